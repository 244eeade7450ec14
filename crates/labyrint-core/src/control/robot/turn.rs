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
    pub(super) fn turn(&mut self, rate: i32) -> (MotorCommand, MotorCommand) {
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
