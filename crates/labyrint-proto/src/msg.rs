//! The messages. Codes of modes, tasks, states and phases are those of `labyrint-core`
//! (`State::ALL` order and so on); this crate depends on nothing, so the chip links only what
//! it uses.

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// A cell field that holds no cell.
pub const NO_CELL: u16 = 0xFFFF;

/// Robot to PC: telemetry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
pub enum ToPc {
    /// Alive; the robot's clock.
    Heartbeat {
        /// Milliseconds since power-up.
        t_ms: u32,
    },
    /// The sensor module's frame of this step.
    Sensors {
        /// Side distances `[x_v1, x_v2, x_h1, x_h2]`, mm.
        side_mm: [u16; 4],
        /// Forward distance, mm.
        front_mm: u16,
        /// Yaw rate, mrad/s.
        gyro_mrad_s: i16,
        /// Left encoder, ticks (wrapping).
        enc_left: u16,
        /// Right encoder, ticks (wrapping).
        enc_right: u16,
        /// The floor sensor sees the goal.
        on_goal: bool,
    },
    /// Mode, task, state, pose and the phase clock.
    Status {
        /// 0 autonomous, 1 manual.
        mode: u8,
        /// Task code (Explore, Return, PickUp, Deliver, Done).
        task: u8,
        /// State code.
        state: u8,
        /// Mission phase code (Explore, Return, PickUp, Deliver, ReturnHome).
        phase: u8,
        /// The robot's map cell.
        cell: u16,
        /// Heading code (north, east, south, west).
        heading: u8,
        /// The goal's map cell, or [`NO_CELL`].
        goal: u16,
        /// The cell the planner is heading for, or [`NO_CELL`].
        target: u16,
        /// Manual mode stopped the motors: no command or heartbeat for too long.
        link_lost: bool,
        /// 0, or the failure's code.
        failure: u8,
        /// Milliseconds of the mission so far: the phases' sum, so it stops when the mission ends.
        mission_ms: u32,
    },
    /// The controller's terms and the motor duties.
    Control {
        /// `e_x`, mm.
        e_x: i16,
        /// `e_theta`, mm.
        e_theta: i16,
        /// `u`, duty steps.
        u: i16,
        /// Left duty, signed: positive forward.
        duty_left: i16,
        /// Right duty, signed.
        duty_right: i16,
    },
    /// One row of the robot's map: the seed's bytes (knowledge and flood numbers).
    MapRow {
        /// Row 0..32.
        row: u8,
        /// Its 32 bytes.
        bytes: [u8; 32],
    },
    /// The tunable settings in force.
    Gains {
        /// `K_P`, Q8.
        k_p: i16,
        /// `K_D`, Q8.
        k_d: i16,
        /// Cruise speed, mm/s.
        speed_mm_s: u16,
        /// Junction threshold, mm/s.
        junction_mm_s: u16,
        /// Cruise speed on known routes, mm/s (0 in recordings made before it was sent).
        #[cfg_attr(feature = "serde", serde(default))]
        run_speed_mm_s: u16,
        /// Acceleration, mm/s^2 (0 in recordings made before it was sent).
        #[cfg_attr(feature = "serde", serde(default))]
        accel_mm_s2: u16,
        /// Braking, mm/s^2 (0 in recordings made before it was sent).
        #[cfg_attr(feature = "serde", serde(default))]
        brake_mm_s2: u16,
        /// Duty of the turns on the spot (0 in recordings made before it was sent).
        #[cfg_attr(feature = "serde", serde(default))]
        turn_duty: u8,
    },
    /// The robot's side of the link: command frames taken and dropped.
    LinkStats {
        /// Frames decoded and acted on.
        rx_ok: u16,
        /// Malformed frames dropped.
        rx_dropped: u16,
    },
    /// Time spent in each phase of the mission so far, ms.
    PhaseTimes {
        /// Exploring.
        explore_ms: u32,
        /// Back to the start after exploring.
        return_ms: u32,
        /// Loading at the start.
        pickup_ms: u32,
        /// To the goal with the package.
        deliver_ms: u32,
        /// Back to the start after the drop.
        home_ms: u32,
    },
    /// The last frame of every control step: what the chip measured of it, of the whole
    /// previous tick, and counts since reset (all 0 off the chip).
    Chip {
        /// Timer ticks (x 64 CPU cycles) from the tick's start to the motors being set.
        step_ticks: u16,
        /// Bytes of stack never touched.
        stack_free: u16,
        /// Junction edges detected this step: left.
        junction_left: bool,
        /// Junction edges detected this step: right.
        junction_right: bool,
        /// The previous tick, whole (everything the main loop did in it), CPU cycles.
        #[cfg_attr(feature = "serde", serde(default))]
        tick_cycles: u32,
        /// The longest whole tick since reset, CPU cycles.
        #[cfg_attr(feature = "serde", serde(default))]
        tick_max_cycles: u32,
        /// Ticks since reset whose work ran past the next tick's start.
        #[cfg_attr(feature = "serde", serde(default))]
        tick_overruns: u16,
        /// Timer periods since reset with no step.
        #[cfg_attr(feature = "serde", serde(default))]
        ticks_missed: u16,
        /// Telemetry frames since reset dropped on the chip (no room to send them); each is
        /// also a gap in the sequence numbers.
        #[cfg_attr(feature = "serde", serde(default))]
        frames_dropped: u16,
        /// Why the chip last reset: its MCUSR at boot (bit 0 power-on, 1 external, 2
        /// brown-out, 3 watchdog, 4 JTAG; 0 where there is no chip).
        #[cfg_attr(feature = "serde", serde(default))]
        reset_cause: u8,
        /// Sensor-link frames since reset that failed their CRC.
        #[cfg_attr(feature = "serde", serde(default))]
        sensor_corrupt: u16,
        /// Ticks since reset that came without a sensor-link frame.
        #[cfg_attr(feature = "serde", serde(default))]
        sensor_lost: u16,
    },
    /// Where the settings in force came from (`labyrint_core::control::settings::Source`:
    /// 0 defaults, nothing saved; 1 saved on the robot; 2 defaults, the saved ones damaged;
    /// 3 defaults, restored).
    Settings {
        /// The source's code.
        source: u8,
        /// A save is being written.
        saving: bool,
    },
}

