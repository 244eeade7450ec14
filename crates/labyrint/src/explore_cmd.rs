//! `labyrint explore`: one mission at cell level, its phases and the route it delivered.

use crate::common::{load, parse_stop, parse_strategy, route_line, write_mission_svg};
use clap::Args;
use labyrint_core::{Phase, StopRule, Strategy, TimeModel};
use labyrint_maze::Maze;
use labyrint_sim::cell::{lower_bound_ms, run, Run};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint explore`.
#[derive(Args)]
pub struct ExploreArgs {
    /// Maze file; the built-in maze if left out.
    #[arg(long)]
    maze: Option<PathBuf>,
    /// wall-left, wall-right, nearest, full or best.
    #[arg(long, default_value = "best", value_parser = parse_strategy)]
    strategy: Strategy,
    /// proven (certain shortest path) or explored (shortest within the explored area).
    #[arg(long, default_value = "proven", value_parser = parse_stop)]
    stop: StopRule,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Draw the maze, what the robot knew at the end and its path into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// One run, as printed by `--json`.
#[derive(Serialize)]
pub struct RunReport {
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
pub fn report(
    name: &str,
    maze: &Maze,
    strategy: Strategy,
    stop: StopRule,
    r: &Run,
    time: &TimeModel,
) -> RunReport {
    let true_shortest = maze.shortest_path().unwrap_or(0);
    let route_cells = r.route.len().saturating_sub(1);
    let on_shortest = r.completed
        && route_cells as u32 == true_shortest
        && r.route.first() == Some(&maze.start())
        && r.route.last() == Some(&maze.goal());
    RunReport {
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

/// Runs `labyrint explore`.
pub fn explore(args: ExploreArgs) -> Result<ExitCode, String> {
    let (name, maze) = load(args.maze.as_deref())?;
    let time = TimeModel::DEFAULT;
    let r = run(&maze, args.strategy, args.stop, &time);
    let rep = report(&name, &maze, args.strategy, args.stop, &r, &time);
    if let Some(path) = &args.svg {
        let trail: Vec<(f64, f64)> = r
            .path
            .iter()
            .map(|p| (p.col as f64 + 0.5, p.row as f64 + 0.5))
            .collect();
        let title = format!("{name}: {} / {}", rep.strategy, rep.stop);
        write_mission_svg(path, &maze, &r.known, &trail, &r.route, &title)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&rep).map_err(|e| e.to_string())?
        );
    } else {
        println!("{name}: strategy {}, stop rule {}", rep.strategy, rep.stop);
        for (p, ms) in Phase::ALL.iter().zip(r.phase_ms) {
            println!("  {:<12} {:>8.1} s", p.name(), ms as f64 / 1000.0);
        }
        println!(
            "  {:<12} {:>8.1} s  (lower bound {:.1} s)",
            "total", rep.mission_time_s, rep.lower_bound_time_s
        );
        println!(
            "  visited {} of {} open cells, {} moves, {} turns",
            rep.cells_visited, rep.open_cells, rep.moves, rep.turns
        );
        println!(
            "{}",
            route_line(rep.route_cells, rep.true_shortest_cells, rep.on_shortest)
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
