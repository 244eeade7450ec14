//! Easing off a side wall. Placed anywhere in the start square ("with all parts inside its
//! edges", SPEC 1), or knocked, the body may stand a few millimetres from a side wall; the
//! sensors read no nearer than 40 mm, so they cannot say how near. A body so near can
//! neither turn on the spot (its corners swing out to 160 mm from its centre) nor steer
//! toward the centre as it drives (turning the nose off the wall swings the rear corner in,
//! 125 mm times the angle). It eases off instead, at rest on a centre before it decides:
//!
//! 1. it reads the far wall for 0.8 s ([`MEASURE_TICKS`]): the corridor's heading
//!    from that pair, the near gap from the cell's width (400 mm, less the body's 200 and
//!    the far reading, with [`GAP_BIAS_MM`] of what the curve reads far at 200 mm);
//! 2. it spins to the corridor's heading: a rectangle turned toward the walls' axes takes
//!    less room every way, so no corner comes nearer any wall. Then, where the wall ahead
//!    leaves room, it creeps [`CREEP_UM`] forward: placed against the square's back edge,
//!    its rear corners need that room to swing in the spins to come;
//! 3. it drives on with the nose turned off the wall by as much as the gap `g` allows, `phi =
//!    (g - 1 mm) / 125 mm`: the rear corner then keeps 1 mm. Rolling at `phi` the body moves
//!    off by `sin phi` per mm, so the gap grows and with it the angle allowed, e-fold every
//!    125 mm, up to 25 degrees;
//! 4. at a wall ahead it stops, spins to the mirror angle (backward, the front corner is
//!    the one that swings in) and eases on backward, no farther back than it came (or into
//!    a known open cell behind);
//! 5. once off by the whole offset (or once the near wall reads [`CLEAR_MM`]) it spins back
//!    to the corridor's heading (the corner by the wall moves away as it does) and drives
//!    back to where it crept to along the corridor; then it decides again, near the centre,
//!    where the re-centring before a turn fits (or, before a turn decided on the move, it
//!    re-centres for that turn and carries it out).
//!
//! With no far wall in range there is nothing to take the heading and the gap from, and the
//! robot goes on as it stands.

use super::io::{spin, stopped, SPIN_DUTY};
use super::{MotorCommand, Robot, State};
use crate::control::pd::WALL_MM;
use crate::control::sensor::{SensorFrame, SIDE_MAX_MM};
use crate::mapping::cell::Turn;
use crate::mapping::mission::Motion;

/// A working side sensor reading within this puts its side tight, mm: the sensors read no
/// nearer than 40 mm (38 with noise), so the body may stand anywhere from touching the wall
/// to a few millimetres off where the reading starts to move.
pub const TIGHT_MM: u16 = 42;
/// Ticks the far wall is read at rest before the ease (0.8 s: some 20 measurements of each
/// unit).
pub const MEASURE_TICKS: u8 = 40;
/// What the side sensors read far at 200 mm, mm (measured in the simulator: a wall 193 mm
/// off reads 198 on average, 5 mm far; 3 are counted, so that the gap errs small).
pub const GAP_BIAS_MM: i32 = 3;
/// Both near sensors reading beyond this, mm, the body is some 50 mm off the wall: there the
/// re-centring's sideways move fits, and the ease ends.
pub const CLEAR_MM: u16 = 55;
/// What the swinging corner keeps from the wall, um.
const MARGIN_UM: i32 = 1_000;
/// What the corridor's heading from the far pair may be wrong by, mrad (measured: 13 off
/// after half a second of readings at 200 mm).
const HEADING_DOUBT_MRAD: i32 = 15;
/// The largest angle off the corridor, mrad (25 degrees).
const CAP_MRAD: i32 = 436;
/// Forward, the front sensor (at the body's centre) stops the ease at this, mm.
const FRONT_STOP_MM: u16 = 200;
/// How far the robot creeps forward before the ease, when the wall ahead leaves room, um:
/// a corner of the body, turned 25 degrees, reaches 34 mm behind where the rear stood.
pub const CREEP_UM: i32 = 40_000;
/// The wall ahead leaves room to creep when the front sensor (at the centre) reads this,
/// mm: half the body, the creep and the front corners' swing.
const CREEP_FRONT_MM: u16 = 125 + 40 + 40 + 40;
/// Reversals at most, before the ease stops where it is.
const MAX_PASSES: u8 = 6;
/// How far back a known open cell behind lets the ease go, um.
const BACK_ROOM_UM: i32 = 250_000;
/// A spin stops this short of its angle, mrad (on the safe side).
const SPIN_SHORT_MRAD: i32 = 20;

