//! Whole missions in the physics simulator: the judged behaviour of the control module.

use labyrint_core::control::robot::State;
use labyrint_core::{StopRule, Strategy, TimeModel};
use labyrint_maze::parse_file;
use labyrint_sim::physics::ir::IrTiming;
use labyrint_sim::physics::{run, Config};

mod common;
use common::{careful, corpus, mazes, on_shortest};

/// The physics table of docs/physics.md, one row: every `tsea56/` and `handmade/` maze,
/// default noise and the default random placement in the start square, five seeds each, at
/// this motor mismatch and IR model: at least `clean_min` of the 325 runs completed without
/// a wall contact on a true shortest path, none with a false proof or ended by the time
/// limit; over all runs at most `missed_max` junction edges missed and `invented_max`
/// invented (of some 55,000), and the centring no worse than documented (RMS over all runs,
/// and the largest offset of any run, rounded up to 0.1 mm). docs/physics.md compares them
/// with the idealised sensors' figures before the data-sheet model.
struct Row {
    timing: IrTiming,
    mismatch: f64,
    clean_min: u32,
    rms_doc_mm: f64,
    max_doc_mm: f64,
    missed_max: u32,
    invented_max: u32,
}

fn physics_row(row: Row) {
    let mut n = 0;
    let mut clean = 0;
    let (mut sq, mut samples_max) = (0.0, 0.0f64);
    let (mut missed, mut invented, mut edges) = (0, 0, 0);
    for (name, maze) in mazes("tsea56").into_iter().chain(mazes("handmade")) {
        for seed in 1..=5 {
            let cfg = Config {
                seed,
                mismatch: row.mismatch,
                ir_timing: row.timing,
                ..Config::default()
            };
            let r = run(&maze, &cfg);
            let what = format!("{name} seed {seed}");
            assert!(!r.false_proof && !r.timed_out, "{what}: {:?}", r.failure);
            if r.completed && r.collisions == 0 && on_shortest(&maze, &r) {
                assert!(r.proven_claimed, "{what}");
                clean += 1;
            } else {
                eprintln!("{what}: {} contacts, {:?}", r.collisions, r.failure);
            }
            missed += r.junctions_missed;
            invented += r.junctions_false;
            edges += r.junctions_true;
            sq += r.rms_lateral_m * r.rms_lateral_m;
            samples_max = samples_max.max(r.max_lateral_m);
            n += 1;
        }
    }
    assert_eq!(n, 65 * 5);
    let (rms_mm, max_mm) = ((sq / n as f64).sqrt() * 1000.0, samples_max * 1000.0);
    eprintln!(
        "{} +-{:.0} %: {clean} clean, RMS {rms_mm:.2} mm, max {max_mm:.2} mm, junction edges \
         {edges}, {missed} missed, {invented} invented",
        row.timing.name(),
        row.mismatch * 100.0
    );
    assert!(
        clean >= row.clean_min,
        "{clean} of 325 clean, documented {}",
        row.clean_min
    );
    assert!(
        invented <= row.invented_max,
        "{invented} junction edges invented, documented at most {}",
        row.invented_max
    );
    assert!(
        missed <= row.missed_max,
        "{missed} junction edges missed, documented at most {}",
        row.missed_max
    );
    assert!(
        rms_mm <= row.rms_doc_mm,
        "RMS lateral error {rms_mm:.2} mm, documented {} mm",
        row.rms_doc_mm
    );
    assert!(
        max_mm <= row.max_doc_mm,
        "largest lateral error {max_mm:.2} mm, documented {} mm",
        row.max_doc_mm
    );
}

/// docs/physics.md, data-sheet IR model (the default), +-10 %: 325 / 325 clean, RMS 1.06 mm,
/// max 8.91 mm, 1 edge missed and none invented of 44,535 (the built-in robot's known routes
/// at 540 mm/s with arcs; 0.56 mm, 4.42 mm, 1 and 6 of 55,264 at 300 mm/s with turns on the
/// spot). Before the detector reported over an arc's first 40 mm (the turn cell's entry seen
/// by the front sensor as the arc begins, found some samples later) and took an edge of the
/// way its sensor's last went within 300 ms for that edge's later stage: 11 missed and 2
/// invented, max 8.14 mm.
#[test]
fn physics_row_datasheet_sensors_ten_percent_mismatch() {
    physics_row(Row {
        timing: IrTiming::DataSheet,
        mismatch: 0.10,
        clean_min: 325,
        rms_doc_mm: 1.1,
        max_doc_mm: 8.95,
        missed_max: 1,
        invented_max: 0,
    });
}