/// A manual drive direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
pub enum Drive {
    /// Both wheels forward.
    Forward,
    /// Both wheels back.
    Back,
    /// Spin left on the spot.
    Left,
    /// Spin right on the spot.
    Right,
    /// Motors off.
    Stop,
}

impl Drive {
    const ALL: [Drive; 5] = [
        Drive::Forward,
        Drive::Back,
        Drive::Left,
        Drive::Right,
        Drive::Stop,
    ];
}

/// PC to robot: commands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
pub enum ToRobot {
    /// Switch mode.
    SetMode {
        /// Manual (else autonomous).
        manual: bool,
    },
    /// Manual drive.
    Drive {
        /// Which way.
        motion: Drive,
        /// Duty 0..=255.
        speed: u8,
    },
    /// New PD gains.
    SetGains {
        /// `K_P`, Q8.
        k_p: i16,
        /// `K_D`, Q8.
        k_d: i16,
    },
    /// New cruise speed.
    SetSpeed {
        /// mm/s.
        mm_s: u16,
    },
    /// New cruise speed on known routes (from the cruise speed to 9/10 of the wheels'
    /// speed at full duty; else refused).
    SetRunSpeed {
        /// mm/s.
        mm_s: u16,
    },
    /// New acceleration, braking and turn speed (accelerations 100 to 5000 mm/s^2, the duty
    /// from 10 above the motors' dead band to 255; else refused).
    SetProfile {
        /// Acceleration, mm/s^2.
        accel_mm_s2: u16,
        /// Braking, mm/s^2.
        brake_mm_s2: u16,
        /// Duty of both motors turning on the spot.
        turn_duty: u8,
    },
    /// New junction threshold.
    SetJunction {
        /// mm/s.
        mm_s: u16,
    },
    /// The start button.
    StartMission,
    /// The package-loaded button.
    PackageLoaded,
    /// The PC is alive (keeps Manual mode driving).
    Heartbeat,
    /// Save the settings in force on the robot (its EEPROM), to be loaded at boot.
    SaveSettings,
    /// Back to the robot's defaults, and erase what was saved.
    RestoreDefaults,
    /// Reset the chip (its watchdog): the settings saved are loaded as at power-up.
    Reboot,
    /// Before the start: where the goal is (known-goal mode), as cells ahead of the start and
    /// to its right in the robot's own frame (negative: behind, left), any of which counts;
    /// and the micromouse bounds. Taken only while the mission has not begun.
    Brief {
        /// Goal cells, `[ahead, right]`; the first `cells` count, the rest are zero.
        goal: [[i8; 2]; 4],
        /// How many of `goal` count, 1 to 4.
        cells: u8,
        /// The micromouse maze's side in micromouse cells (start in its south-west corner
        /// facing north), 1 to 16; 0: no bounds told.
        side: u8,
    },
}

