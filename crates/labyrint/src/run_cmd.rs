//! `labyrint run`: the whole timed mission in the physics simulator (the main job).

use crate::explore_cmd::{parse_stop, parse_strategy};
use crate::maze_cmd;
use clap::Args;
use labyrint_core::{Phase, StopRule, Strategy};
use labyrint_maze::Maze;
use labyrint_sim::physics::{self, Config, PhysicsRun};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint run`.
#[derive(Args)]
pub struct RunArgs {
    /// Maze file; the built-in course-like maze if left out.
    #[arg(long)]
    maze: Option<PathBuf>,
    /// Seed of the noise, gyro bias and mismatch sign.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// wall-left, wall-right, nearest, full or best.
    #[arg(long, default_value = "best", value_parser = parse_strategy)]
    strategy: Strategy,
    /// proven or explored.
    #[arg(long, default_value = "proven", value_parser = parse_stop)]
    stop: StopRule,
    /// K_P of the PD law, Q8 (256 = 1 duty step per mm).
    #[arg(long)]
    kp: Option<i16>,
    /// K_D of the PD law, Q8.
    #[arg(long)]
    kd: Option<i16>,
    /// Cruise speed, mm/s.
    #[arg(long)]
    speed: Option<u32>,
    /// Motor gain mismatch, e.g. 0.10 for +-10 %.
    #[arg(long, default_value_t = 0.05)]
    mismatch: f64,
    /// Sensor and gyro noise scale (1 = default, 0 = none).
    #[arg(long, default_value_t = 1.0)]
    noise: f64,
    /// Draw the maze, the driven trajectory and the robot's map into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// One physics run, as printed by `--json`.
#[derive(Serialize)]
pub struct RunReport {
    maze: String,
    seed: u64,
    strategy: &'static str,
    stop: &'static str,
    completed: bool,
    failure: Option<String>,
    mission_time_s: f64,
    phases: BTreeMap<&'static str, f64>,
    on_shortest: bool,
    route_cells: usize,
    true_shortest_cells: u32,
    collisions: u32,
    rms_lateral_error_m: f64,
    max_lateral_error_m: f64,
    rms_heading_error_rad: f64,
    junctions_true: u32,
    junctions_detected: u32,
    junctions_false: u32,
    junctions_missed: u32,
    sim_wall_s: f64,
    sim_time_s: f64,
}

/// The settings of a run from the command line.
pub fn config(args: &RunArgs) -> Config {
    let mut cfg = Config {
        seed: args.seed,
        mismatch: args.mismatch,
        noise: args.noise,
        strategy: args.strategy,
        stop: args.stop,
        record: args.svg.is_some(),
        ..Config::default()
    };
    if let Some(kp) = args.kp {
        cfg.params.gains.k_p = kp;
    }
    if let Some(kd) = args.kd {
        cfg.params.gains.k_d = kd;
    }
    if let Some(v) = args.speed {
        cfg.params.speed_mm_s = v;
    }
    cfg
}

/// The report of a physics run.
pub fn report(name: &str, maze: &Maze, cfg: &Config, r: &PhysicsRun) -> RunReport {
    let shortest = maze.shortest_path().unwrap_or(0);
    let route_cells = r.route.len().saturating_sub(1);
    RunReport {
        maze: name.to_string(),
        seed: cfg.seed,
        strategy: cfg.strategy.name(),
        stop: cfg.stop.name(),
        completed: r.completed,
        failure: r.failure.clone(),
        mission_time_s: r.mission_s(),
        phases: Phase::ALL
            .iter()
            .zip(r.phase_s)
            .map(|(p, s)| (p.name(), s))
            .collect(),
        on_shortest: r.completed
            && route_cells as u32 == shortest
            && r.route.first() == Some(&maze.start())
            && r.route.last() == Some(&maze.goal()),
        route_cells,
        true_shortest_cells: shortest,
        collisions: r.collisions,
        rms_lateral_error_m: r.rms_lateral_m,
        max_lateral_error_m: r.max_lateral_m,
        rms_heading_error_rad: r.rms_heading_rad,
        junctions_true: r.junctions_true,
        junctions_detected: r.junctions_detected,
        junctions_false: r.junctions_false,
        junctions_missed: r.junctions_missed,
        sim_wall_s: r.sim_wall_s,
        sim_time_s: r.sim_s,
    }
}

/// The phases, the total, the delivered route and the wall contacts, as text.
fn print_mission(rep: &RunReport, phase_s: &[f64; 5]) {
    for (p, s) in Phase::ALL.iter().zip(phase_s) {
        println!("  {:<12} {:>8.1} s", p.name(), s);
    }
    println!("  {:<12} {:>8.1} s", "total", rep.mission_time_s);
    println!(
        "{}",
        crate::explore_cmd::route_line(rep.route_cells, rep.true_shortest_cells, rep.on_shortest)
    );
    println!("  wall contacts {}", rep.collisions);
}

/// Runs `labyrint run`.
pub fn run(args: RunArgs) -> Result<ExitCode, String> {
    let (name, maze) = maze_cmd::load(args.maze.as_deref())?;
    let cfg = config(&args);
    let r = physics::run(&maze, &cfg);
    let rep = report(&name, &maze, &cfg, &r);
    if let Some(path) = &args.svg {
        let title = format!("{name}: physics run, {} / {}", rep.strategy, rep.stop);
        crate::explore_cmd::write_mission_svg(
            path,
            &maze,
            &r.known,
            &r.trajectory,
            &r.route,
            &title,
        )?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&rep).map_err(|e| e.to_string())?
        );
    } else {
        println!(
            "{name}: physics mission, strategy {}, stop rule {}, seed {}, mismatch +-{:.0} %",
            rep.strategy,
            rep.stop,
            rep.seed,
            cfg.mismatch * 100.0
        );
        print_mission(&rep, &r.phase_s);
        println!(
            "  lateral error in corridors: RMS {:.1} mm, max {:.1} mm",
            rep.rms_lateral_error_m * 1000.0,
            rep.max_lateral_error_m * 1000.0
        );
        println!(
            "  junction edges: {} true, {} detected, {} false, {} missed",
            rep.junctions_true, rep.junctions_detected, rep.junctions_false, rep.junctions_missed
        );
        println!(
            "  simulated {:.1} s in {:.3} s ({:.0}x real time)",
            rep.sim_time_s,
            rep.sim_wall_s,
            rep.sim_time_s / rep.sim_wall_s.max(1e-9)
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

/// `labyrint bench --physics`: every maze x strategy x stop rule x seed in the physics
/// simulator, in parallel, with a table per strategy.
pub fn bench_physics(
    inputs: &[PathBuf],
    strategies: &[Strategy],
    stops: &[StopRule],
    seeds: u64,
    mismatch: f64,
    json: bool,
) -> Result<ExitCode, String> {
    use indicatif::{ProgressBar, ProgressStyle};
    use rayon::prelude::*;
    let mazes = crate::explore_cmd::load_all(&crate::explore_cmd::maze_files(inputs)?)?;
    let strategies = if strategies.is_empty() {
        vec![Strategy::Best]
    } else {
        strategies.to_vec()
    };
    let stops = if stops.is_empty() {
        vec![StopRule::Proven]
    } else {
        stops.to_vec()
    };
    let mut jobs = Vec::new();
    for i in 0..mazes.len() {
        for &s in &strategies {
            for &r in &stops {
                for seed in 1..=seeds.max(1) {
                    jobs.push((i, s, r, seed));
                }
            }
        }
    }
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} physics runs {elapsed_precise} eta {eta}",
        )
        .map_err(|e| e.to_string())?,
    );
    let started = std::time::Instant::now();
    let reports: Vec<RunReport> = jobs
        .par_iter()
        .map(|&(i, strategy, stop, seed)| {
            let (name, maze) = &mazes[i];
            let cfg = Config {
                seed,
                mismatch,
                strategy,
                stop,
                ..Config::default()
            };
            let rep = report(name, maze, &cfg, &physics::run(maze, &cfg));
            bar.inc(1);
            rep
        })
        .collect();
    bar.finish_and_clear();
    if json {
        for r in &reports {
            println!("{}", serde_json::to_string(r).map_err(|e| e.to_string())?);
        }
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{:<11} {:<9} {:>9} {:>9} {:>8} {:>8} {:>9} {:>8} {:>8} {:>7} {:>7}",
        "strategy",
        "stop",
        "completed",
        "shortest%",
        "mean s",
        "worst s",
        "contacts",
        "rms mm",
        "max mm",
        "j.miss",
        "j.false"
    );
    for &stop in &stops {
        for &s in &strategies {
            let runs: Vec<&RunReport> = reports
                .iter()
                .filter(|r| r.strategy == s.name() && r.stop == stop.name())
                .collect();
            let done: Vec<&&RunReport> = runs.iter().filter(|r| r.completed).collect();
            let n = done.len().max(1) as f64;
            let mean = done.iter().map(|r| r.mission_time_s).sum::<f64>() / n;
            let worst = done.iter().map(|r| r.mission_time_s).fold(0.0, f64::max);
            let rms = (runs
                .iter()
                .map(|r| r.rms_lateral_error_m.powi(2))
                .sum::<f64>()
                / runs.len().max(1) as f64)
                .sqrt();
            let max = runs
                .iter()
                .map(|r| r.max_lateral_error_m)
                .fold(0.0, f64::max);
            println!(
                "{:<11} {:<9} {:>4}/{:<4} {:>9.1} {:>8.1} {:>8.1} {:>9} {:>8.1} {:>8.1} {:>7} {:>7}",
                s.name(),
                stop.name(),
                done.len(),
                runs.len(),
                100.0 * runs.iter().filter(|r| r.on_shortest).count() as f64 / runs.len().max(1) as f64,
                mean,
                worst,
                runs.iter().map(|r| r.collisions).sum::<u32>(),
                rms * 1000.0,
                max * 1000.0,
                runs.iter().map(|r| r.junctions_missed).sum::<u32>(),
                runs.iter().map(|r| r.junctions_false).sum::<u32>(),
            );
        }
    }
    println!(
        "{} physics runs in {:.1} s",
        reports.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}

/// Options of `labyrint tune`.
#[derive(Args)]
pub struct TuneArgs {
    /// Maze files or directories; the built-in maze if left out.
    #[arg(long, num_args = 1..)]
    mazes: Vec<PathBuf>,
    /// Seeds per maze (1..=N).
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// K_P values to try (Q8), comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [80i16, 160, 320, 480])]
    kp: Vec<i16>,
    /// K_D values to try (Q8), comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [0i16, 300, 600, 1200])]
    kd: Vec<i16>,
    /// Motor gain mismatch.
    #[arg(long, default_value_t = 0.10)]
    mismatch: f64,
}

/// Runs `labyrint tune`: a sweep of K_P x K_D, as the seed says gains must be found.
pub fn tune(args: TuneArgs) -> Result<ExitCode, String> {
    use rayon::prelude::*;
    let mazes = if args.mazes.is_empty() {
        vec![maze_cmd::load(None)?]
    } else {
        crate::explore_cmd::load_all(&crate::explore_cmd::maze_files(&args.mazes)?)?
    };
    let mut jobs = Vec::new();
    for &kp in &args.kp {
        for &kd in &args.kd {
            for m in 0..mazes.len() {
                for seed in 1..=args.seeds.max(1) {
                    jobs.push((kp, kd, m, seed));
                }
            }
        }
    }
    let results: Vec<(i16, i16, PhysicsRun)> = jobs
        .par_iter()
        .map(|&(kp, kd, m, seed)| {
            let mut cfg = Config {
                seed,
                mismatch: args.mismatch,
                ..Config::default()
            };
            cfg.params.gains.k_p = kp;
            cfg.params.gains.k_d = kd;
            (kp, kd, physics::run(&mazes[m].1, &cfg))
        })
        .collect();
    println!(
        "{} mazes x {} seeds, mismatch +-{:.0} %",
        mazes.len(),
        args.seeds,
        args.mismatch * 100.0
    );
    println!(
        "{:>6} {:>6} {:>9} {:>8} {:>8} {:>9} {:>8}",
        "K_P", "K_D", "completed", "rms mm", "max mm", "contacts", "mean s"
    );
    for &kp in &args.kp {
        for &kd in &args.kd {
            let runs: Vec<&PhysicsRun> = results
                .iter()
                .filter(|(p, d, _)| *p == kp && *d == kd)
                .map(|(_, _, r)| r)
                .collect();
            let n = runs.len().max(1) as f64;
            let rms = (runs.iter().map(|r| r.rms_lateral_m.powi(2)).sum::<f64>() / n).sqrt();
            let max = runs.iter().map(|r| r.max_lateral_m).fold(0.0, f64::max);
            println!(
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

/// Options of `labyrint hil`.
#[derive(Args)]
pub struct HilArgs {
    /// Maze file; the built-in maze if left out.
    #[arg(long)]
    maze: Option<PathBuf>,
    /// The firmware ELF (built by `cargo xtask firmware`).
    #[arg(
        long,
        default_value = "firmware/target/avr-none/release/labyrint-firmware.elf"
    )]
    elf: PathBuf,
    /// Seed of the noise, gyro bias and mismatch sign.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Motor gain mismatch.
    #[arg(long, default_value_t = 0.05)]
    mismatch: f64,
    /// Simulated seconds after which the run is stopped.
    #[arg(long, default_value_t = 900.0)]
    time_limit: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[cfg(feature = "hil")]
#[derive(Serialize)]
struct HilReport {
    #[serde(flatten)]
    run: RunReport,
    cycles_per_step_max: u64,
    cycles_per_step_mean: f64,
    stack_peak_bytes: u32,
    data_bss_bytes: u32,
    status_frames: u64,
    status_frames_dropped: u16,
}

/// `.data + .bss` of an ELF, from `avr-size -A`.
#[cfg(feature = "hil")]
fn data_bss(elf: &std::path::Path) -> Option<u32> {
    let out = std::process::Command::new("avr-size")
        .arg("-A")
        .arg(elf)
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let size = |name: &str| -> u32 {
        text.lines()
            .find_map(|l| {
                let mut f = l.split_whitespace();
                (f.next() == Some(name))
                    .then(|| f.next()?.parse().ok())
                    .flatten()
            })
            .unwrap_or(0)
    };
    Some(size(".data") + size(".bss"))
}

/// Without the `hil` feature: says how to get it.
#[cfg(not(feature = "hil"))]
pub fn hil(_: HilArgs) -> Result<ExitCode, String> {
    Err(
        "this labyrint was built without hardware in the loop: build it with \
         `cargo build --release --features hil` (needs libclang-dev, libelf-dev, zlib1g-dev, \
         pkg-config; `cargo xtask install-deps` installs them)"
            .into(),
    )
}

#[cfg(feature = "hil")]
/// Runs `labyrint hil`: the firmware in simavr, the robot in the physics simulator.
pub fn hil(args: HilArgs) -> Result<ExitCode, String> {
    let (name, maze) = maze_cmd::load(args.maze.as_deref())?;
    let cfg = Config {
        seed: args.seed,
        mismatch: args.mismatch,
        time_limit_s: args.time_limit,
        ..Config::default()
    };
    let h = labyrint_hil::run(&maze, &cfg, &args.elf)?;
    let statics = data_bss(&args.elf).ok_or("avr-size not found: install binutils-avr")?;
    let rep = HilReport {
        run: report(&name, &maze, &cfg, &h.physics),
        cycles_per_step_max: h.cycles_per_step_max,
        cycles_per_step_mean: h.cycles_per_step_mean,
        stack_peak_bytes: h.stack_peak_bytes(statics),
        data_bss_bytes: statics,
        status_frames: h.status_frames,
        status_frames_dropped: h.status_dropped,
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&rep).map_err(|e| e.to_string())?
        );
    } else {
        let r = &rep.run;
        println!(
            "{name}: firmware in simavr (ATmega1284P, 20 MHz), seed {}",
            r.seed
        );
        print_mission(r, &h.physics.phase_s);
        println!(
            "  control step: max {} cycles ({:.2} ms), mean {:.0} cycles",
            rep.cycles_per_step_max,
            rep.cycles_per_step_max as f64 / 20_000.0,
            rep.cycles_per_step_mean
        );
        println!(
            "  RAM: static {} B + peak stack {} B = {} B of 16384",
            rep.data_bss_bytes,
            rep.stack_peak_bytes,
            rep.data_bss_bytes + rep.stack_peak_bytes
        );
        println!(
            "  simulated {:.1} s in {:.1} s; telemetry of {} steps, {} frames dropped",
            r.sim_time_s, r.sim_wall_s, rep.status_frames, rep.status_frames_dropped
        );
        if let Some(f) = &r.failure {
            println!("  FAILED: {f}");
        }
    }
    Ok(if rep.run.completed {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
