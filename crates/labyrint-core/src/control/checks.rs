//! Sensor values checked before use: the robot does not believe a single reading.
//!
//! - **Outliers** (a glitch, a random ADC value): a reading passes at once when it is near
//!   the one passed last (within [`STEP_MM`] plus a 32nd of the distance: noise and the
//!   robot's own motion), and a bigger change only when the next sample confirms it (within
//!   [`CONFIRM_MM`] plus a 32nd); otherwise the last reading passed stands. A real wall edge
//!   is a step that the Sharp unit holds for its whole measurement period (38 ms, two
//!   samples), so it passes one sample (6 mm at 0.3 m/s) late, as through a median of three;
//!   the position correction at a wall edge allows for that sample. Two glitches within
//!   three samples, which a median of three passes (some three times a run at 0.5 % of
//!   samples, four sensors), pass here only if they agree. A median of three also delayed
//!   every small change by a sample: without it the corridor centring is twice as good
//!   (docs/physics.md).
//! - **A dead side sensor** (reads nothing in range): over 250 mm of forward travel it reads
//!   no wall while the other sensor of its pair reads one. Wall edges give such a
//!   disagreement only over the 120 mm between the pair's sensors, so this is a fault. It
//!   counts as alive again after three readings of a wall.
//! - **A stuck side sensor** (frozen at a value): the same reading, a wall, for 15 samples
//!   over 90 mm of travel while another side sensor's changed. A live sensor's noise alone changes
//!   its reading every few samples. It counts as alive again as soon as its reading changes.
//! - **Fallback**: a faulty sensor's reading is replaced by its partner's (its pair then
//!   measures the distance but no angle, and finds no wall edges); with both sensors of a side
//!   faulty the side is *blind*: it reads as no wall for the PD law, and the map learns
//!   nothing of that side ([`blind`]).
//! - **A front sensor that stops seeing** (off for a moment): a wall ahead does not go away
//!   while the robot drives straight at it. A wall read within [`FRONT_KEEP_MM`], its
//!   readings bearing out the travel for three samples, is remembered (less the travel
//!   since); a reading [`FRONT_VANISH_MM`] beyond it is not believed, and the remembered wall
//!   stands in for it over up to [`FRONT_HOLD_UM`] of travel (a second in bursts at 0.3 m/s).
//!   A turn (the gyro's yaw since the wall was first read past [`TURNED_MRAD`], or its
//!   rate past [`SPINNING_MRAD_S`]) forgets the wall: the sensor then faces another. (A
//!   wall learnt from the readings of a spin held a wall that was not there.)
//! - **The goal**: the floor sensor must see black over 75 mm of forward travel before the
//!   goal is believed (the goal is a whole 400 mm cell; a dark mark of 5 cm, 51 mm crossed at
//!   10 degrees, is not). The robot reads a cell 70 mm before its centre, 130 mm into it, so
//!   the 55 mm left over is what its position along the corridor may be off by (100 mm left
//!   30 mm, and a robot 40 mm ahead of itself drove over the goal unseen).

use crate::control::pd::WALL_MM;
use crate::control::sensor::{SensorFrame, SIDE_MAX_MM, T_S_MS};

/// A reading within this (plus a 32nd of the distance) of the one passed last passes, mm.
pub const STEP_MM: u16 = 8;
/// A bigger change passes when the next sample is within this (plus a 32nd) of it, mm.
pub const CONFIRM_MM: u16 = 6;

/// Forward travel over which a side sensor may read no wall while its partner reads one, um.
const OFF_AFTER_UM: i32 = 250_000;
/// Samples of the same reading that make a sensor stuck.
const STUCK_SAMPLES: u8 = 25;
/// Travel over which those samples must spread, um.
const STUCK_TRAVEL_UM: i32 = 150_000;
/// Forward travel over black before the goal is believed, um.
pub const GOAL_CONFIRM_UM: i32 = 75_000;
/// A partner reads "a wall" for the dead-sensor test below this, mm (margin under
/// [`WALL_MM`]).
const NEAR_MM: u16 = WALL_MM - 40;

