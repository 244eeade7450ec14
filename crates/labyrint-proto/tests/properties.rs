//! Round trips and hostile byte streams.

use labyrint_proto::{encode, Decoder, Drive, ToPc, ToRobot, MAX_FRAME};
use proptest::prelude::*;

fn to_pc() -> impl Strategy<Value = ToPc> {
    prop_oneof![
        any::<u32>().prop_map(|t_ms| ToPc::Heartbeat { t_ms }),
        (
            any::<[u16; 4]>(),
            any::<u16>(),
            any::<i16>(),
            any::<u16>(),
            any::<u16>(),
            any::<bool>()
        )
            .prop_map(
                |(side_mm, front_mm, gyro_mrad_s, enc_left, enc_right, on_goal)| {
                    ToPc::Sensors {
                        side_mm,
                        front_mm,
                        gyro_mrad_s,
                        enc_left,
                        enc_right,
                        on_goal,
                    }
                }
            ),
        (
            any::<[u8; 4]>(),
            any::<u16>(),
            any::<u8>(),
            any::<[u16; 2]>(),
            any::<bool>(),
            any::<u8>(),
            any::<u32>()
        )
            .prop_map(
                |(m, cell, heading, [goal, target], link_lost, failure, mission_ms)| {
                    ToPc::Status {
                        mode: m[0],
                        task: m[1],
                        state: m[2],
                        phase: m[3],
                        cell,
                        heading,
                        goal,
                        target,
                        link_lost,
                        failure,
                        mission_ms,
                    }
                }
            ),
        any::<[i16; 5]>().prop_map(|v| ToPc::Control {
            e_x: v[0],
            e_theta: v[1],
            u: v[2],
            duty_left: v[3],
            duty_right: v[4],
        }),
        (0u8..32, any::<[u8; 32]>()).prop_map(|(row, bytes)| ToPc::MapRow { row, bytes }),
        any::<((i16, i16, u16, u16, u16), (u16, u16, u8))>().prop_map(
            |(
                (k_p, k_d, speed_mm_s, junction_mm_s, run_speed_mm_s),
                (accel_mm_s2, brake_mm_s2, turn_duty),
            )| ToPc::Gains {
                k_p,
                k_d,
                speed_mm_s,
                junction_mm_s,
                run_speed_mm_s,
                accel_mm_s2,
                brake_mm_s2,
                turn_duty,
            }
        ),
        any::<(u16, u16)>().prop_map(|(rx_ok, rx_dropped)| ToPc::LinkStats { rx_ok, rx_dropped }),
        any::<[u32; 5]>().prop_map(|t| ToPc::PhaseTimes {
            explore_ms: t[0],
            return_ms: t[1],
            pickup_ms: t[2],
            deliver_ms: t[3],
            home_ms: t[4],
        }),
        (
            any::<(u16, u16, bool, bool)>(),
            any::<(u32, u32, u16, u16, u16)>()
        )
            .prop_map(
                |((step_ticks, stack_free, l, r), (tick, max, overruns, missed, dropped))| {
                    ToPc::Chip {
                        step_ticks,
                        stack_free,
                        junction_left: l,
                        junction_right: r,
                        tick_cycles: tick,
                        tick_max_cycles: max,
                        tick_overruns: overruns,
                        ticks_missed: missed,
                        frames_dropped: dropped,
                        reset_cause: (dropped & 0x1F) as u8,
                        sensor_corrupt: missed,
                        sensor_lost: overruns,
                    }
                }
            ),
    ]
}

