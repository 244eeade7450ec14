//! What the commands share: loading mazes (files, folders, the built-in one), the parsers of
//! strategy and stop-rule names, and the reports: of a cell-level run ([`CellReport`]) and of
//! a physics run ([`PhysicsReport`]), the delivered-route line, the mission picture. The
//! commands use this module; it uses none of them.

use labyrint_core::{Phase, StopRule, Strategy, TimeModel};
use labyrint_maze::render::Svg;
use labyrint_maze::{parse, parse_bytes, parse_bytes_unrouted, Maze};
use labyrint_sim::cell::{fastest_profile, lower_bound_ms, route_bound_ms, Run};
use labyrint_sim::goal::{Briefing, GoalMode, Rules};
use labyrint_sim::physics::faults::{FaultKind, Faults, Level};
use labyrint_sim::physics::ir::IrTiming;
use labyrint_sim::physics::{Config, PhysicsRun};
use labyrint_sim::proof::{ProofPicture, Seen};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The built-in default maze: a course-like maze made by `labyrint maze gen --seed 2018`.
pub const DEFAULT_MAZE: &str = include_str!("../mazes/default.maze");
/// The name the built-in maze goes by in reports.
pub const DEFAULT_MAZE_NAME: &str = "built-in:default.maze";

/// What a maze read from standard input (`-`) is called in reports and errors.
pub const STDIN_NAME: &str = "<stdin>";

/// Loads `file` (`-`: standard input), or the built-in maze when `None`.
pub fn load(file: Option<&Path>) -> Result<(String, Maze), String> {
    match file {
        Some(f) => read_maze(f),
        None => parse(DEFAULT_MAZE_NAME, DEFAULT_MAZE)
            .map(|m| (DEFAULT_MAZE_NAME.to_string(), m))
            .map_err(|e| e.to_string()),
    }
}

/// Reads one maze file, `-` being standard input.
pub fn read_maze(f: &Path) -> Result<(String, Maze), String> {
    read_with(f, parse_bytes)
}

/// Reads one maze file (`-`: standard input) for a picture: a goal the start cannot reach is
/// no error here. The built-in maze when `None`.
pub fn load_unrouted(file: Option<&Path>) -> Result<(String, Maze), String> {
    match file {
        Some(f) => read_with(f, parse_bytes_unrouted),
        None => load(None),
    }
}

fn read_with(
    f: &Path,
    parse: fn(&str, &[u8]) -> Result<Maze, labyrint_maze::ParseError>,
) -> Result<(String, Maze), String> {
    let name = if f == Path::new("-") {
        STDIN_NAME.to_string()
    } else {
        f.display().to_string()
    };
    if f.is_dir() {
        return Err(format!(
            "{name}: a folder, not a maze file (bench, faults, tune and maze check take folders)"
        ));
    }
    let mut bytes = Vec::new();
    let read = if f == Path::new("-") {
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut bytes).map(|_| ())
    } else {
        std::fs::read(f).map(|b| bytes = b)
    };
    read.map_err(|e| format!("{name}:1:1: cannot read: {e}"))?;
    parse(&name, &bytes)
        .map(|m| (name, m))
        .map_err(|e| e.to_string())
}

/// A strategy by its command-line name (clap value parser).
pub fn parse_strategy(s: &str) -> Result<Strategy, String> {
    Strategy::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Strategy::ALL.iter().map(|s| s.name()).collect();
        format!("unknown strategy {s:?}: use one of {}", names.join(", "))
    })
}

/// A stop rule by its command-line name (clap value parser).
pub fn parse_stop(s: &str) -> Result<StopRule, String> {
    StopRule::from_name(s).ok_or_else(|| format!("unknown stop rule {s:?}: use proven or explored"))
}

