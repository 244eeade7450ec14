//! The station's robot is the firmware in simavr: the ground-station protocol on the chip's
//! USART0 both ways. Needs the ELF (`cargo xtask firmware`, which CI runs first).
#![cfg(feature = "hil")]

use labyrint_proto::{ToPc, ToRobot};
use labyrint_sim::physics::Config;
use labyrint_station::link;
use std::path::Path;
use std::time::{Duration, Instant};

#[test]
fn station_drives_and_tunes_the_firmware_in_simavr() {
    let elf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../firmware/target/avr-none/release/labyrint-firmware.elf");
    assert!(
        elf.is_file(),
        "{}: build the firmware first (cargo xtask firmware)",
        elf.display()
    );
    let maze = labyrint_maze::parse(
        "default.maze",
        include_str!("../../labyrint/mazes/default.maze"),
    )
    .unwrap();
    let l = link::firmware(maze, Config::default(), elf).unwrap();
    l.commands
        .send(ToRobot::SetGains { k_p: 410, k_d: 650 })
        .unwrap();
    l.commands.send(ToRobot::StartMission).unwrap();
    let t = Instant::now();
    let (mut gains, mut started, mut rows, mut chip) = (false, false, 0, 0);
    while t.elapsed() < Duration::from_secs(60) && !(gains && started && rows >= 32 && chip > 20) {
        match l.telemetry.recv_timeout(Duration::from_secs(10)) {
            Ok(ToPc::Gains {
                k_p: 410, k_d: 650, ..
            }) => gains = true,
            Ok(ToPc::Status { state, .. }) if state != 0 => started = true,
            Ok(ToPc::MapRow { .. }) => rows += 1,
            Ok(ToPc::Chip { step_ticks, .. }) if step_ticks > 0 => chip += 1,
            Ok(_) => {}
            Err(e) => panic!("no telemetry from the firmware: {e}"),
        }
    }
    assert!(gains, "the firmware reports the gains the station sent");
    assert!(started, "the mission started by the station's command");
    assert!(rows >= 32, "the whole map came row by row");
    assert!(chip > 20, "the chip reports its cycles per step");
    let s = *l.stats.lock().unwrap();
    assert_eq!(s.dropped(), 0, "{s:?}");
    assert_eq!(s.seq_gaps, 0, "no telemetry frame lost: {s:?}");
}
