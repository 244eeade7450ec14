//! What the commands share: loading mazes (files, folders, the built-in one), the parsers of
//! strategy and stop-rule names, and the report pieces every mission report prints (the
//! delivered-route line, the mission picture). The commands use this module; it uses none
//! of them.

use labyrint_core::{StopRule, Strategy};
use labyrint_maze::render::Svg;
use labyrint_maze::{parse, parse_file, Maze};
use std::path::{Path, PathBuf};

/// The built-in default maze: a course-like maze made by `labyrint maze gen --seed 2018`.
pub const DEFAULT_MAZE: &str = include_str!("../mazes/default.maze");
/// The name the built-in maze goes by in reports.
pub const DEFAULT_MAZE_NAME: &str = "built-in:default.maze";

/// Loads `file`, or the built-in maze when `None`.
pub fn load(file: Option<&Path>) -> Result<(String, Maze), String> {
    match file {
        Some(f) => parse_file(f)
            .map(|m| (f.display().to_string(), m))
            .map_err(|e| e.to_string()),
        None => parse(DEFAULT_MAZE_NAME, DEFAULT_MAZE)
            .map(|m| (DEFAULT_MAZE_NAME.to_string(), m))
            .map_err(|e| e.to_string()),
    }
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

/// Expands directories into the maze files in them (sorted).
pub fn maze_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(input)
                .map_err(|e| format!("{}: {e}", input.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file())
                .collect();
            v.sort();
            files.extend(v);
        } else {
            files.push(input.clone());
        }
    }
    Ok(files)
}

/// Loads every maze, failing on the first bad one with its place.
pub fn load_all(files: &[PathBuf]) -> Result<Vec<(String, Maze)>, String> {
    files
        .iter()
        .map(|f| {
            parse_file(f)
                .map(|m| (f.display().to_string(), m))
                .map_err(|e| e.to_string())
        })
        .collect()
}
