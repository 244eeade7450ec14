//! What goes into the robot's step and what comes out (SPEC 3, 4.1): the frame with the
//! buttons, the settings a user tunes, the motor commands and the telemetry.

use crate::control::junction::DEFAULT_THRESHOLD_MM_S;
use crate::control::pd::{Gains, PdTerms};
use crate::control::robot::{Mode, State};
use crate::control::sensor::Geometry;
use crate::control::sensor::SensorFrame;
use crate::mapping::cell::{Cell, Heading};
use crate::mapping::failure::Failure;
use crate::mapping::mission::{Motion, Task};
use crate::mapping::observe::Observation;

/// Manual drive commands (from the PC link).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ManualCommand {
    /// Both motors forward at this duty.
    Forward(u8),
    /// Both motors backward at this duty.
    Back(u8),
    /// Spin left at this duty.
    Left(u8),
    /// Spin right at this duty.
    Right(u8),
    /// Motors off.
    Stop,
}

/// Settings a user tunes (SPEC 4.2: the gains are found by experiment).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Params {
    /// The PD gains.
    pub gains: Gains,
    /// Cruise speed, mm/s: exploring (the search speed).
    pub speed_mm_s: u32,
    /// Cruise speed on a known route (returning, delivering, going home), mm/s: the straights
    /// are run at it and braked at `brake_mm_s2` for where they end.
    pub run_speed_mm_s: u32,
    /// Acceleration, mm/s^2.
    pub accel_mm_s2: u32,
    /// Braking, mm/s^2.
    pub brake_mm_s2: u32,
    /// Junction threshold on `Dx_v`, `Dx_h`, mm/s.
    pub junction_mm_s: u32,
    /// Duty of both motors when turning on the spot.
    pub turn_duty: u8,
    /// Heading hold in `step_forward`: duty steps per radian of heading error.
    pub heading_gain: i32,
    /// Duty below which the motors do not turn (feed-forward).
    pub dead_duty: u8,
    /// Wheel speed at full duty, mm/s (feed-forward).
    pub full_speed_mm_s: u32,
    /// The robot's sensor spacing, side offset, encoder scale and wheel track.
    pub geometry: Geometry,
    /// Quarter turns on known routes driven as arcs in motion (`control::robot::arc`; not in
    /// a build without the `arcs` feature); on for the built-in robot (the default); off,
    /// every turn is a stop and a turn on the spot.
    pub arc_turns: bool,
}

impl Params {
    /// The cruise speeds any robot may be set to, mm/s: from 50 (below it a wall edge changes
    /// the side readings too slowly for the junction detector's rate threshold: `--speed 20`
    /// saw no goal) to the fastest motors a robot description may give. One robot's own
    /// range ends at its wheels' speed at full duty ([`Params::speed_range`]).
    pub const SPEED_MM_S: core::ops::RangeInclusive<u32> = 50..=3000;

    /// The cruise speeds this robot may be set to, mm/s: from 50 to its wheels' speed at full
    /// duty (600 for the built-in robot), above which the motors cannot follow.
    pub fn speed_range(&self) -> core::ops::RangeInclusive<u32> {
        *Self::SPEED_MM_S.start()..=self.full_speed_mm_s.min(*Self::SPEED_MM_S.end())
    }
    /// The run speeds this robot may be set to, mm/s: from its cruise speed (the known
    /// routes are never slower than exploring) to 9/10 of its wheels' speed at full duty,
    /// which leaves the PD law a tenth of the motors' authority.
    pub fn run_speed_range(&self) -> core::ops::RangeInclusive<u32> {
        let top = self.full_speed_mm_s.min(*Self::SPEED_MM_S.end()) * 9 / 10;
        self.speed_mm_s..=top.max(self.speed_mm_s)
    }
    /// The accelerations and brakings a user may set, mm/s^2 (as a robot description and
    /// the command line).
    pub const ACCEL_MM_S2: core::ops::RangeInclusive<u32> = 100..=5000;
    /// The turn duties this robot may be set to: from 10 above its motors' dead band (below
    /// it a turn on the spot barely moves) to 255.
    pub fn turn_duty_range(&self) -> core::ops::RangeInclusive<u8> {
        self.dead_duty.saturating_add(10)..=255
    }
    /// The K_P a user may set, Q8 (as the station's slider).
    pub const K_P: core::ops::RangeInclusive<i16> = 0..=1200;
    /// The K_D a user may set, Q8 (as the station's slider).
    pub const K_D: core::ops::RangeInclusive<i16> = 0..=2400;

    /// The robot's geometry: the compiled-in robot's as a constant where there is one (on the
    /// chip: the step then multiplies and divides by constants), else this field.
    #[inline(always)]
    pub fn geometry(&self) -> Geometry {
        geometry(self.geometry)
    }
}

