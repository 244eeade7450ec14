//! Stalls and contacts noticed, the way ArduPilot Rover's crash check does it: the motors
//! are driven well above their dead band while the encoders barely move (each driven wheel
//! under a quarter of the travel its duty gives), for 2 s. The
//! robot then backs off (`State::Recover`), takes its heading from the walls if it can, and
//! tries the motion again; after [`MAX_TRIES`] stalls before reaching the next cell it stops
//! with [`Failure::Stalled`], never by running into a time limit.
//!
//! Also here: the heading taken from the side walls at rest ([`Robot::align_at_rest`]), used
//! at every decision on a centre, so that a robot placed askew, or knocked, turns from the
//! corridor's direction and not from wherever the gyro last pointed.

use super::ease::TIGHT_MM;
use super::io::{backward, stopped};
use super::{MotorCommand, Robot, State};
use crate::control::checks::pair_sees_wall;
use crate::control::sensor::SensorFrame;
use crate::mapping::failure::Failure;

/// Ticks of stall (2 s at 20 ms) that make a stall.
pub const STALL_TICKS: u8 = 100;
/// A tick is stalled when a motor's duty is above this ...
const STALL_DUTY: u8 = 50;
/// ... and each such wheel travelled less than a quarter of what its duty gives, or less
/// than this, um (50 mm/s).
const STALL_TRAVEL_UM: i32 = 1_000;
/// The most `e_theta = 2 d theta` the walls at rest may give, mm (some 25 degrees).
pub const ALIGN_MAX_MM: i32 = 100;
/// Stalls allowed before the next cell is reached; the next one fails the mission.
pub const MAX_TRIES: u8 = 3;
/// Backing off: this many ticks at this duty (some 60 mm).
const BACK_TICKS: u8 = 25;
const BACK_DUTY: u8 = 70;

/// What the stall check remembers.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Stall {
    /// Stalled ticks in a row.
    ticks: u8,
    /// Stalls since the last cell reached.
    pub(super) tries: u8,
    /// Ticks of backing off done.
    back: u8,
    /// The state to go back to.
    resume: Option<State>,
}

impl Robot {
    /// One tick of the stall check in a state that drives the motors: `cmds` are this tick's
    /// commands, `wheels_um` the two wheels' travel this tick (absolute, summed). Returns the
    /// commands to use: these, or backing off once a stall is found.
    pub(super) fn check_stall(
        &mut self,
        cmds: (MotorCommand, MotorCommand),
        wheels_um: (i32, i32),
    ) -> (MotorCommand, MotorCommand) {
        // A wheel is held when its duty is well above the dead band and it travelled less
        // than a quarter of what that duty gives (and under 1 mm).
        let held = |duty: u8, um: i32| {
            duty > STALL_DUTY && um < STALL_TRAVEL_UM.max(self.duty_travel_um(duty) / 4)
        };
        let (l, r) = (cmds.0.duty, cmds.1.duty);
        let stalled = (l > STALL_DUTY || r > STALL_DUTY)
            && (held(l, wheels_um.0) || l <= STALL_DUTY)
            && (held(r, wheels_um.1) || r <= STALL_DUTY);
        if stalled {
            self.stall.ticks = self.stall.ticks.saturating_add(1);
        } else {
            self.stall.ticks = 0;
        }
        if self.stall.ticks < STALL_TICKS {
            return cmds;
        }
        self.stall.ticks = 0;
        self.stall.tries += 1;
        if self.stall.tries > MAX_TRIES {
            self.fail(Failure::Stalled {
                cell: self.mission.pose().0,
                tries: MAX_TRIES,
            });
            return (stopped(), stopped());
        }
        self.stall.back = 0;
        self.stall.resume = Some(self.state);
        self.state = State::Recover;
        (stopped(), stopped())
    }

    /// A wheel's travel in one tick at `duty`, um, by the feed-forward's model.
    fn duty_travel_um(&self, duty: u8) -> i32 {
        super::io::speed_for(&self.params, duty) * crate::control::sensor::T_S_MS as i32
    }

    /// A new cell is reached: the stalls before it are forgiven.
    pub(super) fn cell_reached(&mut self) {
        self.stall.tries = 0;
    }

    /// `Recover`: back off, then take the heading from the walls and try the motion again
    /// (from rest: the speed profile starts over, a turn goes on to its target).
    pub(super) fn recover(&mut self, f: &SensorFrame) -> (MotorCommand, MotorCommand) {
        self.stall.back += 1;
        if self.stall.back <= BACK_TICKS {
            return (backward(BACK_DUTY), backward(BACK_DUTY));
        }
        if self.stall.back <= BACK_TICKS + 10 {
            // Let the wheels run down.
            return (stopped(), stopped());
        }
        let resume = self.stall.resume.take().unwrap_or(State::Decide);
        self.state = match (super::turn::turn_of(resume), resume) {
            (Some(t), _) => self.retry_turn(t),
            (None, other) => {
                self.align_at_rest(f);
                self.v_ref_mm_s = 0;
                self.junction.reset();
                other
            }
        };
        (stopped(), stopped())
    }

    /// At rest: the corridor's direction from the side walls, where both sensors of a side
    /// work and see a wall (`e_theta = -2 d theta` for the pair, doubled for one side alone).
    pub(super) fn align_at_rest(&mut self, f: &SensorFrame) {
        let [v1, v2, h1, h2] = f.side_mm.map(|x| x as i32);
        // A pair at the sensors' near end reads no angle (both stand at 40 mm).
        let ok = |a: usize, b: usize| {
            pair_sees_wall(&self.faulty, f, a, b)
                && f.side_mm[a] > TIGHT_MM
                && f.side_mm[b] > TIGHT_MM
        };
        let e_theta = match (ok(0, 1), ok(2, 3)) {
            (true, true) => (v1 - v2) + (h1 - h2),
            (true, false) => 2 * (v1 - v2),
            (false, true) => 2 * (h1 - h2),
            (false, false) => return,
        };
        // Up to some 25 degrees (a knock turns the robot by up to 20, a placement by 15):
        // more is no wall beside a straight corridor, or a sensor frozen at another wall's
        // reading and not yet found so (30 degrees let one turn a robot into a wall).
        if e_theta.abs() <= ALIGN_MAX_MM {
            self.yaw_goal_mrad =
                self.track.yaw_mrad + e_theta * 1000 / self.params.geometry().two_d_mm();
        }
    }
}
