//! The ranges of the numeric options and their parsers (clap value parsers), so that a value
//! out of range is refused when the command line is read, with the range in the message and
//! in `--help`: nothing is capped or ignored silently.

use labyrint_core::control::robot::Params;
use std::ops::RangeInclusive;

/// Seeds per maze (`--seeds`).
pub const SEEDS: RangeInclusive<u64> = 1..=1000;
/// Motor gain mismatch (`--mismatch`): 0.10 is +-10 %.
pub const MISMATCH: RangeInclusive<f64> = 0.0..=0.3;
/// Sensor and gyro noise scale (`--noise`): 1 is the default noise, 0 none.
pub const NOISE: RangeInclusive<f64> = 0.0..=10.0;
/// Simulated time per real time in the station and in replay (`--time-scale`).
pub const TIME_SCALE: RangeInclusive<f64> = 0.1..=100.0;
/// Simulated seconds before a HIL run is stopped (`--time-limit`).
pub const TIME_LIMIT_S: RangeInclusive<f64> = 1.0..=3600.0;

/// `s` as a number in `range`, or what is wrong with it (`what`: "a number", "a whole
/// number"); NaN is in no range.
fn in_range<T>(s: &str, range: RangeInclusive<T>, what: &str) -> Result<T, String>
where
    T: std::str::FromStr + PartialOrd + std::fmt::Display,
{
    let v: T = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not {what}"))?;
    if range.contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "{v} is out of range: {} to {}",
            range.start(),
            range.end()
        ))
    }
}

/// A number in `range`.
fn real(s: &str, range: RangeInclusive<f64>) -> Result<f64, String> {
    in_range(s, range, "a number")
}

/// `--mismatch`, in [`MISMATCH`].
pub fn mismatch(s: &str) -> Result<f64, String> {
    real(s, MISMATCH)
}

/// `--noise`, in [`NOISE`].
pub fn noise(s: &str) -> Result<f64, String> {
    real(s, NOISE)
}

/// `--time-scale`, in [`TIME_SCALE`].
pub fn time_scale(s: &str) -> Result<f64, String> {
    real(s, TIME_SCALE)
}

/// `--time-limit`, in [`TIME_LIMIT_S`].
pub fn time_limit(s: &str) -> Result<f64, String> {
    real(s, TIME_LIMIT_S)
}

/// `--seeds`, in [`SEEDS`].
pub fn seeds(s: &str) -> Result<u64, String> {
    int(s, *SEEDS.start() as i64..=*SEEDS.end() as i64).map(|v| v as u64)
}

/// `--speed` (cruise speed, mm/s), in [`Params::SPEED_MM_S`] (any robot's); the robot's own
/// top speed is checked once its description is read (`robot_cmd::speed_within`): above it
/// the robot could not follow its own reference.
pub fn speed(s: &str) -> Result<u32, String> {
    let r = Params::SPEED_MM_S;
    int(s, *r.start() as i64..=*r.end() as i64).map(|v| v as u32)
}

/// The accelerations and brakings a robot may be set to, mm/s^2: a robot file's range
/// (`labyrint robot check`), the station's.
pub const ACCEL_MM_S2: RangeInclusive<u32> = Params::ACCEL_MM_S2;

/// `--accel`, `--brake` (mm/s^2), in [`ACCEL_MM_S2`].
pub fn accel(s: &str) -> Result<u32, String> {
    int(s, *ACCEL_MM_S2.start() as i64..=*ACCEL_MM_S2.end() as i64).map(|v| v as u32)
}

/// `--turn-duty` (0 to 255); the robot's dead band is checked once its description is read
/// (`run_cmd::config`).
pub fn duty(s: &str) -> Result<u8, String> {
    int(s, 0..=255).map(|v| v as u8)
}

/// `--kp` (Q8), in [`Params::K_P`].
pub fn kp(s: &str) -> Result<i16, String> {
    let r = Params::K_P;
    int(s, *r.start() as i64..=*r.end() as i64).map(|v| v as i16)
}

/// `--kd` (Q8), in [`Params::K_D`].
pub fn kd(s: &str) -> Result<i16, String> {
    let r = Params::K_D;
    int(s, *r.start() as i64..=*r.end() as i64).map(|v| v as i16)
}

/// A whole number in `range`.
fn int(s: &str, range: RangeInclusive<i64>) -> Result<i64, String> {
    in_range(s, range, "a whole number")
}

/// `items` without repeats, in their first order (`--strategies best,best` is `best`).
pub fn merged<T: PartialEq + Copy>(items: &[T]) -> Vec<T> {
    let mut out: Vec<T> = Vec::with_capacity(items.len());
    for &i in items {
        if !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_out_of_range_are_refused_with_the_range() {
        assert_eq!(mismatch("0.1"), Ok(0.1));
        assert_eq!(mismatch("5").unwrap_err(), "5 is out of range: 0 to 0.3");
        assert!(mismatch("-1").is_err());
        assert!(mismatch("NaN").is_err());
        assert!(noise("-1").is_err());
        assert!(noise("inf").is_err());
        assert_eq!(seeds("0").unwrap_err(), "0 is out of range: 1 to 1000");
        // Any robot's range here; the robot's own top speed is checked with its description.
        assert_eq!(speed("600"), Ok(600));
        assert_eq!(speed("3000"), Ok(3000));
        assert!(speed("3001").is_err());
        assert!(speed("20").is_err());
        assert!(speed("10000000").is_err());
        assert!(kp("-1").is_err());
        assert_eq!(kd("x").unwrap_err(), "\"x\" is not a whole number");
        assert_eq!(merged(&[1, 2, 1, 3, 2]), vec![1, 2, 3]);
    }
}
