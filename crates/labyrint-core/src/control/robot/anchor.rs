//! Re-anchoring the heading on the walls after a knock: the gyro sees the body pushed round
//! only up to its full scale (500 degrees/s: a knock of 20 degrees between two samples reads
//! as 10), so after a hard knock the heading the gyro holds (`yaw_goal`) is no longer the
//! corridor's, and the walls' angle disagrees with it by what the gyro missed. Every sample the
//! PD law leaves such a pair out (`PAIR_TOLERANCE_MM`: a wall edge half in one beam gives
//! that too, for the few samples it passes). A disagreement that stays is no edge: when the
//! walls read steady and keep telling one angle for [`BOTH_SIDES_MM`] of travel (both sides
//! agreeing) or [`ONE_SIDE_MM`] (one side: longer than the 120 mm between a pair's sensors,
//! so a dark panel under one of them has passed), the corridor's heading is taken from them.
//! The centring then trusts the walls again and takes out the lateral offset the knock left.
//! One side's word comes sooner where the robot rolls as its angle says ([`DRIFT_MM`]): at
//! an angle to its wall the robot comes nearer it or goes away by the angle's sine, and the
//! mean of the pair's readings shows that, where a dark panel under one sensor or an edge
//! gives the angle without the roll.
//!
//! A knock is also seen directly: the gyro's rate jumping by more than the motors can make
//! it ([`KNOCK_RATE_STEP_MRAD_S`]; in a turn on the spot the turn then starts over from a
//! re-centring, `turn`), or both sensors of a side moving the same way at once, by more
//! than the heading explains ([`JUMP_MM`]). Then the walls are believed after
//! [`KNOCKED_MM`], the robot re-centres before a turn decided on the move, and the map
//! learns nothing until the robot stands on a centre again (its pose is in doubt). A
//! re-anchoring marks the robot knocked too: held off the corridor's heading, it has
//! drifted off its line.

//!
//! A side down to one working sensor has no pair to tell an angle at a glance, but its one
//! reading tells one over a way: rolling at `theta` to its wall, the reading changes by
//! `sin theta` per mm. Over [`LONE_MM`] of steady wall the wall's direction is the mean of
//! the gyro's heading less what the reading's change says ([`Robot::lone_anchor`]); a
//! heading that disagrees with it by more than [`LONE_DISAGREE_MRAD`] is taken from it. With
//! a sensor of each pair faulty this is the only word from the walls on the heading.

use super::Robot;
use crate::control::pd::WALL_MM;
use crate::control::sensor::T_S_MS;

/// Travel with both sides' walls agreeing on an angle the held heading does not bear out,
/// mm, before the heading is taken from them.
pub const BOTH_SIDES_MM: i32 = 140;
/// The same with one side's wall only, mm.
pub const ONE_SIDE_MM: i32 = 200;
/// A pair's `x_1 - x_2` this far from what the held heading gives is a disagreement, mm
/// (six degrees; the PD law leaves a pair out beyond `PAIR_TOLERANCE_MM`, ten).
const DISAGREE_MM: i32 = 12;
/// How far the two sides' `x_1 - x_2` may differ to count as one angle, mm.
const AGREE_MM: i32 = 8;

/// After a knock: the travel with the walls disagreeing before they are believed, mm.
pub const KNOCKED_MM: i32 = 40;
/// Both sensors of a side that move by more than this the same way within two samples, mm,
/// while both see the wall, tell a knock (the body pushed sideways): a wall edge or a
/// panel's boundary passes one sensor at a time (the other is 120 mm behind).
pub const JUMP_MM: i32 = 15;

/// A change of the gyro's rate from one frame to the next beyond this, mrad/s, is a knock:
/// the motors (60 ms time constant) move a wheel's speed by at most 28 % of the way to its
/// target in a 20 ms frame, so even full ahead to full astern on both sides (1.2 m/s a
/// wheel) changes the rate by at most `2 x 0.28 x 1.2 / 0.17` = 4.0 rad/s, and driving does
/// not come near (a spot turn's start: under 1 rad/s a frame; a spin stopped dead by a
/// wall: 2.7). A knock of 10 degrees or more between two frames reads 8.7 (the gyro's full
/// scale, 500 degrees/s).
pub const KNOCK_RATE_STEP_MRAD_S: i32 = 5_000;

