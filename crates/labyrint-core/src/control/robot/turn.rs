//! The turning states (SPEC 4.1): `turn_left`, `turn_right` and `turn_around`, on the spot,
//! measured with the gyro.
//!
//! A turn's target is the heading the walls last gave (the corridor's direction, followed
//! while driving) plus a quarter or half turn, so that small heading errors do not add up
//! from turn to turn. The motors stop early by what the spin-down will still turn, and the
//! robot settles before it decides again.

use super::io::{spin, stopped};
use super::{MotorCommand, Robot, State};
use crate::mapping::cell::Turn;

/// A quarter turn, mrad.
pub(super) const QUARTER_MRAD: i32 = 1571;

/// A turn in quarter turns, counter-clockwise.
pub(super) fn quarters(t: Turn) -> i32 {
    match t {
        Turn::Left => 1,
        Turn::Right => -1,
        Turn::Around => 2,
        Turn::Straight => 0,
    }
}

/// The turn a turning state carries out (`None`: not a turn on the spot).
pub(super) fn turn_of(s: State) -> Option<Turn> {
    match s {
        State::TurnLeft => Some(Turn::Left),
        State::TurnRight => Some(Turn::Right),
        State::TurnAround => Some(Turn::Around),
        _ => None,
    }
}

impl Robot {
    /// Sets up a turn from rest: the state that carries it out.
    pub(super) fn begin_turn(&mut self, t: Turn) -> State {
        let q = quarters(t);
        self.turn_start_mrad = self.track.yaw_mrad;
        self.turn_target_mrad = self.yaw_goal_mrad + q * QUARTER_MRAD;
        self.yaw_goal_mrad = self.turn_target_mrad;
        self.settle = 0;
        match t {
            Turn::Left => State::TurnLeft,
            Turn::Right => State::TurnRight,
            Turn::Around => State::TurnAround,
            Turn::Straight => State::Decide,
        }
    }

    /// The turns: spin until the gyro says the target heading is reached, then settle.
    pub(super) fn turn(&mut self, rate: i32, knock: bool) -> (MotorCommand, MotorCommand) {
        if knock && self.settle == 0 {
            // Knocked while it turns (`anchor::KNOCK_RATE_STEP_MRAD_S`): pushed off the centre
            // the turning body may sweep into a wall, and the gyro may have clipped the knock.
            // Back to the heading the turn began from, the walls' word on it, re-centred, and
            // the turn again, as after a turn that stalled.
            let t = turn_of(self.state).unwrap_or(Turn::Around);
            self.state = self.retry_turn(t);
            return (stopped(), stopped());
        }
        let to_go = self.turn_target_mrad - self.track.yaw_mrad;
        // Stop early by what the spin-down will still turn (about 60 ms at this rate).
        let lead = rate * 60 / 1000;
        let remaining = to_go - lead;
        let done = if self.turn_target_mrad >= self.turn_start_mrad {
            remaining <= 0
        } else {
            remaining >= 0
        };
        if done || self.settle > 0 {
            self.settle = self.settle.saturating_add(1);
            if self.settle > 8 && rate.abs() < 60 {
                self.junction.reset();
                self.state = State::Decide;
            }
            return (stopped(), stopped());
        }
        spin(to_go > 0, self.params.turn_duty)
    }
}

#[cfg(test)]
mod tests {
    use crate::control::robot::{inputs_of, State};
    use crate::mapping::cell::Turn;
    use crate::{Inputs, Mission, Params, Robot, StopRule, Strategy};

    fn spinning(gyro: i16, enc: u16) -> Inputs {
        inputs_of([100; 4], gyro, (1000 - enc, 1000 + enc))
    }

    /// A turn on the spot goes on while the gyro's rate changes as the motors can change it;
    /// a rate that jumps by more (a knock: the gyro clipped it) takes the robot back to the
    /// heading the turn began from, to re-centre and turn again.
    #[test]
    fn a_knock_in_a_turn_starts_it_over_from_a_re_centring() {
        let mut r = Robot::new(
            Mission::new(Strategy::Best, StopRule::Proven),
            Params::default(),
        );
        r.state = r.begin_turn(Turn::Left);
        // Spinning up (the rate a frame at most what the motors give, 60 ms time constant),
        // and stopped dead by a wall: not knocks.
        for (i, gyro) in [0, 800, 1500, 2000, 2500, 2700, 0, 800]
            .into_iter()
            .enumerate()
        {
            r.step(&spinning(gyro, 5 * i as u16));
            assert_eq!(
                r.state,
                State::TurnLeft,
                "a turn broken off at {gyro} mrad/s"
            );
        }
        assert!(!r.anchor.knocked);
        // Knocked the other way: -8.7 rad/s, the gyro's full scale.
        r.step(&spinning(-8727, 40));
        assert_eq!(r.state, State::Recentre);
        assert!(r.anchor.knocked);
    }
}