/// A wall read ahead within this is remembered, mm.
pub const FRONT_KEEP_MM: u16 = 600;
/// A front reading this far beyond the remembered wall is a sensor that stopped seeing, mm.
pub const FRONT_VANISH_MM: i32 = 150;
/// The remembered wall stands in for the front reading over at most this travel, um.
pub const FRONT_HOLD_UM: i32 = 400_000;
/// Samples the front readings must bear out the travel before the wall is remembered.
const FRONT_STEADY: u8 = 3;
/// ... within this plus a 16th of the distance, mm.
const FRONT_NOISE_MM: i32 = 30;
/// Turning faster than this, the robot spins (the PD law's steering sways it at up to some
/// 350, and 600 where one sensor of a pair is left: 600 forgot a wall a front sensor's burst
/// then hid, and the robot drove into it), and its front sensor sweeps the walls: no wall is
/// remembered, mrad/s. A spin on the spot passes it within its first 0.1 s.
pub const SPINNING_MRAD_S: u16 = 1_000;
/// Turned by this since the wall was first read, the robot faces another, mrad.
pub const TURNED_MRAD: i32 = 250;

/// The pair partner of each side sensor (`[x_v1, x_v2, x_h1, x_h2]`).
const PARTNER: [usize; 4] = [1, 0, 3, 2];

/// The frame after the checks, and what they found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Checked {
    /// The frame to use: IR readings checked for outliers, faulty ones replaced, the goal only
    /// once confirmed.
    pub frame: SensorFrame,
    /// The side sensors found faulty (`[x_v1, x_v2, x_h1, x_h2]`).
    pub faulty: [bool; 4],
}

/// Sides with both sensors faulty, (left, right): the map learns nothing of them.
pub fn blind(faulty: &[bool; 4]) -> (bool, bool) {
    (faulty[0] && faulty[1], faulty[2] && faulty[3])
}

/// The sides (left, right) a checked frame cannot tell, read where both sensors of each pair
/// face the same cell's side (on a centre, or where the next cell is read on the move): the
/// two working sensors of a pair disagree (one reads a wall, one none: one of them is out
/// for a moment, not yet found dead), or one reads between [`WALL_MM`] and its range's end.
/// A wall reads some 100 mm from a centred robot and nothing reads 300 (the next wall is
/// 500 mm off); a reading in between is a robot 100 mm or more off its line (knocked) or
/// turned, and whether the side is open it cannot say.
pub fn unsure_sides(faulty: &[bool; 4], f: &SensorFrame) -> (bool, bool) {
    let unsure = |a: usize, b: usize| {
        let works = |k: usize| !faulty[k];
        let wall = |k: usize| f.side_mm[k] < WALL_MM;
        let between = |k: usize| works(k) && !wall(k) && f.side_mm[k] < SIDE_MAX_MM;
        (works(a) && works(b) && wall(a) != wall(b)) || between(a) || between(b)
    };
    (unsure(0, 1), unsure(2, 3))
}

/// Whether side sensors `a` and `b` (a pair) both work and both read a wall in `f`: the pair
/// then measures the robot's angle and offset to that wall.
pub fn pair_sees_wall(faulty: &[bool; 4], f: &SensorFrame, a: usize, b: usize) -> bool {
    !faulty[a] && !faulty[b] && f.side_mm[a] < WALL_MM && f.side_mm[b] < WALL_MM
}

