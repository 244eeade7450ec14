//! Whole missions at cell level over the shared corpus.

use labyrint_core::{StopRule, Strategy, TimeModel};
use labyrint_maze::{parse_file, Maze};
use labyrint_sim::cell::{fastest_profile, lower_bound_ms, route_bound_ms, run, Run, STEP_LIMIT};
use labyrint_sim::goal::Briefing;

mod common;
use common::{corpus, mazes};

/// The delivered route is a path of open, adjacent cells from start to goal, as long as the
/// true shortest path (the goal seen, the seed's mode).
fn assert_true_shortest(name: &str, maze: &Maze, r: &Run) {
    common::assert_true_shortest(name, maze, &Briefing::default(), r);
}

#[test]
fn proven_missions_deliver_on_a_true_shortest_path_everywhere() {
    let time = TimeModel::DEFAULT;
    let mut runs = 0;
    for sub in [
        "handmade",
        "tsea56",
        "generated",
        "micromouse",
        "micromouse-raw",
    ] {
        for (name, maze) in mazes(sub) {
            for s in [Strategy::Nearest, Strategy::Full, Strategy::Best] {
                let r = run(&maze, s, StopRule::Proven, &time);
                assert_true_shortest(&format!("{name} {}", s.name()), &maze, &r);
                assert!(r.mission_ms() >= lower_bound_ms(&maze, &time));
                assert!(r.mission_ms() >= route_bound_ms(&maze, &fastest_profile()));
                runs += 1;
            }
        }
    }
    assert_eq!(runs, 395 * 3);
}

#[test]
fn full_visits_every_reachable_cell() {
    let time = TimeModel::DEFAULT;
    for (name, maze) in mazes("handmade").into_iter().chain(mazes("tsea56")) {
        let r = run(&maze, Strategy::Full, StopRule::Proven, &time);
        let reachable = maze
            .distances_from(maze.start())
            .iter()
            .filter(|d| d.is_some())
            .count();
        assert_eq!(r.cells_visited as usize, reachable, "{name}");
    }
}

#[test]
fn wall_followers_fail_on_the_island_goal_with_a_reason() {
    let maze = parse_file(&corpus().join("handmade/island-goal.maze")).unwrap();
    for s in [Strategy::WallLeft, Strategy::WallRight] {
        for stop in [StopRule::Proven, StopRule::Explored] {
            let r = run(&maze, s, stop, &TimeModel::DEFAULT);
            assert!(!r.completed, "{}", s.name());
            let why = r.failure.unwrap();
            assert!(
                why.contains("loop") && why.contains("without finding the goal"),
                "{why}"
            );
            assert!(r.moves < 200, "bounded: {} moves", r.moves);
        }
    }
}

#[test]
fn explored_rule_completes_and_is_never_slower_to_explore() {
    let time = TimeModel::DEFAULT;
    for (name, maze) in mazes("handmade").into_iter().chain(mazes("tsea56")) {
        for s in [Strategy::Nearest, Strategy::Best] {
            let e = run(&maze, s, StopRule::Explored, &time);
            let p = run(&maze, s, StopRule::Proven, &time);
            assert!(e.completed, "{name}: {:?}", e.failure);
            assert!(e.phase_ms[0] <= p.phase_ms[0], "{name} {}", s.name());
            assert_eq!(
                e.goal_found_ms,
                Some(e.phase_ms[0]),
                "{name}: stops at the goal"
            );
        }
    }
}

#[test]
fn same_maze_same_result() {
    let maze = parse_file(&corpus().join("tsea56/tsea56-007.maze")).unwrap();
    let a = run(&maze, Strategy::Best, StopRule::Proven, &TimeModel::DEFAULT);
    let b = run(&maze, Strategy::Best, StopRule::Proven, &TimeModel::DEFAULT);
    assert_eq!(a.path, b.path);
    assert_eq!(a.phase_ms, b.phase_ms);
}

#[test]
fn every_start_heading_works() {
    // The same corridor maze, its start facing each way: the torus map never runs out.
    let time = TimeModel::DEFAULT;
    for start in ['^', '>', 'v', '<'] {
        let text = format!("#######\n#..G..#\n#.###.#\n#..{start}..#\n#######\n");
        let maze = labyrint_maze::parse("t", &text).unwrap();
        let r = run(&maze, Strategy::Best, StopRule::Proven, &time);
        assert_true_shortest(&format!("start {start}"), &maze, &r);
        assert!(r.moves < STEP_LIMIT);
    }
}