use crate::wire::{FrameError, Reader, Wire, Writer};

impl Wire for ToPc {
    fn kind(&self) -> u8 {
        match self {
            ToPc::Heartbeat { .. } => 0x01,
            ToPc::Sensors { .. } => 0x02,
            ToPc::Status { .. } => 0x03,
            ToPc::Control { .. } => 0x04,
            ToPc::MapRow { .. } => 0x05,
            ToPc::Gains { .. } => 0x06,
            ToPc::LinkStats { .. } => 0x07,
            ToPc::Chip { .. } => 0x08,
            ToPc::PhaseTimes { .. } => 0x09,
            ToPc::Settings { .. } => 0x0A,
        }
    }

    fn write_body(&self, w: &mut Writer<'_>) {
        match *self {
            ToPc::Heartbeat { t_ms } => w.u32(t_ms),
            ToPc::Sensors {
                side_mm,
                front_mm,
                gyro_mrad_s,
                enc_left,
                enc_right,
                on_goal,
            } => {
                for s in side_mm {
                    w.u16(s);
                }
                w.u16(front_mm);
                w.i16(gyro_mrad_s);
                w.u16(enc_left);
                w.u16(enc_right);
                w.bool(on_goal);
            }
            ToPc::Status {
                mode,
                task,
                state,
                phase,
                cell,
                heading,
                goal,
                target,
                link_lost,
                failure,
                mission_ms,
            } => {
                w.u8(mode);
                w.u8(task);
                w.u8(state);
                w.u8(phase);
                w.u16(cell);
                w.u8(heading);
                w.u16(goal);
                w.u16(target);
                w.bool(link_lost);
                w.u8(failure);
                w.u32(mission_ms);
            }
            ToPc::Control {
                e_x,
                e_theta,
                u,
                duty_left,
                duty_right,
            } => {
                for v in [e_x, e_theta, u, duty_left, duty_right] {
                    w.i16(v);
                }
            }
            ToPc::MapRow { row, bytes } => {
                w.u8(row);
                w.bytes(&bytes);
            }
            ToPc::Gains {
                k_p,
                k_d,
                speed_mm_s,
                junction_mm_s,
                run_speed_mm_s,
                accel_mm_s2,
                brake_mm_s2,
                turn_duty,
            } => {
                w.i16(k_p);
                w.i16(k_d);
                w.u16(speed_mm_s);
                w.u16(run_speed_mm_s);
                w.u16(junction_mm_s);
                w.u16(accel_mm_s2);
                w.u16(brake_mm_s2);
                w.u8(turn_duty);
            }
            ToPc::LinkStats { rx_ok, rx_dropped } => {
                w.u16(rx_ok);
                w.u16(rx_dropped);
            }
            ToPc::Chip {
                step_ticks,
                stack_free,
                junction_left,
                junction_right,
                tick_cycles,
                tick_max_cycles,
                tick_overruns,
                ticks_missed,
                frames_dropped,
                reset_cause,
                sensor_corrupt,
                sensor_lost,
            } => {
                w.u16(step_ticks);
                w.u16(stack_free);
                w.bool(junction_left);
                w.bool(junction_right);
                w.u32(tick_cycles);
                w.u32(tick_max_cycles);
                w.u16(tick_overruns);
                w.u16(ticks_missed);
                w.u16(frames_dropped);
                w.u8(reset_cause);
                w.u16(sensor_corrupt);
                w.u16(sensor_lost);
            }
            ToPc::PhaseTimes {
                explore_ms,
                return_ms,
                pickup_ms,
                deliver_ms,
                home_ms,
            } => {
                for v in [explore_ms, return_ms, pickup_ms, deliver_ms, home_ms] {
                    w.u32(v);
                }
            }
            ToPc::Settings { source, saving } => {
                w.u8(source);
                w.bool(saving);
            }
        }
    }

