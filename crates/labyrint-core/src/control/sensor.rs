//! The sensor frame the sensor module delivers every sample period, and its linearisation.
//!
//! Geometry (SPEC 3): four side IR sensors of the GP2D120 kind (4 to 30 cm), two on each side,
//! [`D_MM`] apart along the robot; one forward IR sensor of the GP2Y0A21 kind (10 to 80 cm) at
//! the robot's centre; a gyro; two wheel encoders; a floor sensor for the goal's black square.
//!
//! **Sensor numbering.** SPEC 4.2 restates the seed's angle error as
//! `e_theta = (x_v1 - x_v2) + (x_h1 - x_h2)`. For that sum to measure the robot's rotation,
//! the two differences must have the same sign when the robot turns, so the seed's figure 2
//! numbers the sensors *around* the robot: `x_v1` left front, `x_v2` left rear, `x_h1` right
//! **rear**, `x_h2` right **front**. (With `x_h1` at the right front, as SPEC 3 words it, the
//! sum is zero for every pure rotation and the D term does nothing.) The seed's formula wins,
//! so this is the numbering used throughout: `side_mm = [x_v1, x_v2, x_h1, x_h2]`.
//!
//! The sensor module turns each 10-bit ADC value into millimetres through the lookup tables
//! here ([`side_mm`], [`front_mm`]); the simulator and the firmware use the same tables.

/// Sample period `T_s`, ms.
pub const T_S_MS: u32 = 20;
/// Measurement period of the Sharp IR units, ms (GP2D120 and GP2Y0A21 data sheets: 38.3 +-
/// 9.6 ms). Each unit is free-running and holds its last measurement, so a change in a
/// reading is on average half a period old when a frame brings it.
pub const IR_PERIOD_MS: u32 = 38;
/// Spacing `d` of the two side sensors on each side, mm.
pub const D_MM: u32 = 120;
/// Distance from the robot's centre line to a side sensor's face, mm (robot 200 mm wide).
pub const SIDE_OFFSET_MM: u32 = 100;
/// Longest distance a side sensor reports, mm: farther reads as this.
pub const SIDE_MAX_MM: u16 = 300;
/// Longest distance the front sensor reports, mm.
pub const FRONT_MAX_MM: u16 = 800;
/// Encoder resolution: micrometres of wheel travel per tick (60 mm wheel, 360 ticks a turn).
pub const UM_PER_TICK: u32 = 524;
/// Wheel track: the distance between the wheels, mm (what an arc's wheel speeds need).
pub const TRACK_MM: u32 = 170;
/// The motors' first-order time constant, ms: a wheel reaches 63 % of a new duty's speed
/// in this time (what an arc's wheel speeds lag their command by).
pub const MOTOR_TAU_MS: u32 = 60;

/// The robot's own geometry, as its description gives it (`robots/*.toml`): what the control
/// module needs to know of the body it drives. The constants above are the default robot's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Geometry {
    /// Spacing `d` of the two side sensors on each side, mm (the seed's `d`).
    pub d_mm: u16,
    /// Distance from the robot's centre line to a side sensor's face, mm.
    pub side_offset_mm: u16,
    /// Encoder resolution: micrometres of wheel travel per tick.
    pub um_per_tick: u16,
    /// Wheel track: the distance between the wheels, mm.
    pub track_mm: u16,
    /// The motors' time constant, ms (`motors.time_constant_ms`): an arc ends its wheels'
    /// speed difference this long before its quarter is driven.
    pub motor_tau_ms: u16,
}

impl Geometry {
    /// The default robot's: `d` = [`D_MM`], [`SIDE_OFFSET_MM`], [`UM_PER_TICK`].
    pub const DEFAULT: Geometry = Geometry {
        d_mm: D_MM as u16,
        side_offset_mm: SIDE_OFFSET_MM as u16,
        um_per_tick: UM_PER_TICK as u16,
        track_mm: TRACK_MM as u16,
        motor_tau_ms: MOTOR_TAU_MS as u16,
    };
    /// The side sensor spacings the control law is made for, mm: at least 40 mm (below it the
    /// pair's difference is lost in the readings' noise), at most 240 mm (the pair must see
    /// one 400 mm cell's wall at once).
    pub const D_MM: core::ops::RangeInclusive<u16> = 40..=240;
    /// The side offsets it is made for, mm: a centred sensor must read at least 50 mm (the
    /// side sensors read from 40 mm).
    pub const SIDE_OFFSET_MM: core::ops::RangeInclusive<u16> = 30..=150;
    /// The encoder resolutions it is made for, um per tick.
    pub const UM_PER_TICK: core::ops::RangeInclusive<u16> = 50..=5000;

    /// Twice the sensor spacing, mm, at least 1: the divisor that turns a pair's `e_theta`
    /// (mm) into an angle (a `d` of 0 never divides by zero).
    pub const fn two_d_mm(self) -> i32 {
        let d = 2 * self.d_mm as i32;
        if d > 0 {
            d
        } else {
            1
        }
    }