/// Knocked since its last centre, the robot drives at most its exploring speed over this
/// (100 mm/s for the built-in robot) until it stands on a centre again: the walls re-anchor
/// its heading over the same travel at any speed, but the heading hold turns it back, and a
/// brake stops it, in less of it. `bump` severe (`labyrint faults --mazes
/// ../shared/mazes/tsea56 --seeds 3`): 123 of 180 clean at full speed, 128 at the exploring
/// speed, 135 at a half of it, 137 at a third, 133 at a fifth (the duty then near the
/// motors' dead band); the time `bump` severe costs +2.8 to +6.3 %, `bump` course +0.6 to
/// +3.3 %.
pub const KNOCKED_SPEED_DIVISOR: i32 = 3;

/// A side whose pair has disagreed with the held heading over this, mm, and whose mean
/// reading moved the way the pair's angle drives the robot toward or from its wall (within
/// half of it, and at least [`DRIFT_MIN_MM`]), is believed: a knock the walls saw.
pub const DRIFT_MM: i32 = 50;
/// The least move of the mean reading that [`DRIFT_MM`]'s word needs, mm.
pub const DRIFT_MIN_MM: i32 = 8;

/// The way over which a lone sensor's reading gives the wall's direction, mm.
pub const LONE_MM: i32 = 300;
/// The direction a lone sensor gives, off the held heading by this, is taken, mrad (its
/// error over 300 mm: some 7 mrad of a 2 mm reading noise).
pub const LONE_DISAGREE_MRAD: i32 = 35;
/// A lone sensor's reading that moves by more than this in a sample is a panel's boundary
/// or an edge: the way is begun again, mm.
const LONE_STEP_MM: i32 = 8;

/// A lone sensor's way along its wall.
#[derive(Clone, Copy, Debug, Default)]
struct LoneWay {
    /// Its reading at the way's start and last, mm (0: no way under way).
    first_mm: i32,
    last_mm: i32,
    /// The way so far, um, and the heading against the held one times the speed, summed
    /// over it a tick, mrad mm/s (divided by 1000 / T_S it is mrad mm).
    way_um: i32,
    theta_v: i32,
}

/// What the re-anchoring remembers.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Anchor {
    /// Travel with the disagreement, mm times 1000 / `T_S_MS` (the speed in mm/s summed).
    both: i32,
    one: i32,
    /// The side readings one and two samples ago.
    last: [u16; 4],
    before: [u16; 4],
    /// Samples since the drive began (the readings before it are not this corridor's).
    samples: u8,
    /// A knock was seen since the robot last stood on a centre.
    pub(super) knocked: bool,
    /// Each side's pair (left, right): the travel with it disagreeing, eighths of a mm, and
    /// the sum of its readings when that began, mm.
    drift: [(u16, i16); 2],
    /// The lone sensors' ways (left, right).
    lone: [LoneWay; 2],
}

