//! `labyrint explore` (one mission at cell level) and `labyrint bench` (strategies compared
//! over many mazes, in parallel).

use crate::maze_cmd;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use labyrint_core::{Phase, StopRule, Strategy, TimeModel};
use labyrint_maze::render::Svg;
use labyrint_maze::{parse_file, Maze};
use labyrint_sim::cell::{lower_bound_ms, run, Run};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint explore`.
#[derive(Args)]
pub struct ExploreArgs {
    /// Maze file; the built-in maze if left out.
    #[arg(long)]
    maze: Option<PathBuf>,
    /// wall-left, wall-right, nearest, full or best.
    #[arg(long, default_value = "best", value_parser = parse_strategy)]
    strategy: Strategy,
    /// proven (certain shortest path) or explored (shortest within the explored area).
    #[arg(long, default_value = "proven", value_parser = parse_stop)]
    stop: StopRule,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Draw the maze, what the robot knew at the end and its path into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// Options of `labyrint bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Maze files or directories of them.
    #[arg(long, required = true, num_args = 1..)]
    mazes: Vec<PathBuf>,
    /// Comma-separated strategies (default: all five).
    #[arg(long, value_delimiter = ',', value_parser = parse_strategy)]
    strategies: Vec<Strategy>,
    /// Comma-separated stop rules (default: proven).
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
    /// Seeds per maze in the physics simulator (seeds 1..=N).
    #[arg(long, default_value_t = 1)]
    seeds: u64,
    /// Motor gain mismatch in the physics simulator.
    #[arg(long, default_value_t = 0.05)]
    mismatch: f64,
}

pub fn parse_strategy(s: &str) -> Result<Strategy, String> {
    Strategy::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Strategy::ALL.iter().map(|s| s.name()).collect();
        format!("unknown strategy {s:?}: use one of {}", names.join(", "))
    })
}

pub fn parse_stop(s: &str) -> Result<StopRule, String> {
    StopRule::from_name(s).ok_or_else(|| format!("unknown stop rule {s:?}: use proven or explored"))
}

/// One run, as printed by `--json`.
#[derive(Serialize)]
pub struct RunReport {
    maze: String,
    strategy: &'static str,
    stop: &'static str,
    completed: bool,
    failure: Option<String>,
    mission_time_s: f64,
    explore_time_s: f64,
    goal_found_s: Option<f64>,
    phases: BTreeMap<&'static str, f64>,
    cells_visited: u32,
    moves: u32,
    turns: u32,
    open_cells: usize,
    route_cells: usize,
    true_shortest_cells: u32,
    on_shortest: bool,
    lower_bound_time_s: f64,
}

fn report(
    name: &str,
    maze: &Maze,
    strategy: Strategy,
    stop: StopRule,
    r: &Run,
    time: &TimeModel,
) -> RunReport {
    let true_shortest = maze.shortest_path().unwrap_or(0);
    let route_cells = r.route.len().saturating_sub(1);
    let on_shortest = r.completed
        && route_cells as u32 == true_shortest
        && r.route.first() == Some(&maze.start())
        && r.route.last() == Some(&maze.goal());
    RunReport {
        maze: name.to_string(),
        strategy: strategy.name(),
        stop: stop.name(),
        completed: r.completed,
        failure: r.failure.clone(),
        mission_time_s: r.mission_ms() as f64 / 1000.0,
        explore_time_s: r.phase_ms[0] as f64 / 1000.0,
        goal_found_s: r.goal_found_ms.map(|ms| ms as f64 / 1000.0),
        phases: Phase::ALL
            .iter()
            .zip(r.phase_ms)
            .map(|(p, ms)| (p.name(), ms as f64 / 1000.0))
            .collect(),
        cells_visited: r.cells_visited,
        moves: r.moves,
        turns: r.turns,
        open_cells: maze.open_cells(),
        route_cells,
        true_shortest_cells: true_shortest,
        on_shortest,
        lower_bound_time_s: lower_bound_ms(maze, time) as f64 / 1000.0,
    }
}