fn to_robot() -> impl Strategy<Value = ToRobot> {
    let drive = prop_oneof![
        Just(Drive::Forward),
        Just(Drive::Back),
        Just(Drive::Left),
        Just(Drive::Right),
        Just(Drive::Stop)
    ];
    prop_oneof![
        any::<bool>().prop_map(|manual| ToRobot::SetMode { manual }),
        (drive, any::<u8>()).prop_map(|(motion, speed)| ToRobot::Drive { motion, speed }),
        any::<(i16, i16)>().prop_map(|(k_p, k_d)| ToRobot::SetGains { k_p, k_d }),
        any::<u16>().prop_map(|mm_s| ToRobot::SetSpeed { mm_s }),
        any::<u16>().prop_map(|mm_s| ToRobot::SetJunction { mm_s }),
        any::<u16>().prop_map(|mm_s| ToRobot::SetRunSpeed { mm_s }),
        any::<(u16, u16, u8)>().prop_map(|(accel_mm_s2, brake_mm_s2, turn_duty)| {
            ToRobot::SetProfile {
                accel_mm_s2,
                brake_mm_s2,
                turn_duty,
            }
        }),
        Just(ToRobot::StartMission),
        Just(ToRobot::PackageLoaded),
        Just(ToRobot::Heartbeat),
        (1u8..=4, any::<[[i8; 2]; 4]>(), 0u8..=16).prop_map(|(cells, mut goal, side)| {
            for g in &mut goal[cells as usize..] {
                *g = [0, 0];
            }
            ToRobot::Brief { goal, cells, side }
        }),
    ]
}

fn frame<M: labyrint_proto::Wire>(msg: &M, seq: u8) -> Vec<u8> {
    let mut out = [0u8; MAX_FRAME];
    let n = encode(msg, seq, &mut out);
    out[..n].to_vec()
}

fn decode_all<M: labyrint_proto::Wire>(d: &mut Decoder<M>, bytes: &[u8]) -> Vec<(u8, M)> {
    bytes
        .iter()
        .filter_map(|&b| d.push(b))
        .map(|p| (p.seq, p.msg))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn telemetry_round_trips(msgs in prop::collection::vec((to_pc(), any::<u8>()), 1..20)) {
        let mut d = Decoder::<ToPc>::new();
        let bytes: Vec<u8> = msgs.iter().flat_map(|(m, s)| frame(m, *s)).collect();
        // Only the delimiters are zero.
        prop_assert_eq!(bytes.iter().filter(|&&b| b == 0).count(), msgs.len());
        let got = decode_all(&mut d, &bytes);
        let want: Vec<(u8, ToPc)> = msgs.iter().map(|(m, s)| (*s, *m)).collect();
        prop_assert_eq!(got, want);
        prop_assert_eq!(d.stats().dropped(), 0);
    }

    #[test]
    fn commands_round_trip(m in to_robot(), seq in any::<u8>()) {
        let mut d = Decoder::<ToRobot>::new();
        prop_assert_eq!(decode_all(&mut d, &frame(&m, seq)), vec![(seq, m)]);
    }

    /// Garbage before a frame: at most one frame's worth is lost, then the decoder is back
    /// in step at the next delimiter.
    #[test]
    fn resynchronises_after_garbage(
        garbage in prop::collection::vec(any::<u8>(), 0..300),
        m in to_robot(),
    ) {
        let mut d = Decoder::<ToRobot>::new();
        let mut bytes = garbage.clone();
        bytes.push(0);
        bytes.extend(frame(&m, 7));
        let got = decode_all(&mut d, &bytes);
        prop_assert_eq!(got.last().copied(), Some((7, m)));
    }

    /// Any one byte of a frame changed on the way (header, body or CRC): the frame is dropped
    /// and counted, never misread. (CRC-16 catches every burst of up to 16 bits for certain;
    /// a damaged COBS code byte is caught by the framing or, but for a 2^-16 chance, the CRC.)
    #[test]
    fn a_corrupt_byte_is_caught(m in to_pc(), at in any::<prop::sample::Index>(), x in 1u8..=255) {
        let f = frame(&m, 3);
        let mut raw = [0u8; 64];
        let n = labyrint_proto::cobs::decode(&f[..f.len() - 1], &mut raw).unwrap();
        raw[at.index(n)] ^= x;
        let mut enc = [0u8; 64];
        let len = labyrint_proto::cobs::encode(&raw[..n], &mut enc).unwrap();
        let mut bad = enc[..len].to_vec();
        bad.push(0);
        let mut d = Decoder::<ToPc>::new();
        let got = decode_all(&mut d, &bad);
        prop_assert!(got.is_empty(), "misread {:?}", got);
        prop_assert_eq!(d.stats().dropped(), 1);
    }

    /// Random streams never panic; every frame delimited is either a message or counted.
    #[test]
    fn random_bytes_are_counted_not_acted_on(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        let mut d = Decoder::<ToRobot>::new();
        let got = decode_all(&mut d, &bytes).len() as u32;
        let s = d.stats();
        prop_assert_eq!(s.ok, got);
        let mut frames = 0u32;
        let mut len = 0usize;
        for &b in &bytes {
            if b == 0 {
                frames += (len > 0) as u32;
                len = 0;
            } else {
                len += 1;
            }
        }
        prop_assert_eq!(s.ok + s.dropped(), frames);
    }
}