/// docs/physics.md, data-sheet IR model, +-5 %: 325 / 325 clean, RMS 0.78 mm, max 7.72 mm,
/// none missed, 1 invented (0.50 mm, 3.95 mm, 1 and 10 at 300 mm/s with turns on the spot;
/// 0.77, 6.66, 7 and 4 before the detector's two changes above).
#[test]
fn physics_row_datasheet_sensors_five_percent_mismatch() {
    physics_row(Row {
        timing: IrTiming::DataSheet,
        mismatch: 0.05,
        clean_min: 325,
        rms_doc_mm: 0.8,
        max_doc_mm: 7.75,
        missed_max: 0,
        invented_max: 1,
    });
}

/// docs/physics.md, idealised IR readings, +-10 %: 325 / 325 clean, RMS 0.93 mm, max 4.75
/// mm, 1 edge missed, 1 invented (0.42 mm, 3.29 mm, 1 and 1 at 300 mm/s on the spot; max
/// 5.06 before the detector's two changes above).
#[test]
fn physics_row_ideal_sensors_ten_percent_mismatch() {
    physics_row(Row {
        timing: IrTiming::Ideal,
        mismatch: 0.10,
        clean_min: 325,
        rms_doc_mm: 0.95,
        max_doc_mm: 4.8,
        missed_max: 1,
        invented_max: 1,
    });
}

/// A robot that cannot drive straight (no damping: `K_D = 0`) or has a motor 20 % weaker
/// than the other ends its mission by a named reason, never by the time limit.
#[test]
fn a_bad_robot_ends_by_a_named_reason_not_the_time_limit() {
    let maze = parse_file(&corpus().join("tsea56/tsea56-000.maze")).unwrap();
    let mut no_damping = Config::default();
    no_damping.params.gains.k_d = 0;
    let weak = Config {
        mismatch: 0.2,
        ..Config::default()
    };
    for cfg in [no_damping, weak] {
        let r = run(&maze, &cfg);
        assert!(!r.timed_out, "{:?}", r.failure);
        assert!(r.completed || r.failure.is_some());
        assert!(r.sim_s < 1200.0, "{} s", r.sim_s);
        assert!(!r.false_proof);
    }
}

#[test]
fn same_maze_and_seed_give_the_same_run_bit_for_bit() {
    let maze = parse_file(&corpus().join("tsea56/tsea56-004.maze")).unwrap();
    let cfg = Config {
        seed: 7,
        record: true,
        ..Config::default()
    };
    let (a, b) = (run(&maze, &cfg), run(&maze, &cfg));
    assert_eq!(a.phase_s, b.phase_s);
    assert_eq!(a.trajectory, b.trajectory);
    assert_eq!(a.route, b.route);
    assert_eq!(a.rms_lateral_m.to_bits(), b.rms_lateral_m.to_bits());
    let c = run(&maze, &Config { seed: 8, ..cfg });
    assert_ne!(a.trajectory, c.trajectory, "another seed, another run");
}

/// A golden run of the built-in maze's twin: if the control module or the physics change,
/// this changes, on purpose. Update the figures with `labyrint run --maze ... --json`.
#[test]
fn golden_run_of_tsea56_000() {
    let maze = parse_file(&corpus().join("tsea56/tsea56-000.maze")).unwrap();
    let r = run(&maze, &Config::default());
    assert!(r.completed);
    let total = (r.mission_s() * 100.0).round() / 100.0;
    assert_eq!(total, 123.12, "mission time");
    assert_eq!(r.route.len(), 21);
    assert_eq!(r.junctions_true, 109);
}