impl Robot {
    /// One sample of the check, while driving straight: re-anchors `yaw_goal` on the walls
    /// when they have disagreed with it long enough.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn reanchor(&mut self, side_mm: [u16; 4]) {
        let [v1, v2, h1, h2] = side_mm.map(|x| x as i32);
        let steady = |a: usize, b: usize| {
            side_mm[a] < WALL_MM
                && side_mm[b] < WALL_MM
                && !self.faulty[a]
                && !self.faulty[b]
                && self.junction.settled(a)
                && self.junction.settled(b)
        };
        let expect = self.held_pair_diff_mm();
        let off = |d: i32| (d - expect).abs() > DISAGREE_MM;
        let (dl, dr) = (v1 - v2, h1 - h2);
        let v = self.v_ref_mm_s.max(0);
        let faulty = self.faulty;
        let a = &mut self.anchor;
        // A knock: both sensors of a side moved the same way at once, by more than the
        // heading against the corridor explains (v theta over the two samples, toward the
        // left wall for a heading left of the corridor's).
        let then = a.before;
        (a.before, a.last) = (a.last, side_mm);
        a.samples = a.samples.saturating_add(1);
        // (Both within bounds that cannot overflow: any speed or heading a link may set.)
        let theta = (self.track.yaw_mrad - self.yaw_goal_mrad).clamp(-4_000, 4_000);
        let toward_left = v.min(10_000) * theta / 25_000;
        let jumped = |i: usize, j: usize, drift: i32| {
            let seen = |x: [u16; 4]| x[i] < WALL_MM && x[j] < WALL_MM;
            let d = |k: usize| side_mm[k] as i32 - then[k] as i32 - drift;
            let shifted =
                (d(i) > JUMP_MM && d(j) > JUMP_MM) || (d(i) < -JUMP_MM && d(j) < -JUMP_MM);
            // (A faulty sensor carries its partner's reading: the pair's two readings are
            // one, and move together whenever it does.)
            a.samples > 2 && !faulty[i] && !faulty[j] && seen(side_mm) && seen(then) && shifted
        };
        if jumped(0, 1, -toward_left) || jumped(2, 3, toward_left) {
            a.knocked = true;
        }
        let (both_mm, one_mm) = if a.knocked {
            (KNOCKED_MM, KNOCKED_MM)
        } else {
            (BOTH_SIDES_MM, ONE_SIDE_MM)
        };
        // A side's word sooner: the robot at an angle to its wall rolls toward it or away
        // from it by that angle's sine, and the mean of the pair's readings shows it (a dark
        // panel under one sensor, or an edge, gives the angle and not the roll). Multiplied
        // out: `moved x spacing` against `travel x (x_1 - x_2)`, no division on the chip.
        let (sl, sr, ol, or) = (steady(0, 1), steady(2, 3), off(dl), off(dr));
        let spacing = self.params.geometry().two_d_mm() / 2;
        let left = drift_word(&mut a.drift[0], v1, v2, sl && ol, v, spacing);
        let right = drift_word(&mut a.drift[1], h2, h1, sr && or, v, spacing).map(|e| -e);
        let rolled = left.or(right);
        // `e_theta = 2 d theta` from the walls, if they disagree with the held heading.
        let e_theta = match (sl, sr) {
            (true, true) if (dl - dr).abs() <= AGREE_MM && off((dl + dr) / 2) => {
                a.both = a.both.saturating_add(v);
                a.one = a.one.saturating_add(v);
                (a.both >= both_mm * 1000 / T_S_MS as i32).then_some(dl + dr)
            }
            (true, false) if ol => {
                a.both = 0;
                a.one = a.one.saturating_add(v);
                (a.one >= one_mm * 1000 / T_S_MS as i32).then_some(2 * dl)
            }
            (false, true) if or => {
                a.both = 0;
                a.one = a.one.saturating_add(v);
                (a.one >= one_mm * 1000 / T_S_MS as i32).then_some(2 * dr)
            }
            _ => {
                (a.both, a.one) = (0, 0);
                None
            }
        };
        if let Some(e) = e_theta.or(rolled) {
            (a.both, a.one) = (0, 0);
            a.drift = [(0, 0); 2];
            // Up to some 30 degrees; more is no wall beside a straight corridor.
            if e.abs() <= 140 {
                self.yaw_goal_mrad =
                    self.track.yaw_mrad + e * 1000 / self.params.geometry().two_d_mm();
                // Held off the corridor's heading, the robot has drifted off its line too.
                self.anchor.knocked = true;
            }
        }
    }
}

// `drift_word` counts the travel for a 20 ms sample.
const _: () = assert!(T_S_MS == 20);

/// One side's word by its roll ([`DRIFT_MM`]): `front` and `rear` its readings (the rear
/// one first on the right: the wall comes nearer there for `x_h1 > x_h2`), `on` whether the
/// pair disagrees with the held heading, `v` the speed, mm/s. `e_theta` if believed.
#[inline(never)] // out of line on the chip: see `control::robot`
fn drift_word(
    drift: &mut (u16, i16),
    front: i32,
    rear: i32,
    on: bool,
    v: i32,
    spacing: i32,
) -> Option<i32> {
    let (way, sum0) = drift;
    if !on {
        *way = 0;
        return None;
    }
    let (d, sum) = ((front - rear) as i16, (front + rear) as i16);
    if *way == 0 {
        *sum0 = sum;
    }
    // The travel in eighths of a mm: `v` mm/s for 20 ms is v / 50 mm, 41 / 256 of `v`
    // eighths (within 0.1 %), in 16 bits; held at 125 mm (the rule has had its say by then).
    *way = (*way + ((v.clamp(0, 1500) as u16 * 41) >> 8)).min(1000);
    if *way < (DRIFT_MM * 8) as u16 {
        return None;
    }
    // 16 times the mean's move the angle makes over the way, and the move seen (half the
    // sum's), each times the spacing: no division.
    let want = *way as i32 * d as i32 * 2;
    let got = (sum - *sum0) as i32 * spacing * 8;
    (want.abs() >= DRIFT_MIN_MM * spacing * 16 && 2 * (got - want).abs() <= want.abs())
        .then_some(2 * d as i32)
}

