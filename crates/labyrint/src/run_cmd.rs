//! `labyrint run`: the whole timed mission in the physics simulator (the main job).

use crate::explore_cmd::{parse_stop, parse_strategy};
use crate::maze_cmd;
use clap::Args;
use labyrint_core::{Phase, StopRule, Strategy};
use labyrint_maze::render::Svg;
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

/// Runs `labyrint run`.
pub fn run(args: RunArgs) -> Result<ExitCode, String> {
    let (name, maze) = maze_cmd::load(args.maze.as_deref())?;
    let cfg = config(&args);
    let r = physics::run(&maze, &cfg);
    let rep = report(&name, &maze, &cfg, &r);
    if let Some(path) = &args.svg {
        let cols = maze.cols();
        let svg = Svg::new(&maze)
            .fog(|p| r.known[p.row * cols + p.col])
            .trail(&r.trajectory, "#1f6feb", 1.5)
            .route(&r.route, "#d1242f", 3.0)
            .finish(&format!(
                "{name}: physics run, {} / {}",
                rep.strategy, rep.stop
            ));
        std::fs::write(path, svg).map_err(|e| format!("{}: {e}", path.display()))?;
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
        for (p, s) in Phase::ALL.iter().zip(r.phase_s) {
            println!("  {:<12} {:>8.1} s", p.name(), s);
        }
        println!("  {:<12} {:>8.1} s", "total", rep.mission_time_s);
        println!(
            "  delivered route {} cells, true shortest {}: {}",
            rep.route_cells,
            rep.true_shortest_cells,
            if rep.on_shortest {
                "a true shortest path"
            } else {
                "NOT a true shortest path"
            }
        );
        println!("  wall contacts {}", rep.collisions);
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
