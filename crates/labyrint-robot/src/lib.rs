//! Robot descriptions: one TOML file per robot (`robots/*.toml`) saying what the control
//! module, the simulator and the firmware build need to know of a robot's body.
//!
//! | key | unit | what |
//! | --- | --- | --- |
//! | `name` | | the robot's name, shown by `run` and the station |
//! | `body.length_mm`, `body.width_mm` | mm | the outline (a rectangle) |
//! | `body.track_mm` | mm | distance between the wheels |
//! | `body.grip_permille` | 1/1000 | optional (700): the tyres' friction coefficient on the floor; the simulator's wheels slip beyond it |
//! | `encoders.um_per_tick` | um | wheel travel per encoder tick |
//! | `motors.top_speed_mm_s` | mm/s | wheel speed at full duty |
//! | `motors.time_constant_ms` | ms | the motors' first-order time constant |
//! | `motors.dead_duty` | duty | duty below which a motor does not turn |
//! | `sensors.side.spacing_mm` | mm | the seed's `d`: front to rear sensor of a side |
//! | `sensors.side.offset_mm` | mm | centre line to a side sensor's face |
//! | `sensors.side.table`, `sensors.front.table` | `[adc, mm]` | the sensor module's linearisation: 33 pairs, ADC 0, 32, ..., 1024 |
//! | `sensors.side.curve`, `sensors.front.curve` | mV mm, mm | optional: the unit's true curve `V = k_mv_mm / (d + c_mm)` for the simulator (else the table, inverted) |
//! | `control.kp`, `control.kd` | Q8 | the PD gains |
//! | `control.speed_mm_s`, `control.accel_mm_s2`, `control.brake_mm_s2` | | cruise speed exploring, acceleration, braking |
//! | `control.run_speed_mm_s` | mm/s | optional: cruise speed on known routes, from `speed_mm_s` (the default) to 9/10 of the motors' top speed |
//! | `control.arc_turns` | bool | optional (`false`): quarter turns on known routes driven as arcs in motion (the firmware is then built with its `arcs` feature); `false`, stops and turns on the spot |
//! | `control.junction_mm_s` | mm/s | the junction detector's threshold on `Dx` |
//! | `control.turn_duty`, `control.heading_gain` | | turns on the spot, the gyro's heading hold |
//! | `link.pc_baud`, `link.sensor_baud` | baud | the PC link (USART0) and the sensor module (USART1) |
//!
//! [`Description::parse`] refuses unknown keys, wrong types, values out of range and a robot
//! that breaks the seed's eq. 4 (`v < d / T_s`) with the file's line and column
//! ([`Error`]). [`Description::params`] is what the control module runs with; the simulator
//! builds its body from the rest. [`table`] holds the IR tables' arithmetic and
//! [`calibrate`] the fit of a table to measured pairs.
//!
//! The default robot, `robots/default.toml`, is built in ([`Description::builtin`]).

pub mod calibrate;
mod check;
pub mod table;

use labyrint_core::control::pd::Gains;
use labyrint_core::control::robot::Params;
use labyrint_core::control::sensor::Geometry;
use serde::{Deserialize, Serialize};

pub use check::Error;

/// A robot description (see the crate docs for the keys).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Description {
    /// The robot's name.
    pub name: String,
    /// The outline and the wheels.
    pub body: Body,
    /// The wheel encoders.
    pub encoders: Encoders,
    /// The drive motors.
    pub motors: Motors,
    /// The IR sensors.
    pub sensors: Sensors,
    /// The control module's defaults.
    pub control: Control,
    /// The serial links.
    pub link: Link,
}

/// `[body]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Length, mm.
    pub length_mm: u32,
    /// Width, mm.
    pub width_mm: u32,
    /// Distance between the wheels, mm.
    pub track_mm: u32,
    /// The tyres' friction coefficient on the course's floor, in thousandths: the most the
    /// ground can push a wheel, as a share of its weight (optional; 700 if left out).
    #[serde(default = "default_grip")]
    pub grip_permille: u32,
}

/// Rubber tyres on painted wood: a friction coefficient of 0.7 (see docs/physics.md).
pub const DEFAULT_GRIP_PERMILLE: u32 = 700;

fn default_grip() -> u32 {
    DEFAULT_GRIP_PERMILLE
}

/// `[encoders]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Encoders {
    /// Wheel travel per tick, um.
    pub um_per_tick: u32,
}

/// `[motors]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motors {
    /// Wheel speed at full duty, mm/s.
    pub top_speed_mm_s: u32,
    /// First-order time constant, ms.
    pub time_constant_ms: u32,
    /// Duty below which a motor does not turn.
    pub dead_duty: u32,
}