/// The ease under way.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Ease {
    /// Ticks of reading the far wall done, and its pair's sums there (mean, difference),
    /// mm.
    measured: u8,
    sum_mean: i32,
    sum_diff: i32,
    /// Which pair is the far one (the first sensor: 0 left, 2 right).
    far: u8,
    /// The corridor's heading, mrad.
    base: i32,
    /// +1 when the nose turns left (the yaw rises) to move off driving forward: the near
    /// wall is on the right.
    away: i32,
    /// The near gap, um, and the sideways move still to go, um.
    gap_um: i32,
    left_um: i32,
    /// Along the corridor from where the ease began, um.
    along_um: i32,
    back_room_um: i32,
    last_um: i32,
    forward: bool,
    spinning: bool,
    passes: u8,
    /// Spun to the corridor's heading, the ticks settled since, and how far to creep, um.
    aligned: bool,
    /// The creep is done (backward passes later go behind where it began).
    crept: bool,
    spin_sign: i32,
    settled: u8,
    creep_um: i32,
}

impl Ease {
    /// The corridor's heading the ease took, mrad.
    pub(super) fn base(&self) -> i32 {
        self.base
    }

    /// How far along the corridor the ease went beyond the creep, um (the drive back).
    pub(super) fn along_um(&self) -> i32 {
        self.along_um - self.creep_um
    }
}

/// `sin phi` per mille for `phi` in mrad (to 1 rad: `phi - phi^3 / 6`).
fn sin_pm(phi: i32) -> i32 {
    let p = phi.clamp(-1000, 1000);
    p - (p * p / 1000) * p / 6000
}

/// `cos phi` per mille for `phi` in mrad (to 1 rad: `1 - phi^2 / 2`).
fn cos_pm(phi: i32) -> i32 {
    let p = phi.clamp(-1000, 1000);
    1000 - p * p / 2000
}

/// The largest angle off the corridor a gap allows, mrad: `(g - margin) / 125 mm` rad, less
/// what the corridor's heading may be wrong by.
fn allowed_mrad(gap_um: i32) -> i32 {
    (gap_um.saturating_sub(MARGIN_UM) / 125 - HEADING_DOUBT_MRAD).clamp(0, CAP_MRAD)
}

impl Robot {
    /// The sides (left, right) with a working sensor within [`TIGHT_MM`].
    fn tight_sides(&self, f: &SensorFrame) -> (bool, bool) {
        let tight = |i: usize| !self.faulty[i] && f.side_mm[i] <= TIGHT_MM;
        (tight(0) || tight(1), tight(2) || tight(3))
    }

