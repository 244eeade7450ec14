//! Re-centring before a turn on the spot: a turning body sweeps a circle of 160 mm radius
//! (the corners of 250 x 200 mm), and a cell gives 200 mm. A robot more than
//! [`OFF_CENTRE_MM`] off its cell's centre (placed anywhere in the start square, or knocked)
//! would touch a wall while it turns, so it first moves back to the centre:
//!
//! 1. sideways, from the side walls: it turns 25 degrees (the corners then reach 143 mm of
//!    the 147 mm left beside a robot 53 mm off centre), drives until it has moved the offset
//!    sideways (forward, or backward into a known open cell behind), and turns back;
//! 2. along the corridor: to 200 mm from a wall ahead (toward it only before the first cell
//!    driven: a dark panel reads far), or back by what step 1 drove forward.
//!
//! Where there is no room for step 1 (a wall ahead and behind), the offset is not driven off:
//! after a quarter turn it lies along the corridor, and the next straight starts from it.
//!
//! Then the turn goes ahead as asked. Each step is a spin or a straight drive by gyro and
//! encoders; the stall check watches them as it watches every motion.

use super::io::{backward, forward, spin, stopped, SPIN_DUTY};
use super::{MotorCommand, Robot, State};
use crate::control::checks::pair_sees_wall;
use crate::control::pd::WALL_MM;
use crate::control::sensor::SensorFrame;
use crate::mapping::cell::Turn;
use crate::mapping::mission::Motion;

/// Off the centre by more than this (sideways, or along the corridor from a wall ahead), a
/// robot re-centres before it turns, mm.
pub const OFF_CENTRE_MM: i32 = 20;
/// The largest sideways offset the re-centring moves off, mm (see [`Robot::recentre_before`]).
pub const SIDE_OFF_MAX_MM: i32 = 75;
/// Rolled in on a centre (a turn decided on the move), the offset one wall alone must give,
/// mm: a panel that reads 35 % far (`ir-wrong` at `severe`) puts a centred robot 35 mm off.
pub const ONE_WALL_ROLLED_MM: i32 = 40;
/// The angles of the sideways move, largest first: mrad, their sin and cos per mille (25,
/// 20, 15 and 10 degrees), and how far ahead of the centre the body's front corner on the
/// far side then reaches, `125 cos + 100 sin` mm. The largest whose swept corner fits beside
/// the robot is taken ([`side_angle`]). (In `i16`: the table lives in RAM too, copied there
/// from flash at the start.)
const SIDE_ANGLES: [(i16, i16, i16, i16); 4] = [
    (436, 423, 906, nose(906, 423)),
    (349, 342, 940, nose(940, 342)),
    (262, 259, 966, nose(966, 259)),
    (175, 174, 985, nose(985, 174)),
];
const fn nose(cos_pm: i16, sin_pm: i16) -> i16 {
    ((HALF_LENGTH_MM * cos_pm as i32 + HALF_WIDTH_MM * sin_pm as i32) / 1000) as i16
}
/// Half the body's length and width, mm (250 x 200), and half a cell.
const HALF_LENGTH_MM: i32 = 125;
const HALF_WIDTH_MM: i32 = 100;
const HALF_CELL_MM: i32 = 200;
/// What a swept corner keeps from the wall, mm.
const CORNER_MARGIN_MM: i32 = 5;

/// The sideways move's angle for a robot `off_mm` off the centre: turned by `phi` on the
/// spot, its rear corner on the near side reaches `125 sin phi + 100 cos phi` toward that
/// wall, which must stay within the `200 - off` beside it (less a margin). 25 degrees fits
/// up to 51 mm off, 10 degrees up to 74 (and beyond, the least there is).
fn side_angle(off_mm: i32) -> (i32, i32, i32, i32) {
    let room = (HALF_CELL_MM - off_mm.abs() - CORNER_MARGIN_MM) * 1000;
    let (angle, sin, cos, nose) = SIDE_ANGLES
        .into_iter()
        .find(|&(_, sin, cos, _)| HALF_LENGTH_MM * sin as i32 + HALF_WIDTH_MM * cos as i32 <= room)
        .unwrap_or(SIDE_ANGLES[3]);
    (angle as i32, sin as i32, cos as i32, nose as i32)
}
/// The farthest a move to the wall ahead goes, um (the wall was within 400 mm).
const TO_WALL_MAX_UM: i32 = 220_000;
/// Duty of the straight moves.
const MOVE_DUTY: u8 = 60;