/// The checks' memory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SensorChecks {
    /// Per IR reading (side sensors, then the front one): the last raw sample and the
    /// reading passed on.
    hist: [(u16, u16); 5],
    /// Samples seen, up to 3.
    seen: u8,
    /// Forward travel with this sensor reading no wall and its partner one, um.
    off_um: [i32; 4],
    /// Readings of a wall since the sensor was found dead.
    revive: [u8; 4],
    dead: [bool; 4],
    /// Identical filtered readings in a row, the travel they span, and whether another side
    /// sensor's reading changed meanwhile.
    same: [u8; 4],
    same_um: [i32; 4],
    others_moved: [bool; 4],
    last: [u16; 4],
    stuck: [bool; 4],
    /// Forward travel over black, um.
    black_um: i32,
    /// The wall ahead remembered, um (0: none), samples it has been borne out, and the
    /// travel over which it has stood in for the reading, um.
    front_wall_um: i32,
    front_steady: u8,
    front_held_um: i32,
    /// The gyro's readings summed since the wall was first read, mrad/s (a tick each).
    front_turned: i32,
}

/// The reading to pass on for raw sample `r`, after raw sample `last_raw` and the reading
/// `passed` (see the module docs).
fn outlier_checked(r: u16, last_raw: u16, passed: u16) -> u16 {
    // (The confirmation's slack is at most a side reading's, 9 mm: two random values near
    // the front sensor's near end, confirmed with the 25 mm of a far front reading passed
    // before, got through as a wall 60 mm ahead.)
    let slack = passed.max(r) / 32;
    let confirm_slack = passed.max(r).min(SIDE_MAX_MM) / 32;
    if r.abs_diff(passed) <= STEP_MM + slack || r.abs_diff(last_raw) <= CONFIRM_MM + confirm_slack {
        r
    } else {
        passed
    }
}

impl SensorChecks {
    /// Checks one frame; `ds_um` is the forward travel since the last one (encoders).
    pub fn check(&mut self, raw: &SensorFrame, ds_um: i32) -> Checked {
        let readings = [
            raw.side_mm[0],
            raw.side_mm[1],
            raw.side_mm[2],
            raw.side_mm[3],
            raw.front_mm,
        ];
        let mut passed = [0u16; 5];
        for (i, &r) in readings.iter().enumerate() {
            let h = &mut self.hist[i];
            if self.seen == 0 {
                *h = (r, r);
            }
            let out = outlier_checked(r, h.0, h.1);
            *h = (r, out);
            passed[i] = out;
        }
        self.seen = self.seen.saturating_add(1).min(3);
        let fwd = ds_um.max(0);
        let side = [passed[0], passed[1], passed[2], passed[3]];
        let changed: [bool; 4] = core::array::from_fn(|i| side[i] != self.last[i]);
        for i in 0..4 {
            let p = PARTNER[i];
            // Dead: no wall here, a wall at the partner, over a long way.
            if side[i] >= WALL_MM && side[p] < NEAR_MM {
                self.off_um[i] = self.off_um[i].saturating_add(fwd);
            } else if side[i] < WALL_MM {
                self.off_um[i] = 0;
            }
            if self.off_um[i] >= OFF_AFTER_UM {
                self.dead[i] = true;
                self.revive[i] = 0;
            }
            if self.dead[i] && side[i] < WALL_MM {
                self.revive[i] += 1;
                if self.revive[i] >= 3 {
                    self.dead[i] = false;
                    self.off_um[i] = 0;
                }
            } else if self.dead[i] {
                self.revive[i] = 0;
            }
            // Stuck: the same reading of a wall for a long time and way, while another
            // sensor's reading changed (without noise at all nothing would).
            if changed[i] || side[i] >= WALL_MM {
                self.same[i] = 0;
                self.same_um[i] = 0;
                self.others_moved[i] = false;
                self.stuck[i] = false;
            } else {
                self.same[i] = self.same[i].saturating_add(1);
                self.same_um[i] = self.same_um[i].saturating_add(fwd);
                self.others_moved[i] |= (0..4).any(|j| j != i && changed[j]);
                if self.same[i] >= STUCK_SAMPLES
                    && self.same_um[i] >= STUCK_TRAVEL_UM
                    && self.others_moved[i]
                {
                    self.stuck[i] = true;
                }
            }
        }
        self.last = side;
        let faulty: [bool; 4] = core::array::from_fn(|i| self.dead[i] || self.stuck[i]);
        let mut out = side;
        for i in 0..4 {
            if faulty[i] {
                out[i] = if faulty[PARTNER[i]] {
                    SIDE_MAX_MM
                } else {
                    side[PARTNER[i]]
                };
            }
        }
        // The goal: black over a long enough way.
        if raw.on_goal {
            self.black_um = self.black_um.saturating_add(fwd);
        } else {
            self.black_um = 0;
        }
        let front = self.front_checked(passed[4], raw.gyro_mrad_s, ds_um);
        let frame = SensorFrame {
            side_mm: out,
            front_mm: front,
            on_goal: self.black_um >= GOAL_CONFIRM_UM,
            ..*raw
        };
        Checked { frame, faulty }
    }
}