/// The cell-level time model predicts the physics mission time within 5 % on every
/// `tsea56/` maze: the built-in robot's (`TimeModel::DEFAULT`: known routes at 540 mm/s with
/// arcs), the same robot with its known routes at the exploring speed and every turn on the
/// spot (`TimeModel::CAREFUL`, the defaults before; measured 0.988 to 1.024), and with arcs
/// at that speed (`cell::model_of`). Seen failing with the model's
/// known-route runs timed at the exploring speed, and with an S-bend after an arc timed as a
/// second arc.
#[test]
fn cell_level_time_model_is_calibrated_against_physics() {
    let careful = careful(labyrint_core::Params::default());
    let arcs = labyrint_core::Params {
        arc_turns: true,
        ..careful
    };
    let models = [
        (Config::default(), TimeModel::DEFAULT),
        (
            Config {
                params: careful,
                ..Config::default()
            },
            TimeModel::CAREFUL,
        ),
        (
            Config {
                params: arcs,
                ..Config::default()
            },
            labyrint_sim::cell::model_of(&arcs),
        ),
    ];
    for (cfg, model) in models {
        let mut worst: (f64, String) = (1.0, String::new());
        for (name, maze) in mazes("tsea56") {
            let cell = labyrint_sim::cell::run(&maze, Strategy::Best, StopRule::Proven, &model);
            let phys = run(&maze, &cfg);
            assert!(phys.completed, "{name}: {:?}", phys.failure);
            let ratio = cell.mission_ms() as f64 / 1000.0 / phys.mission_s();
            if (ratio - 1.0).abs() > (worst.0 - 1.0).abs() {
                worst = (ratio, name.clone());
            }
            assert!(
                (0.95..=1.05).contains(&ratio),
                "{name}, run speed {}, arcs at {}: cell/physics = {ratio:.3}",
                model.run_mm_s,
                model.arc_mm_s
            );
        }
        eprintln!(
            "run speed {}, arcs at {}: worst cell/physics {:.3} ({})",
            model.run_mm_s, model.arc_mm_s, worst.0, worst.1
        );
    }
}

/// Every transition of the state machine that a mission goes through, seen in real runs.
#[test]
fn every_state_transition_occurs() {
    let mut seen = Vec::new();
    // Handmade mazes, and one whose start faces a wall with the way on the left: a left
    // turn from rest at the start, re-centred first (the corpus's strategies rarely turn
    // left at rest).
    let left = labyrint_maze::parse("left-first", "####\n#G.#\n##>#\n####\n").unwrap();
    let mut all = mazes("handmade");
    all.push(("left-first".into(), left));
    for (_, maze) in all {
        for strategy in [Strategy::Best, Strategy::Nearest] {
            let r = run(
                &maze,
                &Config {
                    strategy,
                    ..Config::default()
                },
            );
            // Completion is the physics rows' concern (the open room does not always
            // complete with the data-sheet sensors); here only the transitions count.
            assert!(!r.timed_out, "{:?}", r.failure);
            for t in r.transitions {
                if !seen.contains(&t) {
                    seen.push(t);
                }
            }
        }
    }
    use State::*;
    for t in [
        (Idle, Decide),
        (Decide, DriveAndMap),
        (Decide, DriveForward),
        // A turn from rest off the centre is re-centred first.
        (Decide, Recentre),
        (Recentre, TurnLeft),
        (Decide, TurnRight),
        (Decide, TurnAround),
        (DriveAndMap, StepForward),
        (StepForward, DriveAndMap),
        (DriveForward, StepForward),
        (StepForward, DriveForward),
        (DriveAndMap, Stop),
        (DriveForward, Stop),
        (StepForward, Stop),
        (Stop, TurnLeft),
        (Stop, TurnRight),
        (Stop, TurnAround),
        (Stop, PickUp),
        (Stop, Drop),
        (Stop, Done),
        (TurnLeft, Decide),
        (TurnRight, Decide),
        (TurnAround, Decide),
        (PickUp, Decide),
        (Drop, Decide),
    ] {
        assert!(seen.contains(&t), "{t:?} never happened; seen {seen:?}");
    }
}

#[test]
fn a_blind_robot_hits_the_wall_and_the_contact_is_counted() {
    // With the PD switched off and a large mismatch the robot drifts into a wall.
    let maze = parse_file(&corpus().join("handmade/corridor.maze")).unwrap();
    let mut cfg = Config {
        mismatch: 0.25,
        time_limit_s: 60.0,
        ..Config::default()
    };
    cfg.params.gains.k_p = 0;
    cfg.params.gains.k_d = 0;
    cfg.params.heading_gain = 0;
    let r = run(&maze, &cfg);
    assert!(r.collisions > 0);
    assert!(!r.completed);
}

