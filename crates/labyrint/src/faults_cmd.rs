//! `labyrint faults`: the fault matrix. One row per fault and level, and one clean row (the
//! robot centred, no fault): every maze x seed in the physics simulator, in parallel.
//!
//! Each fault row runs with random placement at course level (the default of every physics
//! run) and the fault at the level asked for; the placement row with placement at that level.
//! Per row: runs, completed, clean (completed with no contact on a true shortest path), on a
//! true shortest path, contacts, false proofs (a route claimed the shortest that is not),
//! runs ended by the time limit, and the mean time overhead against the clean run of the
//! same maze and seed (over the runs that completed in both).

use crate::common::{load, load_all, maze_files, on_shortest};
use crate::options;
use crate::robot_cmd::RobotArg;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use labyrint_sim::goal::Briefing;
use labyrint_sim::physics::faults::{FaultKind, Faults, Level};
use labyrint_sim::physics::{self, Config, PhysicsRun};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint faults`.
#[derive(Args)]
pub struct FaultsArgs {
    /// Maze files, folders of them (.maze and .txt files, subfolders too) or `-` (standard input); the built-in maze if left out.
    #[arg(long, num_args = 1..)]
    mazes: Vec<PathBuf>,
    /// Seeds per maze (seeds 1..=N).
    #[arg(long, default_value_t = 3, value_parser = options::seeds)]
    seeds: u64,
    /// Levels: course, severe, or both (comma-separated; default both).
    #[arg(long, value_delimiter = ',', value_parser = Level::parse)]
    level: Vec<Level>,
    /// Only these faults (comma-separated; default all).
    #[arg(long, value_delimiter = ',', value_parser = FaultKind::parse)]
    only: Vec<FaultKind>,
    /// Motor gain mismatch, 0 to 0.3.
    #[arg(long, default_value_t = 0.10, value_parser = options::mismatch)]
    mismatch: f64,
    /// Cruise speed on known routes, mm/s, from the robot's exploring speed to 9/10 of its
    /// motors' top speed [default: the robot's].
    #[arg(long, value_parser = options::speed)]
    run_speed: Option<u32>,
    #[command(flatten)]
    profile: crate::common::ProfileArgs,
    /// One JSON object per row instead of the table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    robot: RobotArg,
}

/// One row of the matrix.
#[derive(Serialize, Debug, Default, Clone)]
pub struct Row {
    /// The fault, or `none` for the clean row.
    pub fault: &'static str,
    /// Its level (`-` for the clean row).
    pub level: &'static str,
    /// Runs.
    pub runs: u32,
    /// Back on the start, mission done.
    pub completed: u32,
    /// Completed with no contact, on a true shortest path.
    pub clean: u32,
    /// Delivered on a true shortest path.
    pub on_shortest: u32,
    /// Wall contacts over all runs.
    pub contacts: u32,
    /// Routes claimed the shortest that are not.
    pub false_proofs: u32,
    /// Runs ended by the time limit.
    pub time_limit_runs: u32,
    /// Mean mission time over the clean row's, same maze and seed, %.
    pub mean_overhead_pct: f64,
    /// Why runs failed, and how often.
    pub failures: Vec<String>,
}

/// Runs `labyrint faults`.
pub fn faults(args: FaultsArgs) -> Result<ExitCode, String> {
    let mazes = if args.mazes.is_empty() {
        vec![load(None)?]
    } else {
        load_all(&maze_files(&args.mazes)?)?
    };
    let levels = if args.level.is_empty() {
        Level::ALL.to_vec()
    } else {
        args.level.clone()
    };
    let kinds = if args.only.is_empty() {
        FaultKind::ALL.to_vec()
    } else {
        args.only.clone()
    };
    // Row 0 is the clean row; then each level's faults.
    let mut rows: Vec<(Option<(FaultKind, Level)>, Faults)> = vec![(None, Faults::NONE)];
    for &l in &levels {
        for &k in &kinds {
            rows.push((Some((k, l)), Faults::DEFAULT.with(k, l)));
        }
    }
    let mut jobs = Vec::new();
    for row in 0..rows.len() {
        for m in 0..mazes.len() {
            for seed in 1..=args.seeds {
                jobs.push((row, m, seed));
            }
        }
    }
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} fault runs {elapsed_precise} eta {eta}")
            .map_err(|e| e.to_string())?,
    );
    let started = std::time::Instant::now();
    let mut base = Config::default();
    let robot = args.robot.apply(&mut base)?;
    if let Some(v) = args.run_speed {
        crate::robot_cmd::run_speed_within(&robot, base.params.speed_mm_s, v)?;
        base.params.run_speed_mm_s = v;
    }
    args.profile.apply(&mut base.params, &robot.name)?;
    let runs: Vec<(usize, usize, u64, PhysicsRun)> = jobs
        .par_iter()
        .map(|&(row, m, seed)| {
            let cfg = Config {
                seed,
                mismatch: args.mismatch,
                faults: rows[row].1,
                ..base
            };
            let r = physics::run(&mazes[m].1, &cfg);
            bar.inc(1);
            (row, m, seed, r)
        })
        .collect();
    bar.finish_and_clear();
    let clean_time = |m: usize, seed: u64| {
        runs.iter()
            .find(|(row, mm, s, r)| *row == 0 && *mm == m && *s == seed && r.completed)
            .map(|(.., r)| r.mission_s())
    };
    let mut out = Vec::new();
    for (i, (what, _)) in rows.iter().enumerate() {
        let mut row = Row {
            fault: what.map_or("none", |(k, _)| k.name()),
            level: what.map_or("-", |(_, l)| l.name()),
            ..Row::default()
        };
        let (mut over, mut n_over) = (0.0, 0u32);
        for (_, m, seed, r) in runs.iter().filter(|x| x.0 == i) {
            let maze = &mazes[*m].1;
            let shortest = on_shortest(maze, &Briefing::default(), r);
            row.runs += 1;
            row.completed += r.completed as u32;
            row.on_shortest += shortest as u32;
            row.clean += (shortest && r.collisions == 0) as u32;
            row.contacts += r.collisions;
            row.false_proofs += r.false_proof as u32;
            row.time_limit_runs += r.timed_out as u32;
            if let (true, Some(t0)) = (r.completed, clean_time(*m, *seed)) {
                over += (r.mission_s() - t0) / t0 * 100.0;
                n_over += 1;
            }
            if r.false_proof {
                let why = format!(
                    "{} seed {}: false proof: a route claimed the shortest that is not",
                    mazes[*m].0, seed
                );
                row.failures.push(why);
            }
            if let Some(f) = &r.failure {
                let why = format!("{} seed {}: {f}", mazes[*m].0, seed);
                row.failures.push(why);
            }
        }
        // Rounded to what the times resolve (ms in some 200 s: 0.001 %).
        row.mean_overhead_pct = if n_over > 0 {
            (over / n_over as f64 * 1000.0).round() / 1000.0
        } else {
            0.0
        };
        out.push(row);
    }
    if args.json {
        for r in &out {
            outln!("{}", serde_json::to_string(r).map_err(|e| e.to_string())?);
        }
        return Ok(ExitCode::SUCCESS);
    }
    let cfg = Config {
        mismatch: args.mismatch,
        ..base
    };
    outln!(
        "fault matrix: {} mazes x seeds 1..={}, {}",
        mazes.len(),
        args.seeds,
        crate::common::settings(&cfg)
    );
    outln!(
        "{:<12} {:<7} {:>5} {:>10} {:>7} {:>10} {:>8} {:>6} {:>6} {:>9}  what",
        "fault",
        "level",
        "runs",
        "completed%",
        "clean%",
        "shortest%",
        "contacts",
        "false",
        "t.lim",
        "overhead%"
    );
    let pct = |a: u32, n: u32| 100.0 * a as f64 / n.max(1) as f64;
    for (r, (what, _)) in out.iter().zip(&rows) {
        outln!(
            "{:<12} {:<7} {:>5} {:>10.1} {:>7.1} {:>10.1} {:>8} {:>6} {:>6} {:>+9.1}  {}",
            r.fault,
            r.level,
            r.runs,
            pct(r.completed, r.runs),
            pct(r.clean, r.runs),
            pct(r.on_shortest, r.runs),
            r.contacts,
            r.false_proofs,
            r.time_limit_runs,
            r.mean_overhead_pct,
            what.map_or("centred start, no fault", |(k, l)| k.describe(l)),
        );
    }
    let failed: Vec<_> = out
        .iter()
        .flat_map(|r| r.failures.iter().map(move |f| (r, f)))
        .collect();
    if !failed.is_empty() {
        outln!("\nfailures (and false proofs):");
        for (r, why) in failed.iter().take(40) {
            outln!("  {} {}: {why}", r.fault, r.level);
        }
        if failed.len() > 40 {
            outln!("  ... and {} more", failed.len() - 40);
        }
    }
    outln!(
        "{} physics runs in {:.1} s",
        runs.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}
