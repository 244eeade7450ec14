//! `Robot::step` (through `control_step`, as on the chip) fed any sequence of sensor frames,
//! lost frames, buttons and PC-link bytes: no panic, no arithmetic overflow (cargo fuzz builds
//! with overflow checks), and the motors off in every state that stands still. Unless the
//! first byte's top bit is set, the gyro is calibrated first (`CALIBRATION_SAMPLES` still
//! frames, as at power-on), so that a start in the fuzzed bytes sets off at once: without it
//! an input of some hundred ticks would mostly stay idle.
#![no_main]

use labyrint_core::control::hal::{control_step, Scripted};
use labyrint_core::control::robot::{Params, Robot, State, CALIBRATION_SAMPLES};
use labyrint_core::link::remote::RemoteLink;
use labyrint_core::link::sensor::{sensor_frame, SENSOR_PAYLOAD};
use labyrint_core::{Mission, SensorFrame, StopRule, Strategy};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let first = data.first().copied().unwrap_or(0);
    let strategy = Strategy::ALL[(first & 0x7f) as usize % Strategy::ALL.len()];
    let mut robot = Robot::new(Mission::new(strategy, StopRule::Proven), Params::default());
    let mut link = RemoteLink::new(1);
    if first & 0x80 == 0 {
        // At rest in a corridor: walls 100 mm either side, open ahead, a gyro bias of 3.
        let still = SensorFrame {
            side_mm: [100; 4],
            front_mm: 800,
            gyro_mrad_s: 3,
            enc_left: 0,
            enc_right: 0,
            on_goal: false,
        };
        for _ in 0..CALIBRATION_SAMPLES {
            let mut hw = Scripted {
                frame: Some(still),
                buttons: (false, false),
                pc: &[],
                motors: None,
            };
            control_step(&mut robot, &mut link, &mut hw);
        }
    }
    let mut rest = data.get(1..).unwrap_or(&[]);
    let mut buttons = (false, false);
    while let Some((&op, tail)) = rest.split_first() {
        rest = tail;
        let mut frame = None;
        let mut pc: &[u8] = &[];
        match op % 4 {
            0 => {
                let n = SENSOR_PAYLOAD.min(rest.len());
                let mut p = [0u8; SENSOR_PAYLOAD];
                p[..n].copy_from_slice(&rest[..n]);
                rest = &rest[n..];
                frame = Some(sensor_frame(&p));
            }
            1 => {}
            2 => {
                let n = (op as usize >> 2).min(rest.len());
                pc = &rest[..n];
                rest = &rest[n..];
            }
            _ => buttons = (op & 0x10 != 0, op & 0x20 != 0),
        }
        let mut hw = Scripted {
            frame,
            buttons,
            pc,
            motors: None,
        };
        let out = control_step(&mut robot, &mut link, &mut hw);
        if let (Some(o), Some((l, r))) = (out, hw.motors) {
            assert_eq!((o.left, o.right), (l, r));
            if matches!(
                robot.state(),
                State::Idle
                    | State::Decide
                    | State::Done
                    | State::Failed
                    | State::PickUp
                    | State::Drop
            ) {
                assert_eq!(
                    (l.duty, r.duty),
                    (0, 0),
                    "{:?} with the motors on",
                    robot.state()
                );
            }
        }
    }
});