#[test]
fn sequence_gaps_are_counted() {
    let mut d = Decoder::<ToRobot>::new();
    let mut bytes = frame(&ToRobot::Heartbeat, 250);
    bytes.extend(frame(&ToRobot::Heartbeat, 251));
    bytes.extend(frame(&ToRobot::Heartbeat, 2)); // 252..=255, 0, 1 lost: six
    assert_eq!(decode_all(&mut d, &bytes).len(), 3);
    assert_eq!(d.stats().seq_gaps, 6);
}

#[test]
fn other_version_is_dropped() {
    let mut f = frame(&ToRobot::StartMission, 0);
    // Decode by hand, change the version, fix the CRC, encode again: only the version is wrong.
    let mut raw = [0u8; 64];
    let n = labyrint_proto::cobs::decode(&f[..f.len() - 1], &mut raw).unwrap();
    raw[0] = labyrint_proto::VERSION.wrapping_add(1);
    let crc = labyrint_proto::crc16(&raw[..n - 2]);
    raw[n - 2..n].copy_from_slice(&crc.to_be_bytes());
    let mut enc = [0u8; 64];
    let m = labyrint_proto::cobs::encode(&raw[..n], &mut enc).unwrap();
    f = enc[..m].to_vec();
    f.push(0);
    let mut d = Decoder::<ToRobot>::new();
    assert!(decode_all(&mut d, &f).is_empty());
    assert_eq!(d.stats().version, 1);
}

#[test]
fn a_brief_out_of_its_ranges_is_refused() {
    let mut good = ToRobot::Brief {
        goal: [[14, 14], [14, 16], [0, 0], [0, 0]],
        cells: 2,
        side: 16,
    };
    let mut d = Decoder::<ToRobot>::new();
    assert_eq!(decode_all(&mut d, &frame(&good, 1)), vec![(1, good)]);
    for bad in [
        ToRobot::Brief {
            goal: [[1, 1]; 4],
            cells: 0,
            side: 0,
        },
        ToRobot::Brief {
            goal: [[1, 1], [0, 0], [0, 0], [0, 0]],
            cells: 1,
            side: 17,
        },
        ToRobot::Brief {
            goal: [[1, 1], [0, 0], [2, 2], [0, 0]],
            cells: 1,
            side: 0,
        },
    ] {
        let mut d = Decoder::<ToRobot>::new();
        assert!(decode_all(&mut d, &frame(&bad, 2)).is_empty(), "{bad:?}");
        assert_eq!(d.stats().field, 1, "{bad:?}");
    }
    if let ToRobot::Brief { ref mut side, .. } = good {
        *side = 0;
    }
    let mut d = Decoder::<ToRobot>::new();
    assert_eq!(decode_all(&mut d, &frame(&good, 3)).len(), 1);
}
