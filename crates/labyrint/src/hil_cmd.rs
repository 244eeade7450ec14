//! `labyrint hil`: the mission with the firmware in simavr (hardware in the loop) and the
//! robot in the physics simulator; the report adds the chip's cycles, stack and telemetry.

#[cfg(feature = "hil")]
use crate::common::{load, physics_report, print_mission, PhysicsReport};
use clap::Args;
#[cfg(feature = "hil")]
use labyrint_sim::physics::Config;
#[cfg(feature = "hil")]
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint hil`.
#[derive(Args)]
pub struct HilArgs {
    /// Maze file (`-`: standard input); the built-in maze if left out.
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
    /// Motor gain mismatch, 0 to 0.3.
    #[arg(long, default_value_t = 0.05, value_parser = crate::options::mismatch)]
    mismatch: f64,
    /// Simulated seconds after which the run is stopped, 1 to 3600.
    #[arg(long, default_value_t = 900.0, value_parser = crate::options::time_limit)]
    time_limit: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// The simulated robot's build (the firmware must be built from the same description:
    /// `cargo xtask firmware --robot FILE`).
    #[command(flatten)]
    robot: crate::robot_cmd::RobotArg,
    /// What the firmware's mission is told before it starts (over the PC link, as a station
    /// would tell it).
    #[command(flatten)]
    brief: crate::common::BriefArgs,
}

#[cfg(feature = "hil")]
#[derive(Serialize)]
struct HilReport {
    #[serde(flatten)]
    run: PhysicsReport,
    cycles_per_step_max: u64,
    cycles_per_step_mean: f64,
    stack_peak_bytes: u32,
    data_bss_bytes: u32,
    status_frames: u64,
    status_frames_dropped: u16,
    status_frames_gaps: u32,
    tick_max_cycles: u64,
    tick_overruns: u32,
    ticks_missed: u32,
    frames_dropped_on_chip: u32,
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
    let (name, maze) = load(args.maze.as_deref())?;
    let mut cfg = Config {
        seed: args.seed,
        mismatch: args.mismatch,
        time_limit_s: args.time_limit,
        brief: args.brief.briefing(&name, &maze)?,
        ..Config::default()
    };
    args.robot.apply(&mut cfg)?;
    let h = labyrint_hil::run(&maze, &cfg, &args.elf)?;
    let statics = labyrint_hil::static_ram(&args.elf)?;
    let rep = HilReport {
        run: physics_report(&name, &maze, &cfg, &h.physics),
        cycles_per_step_max: h.cycles_per_step_max,
        cycles_per_step_mean: h.cycles_per_step_mean.round(),
        stack_peak_bytes: h.stack_peak_bytes(statics),
        data_bss_bytes: statics,
        status_frames: h.status_frames,
        status_frames_dropped: h.status_dropped,
        status_frames_gaps: h.status_frames_gaps,
        tick_max_cycles: h.tick_max_cycles,
        tick_overruns: h.tick_overruns,
        ticks_missed: h.ticks_missed,
        frames_dropped_on_chip: h.frames_dropped,
    };
    if args.json {
        outln!(
            "{}",
            serde_json::to_string(&rep).map_err(|e| e.to_string())?
        );
    } else {
        let r = &rep.run;
        outln!(
            "{name}: firmware in simavr (ATmega1284P, 20 MHz), seed {}",
            r.seed
        );
        outln!("  {}", crate::common::settings(&cfg));
        print_mission(r, &h.physics.phase_s);
        outln!(
            "  whole tick: max {} cycles ({:.2} ms of 20), {} overruns, {} ticks missed",
            rep.tick_max_cycles,
            rep.tick_max_cycles as f64 / 20_000.0,
            rep.tick_overruns,
            rep.ticks_missed
        );
        outln!(
            "  step (frame, Robot::step, motors): max {} cycles ({:.2} ms), mean {:.0} cycles",
            rep.cycles_per_step_max,
            rep.cycles_per_step_max as f64 / 20_000.0,
            rep.cycles_per_step_mean
        );
        outln!(
            "  RAM: static {} B + peak stack {} B = {} B of 16384",
            rep.data_bss_bytes,
            rep.stack_peak_bytes,
            rep.data_bss_bytes + rep.stack_peak_bytes
        );
        outln!(
            "  simulated {:.1} s in {:.1} s; telemetry of {} steps: {} frames malformed, {} lost (sequence gaps), {} dropped on the chip",
            r.sim_time_s,
            r.sim_wall_s,
            rep.status_frames,
            rep.status_frames_dropped,
            rep.status_frames_gaps,
            rep.frames_dropped_on_chip
        );
        if let Some(f) = &r.failure {
            outln!("  FAILED: {f}");
        }
    }
    Ok(if rep.run.completed {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
