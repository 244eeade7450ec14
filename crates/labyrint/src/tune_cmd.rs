//! `labyrint tune`: a sweep of K_P x K_D in the physics simulator, as the seed says the gains
//! must be found (SPEC 4.2): RMS and largest lateral error, contacts and mission time.

use crate::common::{load, load_all, maze_files};
use crate::options;
use crate::robot_cmd::RobotArg;
use clap::Args;
use labyrint_sim::physics::{self, Config, PhysicsRun};
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint tune`.
#[derive(Args)]
pub struct TuneArgs {
    /// Maze files, folders of them (.maze and .txt files, subfolders too) or `-` (standard input); the built-in maze if left out.
    #[arg(long, num_args = 1..)]
    mazes: Vec<PathBuf>,
    /// Seeds per maze (1..=N), 1 to 1000.
    #[arg(long, default_value_t = 3, value_parser = options::seeds)]
    seeds: u64,
    /// K_P values to try (Q8, 0 to 1200), comma-separated, repeats merged.
    #[arg(long, value_delimiter = ',', default_value = "80,160,320,480", value_parser = options::kp)]
    kp: Vec<i16>,
    /// K_D values to try (Q8, 0 to 2400), comma-separated, repeats merged.
    #[arg(long, value_delimiter = ',', default_value = "0,300,600,1200", value_parser = options::kd)]
    kd: Vec<i16>,
    /// Motor gain mismatch, 0 to 0.3.
    #[arg(long, default_value_t = 0.10, value_parser = options::mismatch)]
    mismatch: f64,
    #[command(flatten)]
    robot: RobotArg,
}

/// Runs `labyrint tune`: a sweep of K_P x K_D, as the seed says gains must be found.
pub fn tune(args: TuneArgs) -> Result<ExitCode, String> {
    use rayon::prelude::*;
    let mazes = if args.mazes.is_empty() {
        vec![load(None)?]
    } else {
        load_all(&maze_files(&args.mazes)?)?
    };
    let (kps, kds) = (options::merged(&args.kp), options::merged(&args.kd));
    let mut jobs = Vec::new();
    for &kp in &kps {
        for &kd in &kds {
            for m in 0..mazes.len() {
                for seed in 1..=args.seeds {
                    jobs.push((kp, kd, m, seed));
                }
            }
        }
    }
    let mut base = Config::default();
    args.robot.apply(&mut base)?;
    let results: Vec<(i16, i16, PhysicsRun)> = jobs
        .par_iter()
        .map(|&(kp, kd, m, seed)| {
            let mut cfg = Config {
                seed,
                mismatch: args.mismatch,
                ..base
            };
            cfg.params.gains.k_p = kp;
            cfg.params.gains.k_d = kd;
            (kp, kd, physics::run(&mazes[m].1, &cfg))
        })
        .collect();
    outln!(
        "{} mazes x {} seeds, mismatch +-{:.0} %",
        mazes.len(),
        args.seeds,
        args.mismatch * 100.0
    );
    outln!(
        "{:>6} {:>6} {:>9} {:>8} {:>8} {:>9} {:>8}",
        "K_P",
        "K_D",
        "completed",
        "rms mm",
        "max mm",
        "contacts",
        "mean s"
    );
    for &kp in &kps {
        for &kd in &kds {
            let runs: Vec<&PhysicsRun> = results
                .iter()
                .filter(|(p, d, _)| *p == kp && *d == kd)
                .map(|(_, _, r)| r)
                .collect();
            let n = runs.len().max(1) as f64;
            let rms = (runs.iter().map(|r| r.rms_lateral_m.powi(2)).sum::<f64>() / n).sqrt();
            let max = runs.iter().map(|r| r.max_lateral_m).fold(0.0, f64::max);
            outln!(
                "{:>6} {:>6} {:>4}/{:<4} {:>8.1} {:>8.1} {:>9} {:>8.1}",
                kp,
                kd,
                runs.iter().filter(|r| r.completed).count(),
                runs.len(),
                rms * 1000.0,
                max * 1000.0,
                runs.iter().map(|r| r.collisions).sum::<u32>(),
                runs.iter().map(|r| r.mission_s()).sum::<f64>() / n
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
