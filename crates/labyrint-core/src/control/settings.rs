//! The settings a robot keeps over a power cycle (the firmware's EEPROM): gains, speeds and
//! thresholds as the station tuned them, in a block with a magic number, a layout version
//! and a CRC-16. At boot the block is read back ([`decode`]); a blank EEPROM (every byte
//! 0xFF), or one whose magic, version, CRC or values do not hold, gives the robot's
//! defaults (the description's, compiled in), and [`Source`] says which, for the station.
//!
//! The geometry is not in the block: it is the robot's build, compiled in from its
//! description, not something a station tunes.

use crate::control::robot::Params;
use labyrint_proto::crc16;

/// Bytes of the block.
pub const LEN: usize = 22;
/// The block's first two bytes.
pub const MAGIC: [u8; 2] = *b"LB";
/// The block's layout. A firmware with another layout reads an older block as not its own
/// and starts from its defaults. 2: the run speed added (a block of layout 1 reads as not
/// its own: the defaults).
pub const VERSION: u8 = 2;

/// Where the settings in force came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Source {
    /// The robot's defaults: nothing was saved (a blank EEPROM).
    Blank,
    /// Saved on the robot and read back whole.
    Saved,
    /// The robot's defaults: what was saved is damaged or of another layout.
    Corrupt,
    /// The robot's defaults, restored at the station's word (the saved block erased).
    Restored,
}

impl Source {
    /// Its code on the link (`labyrint_proto::ToPc::Settings`).
    pub const fn code(self) -> u8 {
        match self {
            Source::Blank => 0,
            Source::Saved => 1,
            Source::Corrupt => 2,
            Source::Restored => 3,
        }
    }

    /// The source of a code (`None` for an unknown one).
    pub const fn from_code(code: u8) -> Option<Source> {
        match code {
            0 => Some(Source::Blank),
            1 => Some(Source::Saved),
            2 => Some(Source::Corrupt),
            3 => Some(Source::Restored),
            _ => None,
        }
    }
}

/// What the station asked the robot to do with its settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Request {
    /// Save the settings in force.
    Save,
    /// Go back to the defaults and erase what was saved.
    Restore,
}

/// A blank block, as an erased EEPROM reads.
pub const BLANK: [u8; LEN] = [0xFF; LEN];

/// The block of the settings in `p`.
#[inline(never)] // once on the chip: out of line, the main loop stays smaller
pub fn encode(p: &Params) -> [u8; LEN] {
    let mut b = [0u8; LEN];
    b[..2].copy_from_slice(&MAGIC);
    b[2] = VERSION;
    let clamp16 = |v: u32| v.min(u16::MAX as u32) as u16;
    b[3..5].copy_from_slice(&p.gains.k_p.to_le_bytes());
    b[5..7].copy_from_slice(&p.gains.k_d.to_le_bytes());
    b[7..9].copy_from_slice(&clamp16(p.speed_mm_s).to_le_bytes());
    b[9..11].copy_from_slice(&clamp16(p.accel_mm_s2).to_le_bytes());
    b[11..13].copy_from_slice(&clamp16(p.brake_mm_s2).to_le_bytes());
    b[13..15].copy_from_slice(&clamp16(p.junction_mm_s).to_le_bytes());
    b[15] = p.turn_duty;
    b[16..18].copy_from_slice(&(p.heading_gain.clamp(0, u16::MAX as i32) as u16).to_le_bytes());
    b[18..20].copy_from_slice(&clamp16(p.run_speed_mm_s).to_le_bytes());
    let crc = crc16(&b[..LEN - 2]);
    b[LEN - 2..].copy_from_slice(&crc.to_le_bytes());
    b
}

/// The settings in block `b` over `defaults` (whose geometry and motor values they keep),
/// and where they came from.
#[inline(never)] // once on the chip, at boot
pub fn decode(b: &[u8; LEN], defaults: Params) -> (Params, Source) {
    if *b == BLANK {
        return (defaults, Source::Blank);
    }
    let u16_at = |i: usize| u16::from_le_bytes([b[i], b[i + 1]]);
    let crc_ok = crc16(&b[..LEN - 2]) == u16_at(LEN - 2);
    if b[..2] != MAGIC || b[2] != VERSION || !crc_ok {
        return (defaults, Source::Corrupt);
    }
    let mut p = defaults;
    p.gains.k_p = u16_at(3) as i16;
    p.gains.k_d = u16_at(5) as i16;
    p.speed_mm_s = u16_at(7) as u32;
    p.accel_mm_s2 = u16_at(9) as u32;
    p.brake_mm_s2 = u16_at(11) as u32;
    p.junction_mm_s = u16_at(13) as u32;
    p.turn_duty = b[15];
    p.heading_gain = u16_at(16) as i32;
    p.run_speed_mm_s = u16_at(18) as u32;
    // A whole block whose values the robot would refuse from the station is not taken
    // either.
    let sane = Params::K_P.contains(&p.gains.k_p)
        && Params::K_D.contains(&p.gains.k_d)
        && defaults.speed_range().contains(&p.speed_mm_s)
        && p.run_speed_range().contains(&p.run_speed_mm_s)
        && p.accel_mm_s2 > 0
        && p.brake_mm_s2 > 0
        && p.junction_mm_s > 0
        && p.turn_duty > p.dead_duty;
    if sane {
        (p, Source::Saved)
    } else {
        (defaults, Source::Corrupt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_saved_block_reads_back_and_a_damaged_one_does_not() {
        let d = Params::default();
        assert_eq!(decode(&BLANK, d), (d, Source::Blank));
        let mut p = d;
        p.gains.k_p = 500;
        p.gains.k_d = 900;
        p.speed_mm_s = 420;
        p.run_speed_mm_s = 500;
        p.junction_mm_s = 3000;
        let b = encode(&p);
        assert_eq!(decode(&b, d), (p, Source::Saved));
        // Any one byte changed: the defaults, and said so.
        for i in 0..LEN {
            let mut bad = b;
            bad[i] ^= 0x10;
            assert_eq!(decode(&bad, d), (d, Source::Corrupt), "byte {i}");
        }
        // Another layout.
        let mut other = b;
        other[2] = VERSION + 1;
        let crc = crc16(&other[..LEN - 2]);
        other[LEN - 2..].copy_from_slice(&crc.to_le_bytes());
        assert_eq!(decode(&other, d).1, Source::Corrupt);
        // Whole, but a gain out of range, or a run speed under the cruise speed or over
        // 9/10 of the wheels' top speed.
        let mut wild = p;
        wild.gains.k_p = 5000;
        assert_eq!(decode(&encode(&wild), d), (d, Source::Corrupt));
        for run in [419, 541] {
            let wild = Params {
                run_speed_mm_s: run,
                ..p
            };
            assert_eq!(decode(&encode(&wild), d), (d, Source::Corrupt), "{run}");
        }
        for s in [
            Source::Blank,
            Source::Saved,
            Source::Corrupt,
            Source::Restored,
        ] {
            assert_eq!(Source::from_code(s.code()), Some(s));
        }
    }
}
