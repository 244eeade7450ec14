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
//! Then the turn goes ahead as asked. Each step is a spin or a straight drive by gyro and
//! encoders; the stall check watches them as it watches every motion.

use super::io::{backward, forward, stopped};
use super::{MotorCommand, Robot, State};
use crate::control::checks::pair_sees_wall;
use crate::control::pd::CENTRED_MM;
use crate::control::sensor::SensorFrame;
use crate::mapping::cell::Turn;
use crate::mapping::mission::Motion;

/// Off the centre by more than this (sideways, or along the corridor from a wall ahead), a
/// robot re-centres before it turns, mm.
pub const OFF_CENTRE_MM: i32 = 20;
/// The angle of the sideways move, mrad (25 degrees).
const SIDE_ANGLE_MRAD: i32 = 436;
/// sin and cos of it, per mille.
const SIN_PM: i32 = 423;
const COS_PM: i32 = 906;
/// Duty of the straight moves.
const MOVE_DUTY: u8 = 60;
/// Duty of the spins.
const SPIN_DUTY: u8 = 80;

/// One step of the manoeuvre.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    /// Spin to this heading, mrad.
    Spin(i32),
    /// Drive straight this far (negative: backward), um, holding this heading, mrad.
    Straight(i32, i32),
    /// Drive straight until the wall ahead is 200 mm away, holding this heading.
    ToWall(i32),
}

/// The manoeuvre under way.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Recentre {
    steps: [Option<Step>; 4],
    at: u8,
    /// Encoder distance at the step's start, um.
    from_um: i32,
    settle: u8,
    /// The motion to carry out after.
    then: Option<Motion>,
}

impl Robot {
    /// At rest on a centre, about to `motion`: if it is a turn and the robot stands off the
    /// centre, the manoeuvre that re-centres it first (the state to go to), else `None`.
    pub(super) fn recentre_before(&mut self, f: &SensorFrame, motion: Motion) -> Option<State> {
        let yaw = self.yaw_goal_mrad;
        if !matches!(motion, Motion::Turn(_)) {
            return None;
        }
        let [v1, v2, h1, h2] = f.side_mm.map(|x| x as i32);
        let ok = |a, b| pair_sees_wall(&self.faulty, f, a, b);
        // Sideways offset, positive toward the left wall.
        let left = ok(0, 1).then(|| CENTRED_MM - (v1 + v2) / 2);
        let right = ok(2, 3).then(|| (h1 + h2) / 2 - CENTRED_MM);
        let side = match (left, right) {
            (Some(l), Some(r)) => (l + r) / 2,
            (Some(o), None) | (None, Some(o)) => o,
            (None, None) => 0,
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
        if side.abs() <= OFF_CENTRE_MM && along.abs() <= OFF_CENTRE_MM {
            return None;
        }
        let mut steps = [None; 4];
        let mut n = 0;
        let mut driven_um = 0;
        if side.abs() > OFF_CENTRE_MM {
            // Moving right (side > 0) forward needs the nose turned right.
            let len_um = side.abs() * 1_000_000 / SIN_PM;
            let fwd_room = front - 125 - len_um * COS_PM / 1000 / 1000 > 40;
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
                        -SIDE_ANGLE_MRAD
                    } else {
                        SIDE_ANGLE_MRAD
                    },
                    len_um,
                )
            } else {
                (
                    if side > 0 {
                        SIDE_ANGLE_MRAD
                    } else {
                        -SIDE_ANGLE_MRAD
                    },
                    -len_um,
                )
            };
            if fwd_room || behind_open {
                steps[n] = Some(Step::Spin(yaw + turn));
                steps[n + 1] = Some(Step::Straight(len, yaw + turn));
                steps[n + 2] = Some(Step::Spin(yaw));
                n += 3;
                driven_um = len * COS_PM / 1000;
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
        };
        Some(State::Recentre)
    }

    /// `Recentre`: one step of the manoeuvre a tick; the motion asked for once it is done.
    pub(super) fn recentre(&mut self, f: &SensorFrame, rate: i32) -> (MotorCommand, MotorCommand) {
        let r = &mut self.recentring;
        let Some(step) = r.steps.get(r.at as usize).copied().flatten() else {
            let then = r.then.take().unwrap_or(Motion::Turn(Turn::Straight));
            self.track.s_um = 0;
            self.state = self.start_motion(then);
            return (stopped(), stopped());
        };
        let yaw = self.track.yaw_mrad;
        let hold = |target: i32, v: u8| {
            // Heading held by the gyro: a duty step per 20 mrad off, within a third of v.
            let u = ((target - yaw) / 20).clamp(-(v as i32) / 3, v as i32 / 3);
            (u, v)
        };
        let cmds = match step {
            Step::Spin(target) => {
                let to_go = target - yaw - rate * 60 / 1000;
                if to_go.abs() < 15 || r.settle > 0 {
                    r.settle = r.settle.saturating_add(1);
                    (stopped(), stopped())
                } else if to_go > 0 {
                    (backward(SPIN_DUTY), forward(SPIN_DUTY))
                } else {
                    (forward(SPIN_DUTY), backward(SPIN_DUTY))
                }
            }
            Step::Straight(len, target) => {
                let done = self.track.s_um - r.from_um;
                if (len >= 0 && done >= len) || (len < 0 && done <= len) || r.settle > 0 {
                    r.settle = r.settle.saturating_add(1);
                    (stopped(), stopped())
                } else {
                    let (u, v) = hold(target, MOVE_DUTY);
                    if len >= 0 {
                        (forward((v as i32 - u) as u8), forward((v as i32 + u) as u8))
                    } else {
                        (
                            backward((v as i32 + u) as u8),
                            backward((v as i32 - u) as u8),
                        )
                    }
                }
            }
            Step::ToWall(target) => {
                let gap = f.front_mm as i32 - 200;
                if gap.abs() <= 5 || r.settle > 0 {
                    r.settle = r.settle.saturating_add(1);
                    (stopped(), stopped())
                } else {
                    let (u, v) = hold(target, MOVE_DUTY);
                    if gap > 0 {
                        (forward((v as i32 - u) as u8), forward((v as i32 + u) as u8))
                    } else {
                        (
                            backward((v as i32 + u) as u8),
                            backward((v as i32 - u) as u8),
                        )
                    }
                }
            }
        };
        if r.settle > 8 && rate.abs() < 60 {
            r.at += 1;
            r.settle = 0;
            r.from_um = self.track.s_um;
        }
        cmds
    }
}
