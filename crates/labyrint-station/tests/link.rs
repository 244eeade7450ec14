//! The simulated robot's side of the link: the Manual-mode watchdog, Autonomous mode without
//! a link, malformed frames, and the same over a serial line (a pseudo-terminal pair).

use labyrint_maze::{parse, Maze};
use labyrint_proto::{Decoder, Drive, ToPc, ToRobot};
use labyrint_sim::physics::Config;
use labyrint_station::link::{self, Encoder};
use labyrint_station::robot::SimRobot;
use std::time::{Duration, Instant};

fn maze() -> Maze {
    parse(
        "default.maze",
        include_str!("../../labyrint/mazes/default.maze"),
    )
    .unwrap()
}

fn frames(cmds: &[ToRobot], enc: &mut Encoder) -> Vec<u8> {
    let mut out = Vec::new();
    for c in cmds {
        enc.push(c, &mut out);
    }
    out
}

/// One tick; the telemetry it sent.
fn tick(sim: &mut SimRobot<'_>, rx: &[u8], dec: &mut Decoder<ToPc>) -> Vec<ToPc> {
    let mut tx = Vec::new();
    sim.tick(rx, &mut tx);
    tx.iter()
        .filter_map(|&b| dec.push(b))
        .map(|p| p.msg)
        .collect()
}

fn encoders(msgs: &[ToPc]) -> Option<(u16, u16)> {
    msgs.iter().find_map(|m| match *m {
        ToPc::Sensors {
            enc_left,
            enc_right,
            ..
        } => Some((enc_left, enc_right)),
        _ => None,
    })
}

fn status(msgs: &[ToPc]) -> ToPc {
    *msgs
        .iter()
        .find(|m| matches!(m, ToPc::Status { .. }))
        .unwrap()
}

#[test]
fn manual_mode_stops_within_half_a_second_of_losing_the_link() {
    let maze = maze();
    let mut sim = SimRobot::new(&maze, &Config::default());
    let (mut enc, mut dec) = (Encoder::default(), Decoder::new());
    tick(
        &mut sim,
        &frames(&[ToRobot::SetMode { manual: true }], &mut enc),
        &mut dec,
    );
    // Drive while the station is alive: a heartbeat every 100 ms (5 ticks).
    let drive = frames(
        &[ToRobot::Drive {
            motion: Drive::Left,
            speed: 120,
        }],
        &mut enc,
    );
    tick(&mut sim, &drive, &mut dec);
    let mut last = encoders(&tick(&mut sim, &[], &mut dec)).unwrap();
    for i in 0..50 {
        let rx = if i % 5 == 4 {
            frames(&[ToRobot::Heartbeat], &mut enc)
        } else {
            Vec::new()
        };
        let msgs = tick(&mut sim, &rx, &mut dec);
        let now = encoders(&msgs).unwrap();
        if i > 5 {
            assert_ne!(now.1, last.1, "turning while the link lives (tick {i})");
        }
        assert!(matches!(
            status(&msgs),
            ToPc::Status {
                link_lost: false,
                ..
            }
        ));
        last = now;
    }
    // The station goes silent: within 500 ms (25 ticks) the wheels stand still for good.
    let mut readings = vec![last];
    let mut said_so = false;
    for _ in 0..60 {
        let msgs = tick(&mut sim, &[], &mut dec);
        readings.push(encoders(&msgs).unwrap());
        said_so |= matches!(
            status(&msgs),
            ToPc::Status {
                link_lost: true,
                ..
            }
        );
    }
    let still_from = readings
        .windows(2)
        .rposition(|w| w[0] != w[1])
        .map_or(0, |i| i + 1);
    assert!(still_from < 50, "the robot stops: {readings:?}");
    println!(
        "wheels still {} ms after the last heartbeat",
        still_from * 20
    );
    assert!(
        still_from * 20 <= 500,
        "wheels still {} ms after the last heartbeat",
        still_from * 20
    );
    assert!(said_so, "telemetry says the link was lost");
}

