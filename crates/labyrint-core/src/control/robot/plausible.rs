//! Frames that passed the sensor link's CRC but cannot be true.
//!
//! The link's CRC-8 finds every error burst of up to 8 bits, and so every frame with one byte
//! changed; of frames with two or three bytes changed it lets one in 256 through. With the
//! `frames` fault at its severe level (2 % of frames corrupted) that is a frame every other
//! run, and one frame was enough: a wheel encoder that jumps by thousands of ticks puts the
//! robot past the centre it drives to, the mission's pose a cell ahead of the robot, and
//! the map it builds from there on wrong. So before the step a frame is checked against
//! what can be: every distance within its sensor's range, each wheel's travel since the last
//! frame within [`MAX_WHEEL_MM_S`] (or three times the robot's full speed, if that is
//! more), and the gyro's rate within its full scale ([`MAX_RATE_MRAD_S`]; not against the
//! last frame's: a knock takes the rate anywhere in the gyro's range within a frame, and a
//! knock against a spin from one end of it toward the other). A frame that
//! fails is dropped as if lost ([`Robot::frame_missed`]): the next frame's encoders count
//! from the last good one, its gyro rate stands for the ticks in between. Three in a row
//! that fail are taken all the same, the encoders counted afresh from the third (a robot
//! whose encoders truly jumped, a reset sensor board, must not stand blind for ever).

use super::Robot;
use crate::control::sensor::{SensorFrame, FRONT_MAX_MM, SIDE_MAX_MM, T_S_MS};

/// The fastest a wheel's rim can plausibly move, mm/s: five times the simulated robot's
/// full speed.
pub const MAX_WHEEL_MM_S: u32 = 3_000;

/// The most the gyro can read, mrad/s: its full scale, +-500 degrees/s (8,727 mrad/s; the
/// simulated robot's spin at full speed is 7,060), with margin.
pub const MAX_RATE_MRAD_S: u16 = 9_000;

/// Implausible frames in a row after which the next one is taken anyway.
const REJECT_AT_MOST: u8 = 3;

impl Robot {
    /// Whether `f` can be a true frame (see the module docs). `false`: the caller drops it
    /// as lost ([`Robot::frame_missed`]), as `control_step` does.
    pub fn plausible(&mut self, f: &SensorFrame) -> bool {
        let in_range = f.side_mm.iter().all(|&d| d <= SIDE_MAX_MM) && f.front_mm <= FRONT_MAX_MM;
        let wheel_mm_s = MAX_WHEEL_MM_S.max(3 * self.params.full_speed_mm_s);
        // A wheel's most travel in one tick, um (mm/s x ms), against the encoders' in um:
        // multiplied, not divided (the chip has no divider and the step is tight).
        let per_tick_um = (wheel_mm_s * T_S_MS) as i32;
        let um = self.params.geometry().um_per_tick as i32;
        let ok = in_range
            && self.track.encoders_plausible(f, per_tick_um, um)
            && f.gyro_mrad_s.unsigned_abs() <= MAX_RATE_MRAD_S;
        if ok {
            self.implausible_run = 0;
            return true;
        }
        self.implausible_frames = self.implausible_frames.saturating_add(1);
        self.implausible_run += 1;
        if self.implausible_run >= REJECT_AT_MOST {
            // Taken all the same: its encoders are the new count.
            self.implausible_run = 0;
            self.track.recount();
            return true;
        }
        false
    }

    /// Frames dropped as implausible since the robot was made.
    pub fn implausible_frames(&self) -> u16 {
        self.implausible_frames
    }
}

#[cfg(test)]
mod tests {
    use crate::control::robot::inputs_of;
    use crate::control::sensor::SensorFrame;
    use crate::{Inputs, Mission, Params, Robot, StopRule, Strategy};

    fn frame(enc: u16, gyro: i16) -> SensorFrame {
        inputs_of([100; 4], gyro, (enc, enc)).frame
    }

    fn step(r: &mut Robot, frame: SensorFrame) {
        r.step(&Inputs {
            frame,
            ..Inputs::default()
        });
    }

    #[test]
    fn jumps_are_dropped_and_the_count_goes_on_from_the_last_good_frame() {
        let mut r = Robot::new(
            Mission::new(Strategy::Best, StopRule::Proven),
            Params::default(),
        );
        let f = frame(1000, 0);
        assert!(r.plausible(&f));
        step(&mut r, f);
        // 20 ticks a frame (0.5 m/s) is a wheel's travel; 2,000 is not.
        assert!(r.plausible(&frame(1020, 0)));
        assert!(!r.plausible(&frame(3020, 0)), "an encoder jump let through");
        assert!(
            !r.plausible(&frame(1020, 20_000)),
            "a gyro beyond its full scale let through"
        );
        // A knock reads up to the full scale either way, from any rate.
        assert!(r.plausible(&frame(1020, 8_727)), "a knock dropped");
        assert!(r.plausible(&frame(1020, -8_727)), "a knock dropped");
        // A good frame ends the run of bad ones.
        assert!(r.plausible(&frame(1020, 0)));
        let mut far = frame(1020, 0);
        far.side_mm[2] = 12_133;
        assert!(!r.plausible(&far), "a distance out of range let through");
        assert_eq!(r.implausible_frames(), 3);
        // The third in a row is taken: the encoders count afresh from it.
        assert!(!r.plausible(&frame(5000, 0)));
        assert!(
            r.plausible(&frame(5000, 0)),
            "blind for ever on a true jump"
        );
        step(&mut r, frame(5000, 0));
        assert!(r.plausible(&frame(5020, 0)));
    }
}