    fn read(kind: u8, r: &mut Reader<'_>) -> Result<ToPc, FrameError> {
        Ok(match kind {
            0x01 => ToPc::Heartbeat { t_ms: r.u32()? },
            0x02 => ToPc::Sensors {
                side_mm: [r.u16()?, r.u16()?, r.u16()?, r.u16()?],
                front_mm: r.u16()?,
                gyro_mrad_s: r.i16()?,
                enc_left: r.u16()?,
                enc_right: r.u16()?,
                on_goal: r.bool()?,
            },
            0x03 => ToPc::Status {
                mode: r.u8()?,
                task: r.u8()?,
                state: r.u8()?,
                phase: r.u8()?,
                cell: r.u16()?,
                heading: r.u8()?,
                goal: r.u16()?,
                target: r.u16()?,
                link_lost: r.bool()?,
                failure: r.u8()?,
                mission_ms: r.u32()?,
            },
            0x04 => ToPc::Control {
                e_x: r.i16()?,
                e_theta: r.i16()?,
                u: r.i16()?,
                duty_left: r.i16()?,
                duty_right: r.i16()?,
            },
            0x05 => {
                let row = r.u8()?;
                if row >= 32 {
                    return Err(FrameError::BadField);
                }
                let mut bytes = [0; 32];
                r.fill(&mut bytes)?;
                ToPc::MapRow { row, bytes }
            }
            0x06 => ToPc::Gains {
                k_p: r.i16()?,
                k_d: r.i16()?,
                speed_mm_s: r.u16()?,
                run_speed_mm_s: r.u16()?,
                junction_mm_s: r.u16()?,
                accel_mm_s2: r.u16()?,
                brake_mm_s2: r.u16()?,
                turn_duty: r.u8()?,
            },
            0x07 => ToPc::LinkStats {
                rx_ok: r.u16()?,
                rx_dropped: r.u16()?,
            },
            0x08 => ToPc::Chip {
                step_ticks: r.u16()?,
                stack_free: r.u16()?,
                junction_left: r.bool()?,
                junction_right: r.bool()?,
                tick_cycles: r.u32()?,
                tick_max_cycles: r.u32()?,
                tick_overruns: r.u16()?,
                ticks_missed: r.u16()?,
                frames_dropped: r.u16()?,
                reset_cause: r.u8()?,
                sensor_corrupt: r.u16()?,
                sensor_lost: r.u16()?,
            },
            0x09 => ToPc::PhaseTimes {
                explore_ms: r.u32()?,
                return_ms: r.u32()?,
                pickup_ms: r.u32()?,
                deliver_ms: r.u32()?,
                home_ms: r.u32()?,
            },
            0x0A => ToPc::Settings {
                source: r.u8()?,
                saving: r.bool()?,
            },
            _ => return Err(FrameError::UnknownKind),
        })
    }
}

