//! The body: the robot's outline, its two motor sides and their kinematics, and contacts
//! with the walls.
//!
//! Its build is the robot description's ([`Model`]; the default robot: 0.25 m long, 0.20 m
//! wide, track 0.17 m). Each side's wheel speed follows its PWM duty through a first-order
//! motor (time constant: 60 ms) with a dead band (duty 20) and saturation (0.6 m/s at duty
//! 255), times a per-side gain (`1 +- mismatch`, sign by seed);
//! optional wheel slip (the ground moves `1 - slip` of what the wheel turns). The outline is
//! checked against blocked cells every millisecond: a contact is counted and the robot
//! stopped where it was.

use super::model::Model;
use super::world::blocked;
use labyrint_core::MotorCommand;
use labyrint_maze::Maze;

/// Physics step, s.
pub(crate) const DT: f64 = 0.001;

/// The robot's body: its build, pose, wheel speeds, motor gains, wheel travel, contact.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Body {
    pub(crate) model: Model,
    pub(crate) x: f64,
    pub(crate) y: f64,
    pub(crate) a: f64,
    pub(crate) vl: f64,
    pub(crate) vr: f64,
    pub(crate) gain_l: f64,
    pub(crate) gain_r: f64,
    pub(crate) travel_l: f64,
    pub(crate) travel_r: f64,
    pub(crate) in_contact: bool,
}

impl Body {
    /// A point `(fx, fy)` of the robot's frame (x forward, y left) in world coordinates.
    pub(crate) fn world_point(&self, fx: f64, fy: f64) -> (f64, f64) {
        let (c, s) = (self.a.cos(), self.a.sin());
        (self.x + fx * c - fy * s, self.y + fx * s + fy * c)
    }
}

/// The wheel speed a motor command settles to, m/s.
fn motor_target(m: &Model, cmd: MotorCommand, gain: f64) -> f64 {
    let duty = cmd.duty as f64;
    let v = if duty <= m.dead_duty {
        0.0
    } else {
        gain * m.full_speed_m_s * (duty - m.dead_duty) / (255.0 - m.dead_duty)
    };
    if cmd.forward {
        v
    } else {
        -v
    }
}

/// One millisecond of the body: motors (each side's gain times `torque`), kinematics with
/// `slip`, contacts (counted in `contacts`).
pub(crate) fn physics_step(
    maze: &Maze,
    b: &mut Body,
    cmds: (MotorCommand, MotorCommand),
    (slip, torque): (f64, (f64, f64)),
    contacts: &mut u32,
) {
    let m = b.model;
    let k = DT / m.tau_s;
    b.vl += (motor_target(&m, cmds.0, b.gain_l * torque.0) - b.vl) * k;
    b.vr += (motor_target(&m, cmds.1, b.gain_r * torque.1) - b.vr) * k;
    b.travel_l += b.vl * DT;
    b.travel_r += b.vr * DT;
    let ground = 1.0 - slip;
    let v = (b.vl + b.vr) / 2.0 * ground;
    let w = (b.vr - b.vl) / m.track_m * ground;
    let (px, py, pa) = (b.x, b.y, b.a);
    b.x += v * b.a.cos() * DT;
    b.y += v * b.a.sin() * DT;
    b.a += w * DT;
    if body_hits(maze, b) {
        if !b.in_contact {
            *contacts += 1;
        }
        b.in_contact = true;
        (b.x, b.y, b.a) = (px, py, pa);
        b.vl = 0.0;
        b.vr = 0.0;
    } else {
        b.in_contact = false;
    }
}

/// Whether the body's outline (corners and the middles of its sides) touches a wall.
pub(crate) fn body_hits(maze: &Maze, b: &Body) -> bool {
    let (hl, hw) = (b.model.length_m / 2.0, b.model.width_m / 2.0);
    [
        (hl, hw),
        (hl, -hw),
        (-hl, hw),
        (-hl, -hw),
        (hl, 0.0),
        (-hl, 0.0),
        (0.0, hw),
        (0.0, -hw),
    ]
    .iter()
    .any(|&(fx, fy)| {
        let (x, y) = b.world_point(fx, fy);
        blocked(maze, x, y)
    })
}
