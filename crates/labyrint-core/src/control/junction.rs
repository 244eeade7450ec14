//! Junction detection (SPEC 4.3): a jump in the angle measurement against a wall.
//!
//! ```text
//! dx_v = x_v1 - x_v2,  dx_h = x_h1 - x_h2
//! Dx_v = |dx_v - dx_v,prev| / T_s,  Dx_h = |dx_h - dx_h,prev| / T_s      (eqs. 2, 3)
//! ```
//!
//! When `Dx_v` or `Dx_h` passes the threshold, one sensor of that side has just passed a wall
//! edge: the robot leaves `drive_and_map` / `drive_forward` for `step_forward` and back. This
//! holds while `v < d / T_s` (eq. 4): here `d = 120 mm`, `T_s = 20 ms`, so `d / T_s = 6 m/s`,
//! twenty times the cruise speed of 0.3 m/s.
//!
//! The detector also says which sensor jumped, so the robot knows where the edge is: wall
//! edges stand on cell boundaries, which corrects its position along the corridor.

use crate::control::sensor::T_S_MS;

/// Default threshold on `Dx_v`, `Dx_h`, mm/s (a jump of 50 mm in one sample).
pub const DEFAULT_THRESHOLD_MM_S: u32 = 2500;

/// A reading this far from a sensor's steady level has left it, mm (the noise at a wall is
/// some 2 mm).
pub const LEVEL_BAND_MM: u16 = 8;
/// A reading away from its level this many samples is the new level (a ramp is shorter).
const RAMP_MAX: u8 = 8;

/// A wall edge passed by one sensor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Edge {
    /// Left side (else right).
    pub left: bool,
    /// The front sensor of the pair jumped (else the rear one).
    pub front: bool,
    /// The wall began (the reading fell) rather than ended.
    pub wall_begins: bool,
    /// Samples before this one in which the jumping sensor's reading had already left its
    /// steady level: a wall's end face or a dark panel seen through the beam makes the
    /// reading ramp for a few samples before it jumps, and the edge is where the ramp began.
    pub ramp: u8,
}

/// The junction detector's memory: the last two samples' readings.
///
/// Beyond the seed: the Sharp units measure every 38 ms and hold their output, and a beam
/// with a width sees a wall edge over several millimetres, so a jump may come split over two
/// samples. `Dx` is taken over the last sample and over the last two, whichever is larger
/// (the jump within `2 T_s`, counted per `T_s`); an edge found on a side is not found again
/// there in the next sample. Each sensor's steady level is followed too, so that an edge
/// says how long its reading had ramped before it jumped ([`Edge::ramp`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct JunctionDetector {
    prev: Option<[u16; 4]>,
    prev2: Option<[u16; 4]>,
    /// Samples each side (left, right) is still held off after an edge.
    hold: (u8, u8),
    /// Each sensor's steady level, mm (0: none yet), and the samples since its reading left
    /// it by more than [`LEVEL_BAND_MM`].
    level: [u16; 4],
    off_level: [u8; 4],
    /// `Dx_v`, `Dx_h` of the last sample, mm/s.
    pub rates: (u32, u32),
}

impl JunctionDetector {
    /// Whether side sensor `i`'s reading is at its steady level (not in the middle of a
    /// ramp or a jump).
    pub fn settled(&self, i: usize) -> bool {
        self.off_level[i] == 0
    }

    /// Forgets the last sample (after a turn the differences jump without a junction).
    pub fn reset(&mut self) {
        *self = JunctionDetector::default();
    }

    /// Forgets the last sample and reports no edge for the next `samples` (out of a turn in
    /// motion: the IR units still hold readings taken while the robot turned).
    pub fn reset_holding(&mut self, samples: u8) {
        *self = JunctionDetector {
            hold: (samples, samples),
            ..JunctionDetector::default()
        };
    }

