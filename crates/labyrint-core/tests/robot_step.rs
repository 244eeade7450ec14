//! The property-test twin of the fuzz target `robot_step` (fuzz/): `control_step` fed any
//! sequence of sensor frames, lost frames, long pushes, buttons and PC-link bytes never panics
//! (the core is built with overflow checks, in `cargo test --release` too: the workspace's
//! `profile.release.package.labyrint-core`), and the motors are off in every state that
//! stands still. Seen to fail with the odometry's saturating add made a plain one.

use labyrint_core::control::hal::{control_step, Scripted};
use labyrint_core::control::robot::{Params, Robot, State, CALIBRATION_SAMPLES};
use labyrint_core::link::remote::RemoteLink;
use labyrint_core::link::sensor::{sensor_frame, SENSOR_PAYLOAD};
use labyrint_core::{Mission, SensorFrame, StopRule, Strategy as Explore};
use proptest::prelude::*;

#[derive(Clone, Debug)]
enum Op {
    Frame([u8; SENSOR_PAYLOAD]),
    /// A frame near a plausible corridor: side readings 40..300, front 100..800, small
    /// encoder steps, so that the robot gets going and decides.
    Corridor([u16; 4], u16, i16, u8),
    /// Thirty frames with both encoders a long way further each (the robot pushed about, or
    /// garbage encoders) and the gyro at this rate.
    Push(u16, i16),
    Lost,
    Pc(Vec<u8>),
    Buttons(bool, bool),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        proptest::array::uniform17(any::<u8>()).prop_map(Op::Frame),
        (
            proptest::array::uniform4(40u16..300),
            100u16..800,
            -3000i16..3000,
            0u8..20
        )
            .prop_map(|(s, f, g, e)| Op::Corridor(s, f, g, e)),
        (16000u16..32767, any::<i16>()).prop_map(|(e, g)| Op::Push(e, g)),
        Just(Op::Lost),
        proptest::collection::vec(any::<u8>(), 0..24).prop_map(Op::Pc),
        (any::<bool>(), any::<bool>()).prop_map(|(a, b)| Op::Buttons(a, b)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn any_input_sequence_is_safe(
        strategy in 0usize..5,
        calibrate in any::<bool>(),
        ops in proptest::collection::vec(op(), 0..400),
    ) {
        let s = Explore::ALL[strategy % Explore::ALL.len()];
        let mut robot = Robot::new(Mission::new(s, StopRule::Proven), Params::default());
        let mut link = RemoteLink::new(1);
        if calibrate {
            // The gyro calibrated first (2 s at rest), so that a start sets off at once.
            let still = SensorFrame {
                side_mm: [100; 4],
                front_mm: 800,
                gyro_mrad_s: 3,
                enc_left: 0,
                enc_right: 0,
                on_goal: false,
            };
            for _ in 0..CALIBRATION_SAMPLES {
                let mut hw = Scripted { frame: Some(still), buttons: (false, false), pc: &[], motors: None };
                control_step(&mut robot, &mut link, &mut hw);
            }
        }
        let mut buttons = (false, false);
        let (mut enc_l, mut enc_r) = (0u16, 0u16);
        for op in &ops {
            let mut frame = None;
            let mut pc: &[u8] = &[];
            match op {
                Op::Frame(p) => frame = Some(sensor_frame(p)),
                Op::Corridor(side, front, gyro, step) => {
                    enc_l = enc_l.wrapping_add(*step as u16);
                    enc_r = enc_r.wrapping_add(*step as u16);
                    frame = Some(SensorFrame {
                        side_mm: *side,
                        front_mm: *front,
                        gyro_mrad_s: *gyro,
                        enc_left: enc_l,
                        enc_right: enc_r,
                        on_goal: false,
                    });
                }
                Op::Lost | Op::Push(..) => {}
                Op::Pc(bytes) => pc = bytes,
                Op::Buttons(a, b) => buttons = (*a, *b),
            }
            if let Op::Push(step, gyro) = op {
                for _ in 0..30 {
                    enc_l = enc_l.wrapping_add(*step);
                    enc_r = enc_r.wrapping_add(*step);
                    let f = SensorFrame {
                        side_mm: [300; 4],
                        front_mm: 800,
                        gyro_mrad_s: *gyro,
                        enc_left: enc_l,
                        enc_right: enc_r,
                        on_goal: false,
                    };
                    let mut hw = Scripted { frame: Some(f), buttons, pc: &[], motors: None };
                    control_step(&mut robot, &mut link, &mut hw);
                }
            }
            let mut hw = Scripted { frame, buttons, pc, motors: None };
            let out = control_step(&mut robot, &mut link, &mut hw);
            if let (Some(o), Some((l, r))) = (out, hw.motors) {
                prop_assert_eq!((o.left, o.right), (l, r));
                if matches!(
                    robot.state(),
                    State::Idle | State::Decide | State::Done | State::Failed | State::PickUp | State::Drop
                ) {
                    prop_assert_eq!((l.duty, r.duty), (0, 0), "{:?} with the motors on", robot.state());
                }
            }
        }
    }
}