impl Wire for ToRobot {
    fn kind(&self) -> u8 {
        match self {
            ToRobot::SetMode { .. } => 0x81,
            ToRobot::Drive { .. } => 0x82,
            ToRobot::SetGains { .. } => 0x83,
            ToRobot::SetSpeed { .. } => 0x84,
            ToRobot::SetJunction { .. } => 0x85,
            ToRobot::StartMission => 0x86,
            ToRobot::PackageLoaded => 0x87,
            ToRobot::Heartbeat => 0x88,
            ToRobot::SaveSettings => 0x89,
            ToRobot::RestoreDefaults => 0x8A,
            ToRobot::Reboot => 0x8B,
            ToRobot::Brief { .. } => 0x8C,
            ToRobot::SetRunSpeed { .. } => 0x8D,
            ToRobot::SetProfile { .. } => 0x8E,
        }
    }

    fn write_body(&self, w: &mut Writer<'_>) {
        match *self {
            ToRobot::SetMode { manual } => w.bool(manual),
            ToRobot::Drive { motion, speed } => {
                w.u8(motion as u8);
                w.u8(speed);
            }
            ToRobot::SetGains { k_p, k_d } => {
                w.i16(k_p);
                w.i16(k_d);
            }
            ToRobot::SetSpeed { mm_s }
            | ToRobot::SetJunction { mm_s }
            | ToRobot::SetRunSpeed { mm_s } => w.u16(mm_s),
            ToRobot::SetProfile {
                accel_mm_s2,
                brake_mm_s2,
                turn_duty,
            } => {
                w.u16(accel_mm_s2);
                w.u16(brake_mm_s2);
                w.u8(turn_duty);
            }
            ToRobot::Brief { goal, cells, side } => {
                w.u8(cells);
                for [ahead, right] in goal {
                    w.u8(ahead as u8);
                    w.u8(right as u8);
                }
                w.u8(side);
            }
            ToRobot::StartMission
            | ToRobot::PackageLoaded
            | ToRobot::Heartbeat
            | ToRobot::SaveSettings
            | ToRobot::RestoreDefaults
            | ToRobot::Reboot => {}
        }
    }

    fn read(kind: u8, r: &mut Reader<'_>) -> Result<ToRobot, FrameError> {
        Ok(match kind {
            0x81 => ToRobot::SetMode { manual: r.bool()? },
            0x82 => ToRobot::Drive {
                motion: *Drive::ALL
                    .get(r.u8()? as usize)
                    .ok_or(FrameError::BadField)?,
                speed: r.u8()?,
            },
            0x83 => ToRobot::SetGains {
                k_p: r.i16()?,
                k_d: r.i16()?,
            },
            0x84 => ToRobot::SetSpeed { mm_s: r.u16()? },
            0x85 => ToRobot::SetJunction { mm_s: r.u16()? },
            0x86 => ToRobot::StartMission,
            0x87 => ToRobot::PackageLoaded,
            0x88 => ToRobot::Heartbeat,
            0x89 => ToRobot::SaveSettings,
            0x8A => ToRobot::RestoreDefaults,
            0x8B => ToRobot::Reboot,
            0x8D => ToRobot::SetRunSpeed { mm_s: r.u16()? },
            0x8E => ToRobot::SetProfile {
                accel_mm_s2: r.u16()?,
                brake_mm_s2: r.u16()?,
                turn_duty: r.u8()?,
            },
            0x8C => {
                let cells = r.u8()?;
                let mut goal = [[0i8; 2]; 4];
                for g in &mut goal {
                    *g = [r.u8()? as i8, r.u8()? as i8];
                }
                let side = r.u8()?;
                // Unused slots are zero, so that a message reads back to its own bytes.
                if !(1..=4).contains(&cells)
                    || side > 16
                    || goal[cells as usize..].iter().any(|g| *g != [0, 0])
                {
                    return Err(FrameError::BadField);
                }
                ToRobot::Brief { goal, cells, side }
            }
            _ => return Err(FrameError::UnknownKind),
        })
    }
}