/// A goal mode by its command-line name (clap value parser).
pub fn parse_goal(s: &str) -> Result<GoalMode, String> {
    GoalMode::from_name(s).ok_or_else(|| {
        format!(
            "unknown goal mode {s:?}: use {}",
            GoalMode::NAMES.join(" or ")
        )
    })
}

/// A rule set by its command-line name (clap value parser).
pub fn parse_rules(s: &str) -> Result<Rules, String> {
    Rules::from_name(s)
        .ok_or_else(|| format!("unknown rules {s:?}: use {}", Rules::NAMES.join(" or ")))
}

/// What the robot is told before it starts: `--goal` and `--rules` of `explore`, `run`,
/// `bench` and `station`.
#[derive(clap::Args, Clone, Copy, Debug, Default)]
pub struct BriefArgs {
    /// How the robot learns where the goal is: seen (only by standing on it, the seed's
    /// mode) or known (told the maze file's goal cell before it starts) [default: seen, or
    /// known with --rules micromouse].
    #[arg(long, value_parser = parse_goal)]
    pub goal: Option<GoalMode>,
    /// seed: the goal is the maze's G; micromouse: the goal is the centre's 2 x 2 cells (any
    /// counts), told with the maze's bounds (a square of 2N - 1 whole cells, the start in
    /// the south-west corner facing north).
    #[arg(long, default_value = "seed", value_parser = parse_rules)]
    pub rules: Rules,
}

impl BriefArgs {
    /// Whether either option was given (not the seed's defaults).
    pub fn given(&self) -> bool {
        self.goal.is_some() || self.rules != Rules::Seed
    }

    /// The briefing for the maze `name`.
    ///
    /// # Errors
    ///
    /// `NAME: what` where the rules do not fit the maze.
    pub fn briefing(&self, name: &str, maze: &Maze) -> Result<Briefing, String> {
        Briefing::new(maze, self.goal, self.rules).map_err(|e| format!("{name}: {e}"))
    }
}

/// The speed profile's accelerations and turn speed: `--accel`, `--brake`, `--turn-duty` of
/// `run`, `contest` and `faults`.
#[derive(clap::Args, Clone, Copy, Debug, Default)]
pub struct ProfileArgs {
    /// Acceleration, mm/s^2, 100 to 5000 [default: the robot's, 600 for the built-in robot].
    #[arg(long, value_parser = crate::options::accel)]
    pub accel: Option<u32>,
    /// Braking to a stop, mm/s^2, 100 to 5000 [default: the robot's, 900 for the built-in
    /// robot].
    #[arg(long, value_parser = crate::options::accel)]
    pub brake: Option<u32>,
    /// Duty of both motors turning on the spot (the turn speed), from 10 above the motors'
    /// dead band to 255 [default: the robot's, 90 for the built-in robot].
    #[arg(long, value_parser = crate::options::duty)]
    pub turn_duty: Option<u8>,
    /// Quarter turns on known routes (returning, delivering, going home): spot (a stop and a
    /// turn on the spot) or arc (in motion, along a quarter circle of half a cell) [default:
    /// the robot's, arc for the built-in robot].
    #[arg(
        long,
        value_name = "TURNS",
        action = clap::ArgAction::Set,
        value_parser = clap::builder::TypedValueParser::map(
            clap::builder::PossibleValuesParser::new(["spot", "arc"]),
            |s: String| s == "arc"
        )
    )]
    pub turns: Option<bool>,
}

impl ProfileArgs {
    /// Puts what was given into `p`, the settings of `robot` (named in errors).
    ///
    /// # Errors
    ///
    /// A turn duty within 10 of the motors' dead band.
    pub fn apply(&self, p: &mut labyrint_core::Params, robot: &str) -> Result<(), String> {
        p.accel_mm_s2 = self.accel.unwrap_or(p.accel_mm_s2);
        p.brake_mm_s2 = self.brake.unwrap_or(p.brake_mm_s2);
        if let Some(d) = self.turn_duty {
            let low = *p.turn_duty_range().start();
            if !p.turn_duty_range().contains(&d) {
                return Err(format!(
                    "--turn-duty {d}: from {low} (10 above robot {robot:?}'s dead band of {}) to 255",
                    p.dead_duty
                ));
            }
            p.turn_duty = d;
        }
        if let Some(arc) = self.turns {
            p.arc_turns = arc;
        }
        Ok(())
    }
}

