//! The property-test twin of the fuzz target `sensor_frames` (fuzz/): the sensor-link frame
//! reader fed any bytes, or good frames with bytes replaced, never panics; every frame it
//! accepts carries the CRC-8 of its payload, every one it rejects is counted, and a good frame
//! after any garbage is read.

use labyrint_core::link::sensor::{crc8, sensor_frame, SensorReader, SENSOR_SYNC};
use labyrint_core::SensorFrame;
use proptest::prelude::*;

fn frame() -> impl Strategy<Value = SensorFrame> {
    (
        proptest::array::uniform4(any::<u16>()),
        any::<u16>(),
        any::<i16>(),
        any::<u16>(),
        any::<u16>(),
        any::<bool>(),
    )
        .prop_map(
            |(side_mm, front_mm, gyro_mrad_s, enc_left, enc_right, on_goal)| SensorFrame {
                side_mm,
                front_mm,
                gyro_mrad_s,
                enc_left,
                enc_right,
                on_goal,
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn any_bytes_then_a_good_frame(garbage in proptest::collection::vec(any::<u8>(), 0..300), f in frame()) {
        let mut r = SensorReader::new(SENSOR_SYNC);
        let mut bad = 0u32;
        for &b in &garbage {
            match r.push(b) {
                Some(Ok(p)) => prop_assert_eq!(crc8(&p), b),
                Some(Err(_)) => bad += 1,
                None => {}
            }
        }
        prop_assert_eq!(r.dropped as u32, bad);
        // The reader is back in step within two frames of the garbage's end.
        let mut got = Vec::new();
        for _ in 0..3 {
            for b in f.to_bytes() {
                if let Some(Ok(p)) = r.push(b) {
                    got.push(sensor_frame(&p));
                }
            }
        }
        prop_assert!(got.contains(&f), "{:?}", got);
    }

    #[test]
    fn replaced_bytes_never_pass_as_another_frame(f in frame(), at in 2usize..20, v in any::<u8>()) {
        let mut bytes = f.to_bytes();
        prop_assume!(bytes[at] != v);
        bytes[at] = v;
        let mut r = SensorReader::new(SENSOR_SYNC);
        for b in bytes {
            if let Some(Ok(p)) = r.push(b) {
                prop_assert!(false, "one byte replaced passed the CRC: {:?}", sensor_frame(&p));
            }
        }
    }
}