/// Runs `labyrint explore`.
pub fn explore(args: ExploreArgs) -> Result<ExitCode, String> {
    let (name, maze) = maze_cmd::load(args.maze.as_deref())?;
    let time = TimeModel::DEFAULT;
    let r = run(&maze, args.strategy, args.stop, &time);
    let rep = report(&name, &maze, args.strategy, args.stop, &r, &time);
    if let Some(path) = &args.svg {
        let trail: Vec<(f64, f64)> = r
            .path
            .iter()
            .map(|p| (p.col as f64 + 0.5, p.row as f64 + 0.5))
            .collect();
        let title = format!("{name}: {} / {}", rep.strategy, rep.stop);
        write_mission_svg(path, &maze, &r.known, &trail, &r.route, &title)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&rep).map_err(|e| e.to_string())?
        );
    } else {
        println!("{name}: strategy {}, stop rule {}", rep.strategy, rep.stop);
        for (p, ms) in Phase::ALL.iter().zip(r.phase_ms) {
            println!("  {:<12} {:>8.1} s", p.name(), ms as f64 / 1000.0);
        }
        println!(
            "  {:<12} {:>8.1} s  (lower bound {:.1} s)",
            "total", rep.mission_time_s, rep.lower_bound_time_s
        );
        println!(
            "  visited {} of {} open cells, {} moves, {} turns",
            rep.cells_visited, rep.open_cells, rep.moves, rep.turns
        );
        println!(
            "{}",
            route_line(rep.route_cells, rep.true_shortest_cells, rep.on_shortest)
        );
        if let Some(f) = &rep.failure {
            println!("  FAILED: {f}");
        }
    }
    Ok(if rep.completed {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// The report line on the delivered route.
pub fn route_line(route_cells: usize, true_shortest: u32, on_shortest: bool) -> String {
    format!(
        "  delivered route {route_cells} cells, true shortest {true_shortest}: {}",
        if on_shortest {
            "a true shortest path"
        } else {
            "NOT a true shortest path"
        }
    )
}

/// Writes the picture of a mission: the maze, the cells the robot never knew greyed
/// (`known` is row-major), the path it drove (blue) and the delivered route (red).
///
/// # Errors
///
/// If the file cannot be written (the message names it).
pub fn write_mission_svg(
    path: &std::path::Path,
    maze: &Maze,
    known: &[bool],
    trail: &[(f64, f64)],
    route: &[labyrint_maze::Pos],
    title: &str,
) -> Result<(), String> {
    let cols = maze.cols();
    let svg = Svg::new(maze)
        .fog(|p| known.get(p.row * cols + p.col).copied().unwrap_or(true))
        .trail(trail, "#1f6feb", 2.0)
        .route(route, "#d1242f", 4.0)
        .finish(title);
    std::fs::write(path, svg).map_err(|e| format!("{}: {e}", path.display()))
}

/// Expands directories into the maze files in them (sorted).
pub fn maze_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(input)
                .map_err(|e| format!("{}: {e}", input.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file())
                .collect();
            v.sort();
            files.extend(v);
        } else {
            files.push(input.clone());
        }
    }
    Ok(files)
}

/// Loads every maze, failing on the first bad one with its place.
pub fn load_all(files: &[PathBuf]) -> Result<Vec<(String, Maze)>, String> {
    files
        .iter()
        .map(|f| {
            parse_file(f)
                .map(|m| (f.display().to_string(), m))
                .map_err(|e| e.to_string())
        })
        .collect()
}

/// Runs `labyrint bench`.
pub fn bench(args: BenchArgs) -> Result<ExitCode, String> {
    if args.physics {
        return crate::run_cmd::bench_physics(
            &args.mazes,
            &args.strategies,
            &args.stop,
            args.seeds,
            args.mismatch,
            args.json,
        );
    }
    let files = maze_files(&args.mazes)?;
    let mazes = load_all(&files)?;
    let strategies = if args.strategies.is_empty() {
        Strategy::ALL.to_vec()
    } else {
        args.strategies
    };
    let stops = if args.stop.is_empty() {
        vec![StopRule::Proven]
    } else {
        args.stop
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
    let reports: Vec<RunReport> = jobs
        .par_iter()
        .map(|&(i, s, r)| {
            let (name, maze) = &mazes[i];
            let rep = report(name, maze, s, r, &run(maze, s, r, &time), &time);
            bar.inc(1);
            rep
        })
        .collect();
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    if args.json {
        for rep in &reports {
            println!("{}", serde_json::to_string(rep).map_err(|e| e.to_string())?);
        }
    } else if args.csv {
        println!("maze,strategy,stop,completed,on_shortest,mission_time_s,explore_time_s,lower_bound_time_s,cells_visited,open_cells,moves,turns,route_cells,true_shortest_cells,failure");
        for r in &reports {
            println!(
                "{},{},{},{},{},{:.3},{:.3},{:.3},{},{},{},{},{},{},{}",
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
                r.failure.as_deref().unwrap_or("").replace(',', ";")
            );
        }
    } else {
        print_table(&reports, &strategies, &stops, mazes.len());
        println!("{} runs in {wall:.1} s", reports.len());
    }
    Ok(ExitCode::SUCCESS)
}

fn print_table(reports: &[RunReport], strategies: &[Strategy], stops: &[StopRule], mazes: usize) {
    println!(
        "{:<11} {:<9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9}",
        "strategy",
        "stop",
        "completed",
        "shortest%",
        "mean s",
        "median s",
        "worst s",
        "x bound",
        "visited"
    );
    for &stop in stops {
        for &s in strategies {
            let runs: Vec<&RunReport> = reports
                .iter()
                .filter(|r| r.strategy == s.name() && r.stop == stop.name())
                .collect();
            let done: Vec<&&RunReport> = runs.iter().filter(|r| r.completed).collect();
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
            let visited = done.iter().map(|r| r.cells_visited as f64).sum::<f64>() / n;
            let shortest = 100.0 * runs.iter().filter(|r| r.on_shortest).count() as f64
                / runs.len().max(1) as f64;
            println!(
                "{:<11} {:<9} {:>4}/{:<4} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>8.2} {:>9.1}",
                s.name(),
                stop.name(),
                done.len(),
                mazes,
                shortest,
                mean,
                median,
                worst,
                ratio,
                visited
            );
        }
    }
}
