//! `labyrint contest`: competition day in the physics simulator, under the course's rules
//! (TSEA56, 2015): one mission from each numbered start square, a fresh robot each time that
//! knows nothing of the maze, placed anywhere in its start square, at most 10 minutes a run;
//! the lowest total of the three wins.

use crate::common::{
    load, ms, on_shortest, write_mission_svg, MissionPicture, Phases, COURSE_LIMIT_S,
};
use crate::options;
use crate::robot_cmd::RobotArg;
use clap::Args;
use labyrint_sim::goal::Briefing;
use labyrint_sim::physics::{self, Config};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint contest`.
#[derive(Args)]
pub struct ContestArgs {
    /// Maze file with numbered start squares `1`, `2`, `3` (`-`: standard input); the
    /// built-in maze (which has them) if left out.
    #[arg(long)]
    maze: Option<PathBuf>,
    /// Seed of the first run (run N has seed + N - 1): the placement in the start square,
    /// the noise and the motors' mismatch.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Cruise speed, mm/s, 50 to the robot's wheels' speed at full duty (600 for the
    /// built-in robot) [default: the robot's, 300 for the built-in robot].
    #[arg(long, value_parser = options::speed)]
    speed: Option<u32>,
    /// Cruise speed on known routes, mm/s, from the exploring speed to 9/10 of the motors'
    /// top speed [default: the robot's, 540 for the built-in robot, and at least --speed].
    #[arg(long, value_parser = options::speed)]
    run_speed: Option<u32>,
    #[command(flatten)]
    profile: crate::common::ProfileArgs,
    /// Motor gain mismatch, 0 to 0.3.
    #[arg(long, default_value_t = 0.05, value_parser = options::mismatch)]
    mismatch: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Draw each run into DIR/contest-run-N.svg (the folder made if missing).
    #[arg(long, value_name = "DIR")]
    svg_dir: Option<PathBuf>,
    #[command(flatten)]
    robot: RobotArg,
}

/// One run of the contest.
#[derive(Serialize)]
pub struct ContestRun {
    /// The start square's number.
    pub start: u8,
    /// The run's seed.
    pub seed: u64,
    /// Back on the start square, the package delivered.
    pub completed: bool,
    /// From the start button until it stands still on the start square again.
    pub mission_time_s: f64,
    /// Seconds per phase, in mission order.
    pub phases: Phases,
    /// Delivered on a true shortest path from this start.
    pub on_shortest: bool,
    /// Cells of the delivered route.
    pub route_cells: usize,
    /// Cells of a true shortest path from this start.
    pub true_shortest_cells: u32,
    /// Wall contacts.
    pub contacts: u32,
    /// Done within the course's 10 minutes.
    pub within_limit: bool,
    /// What the rules count against the run: over the limit, not done, contacts, not a
    /// shortest path.
    pub violations: Vec<String>,
    /// Why the mission failed, if it did.
    pub failure: Option<String>,
}

/// The whole contest, as `--json` prints it.
#[derive(Serialize)]
pub struct ContestReport {
    /// The maze.
    pub maze: String,
    /// The robot description's name.
    pub robot: String,
    /// The cruise speed exploring, mm/s.
    pub speed_mm_s: u32,
    /// The cruise speed on known routes, mm/s.
    pub run_speed_mm_s: u32,
    /// One run per start square, in number order.
    pub runs: Vec<ContestRun>,
    /// The sum of the runs' times.
    pub total_time_s: f64,
    /// Every run done within the limits: the total counts.
    pub valid: bool,
}

/// Runs `labyrint contest`.
pub fn contest(args: ContestArgs) -> Result<ExitCode, String> {
    let (name, maze) = load(args.maze.as_deref())?;
    if maze.starts().is_empty() {
        return Err(format!(
            "{name}: no numbered start squares: the contest runs once from each of '1', '2' \
             and '3' (mark them in the file: a cell with three walls outside the enclosure; \
             `labyrint maze gen --course` makes such courses)"
        ));
    }
    if let Some(dir) = &args.svg_dir {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let jobs: Vec<(u8, u64)> = maze
        .starts()
        .iter()
        .enumerate()
        .map(|(i, s)| (s.number, args.seed.saturating_add(i as u64)))
        .collect();
    let mut base = Config::default();
    let robot = args.robot.apply(&mut base)?;
    let speed = args.speed.unwrap_or(base.params.speed_mm_s);
    crate::robot_cmd::speed_within(&robot, speed)?;
    let run_speed = args
        .run_speed
        .unwrap_or(base.params.run_speed_mm_s.max(speed));
    crate::robot_cmd::run_speed_within(&robot, speed, run_speed)?;
    args.profile.apply(&mut base.params, &robot.name)?;
    let results: Vec<Result<ContestRun, String>> = jobs
        .par_iter()
        .map(|&(n, seed)| {
            let run_maze = maze
                .from_start(n)
                .ok_or_else(|| format!("{name}: no start {n}"))?;
            let mut cfg = Config {
                seed,
                mismatch: args.mismatch,
                // The rules' limit: a run past it is not done.
                time_limit_s: COURSE_LIMIT_S,
                record: args.svg_dir.is_some(),
                ..base
            };
            cfg.params.speed_mm_s = speed;
            cfg.params.run_speed_mm_s = run_speed;
            let r = physics::run(&run_maze, &cfg);
            if let Some(dir) = &args.svg_dir {
                let path = dir.join(format!("contest-run-{n}.svg"));
                let title = format!("{name}: contest run from start {n}");
                let pic = MissionPicture {
                    known: &r.known,
                    trail: &r.trajectory,
                    route: &r.route,
                    at_stop: r.at_stop.as_deref(),
                };
                write_mission_svg(&path, &run_maze, &pic, &title)?;
            }
            let within_limit = r.completed && !r.timed_out && r.mission_s() <= COURSE_LIMIT_S;
            let shortest = on_shortest(&run_maze, &Briefing::default(), &r);
            let mut violations = Vec::new();
            if r.timed_out || r.mission_s() > COURSE_LIMIT_S {
                violations.push("over the 10-minute limit".to_string());
            } else if !r.completed {
                violations.push("not done".to_string());
            }
            if r.collisions > 0 {
                violations.push(format!("{} contacts", r.collisions));
            }
            if r.completed && !shortest {
                violations.push("not a shortest path".to_string());
            }
            Ok(ContestRun {
                start: n,
                seed,
                completed: r.completed,
                mission_time_s: ms(r.mission_s()),
                phases: Phases(r.phase_s),
                on_shortest: shortest,
                route_cells: r.route.len().saturating_sub(1),
                true_shortest_cells: run_maze.shortest_path().unwrap_or(0),
                contacts: r.collisions,
                within_limit,
                violations,
                failure: r.failure.clone(),
            })
        })
        .collect();
    let runs = results.into_iter().collect::<Result<Vec<_>, _>>()?;
    let total = ms(runs.iter().map(|r| r.mission_time_s).sum());
    let valid = runs.iter().all(|r| r.completed && r.within_limit);
    let rep = ContestReport {
        maze: name,
        robot: robot.name.clone(),
        speed_mm_s: speed,
        run_speed_mm_s: run_speed,
        runs,
        total_time_s: total,
        valid,
    };
    if args.json {
        outln!(
            "{}",
            serde_json::to_string(&rep).map_err(|e| e.to_string())?
        );
    } else {
        print_table(&rep, &args);
    }
    Ok(if rep.valid {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn print_table(rep: &ContestReport, args: &ContestArgs) {
    outln!(
        "{}: contest, robot {}, {} runs, seeds {}.., speed {} mm/s, run {} mm/s, mismatch +-{:.0} %, 10 minutes a run",
        rep.maze,
        rep.robot,
        rep.runs.len(),
        args.seed,
        rep.speed_mm_s,
        rep.run_speed_mm_s,
        args.mismatch * 100.0
    );
    outln!(
        "{:>5} {:>8} {:>7} {:>7} {:>8} {:>12} {:>8} {:>6} {:>9} {:>9}  {}",
        "start",
        "explore",
        "return",
        "pickup",
        "deliver",
        "return_home",
        "total s",
        "route",
        "shortest",
        "contacts",
        "verdict"
    );
    for r in &rep.runs {
        let p = r.phases.0;
        outln!(
            "{:>5} {:>8.1} {:>7.1} {:>7.1} {:>8.1} {:>12.1} {:>8.1} {:>6} {:>9} {:>9}  {}",
            r.start,
            p[0],
            p[1],
            p[2],
            p[3],
            p[4],
            r.mission_time_s,
            r.route_cells,
            r.true_shortest_cells,
            r.contacts,
            if r.violations.is_empty() {
                "ok".to_string()
            } else {
                r.violations.join(", ")
            }
        );
        if let Some(f) = &r.failure {
            outln!("{:>5} FAILED: {f}", "");
        }
    }
    outln!(
        "total {:.1} s: {}",
        rep.total_time_s,
        if rep.valid {
            "valid (every run done within 10 minutes)"
        } else {
            "NOT valid (a run not done within 10 minutes)"
        }
    );
}
