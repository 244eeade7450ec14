//! The simulated robot's build, from its description (`labyrint-robot`, `robots/*.toml`):
//! outline, wheel track, motors, encoder scale, where the side sensors sit, and each IR
//! unit's true curve and the sensor module's table. [`Model::default`] is the built-in
//! robot's; `--robot FILE` gives another, with no code changed.

use labyrint_robot::table::{inverse, lookup};
use labyrint_robot::Description;

/// One IR unit's kind: its true distance-to-voltage curve and the table the sensor module
/// linearises it with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IrModel {
    /// `V = k / (d + c)` (mV, mm), when the description gives it; else the table, inverted,
    /// is the truth.
    pub curve: Option<(f64, f64)>,
    /// The sensor module's table at its 33 breakpoints.
    pub table: [u16; 33],
}

impl IrModel {
    /// The unit's output at `d_mm`, mV, without noise.
    pub fn mv(&self, d_mm: f64) -> f64 {
        match self.curve {
            Some((k, c)) => k / (d_mm + c).max(1.0),
            None => inverse(&self.table, d_mm) * 5000.0 / 1023.0,
        }
    }

    /// The sensor module's distance for reading `adc`, mm.
    pub fn mm(&self, adc: u16) -> u16 {
        lookup(&self.table, adc)
    }
}

/// Standard gravity, m/s^2.
pub const G_M_S2: f64 = 9.806_65;

/// The robot the simulator simulates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    /// Length, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
    /// Distance between the wheels, m.
    pub track_m: f64,
    /// Wheel speed at full duty with gain 1, m/s.
    pub full_speed_m_s: f64,
    /// Duty below which a motor does not turn.
    pub dead_duty: f64,
    /// Motor time constant, s.
    pub tau_s: f64,
    /// The most the ground accelerates a wheel's contact point, m/s^2: the tyres' friction
    /// coefficient times g.
    pub grip_m_s2: f64,
    /// Wheel travel per encoder tick, m.
    pub tick_m: f64,
    /// Side sensors before and behind the centre (half the seed's `d`), m.
    pub half_d_m: f64,
    /// Centre line to a side sensor's face, m.
    pub side_offset_m: f64,
    /// The side units.
    pub side: IrModel,
    /// The front unit.
    pub front: IrModel,
}

impl Model {
    /// The model of description `d`.
    pub fn of(d: &Description) -> Model {
        let m = |mm: u32| mm as f64 / 1000.0;
        let curve = |c: Option<labyrint_robot::Curve>| c.map(|c| (c.k_mv_mm, c.c_mm));
        Model {
            length_m: m(d.body.length_mm),
            width_m: m(d.body.width_mm),
            track_m: m(d.body.track_mm),
            full_speed_m_s: m(d.motors.top_speed_mm_s),
            dead_duty: d.motors.dead_duty as f64,
            tau_s: d.motors.time_constant_ms as f64 / 1000.0,
            grip_m_s2: d.body.grip_permille as f64 / 1000.0 * G_M_S2,
            tick_m: d.encoders.um_per_tick as f64 / 1e6,
            half_d_m: d.sensors.side.spacing_mm as f64 / 2000.0,
            side_offset_m: m(d.sensors.side.offset_mm),
            side: IrModel {
                curve: curve(d.sensors.side.curve),
                table: d.side_table(),
            },
            front: IrModel {
                curve: curve(d.sensors.front.curve),
                table: d.front_table(),
            },
        }
    }

    /// Where each side sensor sits in the robot frame (x forward, y left) and where it looks,
    /// in the seed's numbering: `x_v1` left front, `x_v2` left rear, `x_h1` right rear,
    /// `x_h2` right front.
    pub fn side_sensors(&self) -> [(f64, f64, f64); 4] {
        use std::f64::consts::FRAC_PI_2;
        let (h, o) = (self.half_d_m, self.side_offset_m);
        [
            (h, o, FRAC_PI_2),
            (-h, o, FRAC_PI_2),
            (-h, -o, -FRAC_PI_2),
            (h, -o, -FRAC_PI_2),
        ]
    }
}

impl Default for Model {
    /// The built-in robot's.
    fn default() -> Self {
        Model::of(Description::builtin())
    }
}
