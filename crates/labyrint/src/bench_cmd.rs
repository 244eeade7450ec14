//! `labyrint bench`: strategies and stop rules compared over many mazes, in parallel, at
//! cell level (or, with `--physics`, the mission in the physics simulator).

use crate::common::Format;
use crate::common::{
    cell_report, load_all, maze_files, parse_stop, parse_strategy, BriefArgs, CellReport, FaultArgs,
};
use crate::options;
use crate::peer::Peer;
use crate::robot_cmd::RobotArg;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use labyrint_core::{Mission, StopRule, Strategy, TimeModel};
use labyrint_sim::cell::run_with;
use rayon::prelude::*;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Maze files, folders of them (.maze and .txt files, subfolders too) or `-` (standard input).
    #[arg(long, required = true, num_args = 1..)]
    mazes: Vec<PathBuf>,
    /// Comma-separated strategies, repeats merged (default: all five at cell level, best
    /// with --physics).
    #[arg(long, value_delimiter = ',', value_parser = parse_strategy)]
    strategies: Vec<Strategy>,
    /// Comma-separated stop rules, repeats merged (default: proven).
    #[arg(long, value_delimiter = ',', value_parser = parse_stop)]
    stop: Vec<StopRule>,
    /// Print one JSON object per run per line instead of the table.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print one CSV row per run instead of the table.
    #[arg(long)]
    csv: bool,
    /// Run the missions in the physics simulator instead of at cell level.
    #[arg(long)]
    physics: bool,
    /// Seeds per maze in the physics simulator (seeds 1..=N), 1 to 1000 [default: 1]. With
    /// --physics only.
    #[arg(long, value_parser = options::seeds)]
    seeds: Option<u64>,
    /// Motor gain mismatch in the physics simulator, 0 to 0.3 [default: 0.05]. With --physics
    /// only.
    #[arg(long, value_parser = options::mismatch)]
    mismatch: Option<f64>,
    /// A peer's per-maze figures to print beside ours (cell level): a CSV with a `maze`
    /// column and `--peer-column` (e.g. ../shared/peers/kerikun11-search.csv).
    #[arg(long, value_name = "FILE.csv", conflicts_with = "physics")]
    peer: Option<PathBuf>,
    /// The peer CSV's column to compare with our search_return_moves / 2.
    #[arg(long, default_value = "total_steps", requires = "peer")]
    peer_column: String,
    /// What the robot is told before it starts.
    #[command(flatten)]
    brief: BriefArgs,
    /// Faults and placement of the physics runs (with --physics only).
    #[command(flatten)]
    faults: FaultArgs,
    /// The robot of the physics runs (with --physics only).
    #[command(flatten)]
    robot: RobotArg,
}

/// Runs `labyrint bench`.
pub fn bench(args: BenchArgs) -> Result<ExitCode, String> {
    let strategies = options::merged(&args.strategies);
    let stops = options::merged(&args.stop);
    if args.physics {
        return crate::run_cmd::bench_physics(
            &args.mazes,
            &strategies,
            &stops,
            (args.seeds.unwrap_or(1), args.mismatch.unwrap_or(0.05)),
            (args.faults.faults()?, args.faults.ir_timing()),
            Format::of(args.json, args.csv),
            (&args.robot, &args.brief),
        );
    }
    if args.seeds.is_some()
        || args.mismatch.is_some()
        || args.faults.given()
        || args.robot.robot.is_some()
    {
        return Err(
            "--seeds, --mismatch, --fault, --placement, --ir-timing and --robot apply to the \
             physics simulator: add --physics, or leave them out"
                .into(),
        );
    }
    let peer = match &args.peer {
        Some(f) => Some(Peer::read(f, &args.peer_column)?),
        None => None,
    };
    let files = maze_files(&args.mazes)?;
    let mazes = load_all(&files)?;
    let briefs = mazes
        .iter()
        .map(|(name, maze)| args.brief.briefing(name, maze))
        .collect::<Result<Vec<_>, _>>()?;
    let strategies = if strategies.is_empty() {
        Strategy::ALL.to_vec()
    } else {
        strategies
    };
    let stops = if stops.is_empty() {
        vec![StopRule::Proven]
    } else {
        stops
    };
    let time = TimeModel::DEFAULT;
    let jobs: Vec<(usize, Strategy, StopRule)> = (0..mazes.len())
        .flat_map(|i| {
            let stops = &stops;
            strategies
                .iter()
                .flat_map(move |&s| stops.iter().map(move |&r| (i, s, r)))
        })
        .collect();
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs {elapsed_precise} eta {eta}")
            .map_err(|e| e.to_string())?,
    );
    let started = std::time::Instant::now();
    let reports: Vec<CellReport> = jobs
        .par_iter()
        .map(|&(i, s, r)| {
            let (name, maze) = &mazes[i];
            let brief = &briefs[i];
            let mission = brief.brief(maze, Mission::new(s, r));
            let run = run_with(maze, mission, &time);
            let mut rep = cell_report(name, (maze, brief), s, r, &run, &time);
            if let Some(p) = &peer {
                rep.peer_steps = p.figure(name);
                rep.ratio = rep.peer_steps.filter(|&n| n > 0).map(|n| {
                    (rep.search_return_moves as f64 / 2.0 / n as f64 * 1000.0).round() / 1000.0
                });
            }
            bar.inc(1);
            rep
        })
        .collect();
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    if args.json {
        for rep in &reports {
            outln!("{}", serde_json::to_string(rep).map_err(|e| e.to_string())?);
        }
    } else if args.csv {
        outln!("maze,strategy,stop,completed,on_shortest,mission_time_s,explore_time_s,lower_bound_time_s,cells_visited,open_cells,moves,turns,route_cells,true_shortest_cells,failure,search_return_moves,peer_steps,ratio,route_bound_time_s");
        for r in &reports {
            outln!(
                "{},{},{},{},{},{:.3},{:.3},{:.3},{},{},{},{},{},{},{},{},{},{},{:.3}",
                r.maze,
                r.strategy,
                r.stop,
                r.completed,
                r.on_shortest,
                r.mission_time_s,
                r.explore_time_s,
                r.lower_bound_time_s,
                r.cells_visited,
                r.open_cells,
                r.moves,
                r.turns,
                r.route_cells,
                r.true_shortest_cells,
                r.failure.as_deref().unwrap_or("").replace(',', ";"),
                r.search_return_moves,
                r.peer_steps.map_or(String::new(), |n| n.to_string()),
                r.ratio.map_or(String::new(), |x| x.to_string()),
                r.route_bound_time_s
            );
        }
    } else {
        print_table(&reports, &strategies, &stops, mazes.len());
        if let Some(p) = &peer {
            print_peer(&reports, &strategies, &stops, p);
        }
        outln!("{} runs in {wall:.1} s", reports.len());
    }
    Ok(ExitCode::SUCCESS)
}

