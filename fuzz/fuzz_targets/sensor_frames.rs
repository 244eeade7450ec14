//! The sensor-link frame reader fed any bytes: no panic; every frame it accepts carries the
//! CRC-8 of its payload; every frame it rejects is counted.
#![no_main]

use labyrint_core::link::sensor::{crc8, SensorReader, SENSOR_SYNC};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut r = SensorReader::new(SENSOR_SYNC);
    let (mut ok, mut bad) = (0u32, 0u32);
    for &b in data {
        match r.push(b) {
            Some(Ok(p)) => {
                assert_eq!(crc8(&p), b, "a frame accepted with another CRC");
                ok += 1;
            }
            Some(Err(_)) => bad += 1,
            None => {}
        }
    }
    assert_eq!(r.dropped as u32, bad % 65536);
    assert!(ok + bad <= data.len() as u32 / 20 + 1);
});
