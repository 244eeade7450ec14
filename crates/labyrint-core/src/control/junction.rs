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
/// A sensor's edge the way its last one went, within this many samples of it, is that edge
/// again ([`JunctionDetector::update`]).
pub const SAME_EDGE_SAMPLES: u8 = 15;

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
    /// Each sensor's last edge: samples left of its window (0: none), and whether a wall
    /// began.
    recent: [u8; 4],
    began: [bool; 4],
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
    ///
    /// One sensor passes a wall edge, then the other way (a wall begins, ends, begins): its
    /// edges alternate, and two of one way come two whole cells (800 mm) or more apart. An
    /// edge of the way its sensor's last one went within [`SAME_EDGE_SAMPLES`] (300 ms: 180
    /// mm at the motors' top speed) is that edge's jump coming in stages, and is not
    /// reported: a beam with a width over a wall's end face, read by a unit that measures
    /// every 38 to 48 ms, through the checks' median, jumped 111, 256, 247, 297 mm on
    /// `tsea56-023`, and 115, 213, 251, 254, 249, 297 in `generated/lattice-001`; each later
    /// stage was a second, false edge.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub fn update(
        &mut self,
        side_mm: [u16; 4],
        threshold_mm_s: u32,
    ) -> (Option<Edge>, Option<Edge>) {
        // Held within 16 m (no sensor reads farther), the pairs' differences fit in an i16.
        let side_mm = side_mm.map(|x| x.min(READING_MAX_MM));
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
        self.recent = self.recent.map(|n| n.saturating_sub(1));
        let ramps = self.off_level;
        let side = |left: bool, a: usize, b: usize, front_index: usize, held: &mut u8| {
            let (d, p) = pair_jump(&side_mm, &prev, &before, a, b);
            let rate = d as u32 * (1000 / T_S_MS);
            let fired = if *held > 0 {
                *held -= 1;
                false
            } else if rate > threshold_mm_s {
                *held = 1;
                true
            } else {
                false
            };
            (
                rate,
                fired.then(|| edge(&side_mm, p, &ramps, left, (a, b), front_index)),
            )
        };
        let (left_rate, left) = side(true, 0, 1, 0, &mut self.hold.0);
        // Right side: x_h1 is the rear sensor, x_h2 the front one (see `sensor`).
        let (right_rate, right) = side(false, 2, 3, 3, &mut self.hold.1);
        self.rates = (left_rate, right_rate);
        (self.fresh(left, (0, 1)), self.fresh(right, (3, 2)))
    }

    /// `e`, an edge of the pair `(front, rear)`, unless it is its sensor's last edge again
    /// (see [`JunctionDetector::update`]); noted as that sensor's last.
    fn fresh(&mut self, e: Option<Edge>, (front, rear): (usize, usize)) -> Option<Edge> {
        let e = e?;
        let i = if e.front { front } else { rear };
        let again = self.recent[i] > 0 && self.began[i] == e.wall_begins;
        (self.recent[i], self.began[i]) = (SAME_EDGE_SAMPLES, e.wall_begins);
        (!again).then_some(e)
    }
}

/// Readings are held to this, mm.
const READING_MAX_MM: u16 = 16_000;

/// Of the last sample and the last two, the one that moved pair `(a, b)`'s difference more:
/// by how much (mm) and that sample's readings.
fn pair_jump<'a>(
    s: &[u16; 4],
    one: &'a [u16; 4],
    two: &'a [u16; 4],
    a: usize,
    b: usize,
) -> (u16, &'a [u16; 4]) {
    let diff = |x: &[u16; 4]| x[a] as i16 - x[b] as i16;
    let dx = diff(s);
    let (d1, d2) = (
        (dx - diff(one)).unsigned_abs(),
        (dx - diff(two)).unsigned_abs(),
    );
    if d2 > d1 {
        (d2, two)
    } else {
        (d1, one)
    }
}

/// The edge on pair `(a, b)` against the readings `p` it jumped from: which sensor of the
/// pair moved more, and which way.
fn edge(
    s: &[u16; 4],
    p: &[u16; 4],
    ramps: &[u8; 4],
    left: bool,
    (a, b): (usize, usize),
    front: usize,
) -> Edge {
    let (da, db) = (s[a] as i16 - p[a] as i16, s[b] as i16 - p[b] as i16);
    let (jump, idx) = if da.unsigned_abs() >= db.unsigned_abs() {
        (da, a)
    } else {
        (db, b)
    };
    Edge {
        left,
        front: idx == front,
        wall_begins: jump < 0,
        ramp: ramps[idx].saturating_sub(1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Readings of any value (a corrupted frame) do not overflow the i16 differences: they
    /// are held within 16 m, where a jump is still an edge.
    #[test]
    fn readings_out_of_any_range_do_not_overflow() {
        let mut j = JunctionDetector::default();
        let t = DEFAULT_THRESHOLD_MM_S;
        j.update([0, u16::MAX, 0, u16::MAX], t);
        let (l, r) = j.update([u16::MAX, 0, u16::MAX, 0], t);
        assert!(l.is_some() && r.is_some());
        assert_eq!(j.rates.0, 2 * READING_MAX_MM as u32 * 50);
    }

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

    /// An edge whose jump comes in stages (the front-left reading 100, 250, 250, 310 mm) is
    /// one edge; the pair's rear sensor passing it 11 samples later (120 mm at 540 mm/s) is
    /// another, and so is the front sensor's next edge the other way.
    #[test]
    fn an_edge_in_stages_is_one_edge_and_the_rear_sensor_s_is_another() {
        let mut j = JunctionDetector::default();
        let t = DEFAULT_THRESHOLD_MM_S;
        for _ in 0..3 {
            assert_eq!(j.update([100; 4], t), (None, None));
        }
        let (l, _) = j.update([250, 100, 100, 100], t);
        let e = l.expect("the wall's end");
        assert!(e.front && !e.wall_begins);
        for _ in 0..2 {
            assert_eq!(j.update([250, 100, 100, 100], t), (None, None));
        }
        assert_eq!(
            j.update([310, 100, 100, 100], t),
            (None, None),
            "the jump's second stage taken for an edge"
        );
        for _ in 0..7 {
            assert_eq!(j.update([310, 100, 100, 100], t), (None, None));
        }
        let (l, _) = j.update([310, 300, 100, 100], t);
        assert!(l.is_some_and(|e| !e.front && !e.wall_begins), "{l:?}");
        j.update([310, 300, 100, 100], t);
        j.update([310, 300, 100, 100], t);
        let (l, _) = j.update([100, 300, 100, 100], t);
        assert!(l.is_some_and(|e| e.front && e.wall_begins), "{l:?}");
    }
}