/// `[sensors]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensors {
    /// The four side sensors.
    pub side: SideSensors,
    /// The front sensor.
    pub front: Ir,
}

/// `[sensors.side]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SideSensors {
    /// The seed's `d`: front to rear sensor of one side, mm.
    pub spacing_mm: u32,
    /// Centre line to a sensor's face, mm.
    pub offset_mm: u32,
    /// The true curve, for the simulator.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<Curve>,
    /// The linearisation: `[adc, mm]` pairs.
    pub table: Vec<[u32; 2]>,
}

/// `[sensors.front]`: one IR unit's curve and table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ir {
    /// The true curve, for the simulator.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<Curve>,
    /// The linearisation: `[adc, mm]` pairs.
    pub table: Vec<[u32; 2]>,
}

/// A Sharp-like curve: `V = k_mv_mm / (d + c_mm)`, V in mV, d in mm.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Curve {
    /// `k`, mV mm.
    pub k_mv_mm: f64,
    /// `c`, mm.
    pub c_mm: f64,
}

/// `[control]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Control {
    /// `K_P`, Q8.
    pub kp: i32,
    /// `K_D`, Q8.
    pub kd: i32,
    /// Cruise speed exploring, mm/s.
    pub speed_mm_s: u32,
    /// Cruise speed on known routes, mm/s (optional: `speed_mm_s`; see
    /// [`Description::run_speed_mm_s`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run_speed_mm_s: Option<u32>,
    /// Quarter turns on known routes as arcs in motion (optional: `false`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arc_turns: Option<bool>,
    /// Acceleration, mm/s^2.
    pub accel_mm_s2: u32,
    /// Braking, mm/s^2.
    pub brake_mm_s2: u32,
    /// The junction detector's threshold, mm/s.
    pub junction_mm_s: u32,
    /// Duty of turns on the spot.
    pub turn_duty: u32,
    /// The gyro's heading hold, duty steps per radian.
    pub heading_gain: u32,
}

/// `[link]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// The PC link (USART0), baud.
    pub pc_baud: u32,
    /// The sensor module (USART1), baud.
    pub sensor_baud: u32,
}

/// The built-in robot's file.
pub const DEFAULT_TOML: &str = include_str!("../../../robots/default.toml");