impl SensorChecks {
    /// The front reading to pass on for `front` (after the outlier check), with the gyro's
    /// reading and the travel since the last frame (see the module docs).
    #[inline(never)] // out of line on the chip: see `control::robot`
    fn front_checked(&mut self, front: u16, gyro_mrad_s: i16, ds_um: i32) -> u16 {
        // The heading since the wall was read (the PD law's steering sways it by tens of
        // mrad; a turn is a quarter of 6283), summed in mrad/s a tick (no division on the
        // chip: a turn of `TURNED_MRAD` is that times 1000 / T_S).
        self.front_turned = self.front_turned.saturating_add(gyro_mrad_s as i32);
        if self.front_turned.unsigned_abs() > (TURNED_MRAD * 1000 / T_S_MS as i32) as u32
            || gyro_mrad_s.unsigned_abs() > SPINNING_MRAD_S
        {
            self.front_wall_um = 0;
            self.front_steady = 0;
            self.front_held_um = 0;
        }
        let known = self.front_wall_um > 0;
        if !known && front >= FRONT_KEEP_MM {
            // Nothing remembered and no wall near: the common case, and quick.
            return front;
        }
        if known {
            self.front_wall_um = self.front_wall_um.saturating_sub(ds_um).max(1);
        }
        // (In um throughout: a product, not a division, a tick.)
        let predicted_um = self.front_wall_um;
        let r_um = front as i32 * 1000;
        if known
            && self.front_steady >= FRONT_STEADY
            && r_um > predicted_um + FRONT_VANISH_MM * 1000
            && self.front_held_um < FRONT_HOLD_UM
        {
            self.front_held_um = self
                .front_held_um
                .saturating_add(ds_um.unsigned_abs() as i32);
            return (predicted_um / 1000) as u16;
        }
        self.front_held_um = 0;
        if front < FRONT_KEEP_MM {
            // (Within the unit's noise at the distance: a Sharp reading of 350 mm moves by
            // 20 mm from one measurement to the next.)
            let slack_um = (FRONT_NOISE_MM + (front >> 4) as i32) * 1000;
            let borne_out = known && (r_um - predicted_um).unsigned_abs() <= slack_um as u32;
            self.front_steady = if borne_out {
                self.front_steady.saturating_add(1)
            } else {
                0
            };
            self.front_wall_um = r_um;
            if !borne_out {
                self.front_turned = 0;
            }
        } else {
            self.front_wall_um = 0;
            self.front_steady = 0;
        }
        front
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reading that changes from sample to sample, also after the outlier check.
    fn wiggle(n: u16) -> u16 {
        100 + n * 7 % 5
    }

    fn frame(side: [u16; 4], front: u16) -> SensorFrame {
        SensorFrame {
            side_mm: side,
            front_mm: front,
            ..SensorFrame::default()
        }
    }

    #[test]
    fn a_single_wild_sample_never_gets_through() {
        let mut c = SensorChecks::default();
        for _ in 0..3 {
            c.check(&frame([100, 101, 99, 100], 600), 6000);
        }
        let got = c.check(&frame([17, 101, 300, 100], 45), 6000);
        assert_eq!(got.frame.side_mm, [100, 101, 99, 100]);
        assert_eq!(got.frame.front_mm, 600);
        // A step (a wall edge) gets through one sample late.
        c.check(&frame([100, 101, 99, 100], 600), 6000);
        let a = c.check(&frame([300, 101, 99, 100], 600), 6000);
        assert_eq!(a.frame.side_mm[0], 100);
        let b = c.check(&frame([300, 101, 99, 100], 600), 6000);
        assert_eq!(b.frame.side_mm[0], 300);
    }

    #[test]
    fn two_glitches_in_three_samples_do_not_get_through_and_small_changes_are_not_delayed() {
        let mut c = SensorChecks::default();
        for _ in 0..3 {
            c.check(&frame([300, 300, 100, 100], 600), 6000);
        }
        // x_h2 beside no wall... x_v1 reads no wall; two random values a sample apart (a
        // median of three passes the first of them).
        for v in [45, 300, 24, 300, 300] {
            let got = c.check(&frame([v, 300, 100, 100], 600), 6000);
            assert_eq!(got.frame.side_mm[0], 300, "{v}");
        }
        // The robot drifting toward a wall: each small change passes at once.
        for (k, v) in [102u16, 104, 106, 108].into_iter().enumerate() {
            let got = c.check(&frame([300, 300, v, 100], 600), 6000);
            assert_eq!(got.frame.side_mm[2], v, "sample {k}");
        }
    }

    #[test]
    fn a_dead_sensor_is_found_and_replaced_by_its_partner() {
        let mut c = SensorChecks::default();
        // x_v1 dead: reads 300 beside a wall; 6 mm a sample.
        let mut n = 0u16;
        let got = loop {
            n += 1;
            let g = c.check(&frame([300, wiggle(n), 100, 100], 600), 6000);
            if g.faulty[0] || n > 100 {
                break g;
            }
        };
        assert!(got.faulty[0], "found dead");
        assert!((40..=45).contains(&n), "after 250 mm: {n} samples");
        assert_eq!(got.frame.side_mm[0], got.frame.side_mm[1]);
        assert!(!blind(&got.faulty).0);
        // At a wall edge the pair disagrees over 120 mm only: no fault.
        let mut c = SensorChecks::default();
        for k in 0..60 {
            let v1 = if (10..30).contains(&k) { 300 } else { 100 };
            assert!(!c.check(&frame([v1, 100, 100, 100], 600), 6000).faulty[0]);
        }
        // Alive again after three readings of a wall.
        let mut c = SensorChecks::default();
        for _ in 0..50 {
            c.check(&frame([300, 100, 100, 100], 600), 6000);
        }
        assert!(c.check(&frame([300, 100, 100, 100], 600), 6000).faulty[0]);
        let mut last = Checked::default();
        for _ in 0..5 {
            last = c.check(&frame([100, 100, 100, 100], 600), 6000);
        }
        assert!(!last.faulty[0]);
    }

    #[test]
    fn a_stuck_sensor_is_found_but_a_steady_corridor_is_not_a_fault() {
        let mut c = SensorChecks::default();
        let mut found = None;
        for n in 0..60u16 {
            let g = c.check(&frame([120, wiggle(n), 100, 100], 600), 8000);
            if g.faulty[0] {
                found = Some(n);
                break;
            }
        }
        assert!(found.is_some_and(|n| n >= 25), "{found:?}");
        // Both sensors steady (no noise): no evidence, no fault.
        let mut c = SensorChecks::default();
        for _ in 0..100 {
            assert!(!c
                .check(&frame([100; 4], 600), 8000)
                .faulty
                .iter()
                .any(|&f| f));
        }
        // Standing still: no fault either.
        let mut c = SensorChecks::default();
        for n in 0..100u16 {
            assert!(!c.check(&frame([120, wiggle(n), 100, 100], 600), 0).faulty[0]);
        }
    }

    #[test]
    fn both_sensors_of_a_side_faulty_make_it_blind() {
        // An opening on the left (both read no wall) is no fault.
        let mut c = SensorChecks::default();
        for n in 0..80u16 {
            let g = c.check(&frame([300, 300, wiggle(n), 100], 600), 6000);
            assert!(!g.faulty[0] && !g.faulty[1]);
        }
        // x_v1 dead beside a wall that x_v2 sees; then x_v2 freezes.
        let mut c = SensorChecks::default();
        let mut g = Checked::default();
        for n in 0..120u16 {
            let v2 = if n < 50 { wiggle(n) } else { 101 };
            g = c.check(&frame([300, v2, wiggle(n), wiggle(n + 1)], 600), 6000);
        }
        assert!(g.faulty[0] && g.faulty[1], "{:?}", g.faulty);
        assert_eq!(blind(&g.faulty), (true, false));
        assert_eq!(g.frame.side_mm[..2], [SIDE_MAX_MM; 2]);
    }

    #[test]
    fn the_goal_needs_75_mm_of_black() {
        let mut c = SensorChecks::default();
        let black = SensorFrame {
            on_goal: true,
            ..frame([100; 4], 600)
        };
        // A 50 mm mark at 6 mm a sample: 8 samples of black.
        for _ in 0..8 {
            assert!(!c.check(&black, 6000).frame.on_goal);
        }
        c.check(&frame([100; 4], 600), 6000);
        let mut n = 0;
        while !c.check(&black, 6000).frame.on_goal {
            n += 1;
        }
        assert_eq!(n, 12, "confirmed after 75 mm");
        // Standing on it keeps it.
        assert!(c.check(&black, 0).frame.on_goal);
    }

    #[test]
    fn a_wall_ahead_stands_in_for_a_front_sensor_gone_blind_until_a_spin() {
        let mut c = SensorChecks::default();
        let at = |front: u16, gyro: i16| SensorFrame {
            side_mm: [100; 4],
            front_mm: front,
            gyro_mrad_s: gyro,
            ..SensorFrame::default()
        };
        // Driving at a wall 500 mm ahead, 6 mm a sample.
        let mut d = 500u16;
        for _ in 0..10 {
            c.check(&at(d, 0), 6000);
            d -= 6;
        }
        // The sensor reads nothing in range for a second: the wall is where it was, less the
        // travel (one sample late, as any step).
        c.check(&at(800, 0), 6000);
        for k in 1..=40u16 {
            let got = c.check(&at(800, 0), 6000).frame.front_mm;
            let want = d - 6 * (k + 1);
            assert!(got.abs_diff(want) <= 12, "sample {k}: {got}, not {want}");
        }
        // Not beyond the hold's travel: the reading is believed again.
        for _ in 0..40 {
            c.check(&at(800, 0), 6000);
        }
        assert_eq!(c.check(&at(800, 0), 6000).frame.front_mm, 800);
        // A spin forgets the wall: the sensor then faces another.
        let mut c = SensorChecks::default();
        for k in 0..10u16 {
            c.check(&at(400 - 6 * k, 0), 6000);
        }
        c.check(&at(340, 1500), 0);
        c.check(&at(800, 1500), 0);
        assert_eq!(c.check(&at(800, 1500), 0).frame.front_mm, 800);
    }

    #[test]
    fn two_random_values_near_the_front_sensors_near_end_do_not_pass_as_a_wall() {
        let mut c = SensorChecks::default();
        for _ in 0..3 {
            c.check(&frame([100; 4], 800), 6000);
        }
        // (They once passed with the slack of the far reading before them: 800 / 32.)
        assert_eq!(c.check(&frame([100; 4], 52), 6000).frame.front_mm, 800);
        assert_eq!(c.check(&frame([100; 4], 83), 6000).frame.front_mm, 800);
        assert_eq!(c.check(&frame([100; 4], 800), 6000).frame.front_mm, 800);
    }
}