#[test]
fn autonomous_mode_carries_on_without_the_link() {
    let maze = maze();
    let mut sim = SimRobot::new(&maze, &Config::default());
    let (mut enc, mut dec) = (Encoder::default(), Decoder::new());
    tick(
        &mut sim,
        &frames(&[ToRobot::StartMission], &mut enc),
        &mut dec,
    );
    let mut cells = std::collections::HashSet::new();
    for _ in 0..1500 {
        // 30 s without a byte from the station.
        if let ToPc::Status {
            cell, link_lost, ..
        } = status(&tick(&mut sim, &[], &mut dec))
        {
            assert!(!link_lost);
            cells.insert(cell);
        }
    }
    assert!(cells.len() > 10, "explored on: {} cells", cells.len());
}

#[test]
fn malformed_frames_are_counted_and_never_acted_on() {
    let maze = maze();
    let mut sim = SimRobot::new(&maze, &Config::default());
    let (mut enc, mut dec) = (Encoder::default(), Decoder::new());
    let k_p = sim.robot().params().gains.k_p;
    let mut bad = frames(&[ToRobot::SetGains { k_p: 1, k_d: 1 }], &mut enc);
    bad[3] ^= 0x40; // a damaged body: the CRC no longer matches
    let mut rx = vec![0x55, 0x13, 0x00, 0xFF, 0x00]; // line noise, then a frame too short
    rx.extend(bad);
    rx.extend(frames(&[ToRobot::Heartbeat], &mut enc));
    for _ in 0..30 {
        tick(&mut sim, &rx, &mut dec);
    }
    assert_eq!(
        sim.robot().params().gains.k_p,
        k_p,
        "no bad frame was acted on"
    );
    let stats = (0..30)
        .flat_map(|_| tick(&mut sim, &[], &mut dec))
        .find_map(|m| match m {
            ToPc::LinkStats { rx_ok, rx_dropped } => Some((rx_ok, rx_dropped)),
            _ => None,
        })
        .unwrap();
    // Each tick: the noise ends one frame, the short frame another, the damaged a third.
    assert_eq!(
        stats,
        (30, 90),
        "30 heartbeats taken, 90 bad frames dropped"
    );
}

/// The serial path: the station opens one end of a pseudo-terminal pair, a simulated robot
/// speaks the protocol on the other.
#[test]
fn serial_link_over_a_pseudo_terminal() {
    let (robot_end, station_end) = serialport::TTYPort::pair().expect("a pseudo-terminal pair");
    let path = serialport::SerialPort::name(&station_end).expect("the pty's path");
    std::thread::spawn(move || {
        let maze = maze();
        link::serve_simulated(&maze, &Config::default(), 1.0, Box::new(robot_end));
    });
    let l = link::serial(&path, 115_200).unwrap();
    l.commands
        .send(ToRobot::SetGains { k_p: 400, k_d: 700 })
        .unwrap();
    l.commands.send(ToRobot::StartMission).unwrap();
    let t = Instant::now();
    let (mut gains_seen, mut moving) = (false, false);
    while t.elapsed() < Duration::from_secs(20) && !(gains_seen && moving) {
        match l.telemetry.recv_timeout(Duration::from_secs(5)) {
            Ok(ToPc::Gains {
                k_p: 400, k_d: 700, ..
            }) => gains_seen = true,
            Ok(ToPc::Status { state, .. }) if state != 0 => moving = true,
            Ok(_) => {}
            Err(e) => panic!("no telemetry over the pty: {e}"),
        }
    }
    assert!(gains_seen, "the robot reports the gains sent over the line");
    assert!(moving, "the mission started over the line");
    let s = *l.stats.lock().unwrap();
    assert!(s.ok >= 2 && s.dropped() == 0, "{s:?}");
    assert_eq!(s.seq_gaps, 0, "no telemetry frame lost on the line: {s:?}");
    drop(station_end);
}

#[test]
fn the_simulated_robot_is_told_what_the_briefing_says() {
    use labyrint_sim::goal::{Briefing, Rules};
    let maze = parse("micro", "G....\n.#.#.\n.....\n.#.#.\nS....\n").unwrap();
    let brief = Briefing::new(&maze, None, Rules::Micromouse).unwrap();
    let told = SimRobot::new(
        &maze,
        &Config {
            brief,
            ..Config::default()
        },
    );
    let goal = told.robot().mission().known().goal_cells().copied();
    assert!(goal.is_some_and(|g| g.is_told() && g.cells().len() == 1));
    let blind = SimRobot::new(&maze, &Config::default());
    assert!(blind.robot().mission().known().goal_cells().is_none());
}