/// One step of the manoeuvre.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    /// Spin to this heading, mrad.
    Spin(i32),
    /// Drive straight this far (negative: backward), um, holding this heading, mrad.
    Straight(i32, i32),
    /// Drive straight until the wall ahead is 200 mm away, holding this heading.
    ToWall(i32),
    /// Ease off a side wall ([`super::ease`]).
    Ease,
}

/// The manoeuvre under way.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Recentre {
    steps: [Option<Step>; 4],
    at: u8,
    /// Encoder distance at the step's start, um.
    from_um: i32,
    /// Ticks at rest after the step (it is done).
    pub(super) settle: u8,
    /// The motion to carry out after.
    then: Option<Motion>,
    /// Once the steps are done, look at the walls again (a re-centring may be due) before
    /// the motion: set after a turn that stalled, whose steps only spin back.
    look_again: bool,
    /// The ease off a side wall, when that is the manoeuvre.
    pub(super) ease: super::ease::Ease,
    /// The straight moves' integral of the heading error, mrad ticks, and the direction it
    /// was gathered in.
    integral: i32,
    integral_fwd: bool,
}

impl Recentre {
    /// The ease off a side wall ([`super::ease`]), begun at `s_um`; the spin back and the
    /// drive back are filled in once it is over, and then the robot decides again, or, with
    /// a motion `then` already decided, re-centres for it if need be and carries it out.
    pub(super) fn ease(ease: super::ease::Ease, s_um: i32, then: Option<Motion>) -> Recentre {
        Recentre {
            steps: [Some(Step::Ease), None, None, None],
            at: 0,
            from_um: s_um,
            settle: 0,
            then,
            look_again: then.is_some(),
            ease,
            integral: 0,
            integral_fwd: true,
        }
    }
}

