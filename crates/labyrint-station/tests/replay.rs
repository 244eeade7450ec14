//! Recording and replay: a session's recording, played back, rebuilds the map of the run; a
//! recording cut by a crash reads up to the cut; a damaged one names its line and column.

use labyrint_maze::parse_file;
use labyrint_proto::{Decoder, ToPc, ToRobot};
use labyrint_sim::physics::Config;
use labyrint_station::hub::Hub;
use labyrint_station::link::Encoder;
use labyrint_station::record::{Recorder, Recording};
use labyrint_station::robot::SimRobot;
use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("labyrint-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn replay_rebuilds_the_map_of_the_run() {
    let maze = parse_file(std::path::Path::new(
        "../../../shared/mazes/handmade/tiny.maze",
    ))
    .or_else(|_| {
        parse_file(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../../shared/mazes/handmade/tiny.maze"),
        )
    })
    .expect("handmade/tiny.maze");
    let path = temp("tiny.jsonl");
    let mut hub = Hub::new(Some(Recorder::create(&path, "test: tiny").unwrap()));
    let mut sim = SimRobot::new(&maze, &Config::default());
    let (mut enc, mut dec) = (Encoder::default(), Decoder::<ToPc>::new());
    let mut rx = Vec::new();
    enc.push(&ToRobot::StartMission, &mut rx);
    hub.command(ToRobot::StartMission);
    let mut done_for = 0;
    for _ in 0..20_000 {
        let mut tx = Vec::new();
        sim.tick(&rx, &mut tx);
        rx.clear();
        for m in tx.iter().filter_map(|&b| dec.push(b)) {
            hub.telemetry(m.msg);
        }
        if sim.robot().state() == labyrint_core::control::robot::State::Done {
            done_for += 1;
            if done_for > 20 {
                break;
            }
        }
    }
    assert!(done_for > 20, "the mission on tiny.maze finished");
    let robot_map = *sim.robot().mission().map().bytes();
    assert_eq!(
        hub.model.map.bytes(),
        &robot_map,
        "the station's live map is the robot's"
    );
    assert!(hub.record_error.is_none());
    drop(hub);

    let rec = Recording::read(&path).unwrap();
    assert_eq!(rec.header.source, "test: tiny");
    let replay = replayed(&rec);
    assert_eq!(
        replay.model.map.bytes(),
        &robot_map,
        "the replay rebuilds the map"
    );
    assert_eq!(replay.model.status, hub_status(&rec));

    // A crash mid-line: everything before the cut is still read.
    let text = std::fs::read_to_string(&path).unwrap();
    let cut = temp("cut.jsonl");
    std::fs::write(&cut, &text[..text.len() - 10]).unwrap();
    let short = Recording::read(&cut).unwrap();
    assert_eq!(short.entries.len(), rec.entries.len() - 1);

    // A damaged line in the middle: its file, line and column.
    let mut lines: Vec<&str> = text.lines().collect();
    lines[5] = "{\"t_ms\": 1, \"from\": \"robot\", \"msg\": {\"Status\": 3}}";
    let bad = temp("bad.jsonl");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let err = Recording::read(&bad).unwrap_err();
    assert!(
        err.starts_with(&format!("{}:6:", bad.display())),
        "names the line: {err}"
    );
}

/// A hub fed the robot's messages of `rec`, as `labyrint replay` feeds its pages.
fn replayed(rec: &Recording) -> Hub {
    let mut replay = Hub::new(None);
    for e in &rec.entries {
        if let labyrint_station::record::Entry::Robot { msg, .. } = e {
            replay.replayed(*msg);
        }
    }
    replay
}

fn hub_status(rec: &Recording) -> Option<ToPc> {
    rec.entries.iter().rev().find_map(|e| match e {
        labyrint_station::record::Entry::Robot {
            msg: m @ ToPc::Status { .. },
            ..
        } => Some(*m),
        _ => None,
    })
}