    /// Half the sensor spacing, mm: how far before and behind the centre a side sensor sits.
    pub const fn half_d_mm(self) -> i32 {
        self.d_mm as i32 / 2
    }

    /// A side sensor's distance to the wall when the robot is centred in a 400 mm corridor,
    /// mm.
    pub const fn centred_mm(self) -> i32 {
        200 - self.side_offset_mm as i32
    }
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry::DEFAULT
    }
}

/// One frame from the sensor module.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SensorFrame {
    /// Side distances `[x_v1, x_v2, x_h1, x_h2]`, mm from each sensor's face (see the module
    /// docs for the numbering).
    pub side_mm: [u16; 4],
    /// Forward distance from the robot's centre, mm.
    pub front_mm: u16,
    /// Yaw rate, milliradians per second, counter-clockwise positive.
    pub gyro_mrad_s: i16,
    /// Left wheel encoder, ticks (wrapping counter).
    pub enc_left: u16,
    /// Right wheel encoder, ticks (wrapping counter).
    pub enc_right: u16,
    /// The floor sensor sees the goal's black square.
    pub on_goal: bool,
}

/// Volts times 1000 at the ADC's full scale.
const VREF_MV: u32 = 5000;

/// A Sharp-like curve `V = k / (d + c)` (V in mV, d in mm), as ADC counts for distance `d_mm`.
pub const fn sharp_adc(k_mv_mm: u32, c_mm: u32, d_mm: u32) -> u16 {
    let mv = k_mv_mm / (d_mm + c_mm);
    let adc = mv * 1023 / VREF_MV;
    if adc > 1023 {
        1023
    } else {
        adc as u16
    }
}

/// GP2D120-like side sensor curve constants: 2.5 V at 40 mm, 0.37 V at 300 mm.
pub const SIDE_K: u32 = 110_000;
/// Offset of the side curve, mm.
pub const SIDE_C: u32 = 4;
/// GP2Y0A21-like front sensor constants: 2.3 V at 100 mm, 0.33 V at 800 mm.
pub const FRONT_K: u32 = 270_000;
/// Offset of the front curve, mm.
pub const FRONT_C: u32 = 15;

/// Lookup table: for ADC values `0, 32, 64, ..., 1024`, the distance in mm.
const fn table(k: u32, c: u32, max: u16) -> [u16; 33] {
    let mut t = [0u16; 33];
    let mut i = 0;
    while i < 33 {
        let adc = (i * 32) as u32;
        // Invert V = k / (d + c): d = k / V - c, with V = adc * 5000 / 1023 mV.
        let d = if adc == 0 {
            max as u32
        } else {
            let mv = adc * VREF_MV / 1023;
            let d = k / if mv == 0 { 1 } else { mv };
            d.saturating_sub(c)
        };
        t[i] = if d > max as u32 { max } else { d as u16 };
        i += 1;
    }
    t
}

/// Side sensor table.
pub const SIDE_TABLE: [u16; 33] = table(SIDE_K, SIDE_C, SIDE_MAX_MM);
/// Front sensor table.
pub const FRONT_TABLE: [u16; 33] = table(FRONT_K, FRONT_C, FRONT_MAX_MM);

/// The distance for reading `adc` by table `t` (breakpoints at ADC 0, 32, ..., 1024), mm:
/// linear between the two breakpoints, in integers. The sensor module's linearisation.
pub fn lookup(t: &[u16; 33], adc: u16) -> u16 {
    let adc = adc.min(1023) as u32;
    let i = (adc / 32) as usize;
    let f = adc % 32;
    let (a, b) = (t[i] as u32, t[i + 1] as u32);
    // Linear interpolation between the two breakpoints (the curve falls with adc).
    ((a * (32 - f) + b * f) / 32) as u16
}

/// A side sensor's ADC value in mm (the sensor module's linearisation).
pub fn side_mm(adc: u16) -> u16 {
    lookup(&SIDE_TABLE, adc)
}

/// The front sensor's ADC value in mm.
pub fn front_mm(adc: u16) -> u16 {
    lookup(&FRONT_TABLE, adc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_invert_the_curves() {
        for d in [60u32, 100, 150, 200, 250] {
            let got = side_mm(sharp_adc(SIDE_K, SIDE_C, d)) as i32;
            assert!(
                (got - d as i32).abs() <= d as i32 / 12 + 3,
                "side {d}: {got}"
            );
        }
        for d in [150u32, 200, 300, 500, 650, 750] {
            let got = front_mm(sharp_adc(FRONT_K, FRONT_C, d)) as i32;
            assert!(
                (got - d as i32).abs() <= d as i32 / 10 + 5,
                "front {d}: {got}"
            );
        }
        assert_eq!(side_mm(0), SIDE_MAX_MM);
        assert!(side_mm(sharp_adc(SIDE_K, SIDE_C, 500)) >= 280);
    }
}
