//! The hardware the control module needs, behind one small trait, implemented twice: by the
//! firmware on the ATmega1284P's registers and by the physics simulator on its world.
//!
//! [`control_step`] is the whole of one tick on either: take the sensor module's frame and
//! the buttons, run [`Robot::step`], set the motors, send the status frame.

use crate::link::Status;
use crate::mission::Phase;
use crate::robot::{Inputs, MotorCommand, Output, Robot};
use crate::sensor::SensorFrame;

/// What the control module reads and drives.
pub trait Hardware {
    /// The sensor module's newest complete frame, if one came since the last call.
    fn sensor_frame(&mut self) -> Option<SensorFrame>;
    /// The buttons: (autonomous start, package loaded), pressed = true.
    fn buttons(&mut self) -> (bool, bool);
    /// Sets both motors' PWM duty and direction.
    fn set_motors(&mut self, left: MotorCommand, right: MotorCommand);
    /// Sends the status frame on the PC link.
    fn send_status(&mut self, status: &Status);
    /// CPU cycles / 64 spent in this tick so far (0 where there is no CPU to count).
    fn step_ticks(&mut self) -> u16 {
        0
    }
    /// Bytes of stack never touched (0 where not measured).
    fn stack_free(&mut self) -> u16 {
        0
    }
}

/// One tick: frame and buttons in, motors and status out. `None` (motors untouched) if no
/// sensor frame has come.
pub fn control_step<H: Hardware>(robot: &mut Robot, hw: &mut H) -> Option<Output> {
    let frame = hw.sensor_frame()?;
    let (start, loaded) = hw.buttons();
    let out = robot.step(&Inputs {
        frame,
        start,
        loaded,
    });
    hw.set_motors(out.left, out.right);
    let t = out.telemetry;
    let phase = Phase::ALL
        .iter()
        .position(|&p| p == robot.mission().phase())
        .unwrap_or(0) as u8;
    let status = Status {
        left: (out.left.duty, out.left.forward),
        right: (out.right.duty, out.right.forward),
        junction: t.junction,
        state: t.state as u8,
        task: t.task as u8,
        phase,
        cell: t.cell.index() as u16,
        step_ticks: hw.step_ticks(),
        stack_free: hw.stack_free(),
    };
    hw.send_status(&status);
    Some(out)
}