impl Robot {
    /// One sample of the lone sensors' check, driving straight at `v_mm_s` (see the module
    /// docs): re-anchors `yaw_goal` on a side down to one working sensor.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn lone_anchor(&mut self, side_mm: [u16; 4], v_mm_s: i32) {
        if self.faulty == [false; 4] {
            // (The common case, and the step's time is counted: nothing to do.)
            self.anchor.lone = [LoneWay::default(); 2];
            return;
        }
        let theta = self
            .track
            .yaw_mrad
            .saturating_sub(self.yaw_goal_mrad)
            .clamp(-1_000, 1_000);
        let ds_um = v_mm_s.clamp(0, 2_000) * T_S_MS as i32;
        let mut taken = None;
        for k in 0..2 {
            let Some(working) = self.lone_sensor(k) else {
                self.anchor.lone[k] = LoneWay::default();
                continue;
            };
            let d = side_mm[working] as i32;
            let w = &mut self.anchor.lone[k];
            let steady = side_mm[working] < WALL_MM && self.junction.settled(working);
            if !steady || (w.first_mm != 0 && (d - w.last_mm).abs() > LONE_STEP_MM) {
                *w = LoneWay::default();
                if steady {
                    w.first_mm = d;
                    w.last_mm = d;
                }
                continue;
            }
            if w.first_mm == 0 {
                w.first_mm = d;
            }
            w.last_mm = d;
            w.way_um = w.way_um.saturating_add(ds_um);
            // (mrad times mm/s a tick: no division on the chip; at most 2e6 a tick.)
            w.theta_v = w.theta_v.saturating_add(theta * v_mm_s.clamp(0, 2_000));
            if w.way_um >= LONE_MM * 1000 {
                // The mean heading against the held one, and what the reading's change says
                // of the heading against the wall: nose toward the left wall, its reading
                // falls; toward the right wall, the right one falls.
                let way_mm = (w.way_um / 1000).max(1);
                let mean = w.theta_v / (way_mm * (1000 / T_S_MS as i32));
                let slope = (d - w.first_mm) * 1000 / way_mm;
                let wall = if k == 0 { mean + slope } else { mean - slope };
                *w = LoneWay::default();
                if wall.abs() > LONE_DISAGREE_MRAD && wall.abs() <= 250 {
                    taken = Some(wall);
                }
            }
        }
        if let Some(wall) = taken {
            self.yaw_goal_mrad = self.yaw_goal_mrad.saturating_add(wall);
            self.anchor.lone = [LoneWay::default(); 2];
        }
    }
}

impl Anchor {
    /// A drive begins: the readings before it are forgotten (the knock seen stays).
    pub(super) fn drive_begins(&mut self) {
        // (The ways too: they were along other walls.)
        *self = Anchor {
            knocked: self.knocked,
            ..Anchor::default()
        };
    }
}

#[cfg(test)]
mod tests {
    use crate::control::robot::{Params, Robot};
    use crate::{Mission, StopRule, Strategy};

    fn cruising() -> Robot {
        let mut r = Robot::new(
            Mission::new(Strategy::Best, StopRule::Proven),
            Params::default(),
        );
        r.v_ref_mm_s = 300;
        r
    }

    #[test]
    fn a_steady_angle_of_both_walls_re_anchors_the_heading_a_passing_one_does_not() {
        // Both pairs read x_1 - x_2 = 30 mm: the corridor lies 250 mrad (14 degrees) off the
        // heading the gyro holds.
        let askew = [115, 85, 115, 85];
        let mut r = cruising();
        // 100 mm of it (at 300 mm/s, 6 mm a sample): a wall edge or a dark panel passing.
        for _ in 0..16 {
            r.reanchor(askew);
        }
        assert_eq!(r.yaw_goal_mrad, 0, "re-anchored on a passing disagreement");
        // A straight stretch between: forgotten.
        r.reanchor([100; 4]);
        for _ in 0..16 {
            r.reanchor(askew);
        }
        assert_eq!(r.yaw_goal_mrad, 0);
        // 140 mm of it: the heading the walls give.
        for _ in 0..8 {
            r.reanchor(askew);
        }
        assert_eq!(r.yaw_goal_mrad, 250);
        assert!(
            r.anchor.knocked,
            "held off its line: re-centre before a turn"
        );
    }

