//! Corridor centring: the seed's PD law (SPEC 4.2), in integers.
//!
//! ```text
//! u_max   = v / 2
//! e_x     = (x_v1 + x_v2) - (x_h1 + x_h2)
//! e_theta = (x_v1 - x_v2) + (x_h1 - x_h2)
//! u       = clamp(K_P * e_x + K_D * e_theta, -u_max, u_max)
//! ```
//!
//! `u` is added to the right motor's duty and taken from the left one's (a positive `e_x`
//! means the left wall is farther: steer left). See [`crate::control::sensor`] for the numbering that
//! makes `e_theta` measure the robot's angle. `K_P` and `K_D` are Q8 fixed point (256 = 1.0
//! duty step per mm).
//!
//! Beyond the seed: where one side has no wall (its sensors read beyond [`WALL_MM`]), that
//! side's sum is replaced by twice the centred distance [`CENTRED_MM`] and its difference by
//! the other side's, so one wall still centres the robot; with no wall at all `u = 0`.

use crate::control::sensor::Geometry;

/// A side reading below this is a wall, mm.
pub const WALL_MM: u16 = 200;
/// A side sensor's distance to the wall when the default robot is centred in a 400 mm
/// corridor ([`Geometry::centred_mm`] for another).
pub const CENTRED_MM: i32 = Geometry::DEFAULT.centred_mm();

/// Gains of the PD law, Q8 (256 = 1.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Gains {
    /// `K_P`, duty steps per mm of `e_x`, Q8.
    pub k_p: i16,
    /// `K_D`, duty steps per mm of `e_theta`, Q8.
    pub k_d: i16,
}

impl Default for Gains {
    fn default() -> Self {
        Gains { k_p: 320, k_d: 600 }
    }
}

/// The terms of one evaluation of the PD law.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PdTerms {
    /// Position error `e_x`, mm.
    pub e_x: i32,
    /// Angle error `e_theta`, mm (the small-angle form: `d * theta` per side).
    pub e_theta: i32,
    /// Saturation `u_max = v / 2`, duty steps.
    pub u_max: i32,
    /// Steering signal `u`, duty steps.
    pub u: i32,
    /// Which walls were used: left, right.
    pub walls: (bool, bool),
}

/// Evaluates the PD law for base duty `v` and side readings `[x_v1, x_v2, x_h1, x_h2]` of
/// a robot of geometry `geo`.
pub fn pd(v: u8, side_mm: [u16; 4], gains: Gains, geo: Geometry) -> PdTerms {
    let centred = geo.centred_mm();
    let [v1, v2, h1, h2] = side_mm.map(|x| x as i32);
    let left = side_mm[0] < WALL_MM && side_mm[1] < WALL_MM;
    let right = side_mm[2] < WALL_MM && side_mm[3] < WALL_MM;
    let u_max = v as i32 / 2;
    let (e_x, e_theta) = match (left, right) {
        (true, true) => ((v1 + v2) - (h1 + h2), (v1 - v2) + (h1 - h2)),
        (true, false) => ((v1 + v2) - 2 * centred, 2 * (v1 - v2)),
        (false, true) => (2 * centred - (h1 + h2), 2 * (h1 - h2)),
        (false, false) => (0, 0),
    };
    let raw = (gains.k_p as i32 * e_x + gains.k_d as i32 * e_theta) >> 8;
    PdTerms {
        e_x,
        e_theta,
        u_max,
        u: raw.clamp(-u_max, u_max),
        walls: (left, right),
    }
}

impl PdTerms {
    /// The same law with `e_theta` measured otherwise (where a side's pair cannot measure
    /// the angle: by the other pair, or the gyro against the corridor's heading), `u`
    /// recomputed.
    pub fn with_angle(self, e_theta: i32, gains: Gains) -> PdTerms {
        let raw = (gains.k_p as i32 * self.e_x + gains.k_d as i32 * e_theta) >> 8;
        PdTerms {
            e_theta,
            u: raw.clamp(-self.u_max, self.u_max),
            ..self
        }
    }
}

/// The two duties `(left, right) = (v - u, v + u)`, never below 0 nor above 255.
pub fn apply(v: u8, u: i32) -> (u8, u8) {
    let v = v as i32;
    ((v - u).clamp(0, 255) as u8, (v + u).clamp(0, 255) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centred_robot_needs_no_steering_whatever_its_rotation() {
        let g = Gains::default();
        assert_eq!(pd(120, [100, 100, 100, 100], g, Geometry::DEFAULT).u, 0);
        // Rotated nose-left by a little: front-left nearer, front-right (x_h2) farther.
        let t = pd(120, [95, 105, 95, 105], g, Geometry::DEFAULT);
        assert_eq!(t.e_x, 0);
        assert_eq!(t.e_theta, -20);
        assert!(t.u < 0, "turn back right: {t:?}");
    }

    #[test]
    fn off_centre_steers_back_and_saturates() {
        let g = Gains::default();
        // Closer to the right wall: left sums larger, steer left (u > 0).
        let t = pd(120, [130, 130, 70, 70], g, Geometry::DEFAULT);
        assert_eq!(t.e_x, 120);
        assert!(t.u > 0);
        let t = pd(
            100,
            [290, 290, 10, 10],
            Gains { k_p: 2000, k_d: 0 },
            Geometry::DEFAULT,
        );
        assert_eq!(t.u, 50, "u_max = v / 2");
        assert_eq!(apply(100, t.u), (50, 150));
        assert_eq!(apply(250, 40), (210, 255), "no overflow");
        assert_eq!(apply(10, -40), (50, 0), "no underflow");
    }

    #[test]
    fn one_wall_still_centres() {
        let g = Gains::default();
        let t = pd(120, [130, 130, 300, 300], g, Geometry::DEFAULT);
        assert_eq!(t.walls, (true, false));
        assert_eq!(t.e_x, 60);
        assert!(t.u > 0);
        assert_eq!(pd(120, [300; 4], g, Geometry::DEFAULT).u, 0);
    }
}
