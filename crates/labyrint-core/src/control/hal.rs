//! The hardware the control module needs, behind one small trait, implemented twice: by the
//! firmware on the ATmega1284P's registers and by the physics simulator on its world.
//!
//! [`control_step`] is the whole of one tick on either: take the PC's commands, the sensor
//! module's frame and the buttons, run [`Robot::step`], set the motors, send the telemetry.
//! The PC link comes in as a [`PcLink`] (implemented by [`crate::link::remote::RemoteLink`]),
//! so that the control module does not depend on the link that reports on it.

use crate::control::robot::{Inputs, MotorCommand, Output, Robot};
use crate::control::sensor::SensorFrame;
use crate::control::settings::{self, Request};

/// What the chip measured, for the telemetry: of this step so far, of the whole previous
/// tick, and counts since reset. All 0 where there is no chip to measure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ChipStats {
    /// Timer ticks (x 64 cycles) from this tick's start to the motors being set: the sensor
    /// frame and `Robot::step`.
    pub step_ticks: u16,
    /// Bytes of stack never touched.
    pub stack_free: u16,
    /// The previous tick, whole, CPU cycles: from its start (the timer's period) to the end
    /// of all the main loop did before it waited again (commands, frame, step, motors,
    /// telemetry, the stack check).
    pub tick_cycles: u32,
    /// The longest whole tick since reset, CPU cycles.
    pub tick_max_cycles: u32,
    /// Ticks since reset whose work ran past the start of the next one.
    pub tick_overruns: u16,
    /// Timer periods since reset that passed with no step at all.
    pub ticks_missed: u16,
    /// Telemetry frames since reset that the chip dropped for want of room to send them.
    pub frames_dropped: u16,
    /// Why the chip last reset: MCUSR at boot (bit 0 power-on, 1 external, 2 brown-out, 3
    /// watchdog, 4 JTAG).
    pub reset_cause: u8,
    /// Sensor-link frames since reset that failed their CRC.
    pub sensor_corrupt: u16,
    /// Ticks since reset that came without a sensor-link frame.
    pub sensor_lost: u16,
    /// A settings block is still being written to the EEPROM.
    pub saving: bool,
}

/// The robot's end of the PC link, as one tick uses it.
pub trait PcLink {
    /// One byte from the PC: a complete good command frame is carried out at once.
    fn receive(&mut self, byte: u8, robot: &mut Robot);
    /// The PC's buttons: (start, package loaded).
    fn buttons(&self) -> (bool, bool);
    /// The telemetry of the step that took `inputs` and gave `out`, one frame at a time to
    /// `send`; then the step is over for the link.
    fn telemetry(
        &mut self,
        robot: &Robot,
        inputs: &Inputs,
        out: &Output,
        chip: ChipStats,
        send: impl FnMut(&[u8]),
    );
    /// What the PC asked of the settings since the last call, once.
    fn settings_request(&mut self) -> Option<Request> {
        None
    }
}

/// What the control module reads and drives.
pub trait Hardware {
    /// The sensor module's newest complete frame, if one came since the last call.
    fn sensor_frame(&mut self) -> Option<SensorFrame>;
    /// The buttons: (autonomous start, package loaded), pressed = true.
    fn buttons(&mut self) -> (bool, bool);
    /// Sets both motors' PWM duty and direction.
    fn set_motors(&mut self, left: MotorCommand, right: MotorCommand);
    /// The next byte that came over the PC link, if any.
    fn pc_byte(&mut self) -> Option<u8> {
        None
    }
    /// Sends bytes over the PC link (one protocol frame at a time).
    fn send_pc(&mut self, bytes: &[u8]);
    /// Keeps a settings block over a power cycle (the firmware: its EEPROM, a byte a tick);
    /// [`control_step`] hands it the block of the settings in force when the PC asks to
    /// save them, and a blank one when it asks for the defaults. Nowhere to keep it: nothing.
    fn store_settings(&mut self, block: &[u8; settings::LEN]) {
        let _ = block;
    }
    /// What the chip measured (all 0 where there is no chip), read once a step, after the
    /// motors are set and before the telemetry is sent.
    fn chip_stats(&mut self) -> ChipStats {
        ChipStats::default()
    }
}

/// One tick: the PC's commands and the sensor frame in, the buttons read (the PC's count as
/// pressed too), one robot step, motors and telemetry out. `None` (motors untouched) if no
/// sensor frame has come; the robot is told ([`Robot::frame_missed`]), so that its yaw
/// integrates the next frame's rate over both ticks.
pub fn control_step<H: Hardware, L: PcLink>(
    robot: &mut Robot,
    link: &mut L,
    hw: &mut H,
) -> Option<Output> {
    while let Some(b) = hw.pc_byte() {
        link.receive(b, robot);
    }
    match link.settings_request() {
        Some(Request::Save) => hw.store_settings(&settings::encode(robot.params())),
        Some(Request::Restore) => hw.store_settings(&settings::BLANK),
        None => {}
    }
    let Some(frame) = hw.sensor_frame().filter(|f| robot.plausible(f)) else {
        // Lost on the link, or late, or corrupted past the CRC into what cannot be: the next
        // frame's gyro reading stands for both ticks.
        robot.frame_missed();
        return None;
    };
    let (start, loaded) = hw.buttons();
    let (pc_start, pc_loaded) = link.buttons();
    let inputs = Inputs {
        frame,
        start: start || pc_start,
        loaded: loaded || pc_loaded,
    };
    let out = robot.step(&inputs);
    hw.set_motors(out.left, out.right);
    let chip = hw.chip_stats();
    link.telemetry(robot, &inputs, &out, chip, |bytes| hw.send_pc(bytes));
    Some(out)
}

/// A [`Hardware`] that plays back one tick's inputs given in advance and keeps what the
/// step set: for tests, property tests and fuzzing, which drive `control_step` with made-up
/// frames, buttons and PC-link bytes.
#[derive(Clone, Debug, Default)]
pub struct Scripted<'a> {
    /// The sensor frame this tick brings (`None`: lost).
    pub frame: Option<SensorFrame>,
    /// The buttons: (start, package loaded).
    pub buttons: (bool, bool),
    /// PC-link bytes still to come.
    pub pc: &'a [u8],
    /// The motors as the step set them, if it did.
    pub motors: Option<(MotorCommand, MotorCommand)>,
}

impl Hardware for Scripted<'_> {
    fn sensor_frame(&mut self) -> Option<SensorFrame> {
        self.frame.take()
    }
    fn buttons(&mut self) -> (bool, bool) {
        self.buttons
    }
    fn set_motors(&mut self, left: MotorCommand, right: MotorCommand) {
        self.motors = Some((left, right));
    }
    fn pc_byte(&mut self) -> Option<u8> {
        let (&b, rest) = self.pc.split_first()?;
        self.pc = rest;
        Some(b)
    }
    /// Telemetry goes nowhere.
    fn send_pc(&mut self, _: &[u8]) {}
}