#[test]
fn a_failed_mission_ends_in_the_failed_state_with_motors_off() {
    let maze = parse_file(&corpus().join("handmade/island-goal.maze")).unwrap();
    let r = run(
        &maze,
        &Config {
            strategy: Strategy::WallLeft,
            ..Config::default()
        },
    );
    assert!(!r.completed);
    assert!(r.failure.unwrap().contains("loop"));
    assert!(r.transitions.iter().any(|&(_, to)| to == State::Failed));
    assert_eq!(r.collisions, 0);
}

/// The proof drawn from a physics mission (what `run --svg` shows): on the first twenty
/// `tsea56/` mazes, what the robot knew when it stopped exploring has a known route as long
/// as the true shortest path and no unexplored cell with an optimistic detour shorter.
#[test]
fn the_proof_at_the_stop_of_physics_missions() {
    for i in 0..20 {
        let maze = parse_file(&corpus().join(format!("tsea56/tsea56-{i:03}.maze"))).unwrap();
        let r = run(&maze, &Config::default());
        assert!(r.completed && r.proven_claimed, "tsea56-{i:03}");
        let p = labyrint_sim::proof::ProofPicture::new(&maze, r.at_stop.expect("stopped"));
        assert_eq!(p.known_len(), maze.shortest_path(), "tsea56-{i:03}");
        assert!(p.proven(), "tsea56-{i:03}");
    }
}

/// On a known route the straights are run at the run speed and braked for where they end:
/// at 450 mm/s (300 exploring) the delivery on `tsea56-006` takes a sixth less time than at
/// 300, on the same route, with no contact (docs/physics.md, Speed on known routes).
#[test]
fn known_routes_are_run_at_the_run_speed() {
    let maze = parse_file(&corpus().join("tsea56/tsea56-006.maze")).unwrap();
    // The built-in robot's known routes at the exploring speed, with turns on the spot.
    let mut base = Config::default();
    base.params = careful(base.params);
    let slow = run(&maze, &base);
    let mut cfg = base;
    cfg.params.run_speed_mm_s = 450;
    let fast = run(&maze, &cfg);
    assert!(slow.completed && fast.completed, "{:?}", fast.failure);
    assert_eq!(fast.collisions, 0);
    assert_eq!(fast.route, slow.route, "the same delivered route");
    // Exploring is not touched; delivering is faster.
    assert_eq!(
        fast.phase_s[0], slow.phase_s[0],
        "exploring at the search speed"
    );
    let (d_slow, d_fast) = (slow.phase_s[3], fast.phase_s[3]);
    assert!(
        d_fast < d_slow * 0.85,
        "delivery {d_fast:.1} s at 450 mm/s against {d_slow:.1} s at 300"
    );
}

/// At 450 mm/s with the gains tuned at 300 the centring after a junction swerved: these two
/// runs touched a wall (3 contacts each, re-centring after a 19-degree arrival). With `K_P`
/// scaled by the speed and the steering held to its authority at 300 (`drive::scheduled`),
/// they are clean.
#[test]
fn fast_known_routes_keep_the_loop_as_tuned() {
    for name in ["tsea56-011", "tsea56-057"] {
        let maze = parse_file(&corpus().join(format!("tsea56/{name}.maze"))).unwrap();
        let mut cfg = Config {
            mismatch: 0.10,
            ..Config::default()
        };
        cfg.params.arc_turns = false;
        cfg.params.run_speed_mm_s = 450;
        let r = run(&maze, &cfg);
        assert!(r.completed, "{name}: {:?}", r.failure);
        assert_eq!(r.collisions, 0, "{name}");
        assert!(on_shortest(&maze, &r), "{name}");
    }
}

/// The detector runs while the robot brakes to a centre, so an edge a side sensor passes
/// just before the brake is found in it, a sample or more later. At 400 mm/s the brake
/// begins some 120 mm before the centre, where the rear sensors pass the cell's entry: the
/// scoring once dropped those detections with the brake and counted 17 edges missed over
/// the physics rows' 195 runs, one of them this run's.
#[test]
fn edges_found_while_braking_are_scored() {
    let maze = parse_file(&corpus().join("tsea56/tsea56-006.maze")).unwrap();
    let mut cfg = Config {
        mismatch: 0.10,
        ..Config::default()
    };
    cfg.params.speed_mm_s = 400;
    let r = run(&maze, &cfg);
    assert!(r.completed, "{:?}", r.failure);
    assert_eq!(r.junctions_missed, 0, "of {}", r.junctions_true);
}
