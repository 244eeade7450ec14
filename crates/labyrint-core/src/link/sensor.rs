//! The sensor module's serial link to the control module, byte for byte.
//!
//! - **Sensor link** (USART1, sensor module to control module, every `T_s`): a
//!   [`SensorFrame`] as `0xA5 0x5A`, 17 payload bytes (little endian: `x_v1 x_v2 x_h1 x_h2
//!   front` as `u16`, gyro `i16`, encoders `u16 u16`, flags `u8` with bit 0 = on goal) and a
//!   CRC-8 (polynomial 0x07) of the payload: [`SENSOR_FRAME_LEN`] = 20 bytes.
//! - The PC link (USART0) speaks `labyrint-proto`; see [`crate::link::remote`].
//!
//! [`FrameReader`] takes bytes one by one, finds the sync bytes, checks the CRC and
//! resynchronises after garbage; it never panics on any byte stream.

use crate::control::sensor::SensorFrame;

/// Sync bytes of a sensor frame.
pub const SENSOR_SYNC: [u8; 2] = [0xA5, 0x5A];
/// Payload bytes of a sensor frame.
pub const SENSOR_PAYLOAD: usize = 17;
/// Bytes of a whole sensor frame on the wire.
pub const SENSOR_FRAME_LEN: usize = 2 + SENSOR_PAYLOAD + 1;

/// CRC-8, polynomial 0x07, initial value 0.
///
/// A nibble at a time through a 16-entry table: on the chip a third of the bit-by-bit loop's
/// instructions (some 2,500 a tick for the 17 payload bytes were 6 % of all it did).
pub fn crc8(bytes: &[u8]) -> u8 {
    let mut crc = 0u8;
    for &b in bytes {
        crc ^= b;
        crc = (crc << 4) ^ CRC8_NIBBLE[(crc >> 4) as usize];
        crc = (crc << 4) ^ CRC8_NIBBLE[(crc >> 4) as usize];
    }
    crc
}

/// Four steps of the CRC-8 register from `n << 4`: what the high nibble `n` adds.
const CRC8_NIBBLE: [u8; 16] = {
    let mut t = [0u8; 16];
    let mut n = 0;
    while n < 16 {
        let mut c = (n as u8) << 4;
        let mut i = 0;
        while i < 4 {
            c = if c & 0x80 != 0 {
                (c << 1) ^ 0x07
            } else {
                c << 1
            };
            i += 1;
        }
        t[n] = c;
        n += 1;
    }
    t
};

impl SensorFrame {
    /// The frame on the wire.
    pub fn to_bytes(&self) -> [u8; SENSOR_FRAME_LEN] {
        let mut out = [0u8; SENSOR_FRAME_LEN];
        out[..2].copy_from_slice(&SENSOR_SYNC);
        let p = &mut out[2..2 + SENSOR_PAYLOAD];
        for (i, v) in self.side_mm.iter().enumerate() {
            p[2 * i..2 * i + 2].copy_from_slice(&v.to_le_bytes());
        }
        p[8..10].copy_from_slice(&self.front_mm.to_le_bytes());
        p[10..12].copy_from_slice(&self.gyro_mrad_s.to_le_bytes());
        p[12..14].copy_from_slice(&self.enc_left.to_le_bytes());
        p[14..16].copy_from_slice(&self.enc_right.to_le_bytes());
        p[16] = self.on_goal as u8;
        out[SENSOR_FRAME_LEN - 1] = crc8(&out[2..2 + SENSOR_PAYLOAD]);
        out
    }

    /// The frame from its payload (sync and CRC already checked).
    fn from_payload(p: &[u8; SENSOR_PAYLOAD]) -> SensorFrame {
        let u = |i: usize| u16::from_le_bytes([p[i], p[i + 1]]);
        SensorFrame {
            side_mm: [u(0), u(2), u(4), u(6)],
            front_mm: u(8),
            gyro_mrad_s: u(10) as i16,
            enc_left: u(12),
            enc_right: u(14),
            on_goal: p[16] & 1 != 0,
        }
    }
}

/// Why a frame was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FrameError {
    /// The CRC did not match.
    Crc,
}

