//! Quarter turns in motion on known routes (`labyrint_core::control::robot::arc`,
//! `Params::arc_turns`, `labyrint run --turns arc`): against the stops and turns on the spot
//! of the same missions, every run clean on the same true shortest path, the missions and
//! the deliveries shorter, and the junction detector as good.

use labyrint_core::control::robot::State;
use labyrint_sim::physics::{run, Config, PhysicsRun};

mod common;
use common::{mazes, on_shortest};

/// `r` completed without a contact on a true shortest path, with no false proof and not by
/// the time limit.
fn assert_clean(maze: &labyrint_maze::Maze, r: &PhysicsRun, what: &str) {
    assert!(
        r.completed && r.collisions == 0 && on_shortest(maze, r),
        "{what}: {} contacts, {:?}, route {} cells",
        r.collisions,
        r.failure,
        r.route.len().saturating_sub(1)
    );
    assert!(!r.false_proof && !r.timed_out, "{what}");
}

/// The physics rows' mazes (`tsea56/`, `handmade/`), three seeds, +-10 % mismatch, the
/// default placement and data-sheet IR model: 195 runs each way. Measured 2026-12-22:
/// missions 177.5 s against 199.2 s on average (0.891), deliveries 0.77 of the spot's,
/// junction edges 3 missed and 4 invented (the spot's: 0 and 5; 4 and 5 before the arc's
/// duties ended the motors' time constant early).
#[test]
fn arcs_on_known_routes_are_clean_and_save_time() {
    let (mut spot_s, mut arc_s) = (0.0, 0.0);
    let (mut spot_deliver, mut arc_deliver) = (0.0, 0.0);
    let (mut missed, mut invented) = (0, 0);
    let mut seen = Vec::new();
    for (name, maze) in mazes("tsea56").into_iter().chain(mazes("handmade")) {
        for seed in 1..=3 {
            let mut spot = Config {
                seed,
                mismatch: 0.10,
                ..Config::default()
            };
            // The built-in robot turns in arcs and runs its known routes at 540 mm/s: here
            // both go back to what it did before, and the arcs alone come back on.
            spot.params = common::careful(spot.params);
            let mut arc = spot;
            arc.params.arc_turns = true;
            let (s, a) = (run(&maze, &spot), run(&maze, &arc));
            let what = format!("{name} seed {seed}");
            assert_clean(&maze, &a, &what);
            assert_eq!(a.route, s.route, "{what}: another route than the spot's");
            spot_s += s.mission_s();
            arc_s += a.mission_s();
            spot_deliver += s.phase_s[3];
            arc_deliver += a.phase_s[3];
            missed += a.junctions_missed;
            invented += a.junctions_false;
            for t in a.transitions {
                if !seen.contains(&t) {
                    seen.push(t);
                }
            }
        }
    }
    let ratio = arc_s / spot_s;
    let deliver = arc_deliver / spot_deliver;
    eprintln!(
        "arcs: missions {ratio:.3} of the spot's, deliveries {deliver:.3}, edges {missed} missed, {invented} invented"
    );
    assert!(ratio <= 0.90, "missions {ratio:.3} of the spot turns' time");
    assert!(
        deliver <= 0.80,
        "deliveries {deliver:.3} of the spot turns'"
    );
    assert!(missed <= 3, "{missed} junction edges missed, documented 3");
    assert!(
        invented <= 4,
        "{invented} junction edges invented, documented 4"
    );
    use State::*;
    for t in [
        (DriveForward, ArcLeft),
        (DriveForward, ArcRight),
        (StepForward, ArcLeft),
        (StepForward, ArcRight),
        (ArcLeft, DriveForward),
        (ArcRight, DriveForward),
        // Where the route ends (drop, load) or turns around, the stop on the centre stays.
        (DriveForward, Stop),
        (Stop, Drop),
        (Stop, PickUp),
    ] {
        assert!(seen.contains(&t), "{t:?} never happened; seen {seen:?}");
    }
}

/// The same mazes and seeds with the known routes run at 540 mm/s (9/10 of the motors' top
/// speed) into the arcs: every run clean on a true shortest path, missions 157.7 s on average
/// (measured 2026-12-22), junction edges 3 missed and 2 invented. The steering trim the
/// straights learnt at their duty goes into the arcs scaled to theirs; unscaled, the left
/// arcs ran wide and 246 edges were missed. With the arc's duties held to the end of its
/// quarter (the motors' lag not led), 14 were missed and 8 invented.
#[test]
fn arcs_after_fast_straights_keep_the_junction_edges() {
    let (mean, missed, invented) = arcs_row(300, 540);
    eprintln!(
        "arcs at run speed 540: mean {mean:.1} s, edges {missed} missed, {invented} invented"
    );
    assert!(mean <= 160.0, "mean mission {mean:.1} s, documented 157.7");
    assert!(missed <= 3, "{missed} junction edges missed, documented 3");
    assert!(
        invented <= 2,
        "{invented} junction edges invented, documented 2"
    );
}