    /// Takes one sample `[x_v1, x_v2, x_h1, x_h2]`; returns the edges passed on each side
    /// (left, right) when `Dx_v` or `Dx_h` exceeds `threshold_mm_s`.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub fn update(
        &mut self,
        side_mm: [u16; 4],
        threshold_mm_s: u32,
    ) -> (Option<Edge>, Option<Edge>) {
        let Some(prev) = self.prev.replace(side_mm) else {
            return (None, None);
        };
        let before = self.prev2.replace(prev).unwrap_or(prev);
        for (i, &x) in side_mm.iter().enumerate() {
            if self.level[i] == 0 || self.off_level[i] >= RAMP_MAX {
                (self.level[i], self.off_level[i]) = (x, 0);
            } else if x.abs_diff(self.level[i]) <= LEVEL_BAND_MM {
                self.level[i] = ((3 * self.level[i] as u32 + x as u32) / 4) as u16;
                self.off_level[i] = 0;
            } else {
                self.off_level[i] += 1;
            }
        }
        let s = side_mm.map(|x| x as i32);
        // Of the last sample and the last two, the one that moved the pair's difference more.
        let pair = |a: usize, b: usize| {
            let dx = s[a] - s[b];
            let one = prev.map(|x| x as i32);
            let two = before.map(|x| x as i32);
            let (d1, d2) = (
                (dx - (one[a] - one[b])).abs(),
                (dx - (two[a] - two[b])).abs(),
            );
            if d2 > d1 {
                (d2, two)
            } else {
                (d1, one)
            }
        };
        // mm per sample to mm/s: a multiplication (`T_S_MS` divides 1000).
        let rate = |d: i32| d.unsigned_abs() * (1000 / T_S_MS);
        let (left_d, left_p) = pair(0, 1);
        let (right_d, right_p) = pair(2, 3);
        self.rates = (rate(left_d), rate(right_d));
        // Which sensor of the pair moved more, and which way.
        let ramps = self.off_level;
        let edge = |p: [i32; 4], left: bool, a: usize, b: usize, front_index: usize| {
            let (da, db) = (s[a] - p[a], s[b] - p[b]);
            let (jump, idx) = if da.abs() >= db.abs() {
                (da, a)
            } else {
                (db, b)
            };
            Edge {
                left,
                front: idx == front_index,
                wall_begins: jump < 0,
                ramp: ramps[idx].saturating_sub(1),
            }
        };
        let fire = |rate: u32, hold: &mut u8| {
            if *hold > 0 {
                *hold -= 1;
                false
            } else if rate > threshold_mm_s {
                *hold = 1;
                true
            } else {
                false
            }
        };
        let left = fire(self.rates.0, &mut self.hold.0).then(|| edge(left_p, true, 0, 1, 0));
        // Right side: x_h1 is the rear sensor, x_h2 the front one (see `sensor`).
        let right = fire(self.rates.1, &mut self.hold.1).then(|| edge(right_p, false, 2, 3, 3));
        (left, right)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_jump_split_over_two_samples_is_one_edge() {
        let mut j = JunctionDetector::default();
        let t = DEFAULT_THRESHOLD_MM_S;
        j.update([100; 4], t);
        j.update([100; 4], t);
        // 40 mm and 40 mm: neither sample alone passes 50 mm, the two together do.
        assert_eq!(j.update([140, 100, 100, 100], t), (None, None));
        let (l, _) = j.update([180, 100, 100, 100], t);
        assert!(l.is_some_and(|e| e.front && !e.wall_begins && e.ramp == 1));
        assert_eq!(j.update([185, 100, 100, 100], t), (None, None), "held off");
    }

    #[test]
    fn an_opening_on_the_left_is_two_edges() {
        let mut j = JunctionDetector::default();
        let t = DEFAULT_THRESHOLD_MM_S;
        assert_eq!(j.update([100, 100, 100, 100], t), (None, None));
        assert_eq!(j.update([101, 100, 99, 100], t), (None, None), "noise");
        // The front-left sensor passes the wall's end.
        let (l, r) = j.update([300, 100, 100, 100], t);
        assert_eq!(r, None);
        assert_eq!(
            l,
            Some(Edge {
                left: true,
                front: true,
                wall_begins: false,
                ramp: 0
            })
        );
        // Over the last two samples the difference moved by 200 mm.
        assert_eq!(j.rates.0, 200 * 50);
        // The same edge is not found again in the next sample.
        assert_eq!(j.update([300, 100, 100, 100], t), (None, None));
        assert_eq!(j.update([300, 100, 100, 100], t), (None, None));
        // Then the rear one.
        let (l, _) = j.update([300, 300, 100, 100], t);
        assert_eq!(
            l,
            Some(Edge {
                left: true,
                front: false,
                wall_begins: false,
                ramp: 0
            })
        );
        // The wall comes back at the front-right... on the right side nothing changed.
        let (_, r) = j.update([300, 300, 100, 300], t);
        assert_eq!(
            r,
            Some(Edge {
                left: false,
                front: true,
                wall_begins: false,
                ramp: 0
            })
        );
    }
}
