//! # labyrint
//!
//! The Labyrint command line. `labyrint run` (the main job) simulates a whole timed mission
//! in the physics simulator; `labyrint tune` sweeps the PD gains. `labyrint maze ...` reads, checks, shows, renders and generates
//! maze files; `labyrint explore` runs one mission at cell level and `labyrint bench`
//! compares exploration strategies over many mazes; `labyrint station` is the ground station
//! in the browser and `labyrint replay` plays a recorded session back in it; `labyrint robot check`
//! checks a robot description (`--robot FILE` on every physics command) and `labyrint calibrate
//! ir` fits an IR table to measurements. Run `labyrint --help` for the commands.

/// `println!` to standard output, except that a closed pipe ends the program quietly
/// (status 0, as `head` closing it is no error) and another write error with status 1.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::out::line(format_args!($($arg)*))
    };
}

/// `print!` to standard output, a closed pipe handled as by [`outln!`].
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::out::text(format_args!($($arg)*))
    };
}

mod bench_cmd;
mod calibrate_cmd;
mod common;
mod contest_cmd;
mod explore_cmd;
mod faults_cmd;
mod hil_cmd;
mod maze_cmd;
mod options;
mod out;
mod peer;
mod robot_cmd;
mod run_cmd;
mod station_cmd;
mod tune_cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Labyrint: control software for autonomous maze rescue robots.
#[derive(Parser)]
#[command(name = "labyrint", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Maze files: check, show, render, generate.
    #[command(subcommand)]
    Maze(maze_cmd::MazeCommand),
    /// The main job: the whole timed mission in the physics simulator.
    Run(run_cmd::RunArgs),
    /// The mission with the firmware in simavr (hardware in the loop).
    Hil(hil_cmd::HilArgs),
    /// Sweep K_P x K_D in the physics simulator: RMS lateral error and contacts.
    Tune(tune_cmd::TuneArgs),
    /// Run one mission at cell level and report its phases.
    Explore(explore_cmd::ExploreArgs),
    /// Compare exploration strategies over many mazes (cell level, in parallel).
    Bench(bench_cmd::BenchArgs),
    /// Competition day: one mission from each numbered start, 10 minutes a run, the total.
    Contest(contest_cmd::ContestArgs),
    /// The fault matrix: every fault at course and severe level, against a clean run.
    Faults(faults_cmd::FaultsArgs),
    /// The ground station in the browser: live map, sensors, manual driving, tuning.
    Station(station_cmd::StationArgs),
    /// Play a recorded station session back in the station.
    Replay(station_cmd::ReplayArgs),
    /// Robot descriptions: check, show.
    #[command(subcommand)]
    Robot(robot_cmd::RobotCommand),
    /// Calibrate a robot description from measurements.
    #[command(subcommand)]
    Calibrate(calibrate_cmd::CalibrateCommand),
}

fn main() -> ExitCode {
    out::quiet_panics();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Maze(cmd) => maze_cmd::run(cmd),
        Command::Run(args) => run_cmd::run(args),
        Command::Tune(args) => tune_cmd::tune(args),
        Command::Hil(args) => hil_cmd::hil(args),
        Command::Explore(args) => explore_cmd::explore(args),
        Command::Bench(args) => bench_cmd::bench(args),
        Command::Faults(args) => faults_cmd::faults(args),
        Command::Contest(args) => contest_cmd::contest(args),
        Command::Station(args) => station_cmd::station(args),
        Command::Replay(args) => station_cmd::replay(args),
        Command::Robot(cmd) => robot_cmd::run(cmd),
        Command::Calibrate(cmd) => calibrate_cmd::run(cmd),
    };
    match result {
        Ok(code) => {
            out::flush();
            code
        }
        Err(message) => {
            eprintln!("labyrint: {message}");
            ExitCode::FAILURE
        }
    }
}