/// Recordings made before the `Chip` frame carried the whole tick still read: the fields it
/// gained default to 0.
#[test]
fn an_old_chip_message_still_reads() {
    let old = r#"{"Chip":{"step_ticks":40,"stack_free":11000,"junction_left":false,"junction_right":true}}"#;
    let msg: ToPc = serde_json::from_str(old).unwrap();
    assert_eq!(
        msg,
        ToPc::Chip {
            step_ticks: 40,
            stack_free: 11000,
            junction_left: false,
            junction_right: true,
            tick_cycles: 0,
            tick_max_cycles: 0,
            tick_overruns: 0,
            ticks_missed: 0,
            frames_dropped: 0,
            reset_cause: 0,
            sensor_corrupt: 0,
            sensor_lost: 0,
        }
    );
}

/// A whole default mission (the built-in maze, default settings, 10 s idle before the start
/// and 10 s after the end, as a user at the page) records to at most 2 MB, and the replay
/// rebuilds its map and its last status. Seen to fail with the compactor keeping every
/// frame (some 25 MB).
#[test]
fn a_default_mission_records_compactly() {
    let maze = labyrint_maze::parse(
        "default.maze",
        include_str!("../../labyrint/mazes/default.maze"),
    )
    .unwrap();
    let path = temp("default.jsonl");
    let mut hub = Hub::new(Some(Recorder::create(&path, "test: default").unwrap()));
    let mut sim = SimRobot::new(&maze, &Config::default());
    let (mut enc, mut dec) = (Encoder::default(), Decoder::<ToPc>::new());
    let mut rx = Vec::new();
    let (mut ticks, mut all_bytes, mut after) = (0u32, 0usize, 0);
    let mut done_clock = None;
    let clock = |h: &Hub| match h.model.status {
        Some(ToPc::Status { mission_ms, .. }) => Some(mission_ms),
        _ => None,
    };
    while after < 500 {
        ticks += 1;
        assert!(ticks < 60_000, "the default mission ends within 20 minutes");
        if ticks == 500 {
            enc.push(&ToRobot::StartMission, &mut rx);
            hub.command(ToRobot::StartMission);
        }
        let mut tx = Vec::new();
        sim.tick(&rx, &mut tx);
        rx.clear();
        for m in tx.iter().filter_map(|&b| dec.push(b)) {
            all_bytes += serde_json::to_string(&m.msg).unwrap().len() + 30;
            hub.telemetry(m.msg);
        }
        if sim.robot().state() == labyrint_core::control::robot::State::Done {
            after += 1;
            if after == 5 {
                done_clock = clock(&hub);
            }
        }
    }
    // The mission clock stops with the mission: 10 s later it shows what it showed at Done.
    assert!(done_clock.is_some_and(|c| c > 100_000), "{done_clock:?}");
    assert_eq!(clock(&hub), done_clock, "the clock ran on after Done");
    assert!(hub.record_error.is_none());
    // The proof the page shows: at the end, a known route of the true length (24 moves from
    // start 1), the optimistic route no shorter, and no unexplored cell's detour shorter.
    match hub.model.proof() {
        Some(labyrint_station::hub::StationMsg::Proof {
            known,
            optimistic,
            detours,
        }) => {
            assert_eq!(known.len(), 25, "known route");
            assert_eq!(optimistic.len(), 25, "optimistic route");
            assert!(!detours.is_empty());
            assert!(detours.iter().all(|&(_, d)| d >= 24), "{detours:?}");
        }
        other => panic!("no proof: {other:?}"),
    }
    let live_map = *hub.model.map.bytes();
    assert_eq!(&live_map, sim.robot().mission().map().bytes());
    drop(hub);
    let size = std::fs::metadata(&path).unwrap().len();
    eprintln!(
        "a default mission, {:.1} s: recording {size} bytes (every frame: some {all_bytes})",
        ticks as f64 * 0.02
    );
    assert!(size <= 2_000_000, "{size} bytes, at most 2 MB");
    let rec = Recording::read(&path).unwrap();
    let replay = replayed(&rec);
    assert_eq!(
        replay.model.map.bytes(),
        &live_map,
        "the replay rebuilds the map"
    );
    assert_eq!(replay.model.status, hub_status(&rec));
    assert!(
        matches!(replay.model.status, Some(ToPc::Status { state, .. }) if state == labyrint_core::control::robot::State::Done as u8),
        "the replay ends Done"
    );
}
