//! `labyrint run`: the whole timed mission in the physics simulator (the main job).

use crate::common::{
    load, load_all, maze_files, parse_stop, parse_strategy, physics_report, print_mission,
    write_mission_svg, BriefArgs, FaultArgs, Format, MissionPicture, PhysicsReport, ProfileArgs,
};
use crate::options;
use crate::robot_cmd::RobotArg;
use clap::Args;
use labyrint_core::{StopRule, Strategy};
use labyrint_sim::physics::faults::Faults;
use labyrint_sim::physics::ir::IrTiming;
use labyrint_sim::physics::{self, Config};
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint run`.
#[derive(Args)]
pub struct RunArgs {
    /// Maze file (`-`: standard input); the built-in course-like maze if left out.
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
    /// K_P of the PD law, Q8 (256 = 1 duty step per mm), 0 to 1200 [default: the robot's,
    /// 320 for the built-in robot].
    #[arg(long, value_parser = options::kp)]
    kp: Option<i16>,
    /// K_D of the PD law, Q8, 0 to 2400 [default: the robot's, 600 for the built-in robot].
    #[arg(long, value_parser = options::kd)]
    kd: Option<i16>,
    /// Cruise speed, mm/s, 50 to the robot's wheels' speed at full duty (600 for the
    /// built-in robot) [default: the
    /// robot's, 300 for the built-in robot].
    #[arg(long, value_parser = options::speed)]
    speed: Option<u32>,
    /// Cruise speed on known routes (returning, delivering, going home), mm/s, from the
    /// exploring speed to 9/10 of the motors' top speed [default: the robot's, 540 for the
    /// built-in robot, and at least --speed].
    #[arg(long, value_parser = options::speed)]
    run_speed: Option<u32>,
    #[command(flatten)]
    profile: ProfileArgs,
    /// Motor gain mismatch, 0 to 0.3 (0.10: each motor's gain +-10 %).
    #[arg(long, default_value_t = 0.05, value_parser = options::mismatch)]
    mismatch: f64,
    /// Sensor and gyro noise scale, 0 to 10 (1: the default noise, 0: none).
    #[arg(long, default_value_t = 1.0, value_parser = options::noise)]
    noise: f64,
    /// Draw the maze, the driven trajectory and the robot's map into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    faults: FaultArgs,
    #[command(flatten)]
    brief: BriefArgs,
    #[command(flatten)]
    robot: RobotArg,
}

/// The settings of a run from the command line.
///
/// # Errors
///
/// If the fault options contradict each other, the robot description is refused, or the
/// speed is above the robot's top speed.
pub fn config(args: &RunArgs) -> Result<Config, String> {
    let mut cfg = Config {
        faults: args.faults.faults()?,
        ir_timing: args.faults.ir_timing(),
        seed: args.seed,
        mismatch: args.mismatch,
        noise: args.noise,
        strategy: args.strategy,
        stop: args.stop,
        record: args.svg.is_some(),
        ..Config::default()
    };
    let robot = args.robot.apply(&mut cfg)?;
    cfg.params.gains.k_p = args.kp.unwrap_or(cfg.params.gains.k_p);
    cfg.params.gains.k_d = args.kd.unwrap_or(cfg.params.gains.k_d);
    cfg.params.speed_mm_s = args.speed.unwrap_or(cfg.params.speed_mm_s);
    crate::robot_cmd::speed_within(&robot, cfg.params.speed_mm_s)?;
    let p = &mut cfg.params;
    p.run_speed_mm_s = args.run_speed.unwrap_or(p.run_speed_mm_s.max(p.speed_mm_s));
    crate::robot_cmd::run_speed_within(&robot, p.speed_mm_s, p.run_speed_mm_s)?;
    args.profile.apply(p, &robot.name)?;
    Ok(cfg)
}

/// Runs `labyrint run`.
pub fn run(args: RunArgs) -> Result<ExitCode, String> {
    let (name, maze) = load(args.maze.as_deref())?;
    let mut cfg = config(&args)?;
    cfg.brief = args.brief.briefing(&name, &maze)?;
    let r = physics::run(&maze, &cfg);
    let rep = physics_report(&name, &maze, &cfg, &r);
    // The picture is written first, but a failure to write it is told after the report:
    // the mission's result is never lost for a bad path.
    let picture = args.svg.as_ref().map(|path| {
        let title = format!("{name}: physics run, {} / {}", rep.strategy, rep.stop);
        let pic = MissionPicture {
            known: &r.known,
            trail: &r.trajectory,
            route: &r.route,
            at_stop: r.at_stop.as_deref(),
        };
        write_mission_svg(path, &maze, &pic, &title)
    });
    if args.json {
        outln!(
            "{}",
            serde_json::to_string(&rep).map_err(|e| e.to_string())?
        );
    } else {
        outln!(
            "{name}: physics mission, strategy {}, stop rule {}, seed {}",
            rep.strategy,
            rep.stop,
            rep.seed,
        );
        outln!("  {}", crate::common::settings(&cfg));
        let faults: Vec<_> = cfg
            .faults
            .on()
            .map(|(k, l)| format!("{} ({})", k.name(), k.describe(l)))
            .collect();
        outln!(
            "  faults: {}",
            if faults.is_empty() {
                "none (centred start)".into()
            } else {
                faults.join("; ")
            }
        );
        print_mission(&rep, &r.phase_s);
        if rep.lateral_samples > 0 {
            outln!(
                "  lateral error in corridors: RMS {:.1} mm, max {:.1} mm",
                rep.rms_lateral_error_m * 1000.0,
                rep.max_lateral_error_m * 1000.0
            );
        } else {
            outln!("  lateral error in corridors: not measured (no straight corridor driven)");
        }
        outln!(
            "  junction edges: {} true, {} detected, {} false, {} missed",
            rep.junctions_true,
            rep.junctions_detected,
            rep.junctions_false,
            rep.junctions_missed
        );
        outln!(
            "  simulated {:.1} s in {:.3} s ({:.0}x real time)",
            rep.sim_time_s,
            rep.sim_wall_s,
            rep.sim_time_s / rep.sim_wall_s.max(1e-9)
        );
        if let Some(f) = &rep.failure {
            outln!("  FAILED: {f}");
        }
    }
    if let Some(Err(e)) = picture {
        return Err(format!("the picture was not written: {e}"));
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
    (seeds, mismatch): (u64, f64),
    (faults, ir_timing): (Faults, IrTiming),
    format: Format,
    (robot, brief): (&RobotArg, &BriefArgs),
) -> Result<ExitCode, String> {
    let mut base = Config::default();
    robot.apply(&mut base)?;
    use indicatif::{ProgressBar, ProgressStyle};
    use rayon::prelude::*;
    let mazes = load_all(&maze_files(inputs)?)?;
    let briefs = mazes
        .iter()
        .map(|(name, maze)| brief.briefing(name, maze))
        .collect::<Result<Vec<_>, _>>()?;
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
                for seed in 1..=seeds {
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
    let reports: Vec<PhysicsReport> = jobs
        .par_iter()
        .map(|&(i, strategy, stop, seed)| {
            let (name, maze) = &mazes[i];
            let cfg = Config {
                seed,
                mismatch,
                strategy,
                stop,
                faults,
                ir_timing,
                brief: briefs[i],
                ..base
            };
            let rep = physics_report(name, maze, &cfg, &physics::run(maze, &cfg));
            bar.inc(1);
            rep
        })
        .collect();
    bar.finish_and_clear();
    match format {
        Format::Json => {
            for r in &reports {
                outln!("{}", serde_json::to_string(r).map_err(|e| e.to_string())?);
            }
            return Ok(ExitCode::SUCCESS);
        }
        Format::Csv => {
            outln!("maze,seed,strategy,stop,completed,on_shortest,mission_time_s,route_cells,true_shortest_cells,collisions,rms_lateral_error_mm,max_lateral_error_mm,junctions_missed,junctions_false,proven_claimed,false_proof,time_limit,faults,failure");
            for r in &reports {
                outln!(
                    "{},{},{},{},{},{},{:.3},{},{},{},{:.1},{:.1},{},{},{},{},{},{},{}",
                    r.maze,
                    r.seed,
                    r.strategy,
                    r.stop,
                    r.completed,
                    r.on_shortest,
                    r.mission_time_s,
                    r.route_cells,
                    r.true_shortest_cells,
                    r.collisions,
                    r.rms_lateral_error_m * 1000.0,
                    r.max_lateral_error_m * 1000.0,
                    r.junctions_missed,
                    r.junctions_false,
                    r.proven_claimed,
                    r.false_proof,
                    r.time_limit,
                    r.faults.join(" "),
                    r.failure.as_deref().unwrap_or("").replace(',', ";")
                );
            }
            return Ok(ExitCode::SUCCESS);
        }
        Format::Table => {}
    }
    outln!(
        "physics bench: {} mazes x seeds 1..={seeds}, {}",
        mazes.len(),
        crate::common::settings(&Config { mismatch, ..base })
    );
    outln!(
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
            let runs: Vec<&PhysicsReport> = reports
                .iter()
                .filter(|r| r.strategy == s.name() && r.stop == stop.name())
                .collect();
            let done: Vec<&&PhysicsReport> = runs.iter().filter(|r| r.completed).collect();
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
            outln!(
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
    outln!(
        "{} physics runs in {:.1} s",
        reports.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}