/// The robot compiled in (the firmware's, see the crate's `build.rs`): `BUILT`, its settings,
/// and `BUILT_UBRR`, its links' baud-rate registers; `None` on the PC.
pub mod built {
    #[allow(unused_imports)] // used by a compiled-in robot's constants
    use super::{Gains, Geometry, Params};
    include!(concat!(env!("OUT_DIR"), "/robot.rs"));
}

/// `g`, or the compiled-in robot's geometry as a constant where there is one (for code out
/// of line, which a `Params` does not reach).
#[inline(always)]
pub fn geometry(g: Geometry) -> Geometry {
    match built::BUILT {
        Some(p) => p.geometry,
        None => g,
    }
}

impl Default for Params {
    /// The compiled-in robot's settings where there is one, else the default robot's.
    fn default() -> Self {
        if let Some(p) = built::BUILT {
            return p;
        }
        Params {
            gains: Gains::default(),
            speed_mm_s: 300,
            run_speed_mm_s: 540,
            accel_mm_s2: 600,
            brake_mm_s2: 900,
            junction_mm_s: DEFAULT_THRESHOLD_MM_S,
            turn_duty: 90,
            heading_gain: 400,
            dead_duty: 20,
            full_speed_mm_s: 600,
            geometry: Geometry::DEFAULT,
            arc_turns: true,
        }
    }
}

/// A spin on the spot at `duty`: the nose to the left (the yaw rising) or to the right.
pub(super) fn spin(left: bool, duty: u8) -> (MotorCommand, MotorCommand) {
    if left {
        (backward(duty), forward(duty))
    } else {
        (forward(duty), backward(duty))
    }
}

/// Duty of the spins on the spot of the re-centring and the ease.
pub(super) const SPIN_DUTY: u8 = 80;

/// One motor's command: an 8-bit PWM duty and a direction bit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MotorCommand {
    /// PWM duty.
    pub duty: u8,
    /// Direction bit: forward when set.
    pub forward: bool,
}

/// Buttons and link commands that come with a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Inputs {
    /// The sensor module's frame.
    pub frame: SensorFrame,
    /// The autonomous-start button is pressed.
    pub start: bool,
    /// The package-loaded button is pressed.
    pub loaded: bool,
}

/// What the control module tells the world each step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Telemetry {
    /// Mode.
    pub mode: Mode,
    /// Task of the mission.
    pub task: Task,
    /// State.
    pub state: State,
    /// The cell the robot is in or heading for, map terms.
    pub cell: Cell,
    /// Its heading, map terms.
    pub heading: Heading,
    /// The PD law's terms this step.
    pub pd: PdTerms,
    /// Distance past the last cell centre, mm.
    pub s_mm: i32,
    /// A junction edge was detected this step (left, right).
    pub junction: (bool, bool),
    /// The observation and motion of a decision taken this step.
    pub decision: Option<(Observation, Motion)>,
    /// Why the mission failed, if it did.
    pub failure: Option<Failure>,
    /// Manual mode stopped the motors: the link went quiet ([`crate::control::robot::LINK_TIMEOUT_MS`]).
    pub link_lost: bool,
}

/// The step function's answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Output {
    /// Left motor.
    pub left: MotorCommand,
    /// Right motor.
    pub right: MotorCommand,
    /// Telemetry.
    pub telemetry: Telemetry,
}

/// The duty that the feed-forward model gives for a wheel speed.
pub(super) fn duty_for(p: &Params, v_mm_s: i32) -> u8 {
    if v_mm_s <= 0 {
        return 0;
    }
    let span = 255 - p.dead_duty as i32;
    (p.dead_duty as i32 + v_mm_s * span / p.full_speed_mm_s.max(1) as i32).clamp(0, 255) as u8
}

/// The wheel speed the feed-forward model gives for a duty, mm/s ([`duty_for`] inverted: 0
/// in the dead band).
pub(super) fn speed_for(p: &Params, duty: u8) -> i32 {
    let over = duty.saturating_sub(p.dead_duty) as i32;
    let span = (255 - p.dead_duty as i32).max(1);
    over * p.full_speed_mm_s as i32 / span
}

/// Both motors off.
pub(super) const fn stopped() -> MotorCommand {
    MotorCommand {
        duty: 0,
        forward: true,
    }
}

/// A motor forward at `duty`.
pub(super) const fn forward(duty: u8) -> MotorCommand {
    MotorCommand {
        duty,
        forward: true,
    }
}

/// A motor backward at `duty`.
pub(super) const fn backward(duty: u8) -> MotorCommand {
    MotorCommand {
        duty,
        forward: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duty_feed_forward_never_overflows() {
        let p = Params::default();
        assert_eq!(duty_for(&p, 0), 0);
        assert_eq!(duty_for(&p, 10_000), 255);
        assert_eq!(duty_for(&p, 300) as u32, 20 + 300 * 235 / 600);
    }
}