/// README and docs/bench.md: `best` is at least 5 % faster than the seed's `nearest` over the
/// whole mission on `tsea56/` (documented 7.1 %) and `micromouse/` (5.0 %), mean mission
/// time at cell level, every delivery a true shortest path.
#[test]
fn best_beats_nearest_by_five_percent_on_tsea56_and_micromouse() {
    let time = TimeModel::DEFAULT;
    for sub in ["tsea56", "micromouse"] {
        let mazes = mazes(sub);
        let mean = |s: Strategy| {
            let total: u64 = mazes
                .iter()
                .map(|(name, maze)| {
                    let r = run(maze, s, StopRule::Proven, &time);
                    assert_true_shortest(name, maze, &r);
                    r.mission_ms()
                })
                .sum();
            total as f64 / mazes.len() as f64 / 1000.0
        };
        let (nearest, best) = (mean(Strategy::Nearest), mean(Strategy::Best));
        let gain = 100.0 * (1.0 - best / nearest);
        eprintln!("{sub}: nearest {nearest:.1} s, best {best:.1} s, gain {gain:.1} %");
        assert!(
            gain >= 5.0,
            "{sub}: best {best:.1} s against nearest {nearest:.1} s is only {gain:.1} % faster"
        );
    }
}

/// One mission of `strategy` driven call by call with a slice of `pops`
/// ([`common::drive_sliced`]).
fn sliced_mission(maze: &Maze, strategy: Strategy, pops: u16) -> (Vec<String>, u32, u32) {
    let mission = labyrint_core::Mission::new(strategy, StopRule::Proven).with_slice(pops);
    common::drive_sliced(maze, mission)
}

/// The chip spreads a decision over control ticks, a slice of flood fill each: whatever the
/// slice, the decisions are those of whole fills in one call; small slices take more calls,
/// and the chip's slice does split the dearest decisions.
#[test]
fn a_decision_spread_over_slices_is_the_decision_in_one_go() {
    use labyrint_core::mapping::flood::UNSLICED;
    use labyrint_core::mapping::mission::SLICE_POPS;
    let mut chip_split = 0;
    let picked = mazes("tsea56")
        .into_iter()
        .step_by(3)
        .chain(mazes("micromouse").into_iter().step_by(40))
        .chain(mazes("generated").into_iter().step_by(5));
    for (name, maze) in picked {
        for strategy in [Strategy::Best, Strategy::Nearest] {
            let (whole, whole_calls, _) = sliced_mission(&maze, strategy, UNSLICED);
            assert!(whole.last().is_some_and(|m| m == "Ok(Done)"), "{name}");
            let (chip, _, chip_most) = sliced_mission(&maze, strategy, SLICE_POPS);
            let (tiny, tiny_calls, _) = sliced_mission(&maze, strategy, 7);
            for (pops, log) in [(SLICE_POPS, &chip), (7, &tiny)] {
                let at = (0..log.len().max(whole.len())).find(|&i| log.get(i) != whole.get(i));
                assert!(
                    at.is_none(),
                    "{name} {strategy:?}, slice {pops}: decision {at:?} is {:?}, in one go {:?}",
                    at.and_then(|i| log.get(i)),
                    at.and_then(|i| whole.get(i)),
                );
            }
            assert!(tiny_calls > whole_calls, "{name} {strategy:?}");
            chip_split += (chip_most > 2) as u32;
        }
    }
    assert!(chip_split > 0, "no decision took more than two calls");
}

/// The proof drawn (`labyrint_sim::proof`): for every proven mission of `best` and `nearest`
/// over `tsea56/`, `generated/` and `micromouse/`, what the robot knew when it stopped has a
/// known route as long as the true shortest path, and no unexplored cell with an optimistic
/// detour shorter. Seen to fail with the snapshot taken when the goal is first seen.
#[test]
fn the_proof_at_the_stop_holds_in_the_picture() {
    let time = TimeModel::DEFAULT;
    let mut checked = 0;
    for folder in ["tsea56", "generated", "micromouse"] {
        for (name, maze) in mazes(folder) {
            for s in [Strategy::Best, Strategy::Nearest] {
                let r = run(&maze, s, StopRule::Proven, &time);
                assert!(r.completed, "{name}");
                let seen = r.at_stop.clone().expect("exploring stopped");
                let p = labyrint_sim::proof::ProofPicture::new(&maze, seen);
                let shortest = maze.shortest_path().unwrap();
                assert_eq!(p.known_len(), Some(shortest), "{name} {s:?}: known route");
                assert!(p.proven(), "{name} {s:?}: a detour shorter than the route");
                assert!(
                    p.detours.iter().flatten().all(|&d| d >= shortest),
                    "{name} {s:?}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 700, "{checked} missions");
}