/// Beside the peer: per strategy and stop rule, the mean of our search_return_moves / 2 and
/// of the peer's figure over the mazes both have, and their ratio.
fn print_peer(reports: &[CellReport], strategies: &[Strategy], stops: &[StopRule], peer: &Peer) {
    outln!(
        "{:<11} {:<9} {:>7} {:>14} {:>12} {:>7}",
        "strategy",
        "stop",
        "mazes",
        "search+ret /2",
        "peer",
        "ratio"
    );
    for &stop in stops {
        for &s in strategies {
            let both: Vec<(f64, f64)> = reports
                .iter()
                .filter(|r| r.strategy == s.name() && r.stop == stop.name() && r.completed)
                .filter_map(|r| Some((r.search_return_moves as f64 / 2.0, r.peer_steps? as f64)))
                .collect();
            let n = both.len().max(1) as f64;
            let ours = both.iter().map(|b| b.0).sum::<f64>() / n;
            let theirs = both.iter().map(|b| b.1).sum::<f64>() / n;
            outln!(
                "{:<11} {:<9} {:>7} {:>14.1} {:>12.1} {:>7.3}",
                s.name(),
                stop.name(),
                both.len(),
                ours,
                theirs,
                if theirs > 0.0 { ours / theirs } else { 0.0 }
            );
        }
    }
    outln!(
        "(peer: {}, {} mazes; ours: whole-cell moves exploring and returning, halved: one \
         micromouse cell is two whole cells)",
        peer.column,
        peer.len()
    );
}

fn print_table(reports: &[CellReport], strategies: &[Strategy], stops: &[StopRule], mazes: usize) {
    outln!(
        "{:<11} {:<9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8} {:>9}",
        "strategy",
        "stop",
        "completed",
        "shortest%",
        "mean s",
        "median s",
        "worst s",
        "x bound",
        "x route",
        "visited"
    );
    for &stop in stops {
        for &s in strategies {
            let runs: Vec<&CellReport> = reports
                .iter()
                .filter(|r| r.strategy == s.name() && r.stop == stop.name())
                .collect();
            let done: Vec<&&CellReport> = runs.iter().filter(|r| r.completed).collect();
            let mut times: Vec<f64> = done.iter().map(|r| r.mission_time_s).collect();
            times.sort_by(f64::total_cmp);
            let n = done.len().max(1) as f64;
            let mean = times.iter().sum::<f64>() / n;
            let median = if times.is_empty() {
                0.0
            } else {
                times[times.len() / 2]
            };
            let worst = times.last().copied().unwrap_or(0.0);
            let ratio = done
                .iter()
                .map(|r| r.mission_time_s / r.lower_bound_time_s)
                .sum::<f64>()
                / n;
            let route = done
                .iter()
                .map(|r| r.mission_time_s / r.route_bound_time_s)
                .sum::<f64>()
                / n;
            let visited = done.iter().map(|r| r.cells_visited as f64).sum::<f64>() / n;
            let shortest = 100.0 * runs.iter().filter(|r| r.on_shortest).count() as f64
                / runs.len().max(1) as f64;
            outln!(
                "{:<11} {:<9} {:>4}/{:<4} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>8.2} {:>8.2} {:>9.1}",
                s.name(),
                stop.name(),
                done.len(),
                mazes,
                shortest,
                mean,
                median,
                worst,
                ratio,
                route,
                visited
            );
        }
    }
}