/// The fault options of `run` and the physics bench.
#[derive(clap::Args, Clone, Debug)]
pub struct FaultArgs {
    /// Inject a fault: KIND or KIND=course|severe (repeatable). Kinds: placement, ir-garbage,
    /// ir-off, ir-stuck, ir-wrong, gyro-drift, slip, motor-weak, floor-false, frames, bump
    /// (docs/reliability.md).
    #[arg(long = "fault", value_name = "KIND[=LEVEL]", value_parser = Faults::parse_one)]
    pub faults: Vec<(FaultKind, Level)>,
    /// The start pose: random in the start square (placement at course level) or centre
    /// [default: random].
    #[arg(long, value_parser = ["random", "centre"])]
    pub placement: Option<String>,
    /// The IR units' model: datasheet (free-running units measuring every 38.3 +- 9.6 ms, held
    /// outputs, a beam with a width) or ideal (an exact reading every sample) [default:
    /// datasheet].
    #[arg(long, value_parser = ["datasheet", "ideal"])]
    pub ir_timing: Option<String>,
}

impl FaultArgs {
    /// Whether any of these options was given.
    pub fn given(&self) -> bool {
        !self.faults.is_empty() || self.placement.is_some() || self.ir_timing.is_some()
    }

    /// The IR units' model asked for.
    pub fn ir_timing(&self) -> IrTiming {
        self.ir_timing
            .as_deref()
            .and_then(IrTiming::from_name)
            .unwrap_or_default()
    }

    /// The faults asked for.
    ///
    /// # Errors
    ///
    /// If `--placement centre` comes with a placement fault.
    pub fn faults(&self) -> Result<Faults, String> {
        let centre = self.placement.as_deref() == Some("centre");
        let mut f = if centre {
            Faults::NONE
        } else {
            Faults::DEFAULT
        };
        for &(k, l) in &self.faults {
            if k == FaultKind::Placement && centre {
                return Err(format!(
                    "--fault placement={} contradicts --placement centre",
                    l.name()
                ));
            }
            f.set(k, Some(l));
        }
        Ok(f)
    }
}

/// How a bench prints its runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// The summary table.
    Table,
    /// One JSON object per run per line.
    Json,
    /// A header and one CSV row per run.
    Csv,
}

impl Format {
    /// From the `--json` and `--csv` flags (clap keeps them apart).
    pub fn of(json: bool, csv: bool) -> Format {
        match (json, csv) {
            (true, _) => Format::Json,
            (false, true) => Format::Csv,
            _ => Format::Table,
        }
    }
}

/// The report line on the delivered route (none: nothing delivered).
pub fn route_line(route_cells: usize, true_shortest: u32, on_shortest: bool) -> String {
    if route_cells == 0 {
        return format!("  nothing delivered (true shortest path {true_shortest} cells)");
    }
    format!(
        "  delivered route {route_cells} cells, true shortest {true_shortest}: {}",
        if on_shortest {
            "a true shortest path"
        } else {
            "NOT a true shortest path"
        }
    )
}

/// What a mission picture shows.
pub struct MissionPicture<'a> {
    /// For each maze cell (row-major), whether the robot knew it at the end.
    pub known: &'a [bool],
    /// The path driven, cell units.
    pub trail: &'a [(f64, f64)],
    /// The delivered route.
    pub route: &'a [labyrint_maze::Pos],
    /// What the robot knew when it stopped exploring, for the proof.
    pub at_stop: Option<&'a [Seen]>,
}