impl Description {
    /// The built-in robot (`robots/default.toml`), read once.
    pub fn builtin() -> &'static Description {
        static BUILTIN: std::sync::OnceLock<Description> = std::sync::OnceLock::new();
        BUILTIN.get_or_init(
            || match Description::parse(DEFAULT_TOML, "robots/default.toml") {
                Ok(d) => d,
                // The file is checked by this crate's tests; a broken one is a build defect.
                Err(e) => panic!("the built-in robot description: {e}"),
            },
        )
    }

    /// Reads a description from `text`; `file` names it in errors.
    ///
    /// # Errors
    ///
    /// The first problem found, with its line and column: TOML syntax, an unknown or
    /// missing key, a wrong type, a value out of range, a table that is not 33 falling
    /// pairs, or eq. 4 broken.
    pub fn parse(text: &str, file: &str) -> Result<Description, Error> {
        check::parse(text, file)
    }

    /// Reads the description in `path`.
    ///
    /// # Errors
    ///
    /// The file cannot be read or is not text, or [`Description::parse`]'s.
    pub fn load(path: &std::path::Path) -> Result<Description, Error> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| Error::io(&file, &e))?;
        let not_text = || Error {
            file: file.clone(),
            at: None,
            message: "not a text file (a robot description is TOML text)".into(),
        };
        if bytes.contains(&0) {
            return Err(not_text());
        }
        let text = String::from_utf8(bytes).map_err(|_| not_text())?;
        Description::parse(&text, &file)
    }

    /// The description as TOML text.
    pub fn to_toml(&self) -> String {
        table::pretty(self)
    }

    /// The control module's settings for this robot: its gains, speeds and thresholds, the
    /// motors' dead band and top speed (the feed-forward), and its geometry.
    pub fn params(&self) -> Params {
        let c = &self.control;
        let clamp16 = |v: i32| v.clamp(i16::MIN as i32, i16::MAX as i32) as i16;
        Params {
            gains: Gains {
                k_p: clamp16(c.kp),
                k_d: clamp16(c.kd),
            },
            speed_mm_s: c.speed_mm_s,
            run_speed_mm_s: self.run_speed_mm_s(),
            accel_mm_s2: c.accel_mm_s2,
            brake_mm_s2: c.brake_mm_s2,
            junction_mm_s: c.junction_mm_s,
            turn_duty: c.turn_duty.min(255) as u8,
            heading_gain: c.heading_gain.min(i32::MAX as u32) as i32,
            dead_duty: self.motors.dead_duty.min(255) as u8,
            full_speed_mm_s: self.motors.top_speed_mm_s,
            geometry: self.geometry(),
            arc_turns: c.arc_turns.unwrap_or(false),
        }
    }

    /// The cruise speed on known routes, mm/s: `control.run_speed_mm_s`, or, left out, the
    /// exploring speed (faster runs miss junction edges with the data-sheet IR timing: see
    /// docs/physics.md, Speed on known routes).
    pub fn run_speed_mm_s(&self) -> u32 {
        self.control
            .run_speed_mm_s
            .unwrap_or(self.control.speed_mm_s)
    }

    /// The geometry the control module needs.
    pub fn geometry(&self) -> Geometry {
        let s = &self.sensors.side;
        Geometry {
            d_mm: s.spacing_mm.min(u16::MAX as u32) as u16,
            side_offset_mm: s.offset_mm.min(u16::MAX as u32) as u16,
            um_per_tick: self.encoders.um_per_tick.min(u16::MAX as u32) as u16,
            track_mm: self.body.track_mm.min(u16::MAX as u32) as u16,
            motor_tau_ms: self.motors.time_constant_ms.min(u16::MAX as u32) as u16,
        }
    }

    /// One line of what the robot is, for reports and the station: `"narrow" (200 x 150 mm,
    /// track 130 mm, d = 90 mm, motors 400 mm/s)`.
    pub fn summary(&self) -> String {
        format!(
            "{:?} ({} x {} mm, track {} mm, d = {} mm, motors {} mm/s)",
            self.name,
            self.body.length_mm,
            self.body.width_mm,
            self.body.track_mm,
            self.sensors.side.spacing_mm,
            self.motors.top_speed_mm_s
        )
    }

    /// The seed's eq. 4 bound on the speed, mm/s: `d / T_s`.
    pub fn eq4_limit_mm_s(&self) -> u32 {
        self.sensors.side.spacing_mm * 1000 / labyrint_core::control::sensor::T_S_MS
    }

    /// The robot as the firmware compiles it in (`LABYRINT_ROBOT_RS`, see `labyrint-core`'s
    /// `build.rs`): its control settings, geometry and links' baud-rate registers as Rust
    /// constants; `source` names the description in the file's first line.
    pub fn firmware_rs(&self, source: &str) -> String {
        let p = self.params();
        let g = p.geometry;
        let (pc_ubrr, sensor_ubrr) = self.ubrr();
        format!(
            "// Generated by `cargo xtask firmware` from {source}: do not edit.\n\
             /// The compiled-in robot's settings.\n\
             pub const BUILT: Option<Params> = Some(Params {{\n    \
             gains: Gains {{ k_p: {}, k_d: {} }},\n    \
             speed_mm_s: {},\n    run_speed_mm_s: {},\n    accel_mm_s2: {},\n    brake_mm_s2: {},\n    \
             junction_mm_s: {},\n    turn_duty: {},\n    heading_gain: {},\n    \
             dead_duty: {},\n    full_speed_mm_s: {},\n    \
             geometry: Geometry {{ d_mm: {}, side_offset_mm: {}, um_per_tick: {}, track_mm: {}, motor_tau_ms: {} }},\n    \
             arc_turns: {},\n}});\n\
             /// The baud-rate registers (20 MHz, U2X) of the PC link and the sensor link.\n\
             pub const BUILT_UBRR: Option<(u16, u16)> = Some(({}, {}));\n",
            p.gains.k_p,
            p.gains.k_d,
            p.speed_mm_s,
            p.run_speed_mm_s,
            p.accel_mm_s2,
            p.brake_mm_s2,
            p.junction_mm_s,
            p.turn_duty,
            p.heading_gain,
            p.dead_duty,
            p.full_speed_mm_s,
            g.d_mm,
            g.side_offset_mm,
            g.um_per_tick,
            g.track_mm,
            g.motor_tau_ms,
            p.arc_turns,
            pc_ubrr,
            sensor_ubrr
        )
    }

    /// The PC link's and the sensor link's baud-rate registers at 20 MHz with U2X.
    pub fn ubrr(&self) -> (u32, u32) {
        (
            check::ubrr(self.link.pc_baud),
            check::ubrr(self.link.sensor_baud),
        )
    }

    /// The side table as the sensor module's 33 breakpoints (ADC 0, 32, ..., 1024).
    pub fn side_table(&self) -> [u16; 33] {
        table::breakpoints(&self.sensors.side.table)
    }

    /// The front table as the sensor module's 33 breakpoints.
    pub fn front_table(&self) -> [u16; 33] {
        table::breakpoints(&self.sensors.front.table)
    }
}

#[cfg(test)]
mod tests;