    /// Whether one side is tight (a working sensor within [`TIGHT_MM`]) and not both.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn tight(&self, f: &SensorFrame) -> bool {
        let (l, r) = self.tight_sides(f);
        l != r
    }

    /// At rest on a centre, before reading the walls: if one side is tight (and not both),
    /// the ease that takes the body off that wall (the state to go to), else `None`.
    pub(super) fn ease_off(&mut self, f: &SensorFrame) -> Option<State> {
        self.ease_off_then(f, None)
    }

    /// The same before `then`, a motion already decided (a turn decided on the move, the
    /// robot rolled in beside a wall): the ease, then the motion (re-centred first if need
    /// be) instead of a new decision.
    pub(super) fn ease_off_then(&mut self, f: &SensorFrame, then: Option<Motion>) -> Option<State> {
        let (l, r) = self.tight_sides(f);
        if l == r {
            return None;
        }
        // The mission's pose faces where a turn decided will: the heading now is that
        // turned back.
        let (cell, after) = self.mission.pose();
        let heading = match then {
            Some(Motion::Turn(Turn::Left)) => after.turned(Turn::Right),
            Some(Motion::Turn(Turn::Right)) => after.turned(Turn::Left),
            Some(Motion::Turn(Turn::Around)) => after.turned(Turn::Around),
            _ => after,
        };
        let behind_open = self
            .mission
            .map()
            .is_open(cell.step(heading.turned(Turn::Around)));
        self.recentring.ease = Ease {
            far: if l { 2 } else { 0 },
            away: if l { -1 } else { 1 },
            back_room_um: if behind_open { BACK_ROOM_UM } else { 0 },
            forward: true,
            spinning: true,
            ..Ease::default()
        };
        Some(self.begin_ease(then))
    }

    /// `Recentre` in its ease step: one tick. Once the ease is over it settles (the spin
    /// back and the drive back are then the next steps).
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn ease_tick(&mut self, f: &SensorFrame, rate: i32) -> (MotorCommand, MotorCommand) {
        let yaw = self.track.yaw_mrad;
        let s_um = self.track.s_um;
        let e = &mut self.recentring.ease;
        if e.measured < MEASURE_TICKS {
            let a = e.far as usize;
            let (x1, x2) = (f.side_mm[a] as i32, f.side_mm[a + 1] as i32);
            let far_wall = !self.faulty[a]
                && !self.faulty[a + 1]
                && x1 < SIDE_MAX_MM as i32 - 10
                && x2 < SIDE_MAX_MM as i32 - 10;
            if !far_wall {
                // Nothing to take the heading and the gap from: go on as it stands.
                self.recentring.settle = 1;
                e.measured = MEASURE_TICKS;
                e.left_um = 0;
                e.along_um = 0;
                e.base = self.yaw_goal_mrad;
                return (stopped(), stopped());
            }
            e.sum_mean += (x1 + x2) / 2;
            // Per pair, `x_1 - x_2` is front minus rear on the left, rear minus front on the
            // right; both are `D theta` off the corridor's heading.
            e.sum_diff += x1 - x2;
            e.measured += 1;
            if e.measured == MEASURE_TICKS {
                let n = MEASURE_TICKS as i32;
                e.base = yaw.saturating_add(
                    e.sum_diff * 1000 / (n * self.params.geometry().d_mm as i32).max(1),
                );
                let gap_mm = (200 - e.sum_mean / n + GAP_BIAS_MM).clamp(2, 40);
                e.gap_um = gap_mm * 1000;
                e.left_um = (100 - gap_mm) * 1000;
                e.last_um = s_um;
                self.yaw_goal_mrad = e.base;
            }
            return (stopped(), stopped());
        }
        // Dead reckoning: the sideways move and the way along the corridor.
        // (Within bounds that cannot overflow, whatever the inputs: the core is built with
        // overflow checks.)
        let phi = yaw.saturating_sub(e.base).clamp(-4_000, 4_000) * e.away;
        let ds = s_um.saturating_sub(e.last_um).clamp(-100_000, 100_000);
        e.last_um = s_um;
        let off = ds * sin_pm(phi) / 1000;
        e.gap_um = e.gap_um.saturating_add(off);
        e.left_um = e.left_um.saturating_sub(off);
        e.along_um = e.along_um.saturating_add(ds * cos_pm(phi) / 1000);
        let rate = rate.clamp(-100_000, 100_000);
        if !e.aligned {
            // Spin to the corridor's heading, and settle.
            // (Once under way, until the angle to go changes sign: a spin that small
            // would else swing back and forth about its target.)
            let to_go = -phi - rate * e.away * 60 / 1000;
            if e.settled == 0
                && to_go.abs() >= 15
                && (e.spin_sign == 0 || to_go.signum() == e.spin_sign)
            {
                e.spin_sign = to_go.signum();
                return spin(to_go * e.away > 0, SPIN_DUTY);
            }
            e.settled = e.settled.saturating_add(1);
            if e.settled > 8 && rate.abs() < 60 {
                e.aligned = true;
                e.creep_um = if f.front_mm >= CREEP_FRONT_MM {
                    CREEP_UM
                } else {
                    0
                };
            }
            return (stopped(), stopped());
        }
        if !e.crept {
            if e.along_um < e.creep_um {
                let base = e.base;
                return self.straight(base, true);
            }
            e.crept = true;
        }
        // The near wall in range again: the body is clear of it. (Where the wall gives way
        // to an opening, dead reckoning goes on: the wall comes back.)
        let near = if e.far == 0 { 2 } else { 0 };
        let clear = |i: usize| self.faulty[i] || (CLEAR_MM..WALL_MM).contains(&f.side_mm[i]);
        let clear = clear(near) && clear(near + 1) && !(self.faulty[near] && self.faulty[near + 1]);
        if e.left_um <= 0 || clear || e.passes > MAX_PASSES || self.recentring.settle > 0 {
            self.recentring.settle = self.recentring.settle.saturating_add(1);
            return (stopped(), stopped());
        }
        let allowed = allowed_mrad(e.gap_um);
        let want = if e.forward { allowed } else { -allowed };
        if e.spinning {
            let to_go = want - phi - rate * e.away * 60 / 1000;
            let there = if e.forward {
                to_go <= SPIN_SHORT_MRAD
            } else {
                to_go >= -SPIN_SHORT_MRAD
            };
            if there {
                e.spinning = false;
                return (stopped(), stopped());
            }
            // The yaw moves `to_go * away`.
            return spin(to_go * e.away > 0, SPIN_DUTY);
        }
        // Backward, the rear corner at the angle reaches `100 sin phi - 125 (1 - cos phi)`
        // behind the rear: no farther back than where the robot stood, unless the cell
        // behind is known open.
        let reach_um = 100 * sin_pm(phi.abs()) - 125 * (1000 - cos_pm(phi));
        let blocked = if e.forward {
            f.front_mm <= FRONT_STOP_MM
        } else {
            e.along_um <= reach_um.max(0) - e.back_room_um
        };
        if blocked {
            e.forward = !e.forward;
            e.spinning = true;
            e.passes += 1;
            return (stopped(), stopped());
        }
        let target = e.base.saturating_add(want * e.away);
        let fwd = e.forward;
        self.straight(target, fwd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_angle_allowed_keeps_the_swinging_corner_off_the_wall() {
        // A 125 mm lever: the corner comes 125 sin(phi) nearer; it must keep the margin.
        for gap_um in (0..80_000).step_by(500) {
            let phi = allowed_mrad(gap_um);
            let swing_um = 125 * sin_pm(phi + HEADING_DOUBT_MRAD);
            assert!(
                gap_um - swing_um >= MARGIN_UM || phi == 0,
                "{gap_um} um: {phi} mrad"
            );
        }
        assert_eq!(allowed_mrad(1_000), 0);
        assert_eq!(allowed_mrad(6_000), 40 - HEADING_DOUBT_MRAD);
        assert_eq!(allowed_mrad(80_000), CAP_MRAD);
    }

    #[test]
    fn sine_and_cosine_are_close_enough() {
        for phi in (-1000..=1000).step_by(25) {
            let x = phi as f64 / 1000.0;
            assert!(
                (sin_pm(phi) as f64 - 1000.0 * x.sin()).abs() < 10.0,
                "{phi}"
            );
            assert!(
                (cos_pm(phi) as f64 - 1000.0 * x.cos()).abs() < 45.0,
                "{phi}"
            );
        }
    }
}