/// Writes the picture of a mission: the maze, the cells the robot never knew greyed, the
/// path it drove (blue), the delivered route (red), and the proof at the moment it stopped
/// exploring ([`ProofPicture`]): the optimistic route (unexplored cells taken as open,
/// dashed green) and each cell unexplored then outlined in orange with its optimistic
/// detour, no shorter than the route when the proof holds.
///
/// # Errors
///
/// If the file cannot be written (the message names it).
pub fn write_mission_svg(
    path: &std::path::Path,
    maze: &Maze,
    pic: &MissionPicture,
    title: &str,
) -> Result<(), String> {
    let cols = maze.cols();
    let mut svg = Svg::new(maze)
        .fog(|p| pic.known.get(p.row * cols + p.col).copied().unwrap_or(true))
        .trail(pic.trail, "#1f6feb", 2.0)
        .route(pic.route, "#d1242f", 4.0);
    let mut title = title.to_string();
    if let Some(seen) = pic.at_stop {
        let proof = ProofPicture::new(maze, seen.to_vec());
        let labels: Vec<(labyrint_maze::Pos, String)> = proof
            .detours
            .iter()
            .enumerate()
            .filter_map(|(i, d)| {
                d.map(|d| (labyrint_maze::Pos::new(i / cols, i % cols), d.to_string()))
            })
            .collect();
        svg = svg
            .dashed(&proof.optimistic, "#1a7f37", 2.5)
            .labels(&labels, "#bc4c00");
        title.push_str(&match (proof.known_len(), proof.optimistic_len()) {
            (Some(k), Some(o)) => {
                format!(
                "; at the stop: known route {k} moves, optimistic {o}, {} unexplored cells, the \
                 shortest detour through one {}{}",
                labels.len(),
                proof.detours.iter().flatten().min().map_or("-".into(), |d| d.to_string()),
                if proof.proven() { ": proven" } else { ": not a proof" }
            )
            }
            _ => "; at the stop: no known route".into(),
        });
    }
    std::fs::write(path, svg.finish(&title)).map_err(|e| format!("{}: {e}", path.display()))
}

/// Whether a file found in a folder is taken for a maze: `.maze` (the text format) or
/// `.txt` (the micromouse classic format, as in the public collections).
pub fn is_maze_file(p: &Path) -> bool {
    p.extension().is_some_and(|e| e == "maze" || e == "txt")
}

/// Expands folders into the maze files in them and their subfolders (sorted, by
/// [`is_maze_file`]; the others are skipped and counted on standard error). Files named
/// themselves are taken whatever their names, and `-` is standard input.
pub fn maze_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let mut skipped = Vec::new();
            let before = files.len();
            walk(input, &mut files, &mut skipped)?;
            files[before..].sort();
            if !skipped.is_empty() {
                skipped.sort();
                let shown: Vec<String> = skipped
                    .iter()
                    .take(3)
                    .map(|p| p.display().to_string())
                    .collect();
                eprintln!(
                    "labyrint: {}: skipped {} file{} not ending in .maze or .txt ({}{})",
                    input.display(),
                    skipped.len(),
                    if skipped.len() == 1 { "" } else { "s" },
                    shown.join(", "),
                    if skipped.len() > 3 { ", ..." } else { "" }
                );
            }
        } else {
            files.push(input.clone());
        }
    }
    if files.iter().filter(|f| *f == Path::new("-")).count() > 1 {
        return Err("standard input (-) given twice: it holds one maze".into());
    }
    Ok(files)
}

fn walk(dir: &Path, files: &mut Vec<PathBuf>, skipped: &mut Vec<PathBuf>) -> Result<(), String> {
    for e in std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))? {
        let p = e.map_err(|e| format!("{}: {e}", dir.display()))?.path();
        if p.is_dir() {
            walk(&p, files, skipped)?;
        } else if is_maze_file(&p) {
            files.push(p);
        } else {
            skipped.push(p);
        }
    }
    Ok(())
}

