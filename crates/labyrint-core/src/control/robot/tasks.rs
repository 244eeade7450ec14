//! The states around the driving: `idle` before the start, `decide` at rest on a centre,
//! the tasks' actions at the ends of the way (`pick_up` at the start, `drop` in the goal),
//! and `manual` (SPEC 1, 4.1).

use super::drive::observe;
use super::io::{backward, forward, spin, stopped};
use super::{Inputs, ManualCommand, MotorCommand, Robot, State, Telemetry, LOOK_AGAIN_TICKS};
use crate::control::checks::{blind, unsure_sides};
use crate::control::sensor::{SensorFrame, T_S_MS};
use core::task::Poll;

/// Samples of the gyro at rest before the robot sets off: 2 s. The mean of `n` samples
/// of a gyro with 5 mrad/s of noise misses its bias by 5 / sqrt(n) mrad/s, and over open
/// floor (no wall to take the heading from) the heading drifts by that: 1.6 mrad/s after
/// the 10 samples a start pressed 0.2 s after power-on gave, 0.5 after these.
pub const CALIBRATION_SAMPLES: i32 = 100;

impl Robot {
    /// `Idle`: measure the gyro's bias at rest until the start button, and after it until
    /// [`CALIBRATION_SAMPLES`] are in (a start pressed at once waits for them).
    pub(super) fn idle(&mut self, inputs: &Inputs) -> (MotorCommand, MotorCommand) {
        self.track.sample_bias(inputs.frame.gyro_mrad_s);
        self.start_pressed |= inputs.start;
        if self.start_pressed && self.track.bias_samples() >= CALIBRATION_SAMPLES {
            self.start_pressed = false;
            self.track.start();
            self.yaw_goal_mrad = 0;
            self.state = State::Decide;
        }
        (stopped(), stopped())
    }

    /// `decide`: at rest on a centre, read the walls and ask the mission.
    pub(super) fn decide(
        &mut self,
        f: &SensorFrame,
        tele: &mut Telemetry,
    ) -> (MotorCommand, MotorCommand) {
        // At rest: the decision may take a few ticks (see `Mission::begin`).
        let (obs, poll) = match self.planning {
            Some(obs) => (obs, self.mission.resume()),
            None if self.look_wait > 0 => {
                // Looking again: standing still a while before the second reading.
                self.look_wait -= 1;
                return (stopped(), stopped());
            }
            None => {
                // Too near a side wall to turn or steer: ease off it first, once.
                if !self.eased {
                    if let Some(s) = self.ease_off(f) {
                        self.eased = true;
                        self.rolled = false;
                        self.state = s;
                        return (stopped(), stopped());
                    }
                }
                // At rest on a centre: the heading from the walls, and the stalls forgiven.
                self.align_at_rest(f);
                self.cell_reached();
                self.anchor.knocked = false;
                // On a centre both sensors of a side face the same neighbour: where they
                // disagree one of them is wrong (dead, stuck, not yet found so), and that side
                // is not written into the map.
                let (bl, br) = blind(&self.faulty);
                let (ul, ur) = unsure_sides(&self.faulty, f);
                let blind = (bl || ul, br || ur);
                let obs = observe(f, 0, blind);
                // What contradicts the map is looked at again before the map changes: a
                // second reading after LOOK_AGAIN_TICKS (a glitch, a sensor out for a
                // moment, has passed by then); the second reading is handed in.
                // So is a side a working pair cannot tell (a sensor out for a moment, not yet
                // found so): before the strategy turns to look at it with the front sensor,
                // a turn on the spot where the robot was placed (off its centre).
                let unsure = (ul && !bl) || (ur && !br);
                if !self.looked_again && (unsure || self.mission.contradicts(&obs)) {
                    self.looked_again = true;
                    self.look_wait = LOOK_AGAIN_TICKS;
                    return (stopped(), stopped());
                }
                self.looked_again = false;
                self.planning = Some(obs);
                (obs, self.mission.begin(&obs))
            }
        };
        if let Poll::Ready(r) = poll {
            self.planning = None;
            match r {
                Ok(motion) => {
                    tele.decision = Some((obs, motion));
                    let rolled = core::mem::take(&mut self.rolled);
                    self.state = match self.recentre_before(f, motion, rolled) {
                        Some(s) => s,
                        None => self.start_motion(motion),
                    };
                }
                Err(e) => self.fail(e),
            }
        }
        (stopped(), stopped())
    }

    /// `pick_up`: wait for the package-loaded button (re-measuring the gyro's bias).
    pub(super) fn pick_up(&mut self, inputs: &Inputs) -> (MotorCommand, MotorCommand) {
        self.wait_steps = self.wait_steps.saturating_add(1);
        if inputs.loaded && self.wait_steps > 5 {
            self.state = State::Decide;
        }
        (stopped(), stopped())
    }

    /// `drop`: release the package (half a second), then go on.
    pub(super) fn drop_package(&mut self) -> (MotorCommand, MotorCommand) {
        self.wait_steps = self.wait_steps.saturating_add(1);
        if self.wait_steps as u32 * T_S_MS >= 500 {
            self.state = State::Decide;
        }
        (stopped(), stopped())
    }

    pub(super) fn manual_drive(&mut self) -> (MotorCommand, MotorCommand) {
        match self.manual {
            ManualCommand::Forward(d) => (forward(d), forward(d)),
            ManualCommand::Back(d) => (backward(d), backward(d)),
            ManualCommand::Left(d) => spin(true, d),
            ManualCommand::Right(d) => spin(false, d),
            ManualCommand::Stop => (stopped(), stopped()),
        }
    }
}