impl Robot {
    /// At rest on a centre, about to `motion`: if it is a turn and the robot stands off the
    /// centre, the manoeuvre that re-centres it first (the state to go to), else `None`.
    pub(super) fn recentre_before(
        &mut self,
        f: &SensorFrame,
        motion: Motion,
        rolled_in: bool,
    ) -> Option<State> {
        let yaw = self.yaw_goal_mrad;
        if !matches!(motion, Motion::Turn(_)) {
            return None;
        }
        self.along_um = 0;
        let [v1, v2, h1, h2] = f.side_mm.map(|x| x as i32);
        let centred = self.params.geometry().centred_mm();
        let ok = |a, b| pair_sees_wall(&self.faulty, f, a, b);
        // A pair of which one sensor alone reads a wall (its partner faulty, or dead or out
        // in a burst and not found so yet; at rest on a centre both face the same wall): that
        // one's reading, the offset from one sensor.
        let lone = |a: usize, b: usize| {
            let sees = |k: usize| !self.faulty[k] && f.side_mm[k] < WALL_MM;
            match (sees(a), sees(b)) {
                (true, false) => Some(f.side_mm[a] as i32),
                (false, true) => Some(f.side_mm[b] as i32),
                _ => None,
            }
        };
        // Sideways offset, positive toward the left wall.
        let left = ok(0, 1).then(|| centred - (v1 + v2) / 2);
        let right = ok(2, 3).then(|| (h1 + h2) / 2 - centred);
        // The offset, and whether one wall alone gives it; a lone sensor only where no pair
        // sees a wall.
        let (side, one_wall) = match (left, right) {
            (Some(l), Some(r)) => ((l + r) / 2, false),
            (Some(o), None) | (None, Some(o)) => (o, true),
            (None, None) => match (lone(0, 1), lone(2, 3)) {
                (Some(l), Some(r)) => ((r - l) / 2, false),
                (Some(l), None) => (centred - l, true),
                (None, Some(r)) => (r - centred, true),
                (None, None) => (0, false),
            },
        };
        // Rolled in on the centre, the PD law has centred the robot on the walls it passed:
        // one wall's word that it is off counts only beyond what a dark panel gives.
        let side_limit = if rolled_in && one_wall {
            ONE_WALL_ROLLED_MM
        } else {
            OFF_CENTRE_MM
        };
        let front = f.front_mm as i32;
        let wall_ahead = front < 400;
        // Along the corridor by the wall ahead: away from it when nearer than 200 mm; toward
        // it only before the first cell driven (placed anywhere in the start square, no other
        // reference), for a dark panel reads far and would bring the robot into the wall it
        // turns by.
        let first = self.mission.moves() == 0;
        let along = if wall_ahead && (front < 200 || first) {
            200 - front
        } else {
            0
        };
        let wall_ahead = wall_ahead && along != 0;
        // A body inside a cell stands at most 100 mm off its centre (then it touches a wall),
        // and nearer than 58 mm to a wall the ease takes it off (`TIGHT_MM`): an offset beyond
        // [`SIDE_OFF_MAX_MM`] is a pair read askew (knocked, the heading not yet taken
        // again), and at the sideways move's smallest angle it would drive 430 mm and more.
        let side = if side.abs() <= side_limit || side.abs() > SIDE_OFF_MAX_MM {
            0
        } else {
            side
        };
        if side == 0 && along.abs() <= OFF_CENTRE_MM {
            return None;
        }
        let mut steps = [None; 4];
        let mut n = 0;
        let mut driven_um = 0;
        if side.abs() > OFF_CENTRE_MM {
            // Moving right (side > 0) forward needs the nose turned right.
            let (side_angle_mrad, sin_pm, cos_pm, nose_mm) = side_angle(side);
            let len_um = side.abs() * 1_000_000 / sin_pm;
            // Turned by the angle, the body's front corner on the far side reaches
            // `125 cos + 100 sin` ahead of its centre (155 mm at 25 degrees), not 125: with
            // 125, a robot 22 mm off in a dead end drove its corner into the wall ahead (the
            // 180 mm spacing robot on `tsea56-056`, with a junction-detector change that was
            // not kept).
            let fwd_room = front - nose_mm - len_um * cos_pm / 1000 / 1000 > 40;
            let behind_open = {
                // The mission's pose already faces where the turn will: the heading now is
                // that turned back.
                let (cell, after) = self.mission.pose();
                let back = match motion {
                    Motion::Turn(Turn::Left) => Turn::Right,
                    Motion::Turn(Turn::Right) => Turn::Left,
                    Motion::Turn(t) => t,
                    _ => Turn::Straight,
                };
                let now = after.turned(back);
                self.mission
                    .map()
                    .is_open(cell.step(now.turned(Turn::Around)))
            };
            let (turn, len) = if fwd_room || !behind_open {
                (
                    if side > 0 {
                        -side_angle_mrad
                    } else {
                        side_angle_mrad
                    },
                    len_um,
                )
            } else {
                (
                    if side > 0 {
                        side_angle_mrad
                    } else {
                        -side_angle_mrad
                    },
                    -len_um,
                )
            };
            if fwd_room || behind_open {
                steps[n] = Some(Step::Spin(yaw + turn));
                steps[n + 1] = Some(Step::Straight(len, yaw + turn));
                steps[n + 2] = Some(Step::Spin(yaw));
                n += 3;
                driven_um = len * cos_pm / 1000;
            } else {
                // No room to move sideways (a wall ahead and one behind: facing a side wall of
                // the start square, say): after a quarter turn the offset lies along the
                // corridor, and the odometry takes it instead (toward the old left is ahead
                // after a left turn, behind after a right one).
                self.along_um = match motion {
                    Motion::Turn(Turn::Left) => side * 1000,
                    Motion::Turn(Turn::Right) => -side * 1000,
                    _ => 0,
                };
            }
        }
        steps[n] = Some(if wall_ahead {
            Step::ToWall(yaw)
        } else {
            Step::Straight(-driven_um, yaw)
        });
        self.recentring = Recentre {
            steps,
            at: 0,
            from_um: self.track.s_um,
            settle: 0,
            then: Some(motion),
            look_again: false,
            ease: Default::default(),
            integral: 0,
            integral_fwd: true,
        };
        Some(State::Recentre)
    }