/// Loads every maze, failing on the first bad one with its place.
pub fn load_all(files: &[PathBuf]) -> Result<Vec<(String, Maze)>, String> {
    if files.is_empty() {
        return Err("no maze files found".into());
    }
    files.iter().map(|f| read_maze(f)).collect()
}

/// Seconds rounded to the millisecond (the simulators' resolution), for reports.
pub fn ms(s: f64) -> f64 {
    (s * 1000.0).round() / 1000.0
}

/// Metres rounded to a tenth of a millimetre, for reports.
pub fn tenth_mm(m: f64) -> f64 {
    (m * 10_000.0).round() / 10_000.0
}

/// The course's time limit of a run (TSEA56 2015: at most 10 minutes).
pub const COURSE_LIMIT_S: f64 = 600.0;

/// Seconds per mission phase, printed as a JSON object in mission order (explore, return,
/// pickup, deliver, return_home) with the phases' one set of names ([`Phase::name`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Phases(pub [f64; 5]);

impl Serialize for Phases {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(Phase::ALL.len()))?;
        for (p, &t) in Phase::ALL.iter().zip(&self.0) {
            m.serialize_entry(p.name(), &ms(t))?;
        }
        m.end()
    }
}

/// One cell-level run, as `explore --json` and `bench --json` print it.
#[derive(Serialize)]
pub struct CellReport {
    pub maze: String,
    pub strategy: &'static str,
    pub stop: &'static str,
    /// `seen` or `known`: whether the robot was told the goal.
    pub goal: &'static str,
    /// `seed` or `micromouse`.
    pub rules: &'static str,
    pub completed: bool,
    pub failure: Option<String>,
    pub mission_time_s: f64,
    pub explore_time_s: f64,
    pub goal_found_s: Option<f64>,
    pub phases: Phases,
    pub cells_visited: u32,
    pub moves: u32,
    /// Whole-cell moves while exploring and returning to the start (what a micromouse
    /// search run counts, in whole cells: two to a micromouse cell).
    pub search_return_moves: u32,
    /// A peer's figure for this maze (`bench --peer`), in its own units.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peer_steps: Option<u32>,
    /// `search_return_moves / 2` over `peer_steps`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ratio: Option<f64>,
    pub turns: u32,
    pub open_cells: usize,
    pub route_cells: usize,
    pub true_shortest_cells: u32,
    pub on_shortest: bool,
    pub lower_bound_time_s: f64,
    /// The second bound: the true shortest route four times with its turns, at the robot's
    /// fastest profile (`labyrint_sim::cell::route_bound_ms`).
    pub route_bound_time_s: f64,
    /// The mission took longer than the course's 10 minutes ([`COURSE_LIMIT_S`]).
    pub over_course_limit: bool,
}

/// The report of one cell-level run.
pub fn cell_report(
    name: &str,
    (maze, brief): (&Maze, &Briefing),
    strategy: Strategy,
    stop: StopRule,
    r: &Run,
    time: &TimeModel,
) -> CellReport {
    let true_shortest = brief.shortest(maze).unwrap_or(0);
    let route_cells = r.route.len().saturating_sub(1);
    let on_shortest = r.completed
        && route_cells as u32 == true_shortest
        && r.route.first() == Some(&maze.start())
        && r.route.last().is_some_and(|&p| brief.is_goal(maze, p));
    CellReport {
        maze: name.to_string(),
        strategy: strategy.name(),
        stop: stop.name(),
        goal: brief.goal_name(),
        rules: brief.rules_name(),
        completed: r.completed,
        failure: r.failure.clone(),
        mission_time_s: r.mission_ms() as f64 / 1000.0,
        explore_time_s: r.phase_ms[0] as f64 / 1000.0,
        goal_found_s: r.goal_found_ms.map(|t| t as f64 / 1000.0),
        phases: Phases(r.phase_ms.map(|ms| ms as f64 / 1000.0)),
        cells_visited: r.cells_visited,
        moves: r.moves,
        search_return_moves: r.phase_moves[0] + r.phase_moves[1],
        peer_steps: None,
        ratio: None,
        turns: r.turns,
        open_cells: maze.open_cells(),
        route_cells,
        true_shortest_cells: true_shortest,
        on_shortest,
        lower_bound_time_s: lower_bound_ms(maze, time) as f64 / 1000.0,
        route_bound_time_s: route_bound_ms(maze, &fastest_profile()) as f64 / 1000.0,
        over_course_limit: r.mission_ms() as f64 / 1000.0 > COURSE_LIMIT_S,
    }
}