    #[test]
    fn one_wall_is_believed_sooner_where_the_robot_rolls_toward_it_at_its_angle() {
        // The left pair reads x_v1 - x_v2 = -20 mm (the nose 167 mrad toward the wall), and
        // its mean comes 1 mm nearer every 6 mm driven, as that angle makes it: a knock the
        // gyro missed. Believed after 54 mm (9 samples), not 200.
        let mut r = cruising();
        let mut samples = 0;
        while r.yaw_goal_mrad == 0 && samples < 40 {
            let m = 100 - samples as u16;
            r.reanchor([m - 10, m + 10, 300, 300]);
            samples += 1;
        }
        assert_eq!(samples, 9);
        assert_eq!(r.yaw_goal_mrad, -166);
        assert!(r.anchor.knocked);
        // The same on the right: x_h1 - x_h2 = 20 mm, the nose toward the right wall.
        let mut r = cruising();
        let mut samples = 0;
        while r.yaw_goal_mrad == 0 && samples < 40 {
            let m = 100 - samples as u16;
            r.reanchor([300, 300, m + 10, m - 10]);
            samples += 1;
        }
        assert_eq!((samples, r.yaw_goal_mrad), (9, 166));
        // The same angle with the mean still (a dark panel under the front sensor): the
        // 200 mm of one side's rule, not sooner.
        let mut r = cruising();
        for _ in 0..30 {
            r.reanchor([90, 110, 300, 300]);
        }
        assert_eq!(r.yaw_goal_mrad, 0, "a still wall re-anchored within 180 mm");
        // Rolling the other way (away from the wall: the angle and the roll disagree): no.
        let mut r = cruising();
        for k in 0..30 {
            let m = 100 + k as u16;
            r.reanchor([m - 10, m + 10, 300, 300]);
        }
        assert_eq!(r.yaw_goal_mrad, 0);
    }

    #[test]
    fn one_wall_needs_longer_and_both_sensors_jumping_together_is_a_knock() {
        let mut r = cruising();
        for _ in 0..30 {
            r.reanchor([115, 85, 300, 300]);
        }
        assert_eq!(r.yaw_goal_mrad, 0, "one wall: 200 mm, not 180");
        for _ in 0..4 {
            r.reanchor([115, 85, 300, 300]);
        }
        assert_eq!(r.yaw_goal_mrad, 250);

        let mut r = cruising();
        for _ in 0..5 {
            r.reanchor([100, 100, 100, 100]);
        }
        assert!(!r.anchor.knocked);
        // One sensor at a time (a wall edge, a panel's boundary): no knock.
        r.reanchor([130, 100, 100, 100]);
        r.reanchor([130, 100, 100, 100]);
        r.reanchor([130, 100, 100, 100]);
        assert!(!r.anchor.knocked);
        // Both sensors of a side 25 mm nearer at once: the body was pushed.
        r.reanchor([105, 75, 100, 100]);
        assert!(r.anchor.knocked);
    }

    #[test]
    fn a_lone_sensor_tells_the_walls_direction_over_its_way() {
        // The right pair down to its rear sensor (the front one stuck). The right wall comes
        // 1 mm nearer every 6 mm driven: the nose points 167 mrad toward it, the corridor
        // lies 167 mrad left of the heading held.
        let mut r = cruising();
        r.faulty = [false, false, false, true];
        let mut d = 150i32;
        let mut samples = 0;
        while r.yaw_goal_mrad == 0 && samples < 200 {
            r.lone_anchor([100, 100, d as u16, d as u16], 300);
            d -= 1;
            samples += 1;
        }
        // Over 300 mm (50 samples of 6 mm): the heading taken, within its noise.
        assert_eq!(samples, 50);
        assert!(
            (r.yaw_goal_mrad - 167).abs() <= 5,
            "goal {}",
            r.yaw_goal_mrad
        );
        // A wall the held heading bears out moves nothing.
        let mut r = cruising();
        r.faulty = [true, false, false, false];
        for _ in 0..200 {
            r.lone_anchor([100, 100, 300, 300], 300);
        }
        assert_eq!(r.yaw_goal_mrad, 0);
        // A step in the reading (a dark panel's boundary: 30 mm, 100 mrad over the way)
        // begins the way again: 40 samples, a step, 40 more, never 50 in a row.
        let mut r = cruising();
        r.faulty = [false, false, false, true];
        for k in 0..120 {
            let d = 120 + 30 * ((k / 40) % 2);
            r.lone_anchor([100, 100, d as u16, 300], 300);
        }
        assert_eq!(r.yaw_goal_mrad, 0, "took an angle across a step");
    }
}
