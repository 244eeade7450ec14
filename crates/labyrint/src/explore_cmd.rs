//! `labyrint explore`: one mission at cell level, its phases and the route it delivered.

use crate::common::{
    cell_report, load, parse_stop, parse_strategy, route_line, write_mission_svg, BriefArgs,
    MissionPicture,
};
use clap::Args;
use labyrint_core::{Mission, Phase, StopRule, Strategy, TimeModel};
use labyrint_sim::cell::run_with;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `labyrint explore`.
#[derive(Args)]
pub struct ExploreArgs {
    /// Maze file (`-`: standard input); the built-in maze if left out.
    #[arg(long)]
    maze: Option<PathBuf>,
    /// wall-left, wall-right, nearest, full or best.
    #[arg(long, default_value = "best", value_parser = parse_strategy)]
    strategy: Strategy,
    /// proven (certain shortest path) or explored (shortest within the explored area).
    #[arg(long, default_value = "proven", value_parser = parse_stop)]
    stop: StopRule,
    /// What the robot is told before it starts.
    #[command(flatten)]
    brief: BriefArgs,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Draw the maze, what the robot knew at the end and its path into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// Runs `labyrint explore`.
pub fn explore(args: ExploreArgs) -> Result<ExitCode, String> {
    let (name, maze) = load(args.maze.as_deref())?;
    let time = TimeModel::DEFAULT;
    let brief = args.brief.briefing(&name, &maze)?;
    let mission = brief.brief(&maze, Mission::new(args.strategy, args.stop));
    let r = run_with(&maze, mission, &time);
    let rep = cell_report(&name, (&maze, &brief), args.strategy, args.stop, &r, &time);
    // The picture is written first, but a failure to write it is told after the report:
    // the mission's result is never lost for a bad path.
    let picture = args.svg.as_ref().map(|path| {
        let trail: Vec<(f64, f64)> = r
            .path
            .iter()
            .map(|p| (p.col as f64 + 0.5, p.row as f64 + 0.5))
            .collect();
        let title = format!("{name}: {} / {}", rep.strategy, rep.stop);
        let pic = MissionPicture {
            known: &r.known,
            trail: &trail,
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
        outln!("{name}: strategy {}, stop rule {}", rep.strategy, rep.stop);
        for (p, ms) in Phase::ALL.iter().zip(r.phase_ms) {
            outln!("  {:<12} {:>8.1} s", p.name(), ms as f64 / 1000.0);
        }
        outln!(
            "  {:<12} {:>8.1} s  (lower bound {:.1} s)",
            "total",
            rep.mission_time_s,
            rep.lower_bound_time_s
        );
        outln!(
            "  visited {} of {} open cells, {} moves, {} turns",
            rep.cells_visited,
            rep.open_cells,
            rep.moves,
            rep.turns
        );
        outln!(
            "{}",
            route_line(rep.route_cells, rep.true_shortest_cells, rep.on_shortest)
        );
        if rep.over_course_limit {
            outln!("  OVER the course's 10-minute limit");
        }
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