/// One physics run, as `run --json`, `bench --physics --json` and `hil --json` print it.
#[derive(Serialize)]
pub struct PhysicsReport {
    pub maze: String,
    /// The robot description's name.
    pub robot: String,
    pub seed: u64,
    pub strategy: &'static str,
    pub stop: &'static str,
    /// `seen` or `known`: whether the robot was told the goal.
    pub goal: &'static str,
    /// `seed` or `micromouse`.
    pub rules: &'static str,
    pub completed: bool,
    pub failure: Option<String>,
    pub mission_time_s: f64,
    pub phases: Phases,
    pub on_shortest: bool,
    pub route_cells: usize,
    pub true_shortest_cells: u32,
    /// Wall contacts (the older name of `contacts`, kept for the scripts that read it).
    pub collisions: u32,
    /// Wall contacts.
    pub contacts: u32,
    /// The mission took longer than the course's 10 minutes ([`COURSE_LIMIT_S`]).
    pub over_course_limit: bool,
    /// K_P of the PD law, Q8.
    pub k_p: i16,
    /// K_D of the PD law, Q8.
    pub k_d: i16,
    /// Cruise speed exploring, mm/s.
    pub speed_mm_s: u32,
    /// Cruise speed on known routes, mm/s.
    pub run_speed_mm_s: u32,
    pub accel_mm_s2: u32,
    pub brake_mm_s2: u32,
    pub turn_duty: u8,
    /// Quarter turns on known routes: `"spot"` or `"arc"`.
    pub turns: &'static str,
    /// Motor gain mismatch (0.10: +-10 %).
    pub mismatch: f64,
    /// Sensor and gyro noise scale.
    pub noise: f64,
    /// Samples of the lateral error in straight corridors (0: none, and no figures).
    pub lateral_samples: u64,
    pub rms_lateral_error_m: f64,
    pub max_lateral_error_m: f64,
    pub rms_heading_error_rad: f64,
    pub junctions_true: u32,
    pub junctions_detected: u32,
    pub junctions_false: u32,
    pub junctions_missed: u32,
    pub sim_wall_s: f64,
    pub sim_time_s: f64,
    /// The faults of the run, `KIND=LEVEL`.
    pub faults: Vec<String>,
    /// Exploring ended with the stop rule met: the route was claimed a shortest path.
    pub proven_claimed: bool,
    /// The claim was false (wrong goal, or not the true shortest length).
    pub false_proof: bool,
    /// Ended by the time limit.
    pub time_limit: bool,
}

/// Whether a physics run completed and delivered on a true shortest path of `maze` to a
/// cell of the goal as `brief` has it.
pub fn on_shortest(maze: &Maze, brief: &Briefing, r: &PhysicsRun) -> bool {
    r.completed
        && r.route.len().saturating_sub(1) as u32 == brief.shortest(maze).unwrap_or(0)
        && r.route.first() == Some(&maze.start())
        && r.route.last().is_some_and(|&p| brief.is_goal(maze, p))
}