/// Finds frames of `N` payload bytes after `sync` in a byte stream.
#[derive(Clone, Debug)]
pub struct FrameReader<const N: usize> {
    sync: [u8; 2],
    buf: [u8; N],
    /// Bytes of sync (0..2), then payload (2..2+N), then the CRC.
    at: usize,
    /// Frames dropped so far.
    pub dropped: u16,
}

impl<const N: usize> FrameReader<N> {
    /// A reader for frames after these sync bytes.
    pub const fn new(sync: [u8; 2]) -> Self {
        FrameReader {
            sync,
            buf: [0; N],
            at: 0,
            dropped: 0,
        }
    }

    /// Takes one byte; returns a payload when a whole, correct frame has arrived.
    ///
    /// # Errors
    ///
    /// [`FrameError::Crc`] for a frame whose CRC does not match (it is dropped and counted).
    pub fn push(&mut self, b: u8) -> Option<Result<[u8; N], FrameError>> {
        match self.at {
            0 => {
                self.at = (b == self.sync[0]) as usize;
                None
            }
            1 => {
                self.at = if b == self.sync[1] {
                    2
                } else {
                    (b == self.sync[0]) as usize
                };
                None
            }
            i if i < 2 + N => {
                self.buf[i - 2] = b;
                self.at += 1;
                None
            }
            _ => {
                self.at = 0;
                if crc8(&self.buf) == b {
                    Some(Ok(self.buf))
                } else {
                    self.dropped = self.dropped.wrapping_add(1);
                    Some(Err(FrameError::Crc))
                }
            }
        }
    }
}

/// A reader of sensor frames.
pub type SensorReader = FrameReader<SENSOR_PAYLOAD>;

/// The sensor frame of a payload from a [`SensorReader`].
pub fn sensor_frame(p: &[u8; SENSOR_PAYLOAD]) -> SensorFrame {
    SensorFrame::from_payload(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The definition, bit by bit.
    fn crc8_bitwise(bytes: &[u8]) -> u8 {
        let mut crc = 0u8;
        for &b in bytes {
            crc ^= b;
            for _ in 0..8 {
                crc = if crc & 0x80 != 0 {
                    (crc << 1) ^ 0x07
                } else {
                    crc << 1
                };
            }
        }
        crc
    }

    #[test]
    fn crc8_is_the_bitwise_definition() {
        // The standard check value of CRC-8 (poly 0x07, init 0): "123456789" gives 0xF4.
        assert_eq!(crc8(b"123456789"), 0xF4);
        let mut x = 0x1234_5678u32;
        let mut data = [0u8; 64];
        for len in 0..=64 {
            for b in data.iter_mut().take(len) {
                x ^= x << 13;
                x ^= x >> 17;
                x ^= x << 5;
                *b = x as u8;
            }
            assert_eq!(
                crc8(&data[..len]),
                crc8_bitwise(&data[..len]),
                "{len} bytes"
            );
        }
    }

    #[test]
    fn frames_round_trip_and_resynchronise() {
        let f = SensorFrame {
            side_mm: [100, 101, 299, 40],
            front_mm: 650,
            gyro_mrad_s: -1234,
            enc_left: 65535,
            enc_right: 7,
            on_goal: true,
        };
        let mut r = SensorReader::new(SENSOR_SYNC);
        let mut got = None;
        // Garbage, a sync byte, a broken frame, then the frame.
        let mut stream = [0xA5u8, 0x00, 0x5A, 0xA5].to_vec();
        let mut broken = f.to_bytes();
        broken[5] ^= 1;
        stream.extend_from_slice(&broken);
        stream.extend_from_slice(&f.to_bytes());
        let mut errors = 0;
        for b in stream {
            match r.push(b) {
                Some(Ok(p)) => got = Some(sensor_frame(&p)),
                Some(Err(FrameError::Crc)) => errors += 1,
                None => {}
            }
        }
        assert_eq!(got, Some(f));
        assert_eq!((errors, r.dropped), (1, 1));
        assert_eq!(crc8(b"123456789"), 0xF4);
    }
}
