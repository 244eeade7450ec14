//! What the commands share: loading mazes (files, folders, the built-in one), the parsers of
//! strategy and stop-rule names, and the reports: of a cell-level run ([`CellReport`]) and of
//! a physics run ([`PhysicsReport`]), the delivered-route line, the mission picture. The
//! commands use this module; it uses none of them.

use labyrint_core::{Phase, StopRule, Strategy, TimeModel};
use labyrint_maze::render::Svg;
use labyrint_maze::{parse, parse_bytes, parse_file, Maze};
use labyrint_sim::cell::{lower_bound_ms, Run};
use labyrint_sim::physics::faults::{FaultKind, Faults, Level};
use labyrint_sim::physics::ir::IrTiming;
use labyrint_sim::physics::{Config, PhysicsRun};
use serde::Serialize;
use std::collections::BTreeMap;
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
    if f == Path::new("-") {
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut bytes)
            .map_err(|e| format!("{STDIN_NAME}: {e}"))?;
        return parse_bytes(STDIN_NAME, &bytes)
            .map(|m| (STDIN_NAME.to_string(), m))
            .map_err(|e| e.to_string());
    }
    parse_file(f)
        .map(|m| (f.display().to_string(), m))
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

/// One cell-level run, as `explore --json` and `bench --json` print it.
#[derive(Serialize)]
pub struct CellReport {
    pub maze: String,
    pub strategy: &'static str,
    pub stop: &'static str,
    pub completed: bool,
    pub failure: Option<String>,
    pub mission_time_s: f64,
    pub explore_time_s: f64,
    pub goal_found_s: Option<f64>,
    pub phases: BTreeMap<&'static str, f64>,
    pub cells_visited: u32,
    pub moves: u32,
    pub turns: u32,
    pub open_cells: usize,
    pub route_cells: usize,
    pub true_shortest_cells: u32,
    pub on_shortest: bool,
    pub lower_bound_time_s: f64,
}

/// The report of one cell-level run.
pub fn cell_report(
    name: &str,
    maze: &Maze,
    strategy: Strategy,
    stop: StopRule,
    r: &Run,
    time: &TimeModel,
) -> CellReport {
    let true_shortest = maze.shortest_path().unwrap_or(0);
    let route_cells = r.route.len().saturating_sub(1);
    let on_shortest = r.completed
        && route_cells as u32 == true_shortest
        && r.route.first() == Some(&maze.start())
        && r.route.last() == Some(&maze.goal());
    CellReport {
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

/// One physics run, as `run --json`, `bench --physics --json` and `hil --json` print it.
#[derive(Serialize)]
pub struct PhysicsReport {
    pub maze: String,
    pub seed: u64,
    pub strategy: &'static str,
    pub stop: &'static str,
    pub completed: bool,
    pub failure: Option<String>,
    pub mission_time_s: f64,
    pub phases: BTreeMap<&'static str, f64>,
    pub on_shortest: bool,
    pub route_cells: usize,
    pub true_shortest_cells: u32,
    pub collisions: u32,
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

/// Whether a physics run completed and delivered on a true shortest path of `maze`.
pub fn on_shortest(maze: &Maze, r: &PhysicsRun) -> bool {
    r.completed
        && r.route.len().saturating_sub(1) as u32 == maze.shortest_path().unwrap_or(0)
        && r.route.first() == Some(&maze.start())
        && r.route.last() == Some(&maze.goal())
}

/// The report of a physics run.
pub fn physics_report(name: &str, maze: &Maze, cfg: &Config, r: &PhysicsRun) -> PhysicsReport {
    let shortest = maze.shortest_path().unwrap_or(0);
    let route_cells = r.route.len().saturating_sub(1);
    PhysicsReport {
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
        on_shortest: on_shortest(maze, r),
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

/// The phases, the total, the delivered route and the wall contacts, as text.
pub fn print_mission(rep: &PhysicsReport, phase_s: &[f64; 5]) {
    for (p, s) in Phase::ALL.iter().zip(phase_s) {
        outln!("  {:<12} {:>8.1} s", p.name(), s);
    }
    outln!("  {:<12} {:>8.1} s", "total", rep.mission_time_s);
    outln!(
        "{}",
        route_line(rep.route_cells, rep.true_shortest_cells, rep.on_shortest)
    );
    outln!("  wall contacts {}", rep.collisions);
}
