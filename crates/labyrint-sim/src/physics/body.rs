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
//!
//! **Grip.** The ground moves each wheel's contact point at its own speed, which follows the
//! wheel's only as fast as friction allows: each wheel carries half the weight, so the ground
//! can accelerate its contact by at most `mu g` (the description's `body.grip_permille`; 0.7
//! by default), shared (a friction circle) between the push along and the centripetal pull
//! `v omega` a curve needs. Beyond it the wheel slips: it turns on (the encoders count its
//! turning) while the body lags. A curve that asks more than `mu g` sideways skids: the body
//! turns less than the wheels say. At today's profile nothing reaches it (measured on
//! `tsea56-006`: wheel accelerations up to 5.6 m/s^2, curves up to 0.6 m/s^2, against
//! 6.9), so every figure before the grip model stands bit for bit.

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
    /// The ground's speed under each wheel's contact, m/s (the wheel's own speed while it
    /// grips).
    pub(crate) gl: f64,
    pub(crate) gr: f64,
    pub(crate) gain_l: f64,
    pub(crate) gain_r: f64,
    pub(crate) travel_l: f64,
    pub(crate) travel_r: f64,
    pub(crate) in_contact: bool,
    /// The body's yaw rate in the last millisecond, rad/s: what the ground under the wheels
    /// turned it by (slip and skids included; 0 where a wall stopped it). The gyro reads it.
    pub(crate) w: f64,
    /// The turn of knocks (`bump`) the gyro has not read yet, rad: a knock turns the body
    /// between two samples, and the next sample's gyro sees it as a rate over that sample.
    pub(crate) knock_rad: f64,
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
    grip(b);
    let ground = 1.0 - slip;
    let v = (b.gl + b.gr) / 2.0 * ground;
    let w = (b.gr - b.gl) / m.track_m * ground;
    let (px, py, pa) = (b.x, b.y, b.a);
    b.x += v * b.a.cos() * DT;
    b.y += v * b.a.sin() * DT;
    b.a += w * DT;
    b.w = w;
    if body_hits(maze, b) {
        if !b.in_contact {
            *contacts += 1;
        }
        b.in_contact = true;
        (b.x, b.y, b.a) = (px, py, pa);
        b.vl = 0.0;
        b.vr = 0.0;
        b.gl = 0.0;
        b.gr = 0.0;
        b.w = 0.0;
    } else {
        b.in_contact = false;
    }
}

/// The ground's speeds under the wheels after one step of friction (see the module): each
/// follows its wheel by at most what the friction circle leaves after the curve's pull, and
/// a curve beyond the grip skids. While nothing slips the ground's speeds are the wheels'
/// exactly.
pub(crate) fn grip(b: &mut Body) {
    let (mu_g, track) = (b.model.grip_m_s2, b.model.track_m);
    let (v, w) = ((b.gl + b.gr) / 2.0, (b.gr - b.gl) / track);
    let lateral = (v * w).abs().min(mu_g);
    let along = (mu_g * mu_g - lateral * lateral).sqrt() * DT;
    let follow = |g: f64, wheel: f64| {
        let dv = wheel - g;
        if dv.abs() <= along {
            wheel
        } else {
            g + along.copysign(dv)
        }
    };
    b.gl = follow(b.gl, b.vl);
    b.gr = follow(b.gr, b.vr);
    let (v, w) = ((b.gl + b.gr) / 2.0, (b.gr - b.gl) / track);
    if (v * w).abs() > mu_g {
        // A skid: the body turns only as fast as the grip holds it on the curve.
        let w = (mu_g / v.abs()).copysign(w);
        b.gl = v - w * track / 2.0;
        b.gr = v + w * track / 2.0;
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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The default robot at rest in the middle of an empty room, motor gains 1.
    fn body() -> Body {
        Body {
            model: Model::default(),
            x: 1.0,
            y: -1.0,
            a: 0.0,
            vl: 0.0,
            vr: 0.0,
            gl: 0.0,
            gr: 0.0,
            gain_l: 1.0,
            gain_r: 1.0,
            travel_l: 0.0,
            travel_r: 0.0,
            in_contact: false,
            w: 0.0,
            knock_rad: 0.0,
        }
    }

    /// An empty room of 5 x 6 open cells, the start in its north-west corner facing east.
    pub(crate) fn room() -> Maze {
        let mut text = String::from("#######\n");
        text += "#>....#\n";
        for _ in 0..4 {
            text += "#.....#\n";
        }
        text += "#....G#\n#######\n";
        labyrint_maze::parse("room", &text).unwrap()
    }

    #[test]
    fn below_the_grip_the_ground_moves_with_the_wheels_exactly() {
        let mut b = body();
        (b.vl, b.vr) = (0.005, 0.004);
        grip(&mut b);
        assert_eq!((b.gl, b.gr), (0.005, 0.004));
    }

    #[test]
    fn a_wheel_pushed_beyond_the_grip_slips() {
        let maze = room();
        let mut b = body();
        b.model.grip_m_s2 = 0.3 * 9.81;
        let full = MotorCommand {
            duty: 255,
            forward: true,
        };
        let mut contacts = 0;
        // 100 ms at full duty from rest: the motors alone reach 0.6 (1 - e^-100/60) m/s.
        for _ in 0..100 {
            physics_step(
                &maze,
                &mut b,
                (full, full),
                (0.0, (1.0, 1.0)),
                &mut contacts,
            );
        }
        assert_eq!(contacts, 0);
        let ground = (b.gl + b.gr) / 2.0;
        assert!(
            ground <= 0.3 * 9.81 * 0.1 + 1e-9,
            "the ground at {ground} m/s"
        );
        assert!(b.vl > 0.45, "the wheels at {} m/s", b.vl);
        // The encoders count the wheels' turning, more than the body moved.
        assert!(
            b.travel_l > (b.x - 1.0) + 0.01,
            "{} vs {}",
            b.travel_l,
            b.x - 1.0
        );
    }

    #[test]
    fn a_curve_beyond_the_grip_skids() {
        let mut b = body();
        // 1 m/s on a curve of 0.1 m radius: 10 m/s^2 asked, 6.9 held.
        let (v, w) = (1.0, 10.0);
        let t = b.model.track_m;
        (b.gl, b.gr) = (v - w * t / 2.0, v + w * t / 2.0);
        (b.vl, b.vr) = (b.gl, b.gr);
        grip(&mut b);
        let (v, w) = ((b.gl + b.gr) / 2.0, (b.gr - b.gl) / t);
        assert!((v * w).abs() <= b.model.grip_m_s2 + 1e-9, "{} m/s^2", v * w);
        assert!((v - 1.0).abs() < 1e-9, "the speed along kept: {v}");
    }
}