    /// After a turn on the spot stalled (the body met a wall: the robot was off its centre,
    /// or knocked while it turned): spin back to the heading the turn began from, take the
    /// corridor's heading from the walls there, re-centre if the walls say so, and turn
    /// again.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn retry_turn(&mut self, t: Turn) -> State {
        let base = self.turn_target_mrad - super::turn::quarters(t) * super::turn::QUARTER_MRAD;
        self.yaw_goal_mrad = base;
        self.recentring = Recentre {
            steps: [Some(Step::Spin(base)), None, None, None],
            at: 0,
            from_um: self.track.s_um,
            settle: 0,
            then: Some(Motion::Turn(t)),
            look_again: true,
            ease: Default::default(),
            integral: 0,
            integral_fwd: true,
        };
        State::Recentre
    }

    /// `Recentre`: one step of the manoeuvre a tick; the motion asked for once it is done.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn recentre(&mut self, f: &SensorFrame, rate: i32) -> (MotorCommand, MotorCommand) {
        let r = &mut self.recentring;
        let Some(step) = r.steps.get(r.at as usize).copied().flatten() else {
            let then = r.then.take();
            let again = core::mem::take(&mut r.look_again);
            self.track.s_um = 0;
            self.state = match then {
                // An ease: decide again, near the centre.
                None => State::Decide,
                Some(then) if again => {
                    self.align_at_rest(f);
                    match self.recentre_before(f, then, false) {
                        Some(s) => s,
                        None => self.start_motion(then),
                    }
                }
                Some(then) => self.start_motion(then),
            };
            return (stopped(), stopped());
        };
        let cmds = self.recentre_step(step, f, rate);
        let r = &mut self.recentring;
        if r.settle > 8 && rate.abs() < 60 {
            if step == Step::Ease {
                // The ease is over: back to the corridor's heading, and back along it.
                let e = r.ease;
                let at = r.at as usize;
                if let Some(slot) = r.steps.get_mut(at + 1) {
                    *slot = Some(Step::Spin(e.base()));
                }
                if let Some(slot) = r.steps.get_mut(at + 2) {
                    *slot = Some(Step::Straight(-e.along_um(), e.base()));
                }
            }
            r.at += 1;
            r.settle = 0;
            r.from_um = self.track.s_um;
        }
        cmds
    }

    /// Begins the ease off a side wall that `self.recentring.ease` holds
    /// ([`super::ease`]), then `then` (see [`Recentre::ease`]).
    pub(super) fn begin_ease(&mut self, then: Option<Motion>) -> State {
        self.recentring = Recentre::ease(self.recentring.ease, self.track.s_um, then);
        State::Recentre
    }

    /// Straight at [`MOVE_DUTY`] holding `target`, mrad, forward or backward: a duty step
    /// per 4 mrad off (at 20, the mismatch of +-10 % held the heading 7 degrees off on a
    /// backward move), within a third of the duty, and the steering trim learnt while
    /// cruising (for the weaker wheel, whichever way the wheels turn), scaled to this duty:
    /// the motors' mismatch is a ratio of their speeds, and speed grows with the duty over
    /// the dead band.
    ///
    /// Before the trim is learnt (at the start) the mismatch would hold the heading a duty
    /// step per 8 mrad off what it is asked, so an integral of the error takes it up: a duty
    /// step per 64 mrad ticks, begun anew when the wheels change direction (the
    /// mismatch's pull on the heading changes sign with them). At a step per 8 mrad and
    /// 128 mrad ticks a creep beside a wall at the start swung 40 mrad off and touched.
    pub(super) fn straight(&mut self, target: i32, fwd: bool) -> (MotorCommand, MotorCommand) {
        let p = &self.params;
        let over = |d: u8| (d as i32 - p.dead_duty as i32).max(1);
        let trim = (self.trim_acc >> 8) * over(MOVE_DUTY)
            / over(super::io::duty_for(p, p.speed_mm_s as i32));
        let v = MOVE_DUTY;
        let third = v as i32 / 3;
        let err = target
            .saturating_sub(self.track.yaw_mrad)
            .clamp(-100_000, 100_000);
        let r = &mut self.recentring;
        if r.integral_fwd != fwd {
            r.integral_fwd = fwd;
            r.integral = 0;
        }
        r.integral = r
            .integral
            .saturating_add(err)
            .clamp(-third << 6, third << 6);
        let u = (err >> 2).clamp(-third, third) + (r.integral >> 6);
        let u = if fwd { u + trim } else { u - trim };
        let u = u.clamp(-third, third);
        if fwd {
            (forward((v as i32 - u) as u8), forward((v as i32 + u) as u8))
        } else {
            (
                backward((v as i32 + u) as u8),
                backward((v as i32 - u) as u8),
            )
        }
    }

    /// One tick of a spin or a straight step of the re-centring.
    #[inline(never)] // out of line on the chip: see `control::robot`
    fn recentre_step(
        &mut self,
        step: Step,
        f: &SensorFrame,
        rate: i32,
    ) -> (MotorCommand, MotorCommand) {
        let yaw = self.track.yaw_mrad;
        let s_um = self.track.s_um;
        let r = &mut self.recentring;
        match step {
            Step::Spin(target) => {
                let to_go = target.saturating_sub(yaw).clamp(-100_000, 100_000)
                    - rate.clamp(-100_000, 100_000) * 60 / 1000;
                if to_go.abs() < 15 || r.settle > 0 {
                    r.settle = r.settle.saturating_add(1);
                    (stopped(), stopped())
                } else {
                    spin(to_go > 0, SPIN_DUTY)
                }
            }
            Step::Straight(len, target) => {
                let done = s_um.saturating_sub(r.from_um);
                if (len >= 0 && done >= len) || (len < 0 && done <= len) || r.settle > 0 {
                    r.settle = r.settle.saturating_add(1);
                    (stopped(), stopped())
                } else {
                    self.straight(target, len >= 0)
                }
            }
            Step::ToWall(target) => {
                let gap = f.front_mm as i32 - 200;
                // (No farther than a wall in range can be: a reading that goes wrong on the
                // way does not drive the robot down the corridor.)
                let far = s_um.saturating_sub(r.from_um).unsigned_abs() > TO_WALL_MAX_UM as u32;
                if gap.abs() <= 5 || far || r.settle > 0 {
                    r.settle = r.settle.saturating_add(1);
                    (stopped(), stopped())
                } else {
                    self.straight(target, gap > 0)
                }
            }
            Step::Ease => self.ease_tick(f, rate),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The room ahead a sideways move needs: the farthest forward of the body's four corners
    /// turned by the move's angle, within a millimetre (125 mm for the body square on the
    /// corridor; the table once took 125 at every angle).
    #[test]
    fn the_nose_is_the_turned_body_s_farthest_corner() {
        for (mrad, _, _, nose_mm) in SIDE_ANGLES {
            let phi = mrad as f64 / 1000.0;
            let reach = [
                (125.0, 100.0),
                (125.0, -100.0),
                (-125.0, 100.0),
                (-125.0, -100.0),
            ]
            .iter()
            .map(|&(x, y): &(f64, f64)| x * phi.cos() + y * phi.sin())
            .fold(f64::MIN, f64::max);
            assert!(
                (nose_mm as f64 - reach).abs() <= 1.0,
                "{mrad} mrad: {nose_mm} mm, the corner at {reach:.1}"
            );
        }
    }

    #[test]
    fn the_sideways_angle_keeps_the_swept_corner_off_the_wall() {
        // 25 degrees up to 51 mm off the centre, then 20, 15, 10.
        assert_eq!(side_angle(30).0, 436);
        assert_eq!(side_angle(-51).0, 436);
        assert_eq!(side_angle(52).0, 349);
        assert_eq!(side_angle(62).0, 262);
        assert_eq!(side_angle(70).0, 175);
        for off in 0..=74 {
            let (_, sin, cos, _) = side_angle(off);
            let reach = HALF_LENGTH_MM * sin + HALF_WIDTH_MM * cos;
            assert!(
                reach <= (HALF_CELL_MM - off - CORNER_MARGIN_MM) * 1000,
                "{off} mm"
            );
        }
    }
}