/// The report of a physics run.
pub fn physics_report(name: &str, maze: &Maze, cfg: &Config, r: &PhysicsRun) -> PhysicsReport {
    let shortest = cfg.brief.shortest(maze).unwrap_or(0);
    let route_cells = r.route.len().saturating_sub(1);
    PhysicsReport {
        maze: name.to_string(),
        robot: cfg.robot.to_string(),
        seed: cfg.seed,
        strategy: cfg.strategy.name(),
        stop: cfg.stop.name(),
        goal: cfg.brief.goal_name(),
        rules: cfg.brief.rules_name(),
        completed: r.completed,
        failure: r.failure.clone(),
        mission_time_s: ms(r.mission_s()),
        phases: Phases(r.phase_s),
        on_shortest: on_shortest(maze, &cfg.brief, r),
        route_cells,
        true_shortest_cells: shortest,
        collisions: r.collisions,
        contacts: r.collisions,
        over_course_limit: r.mission_s() > COURSE_LIMIT_S,
        k_p: cfg.params.gains.k_p,
        k_d: cfg.params.gains.k_d,
        speed_mm_s: cfg.params.speed_mm_s,
        run_speed_mm_s: cfg.params.run_speed_mm_s,
        accel_mm_s2: cfg.params.accel_mm_s2,
        brake_mm_s2: cfg.params.brake_mm_s2,
        turn_duty: cfg.params.turn_duty,
        turns: turns_name(&cfg.params),
        mismatch: cfg.mismatch,
        noise: cfg.noise,
        lateral_samples: r.lateral_samples,
        rms_lateral_error_m: tenth_mm(r.rms_lateral_m),
        max_lateral_error_m: tenth_mm(r.max_lateral_m),
        rms_heading_error_rad: (r.rms_heading_rad * 10_000.0).round() / 10_000.0,
        junctions_true: r.junctions_true,
        junctions_detected: r.junctions_detected,
        junctions_false: r.junctions_false,
        junctions_missed: r.junctions_missed,
        sim_wall_s: ms(r.sim_wall_s),
        sim_time_s: ms(r.sim_s),
        faults: cfg
            .faults
            .on()
            .map(|(k, l)| format!("{}={}", k.name(), l.name()))
            .collect(),
        proven_claimed: r.proven_claimed,
        false_proof: r.false_proof,
        time_limit: r.timed_out,
    }
}

/// How the robot takes quarter turns on known routes, as the reports name it.
pub fn turns_name(p: &labyrint_core::Params) -> &'static str {
    if p.arc_turns {
        "arc"
    } else {
        "spot"
    }
}

/// The settings a physics run was made with, as the reports name them.
pub fn settings(cfg: &Config) -> String {
    format!(
        "robot {}, K_P {}, K_D {}, speed {} mm/s, run {} mm/s, accel {} / brake {} mm/s^2, turn duty {}, turns {}, mismatch +-{:.0} %, noise x{}",
        cfg.robot,
        cfg.params.gains.k_p,
        cfg.params.gains.k_d,
        cfg.params.speed_mm_s,
        cfg.params.run_speed_mm_s,
        cfg.params.accel_mm_s2,
        cfg.params.brake_mm_s2,
        cfg.params.turn_duty,
        turns_name(&cfg.params),
        cfg.mismatch * 100.0,
        cfg.noise
    )
}

/// The phases, the total, the delivered route and the contacts, as text: no route line
/// when nothing was delivered.
pub fn print_mission(rep: &PhysicsReport, phase_s: &[f64; 5]) {
    for (p, s) in Phase::ALL.iter().zip(phase_s) {
        outln!("  {:<12} {:>8.1} s", p.name(), s);
    }
    outln!(
        "  {:<12} {:>8.1} s{}",
        "total",
        rep.mission_time_s,
        if rep.over_course_limit {
            "  OVER the course's 10-minute limit"
        } else {
            ""
        }
    );
    outln!(
        "{}",
        route_line(rep.route_cells, rep.true_shortest_cells, rep.on_shortest)
    );
    outln!("  contacts {}", rep.contacts);
}
