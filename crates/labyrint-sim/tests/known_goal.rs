//! Known-goal mode at cell level over the shared corpus: the robot told the goal (the maze
//! file's `G`, or the micromouse centre with the maze's bounds) before it starts.

use labyrint_core::{Mission, StopRule, Strategy, TimeModel};
use labyrint_maze::Maze;
use labyrint_sim::cell::{run_with, Run};
use labyrint_sim::goal::{Briefing, GoalMode, Rules};
use std::collections::HashMap;

mod common;
use common::{assert_true_shortest, corpus, drive_sliced, mazes};

fn mission(maze: &Maze, brief: &Briefing, s: Strategy, stop: StopRule) -> Run {
    run_with(
        maze,
        brief.brief(maze, Mission::new(s, stop)),
        &TimeModel::DEFAULT,
    )
}

#[test]
fn every_strategy_proves_a_true_shortest_path_to_a_told_goal() {
    let mut runs = 0;
    let micro = mazes("micromouse")
        .into_iter()
        .chain(mazes("micromouse-raw"));
    let told = micro
        .map(|(n, m)| {
            let b = Briefing::new(&m, None, Rules::Micromouse).unwrap();
            (n, m, b)
        })
        .chain(
            ["handmade", "tsea56", "generated"]
                .into_iter()
                .flat_map(mazes)
                .map(|(n, m)| {
                    let b = Briefing::new(&m, Some(GoalMode::Known), Rules::Seed).unwrap();
                    (n, m, b)
                }),
        );
    for (name, maze, brief) in told {
        assert!(brief.told());
        for s in [Strategy::Nearest, Strategy::Full, Strategy::Best] {
            let r = mission(&maze, &brief, s, StopRule::Proven);
            assert_true_shortest(&format!("{name} {}", s.name()), &maze, &brief, &r);
            runs += 1;
        }
        // The contest rule: stop once a goal cell is stood on, deliver there.
        for s in [Strategy::Nearest, Strategy::Full, Strategy::Best] {
            let r = mission(&maze, &brief, s, StopRule::Explored);
            assert!(r.completed, "{name} {s:?} explored: {:?}", r.failure);
            assert!(
                r.route.last().is_some_and(|&p| brief.is_goal(&maze, p)),
                "{name} {s:?}"
            );
        }
    }
    assert_eq!(runs, 395 * 3);
}

/// Mazes no strategy was tuned on (`labyrint maze gen --micromouse 16`): under the
/// micromouse rules every strategy proves a true shortest path, and `best` drives less than
/// with the goal seen.
#[test]
fn generated_micromouse_mazes_are_proven_too() {
    let (mut told, mut seen) = (0u64, 0u64);
    for seed in 0..100 {
        let maze = labyrint_maze::generate::micromouse(seed, 16).unwrap();
        let name = format!("micromouse --seed {seed}");
        let brief = Briefing::new(&maze, None, Rules::Micromouse).unwrap();
        for s in [Strategy::Nearest, Strategy::Full, Strategy::Best] {
            let r = mission(&maze, &brief, s, StopRule::Proven);
            assert_true_shortest(&format!("{name} {s:?}"), &maze, &brief, &r);
            if s == Strategy::Best {
                told += (r.phase_moves[0] + r.phase_moves[1]) as u64;
            }
        }
        let r = mission(
            &maze,
            &Briefing::default(),
            Strategy::Best,
            StopRule::Proven,
        );
        seen += (r.phase_moves[0] + r.phase_moves[1]) as u64;
    }
    eprintln!("generated: told {told} moves, seen {seen}");
    assert!(told < seen, "told {told}, seen {seen}");
}

/// The peer's figures per maze (`../shared/peers/kerikun11-search.csv`, column
/// `total_steps`).
fn peer() -> HashMap<String, u32> {
    let path = corpus().join("../peers/kerikun11-search.csv");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("peer figures missing at {}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|&h| h == "total_steps").unwrap();
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0].to_string(), f[col].parse().unwrap())
        })
        .collect()
}

/// Issue 18's judged figure, docs/bench.md: under the micromouse rules `best`'s whole-cell
/// moves exploring and returning, halved, are at most 0.95 of the peer's `total_steps` on
/// `micromouse/` (measured 268.6 against 321.6), every delivery a true shortest path; and
/// knowing the goal moves less than seeing it (344.3).
#[test]
fn micromouse_rules_search_within_095_of_the_peer() {
    let peer = peer();
    let (mut ours, mut theirs, mut seen, mut n) = (0.0, 0.0, 0.0, 0);
    for (name, maze) in mazes("micromouse") {
        let stem = std::path::Path::new(&name).file_stem().unwrap();
        let p = peer[stem.to_str().unwrap()];
        let brief = Briefing::new(&maze, None, Rules::Micromouse).unwrap();
        let r = mission(&maze, &brief, Strategy::Best, StopRule::Proven);
        assert_true_shortest(&name, &maze, &brief, &r);
        ours += (r.phase_moves[0] + r.phase_moves[1]) as f64 / 2.0;
        theirs += p as f64;
        let blind = Briefing::new(&maze, None, Rules::Seed).unwrap();
        let r = mission(&maze, &blind, Strategy::Best, StopRule::Proven);
        seen += (r.phase_moves[0] + r.phase_moves[1]) as f64 / 2.0;
        n += 1;
    }
    let (ours, theirs, seen) = (ours / n as f64, theirs / n as f64, seen / n as f64);
    eprintln!("micromouse: ours {ours:.1}, peer {theirs:.1}, goal seen {seen:.1}");
    assert_eq!(n, 260);
    assert!(
        ours <= 0.95 * theirs,
        "{ours:.1} cells against the peer's {theirs:.1}: over 0.95"
    );
    assert!(ours < seen, "told {ours:.1}, seen {seen:.1}");
}

/// The chip spreads a decision over control ticks: with the goal told, too, the decisions
/// are those of whole fills in one call whatever the slice.
#[test]
fn a_told_goal_decides_alike_in_slices() {
    use labyrint_core::mapping::flood::UNSLICED;
    use labyrint_core::mapping::mission::SLICE_POPS;
    let drive = |maze: &Maze, brief: &Briefing, pops: u16| {
        let m = Mission::new(Strategy::Best, StopRule::Proven).with_slice(pops);
        drive_sliced(maze, brief.brief(maze, m)).0
    };
    for (name, maze) in mazes("micromouse").into_iter().step_by(26) {
        let brief = Briefing::new(&maze, None, Rules::Micromouse).unwrap();
        let whole = drive(&maze, &brief, UNSLICED);
        assert_eq!(whole.last().map(String::as_str), Some("Ok(Done)"), "{name}");
        for pops in [SLICE_POPS, 7] {
            assert_eq!(drive(&maze, &brief, pops), whole, "{name}, slice {pops}");
        }
    }
}