/// The physics rows' mazes and seeds with arcs, exploring at `speed` and running the known
/// routes at `run` (mm/s): every run clean on a true shortest path; the mean mission, s, and
/// the junction edges missed and invented.
fn arcs_row(speed: u32, run_speed: u32) -> (f64, u32, u32) {
    let (mut missed, mut invented, mut total_s, mut n) = (0, 0, 0.0, 0.0);
    for (name, maze) in mazes("tsea56").into_iter().chain(mazes("handmade")) {
        for seed in 1..=3 {
            let mut cfg = Config {
                seed,
                mismatch: 0.10,
                ..Config::default()
            };
            cfg.params.arc_turns = true;
            cfg.params.speed_mm_s = speed;
            cfg.params.run_speed_mm_s = run_speed;
            let r = run(&maze, &cfg);
            assert_clean(&maze, &r, &format!("{name} seed {seed}"));
            missed += r.junctions_missed;
            invented += r.junctions_false;
            total_s += r.mission_s();
            n += 1.0;
        }
    }
    (total_s / n, missed, invented)
}

/// Exploring at 400 mm/s, the known routes at 540 into the arcs (each at 378 mm/s, where the
/// outer wheel runs at 9/10 of the motors' top speed), the same mazes and seeds: every run
/// clean on a true shortest path, missions 138.8 s on average (measured 2026-12-22; the
/// judged bench asks for 127), junction edges 26 missed and 4 invented (20 and 3 before the
/// run speed was held to what the trimmed motors can give, 21 and 3 before arcs needed a wall
/// beside the straight before them). The arc's duties end
/// the motors' time constant before its quarter is driven; held to its end, the turn ran on
/// some 110 mrad, the arc to its overrun, and 314 edges were missed just after the arcs.
#[test]
fn arcs_at_a_faster_search_end_on_their_boundary() {
    let (mean, missed, invented) = arcs_row(400, 540);
    eprintln!(
        "arcs, search 400, run 540: mean {mean:.1} s, edges {missed} missed, {invented} invented"
    );
    assert!(mean <= 140.0, "mean mission {mean:.1} s, documented 138.8");
    assert!(
        missed <= 26,
        "{missed} junction edges missed, documented 26"
    );
    assert!(
        invented <= 4,
        "{invented} junction edges invented, documented 4"
    );
}

/// A motor that loses a quarter of its torque over the run (`motor-weak` at `severe`) under
/// arcs and a run speed of 540: the run speed is held to what the trimmed motors can give
/// (`Robot::run_speed_held`), and the long missions where the weak side ran out of duty stay
/// clean. Without the hold, on these two, 1,254 and 22 contacts and both stalled.
#[test]
fn a_weak_motor_holds_the_run_speed_down() {
    use labyrint_sim::physics::faults::{FaultKind, Faults, Level};
    for name in ["tsea56-029.maze", "tsea56-003.maze"] {
        let maze = labyrint_maze::parse_file(&common::corpus().join("tsea56").join(name)).unwrap();
        let mut cfg = Config {
            seed: 1,
            mismatch: 0.10,
            faults: Faults::DEFAULT.with(FaultKind::MotorWeak, Level::Severe),
            ..Config::default()
        };
        cfg.params.arc_turns = true;
        cfg.params.run_speed_mm_s = 540;
        let r = run(&maze, &cfg);
        assert_clean(&maze, &r, name);
    }
}

/// Across open floor the robot holds its line by gyro and encoders, and an arc turns what it
/// drifted sideways into an error along the next corridor: an arc needs a wall beside the
/// robot since its last start or arc (`Robot::arc_may_follow`). On `generated/sparse-022`,
/// seed 3, the built-in robot drove 111 mm off the line into an arc, ended the next 200 mm
/// short, and stalled on a post; with the condition, clean (all 180 runs of `generated/`,
/// three seeds, +-10 %, clean; 179 without it).
#[test]
fn an_arc_needs_a_wall_beside_the_straight_before_it() {
    let maze =
        labyrint_maze::parse_file(&common::corpus().join("generated/sparse-022.maze")).unwrap();
    let cfg = Config {
        seed: 3,
        mismatch: 0.10,
        ..Config::default()
    };
    assert!(cfg.params.arc_turns, "the built-in robot turns in arcs");
    let r = run(&maze, &cfg);
    assert_clean(&maze, &r, "sparse-022 seed 3");
    let arcs = r
        .transitions
        .iter()
        .any(|&(_, to)| matches!(to, State::ArcLeft | State::ArcRight));
    assert!(arcs, "no arc at all: {:?}", r.transitions);
}
