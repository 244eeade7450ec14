//! The sensors, sampled every `T_s = 20 ms`: the four side IR units and the forward one, each
//! holding its last measurement (see [`super::ir`]: data-sheet timing, a beam with a width),
//! through a Sharp-like distance-to-voltage curve (within the GP2D120's band: 0.36 V at 30 cm,
//! 2.5 V at 4 cm), Gaussian noise, a 10-bit ADC and the core's linearisation table; a gyro
//! reading the body's own yaw rate (slips, skids and knocks included, clipped at its full
//! scale, [`GYRO_FULL_SCALE_RAD_S`]) with bias and noise; wheel encoders; the floor
//! sensor over the goal's black square. The run's faults (`faults`) act on the ray (panels
//! that read far, a sensor that is off), on the ADC value (garbage, a frozen sensor), on the
//! gyro's bias and on the floor (dark marks).

use super::body::Body;
use super::faults::FaultState;
use super::ir::{measure, IrUnits};
use super::model::IrModel;
use super::world::cell_at;
use labyrint_core::control::sensor::T_S_MS;
use labyrint_core::SensorFrame;
use labyrint_maze::{Maze, Rng};

/// One Sharp-like output: the distance in m a unit measured (with `gain`, its measurement's
/// standard normal noise draw) to the 10-bit ADC value, with the ADC's own noise.
fn adc(rng: &mut Rng, noise: f64, (d_m, gain): (f64, f64), unit: &IrModel, min_mm: f64) -> u16 {
    let d_mm = (d_m * 1000.0).max(min_mm);
    let mv = unit.mv(d_mm);
    let mv = mv * (1.0 + noise * 0.012 * gain) + noise * 4.0 * rng.gauss();
    (mv * 1023.0 / 5000.0).round().clamp(0.0, 1023.0) as u16
}

/// Range of the side sensors' rays, m.
const SIDE_RANGE_M: f64 = 0.6;
/// Range of the front sensor's ray, m.
const FRONT_RANGE_M: f64 = 1.2;

/// Where IR unit `i` (0..4 side, 4 front) looks from, world frame, and its range: `(x, y,
/// angle)`, m.
fn ray_of(body: &Body, i: usize) -> ((f64, f64, f64), f64) {
    match body.model.side_sensors().get(i) {
        Some(&(fx, fy, dir)) => {
            let (sx, sy) = body.world_point(fx, fy);
            ((sx, sy, body.a + dir), SIDE_RANGE_M)
        }
        None => ((body.x, body.y, body.a), FRONT_RANGE_M),
    }
}

/// The units whose measurement ends by `t` measure the maze from the body as it is (called
/// at every physics step).
pub(crate) fn measure_units(
    maze: &Maze,
    body: &Body,
    t: f64,
    units: &mut IrUnits,
    rng: &mut Rng,
    faults: &FaultState,
) {
    let timing = units.timing();
    units.update(
        t,
        |i| {
            let (ray, range) = ray_of(body, i);
            measure(maze, ray, i, t, range, timing, faults)
        },
        || rng.gauss(),
    );
}

/// IR unit `i`'s reading at sample time `t`: its held output through the ADC with noise,
/// the faults on the ADC value, the core's table.
#[allow(clippy::too_many_arguments)]
fn ir(
    maze: &Maze,
    body: &Body,
    i: usize,
    t: f64,
    (rng, noise): (&mut Rng, f64),
    units: &mut IrUnits,
    faults: &mut FaultState,
) -> u16 {
    let timing = units.timing();
    let (ray, range) = ray_of(body, i);
    let fs: &FaultState = faults;
    let out = units.output(
        i,
        || measure(maze, ray, i, t, range, timing, fs),
        || rng.gauss(),
    );
    let side = i < 4;
    let unit = if side {
        &body.model.side
    } else {
        &body.model.front
    };
    let v = adc(rng, noise, out, unit, if side { 40.0 } else { 100.0 });
    unit.mm(faults.adc(i, t, v))
}

/// The gyro's full scale, rad/s: +-500 degrees/s, the range a MEMS yaw gyro of the
/// course's time is set to for this robot (ST L3GD20: +-250, 500 or 2000 dps; InvenSense
/// MPU-6050: +-250 to 2000): the next above its own fastest turn (both wheels at the
/// motors' top speed, opposite: 2 x 0.6 / 0.17 = 7.1 rad/s, 404 dps). A reading beyond it
/// is clipped: a knock that turns the body by 20 degrees between two samples (0.35 rad in
/// 20 ms, 17 rad/s) reads as 10.
pub(crate) const GYRO_FULL_SCALE_RAD_S: f64 = 500.0 * core::f64::consts::PI / 180.0;

/// This sample's frame at time `t`: what the IR units hold (see [`super::ir`]), the gyro,
/// encoders and floor sensor of the body's pose, with the run's faults.
pub(crate) fn sense(
    maze: &Maze,
    body: &Body,
    (rng, noise): (&mut Rng, f64),
    bias: f64,
    t: f64,
    (units, faults): (&mut IrUnits, &mut FaultState),
) -> SensorFrame {
    let mut side = [0u16; 4];
    for (i, s) in side.iter_mut().enumerate() {
        *s = ir(maze, body, i, t, (rng, noise), units, faults);
    }
    let front = ir(maze, body, 4, t, (rng, noise), units, faults);
    let bias = bias + faults.gyro_drift(t);
    let turn = body.w + body.knock_rad / (T_S_MS as f64 / 1000.0);
    let rate = turn.clamp(-GYRO_FULL_SCALE_RAD_S, GYRO_FULL_SCALE_RAD_S)
        + bias
        + noise * 0.005 * rng.gauss();
    let tick = body.model.tick_m;
    let goal = maze.goal();
    let (r, c) = cell_at(body.x, body.y);
    SensorFrame {
        side_mm: side,
        front_mm: front,
        gyro_mrad_s: (rate * 1000.0).round().clamp(-32000.0, 32000.0) as i16,
        enc_left: ((body.travel_l / tick).floor() as i64).rem_euclid(65536) as u16,
        enc_right: ((body.travel_r / tick).floor() as i64).rem_euclid(65536) as u16,
        on_goal: (r, c) == (goal.row as isize, goal.col as isize)
            || faults.dark_mark(body.x, body.y),
    }
}

#[cfg(test)]
mod tests {
    use super::super::body::tests::room;
    use super::super::faults::{FaultKind, Faults, Level};
    use super::super::{Config, World};
    use super::GYRO_FULL_SCALE_RAD_S;
    use labyrint_core::MotorCommand;

    fn quiet(faults: Faults) -> Config {
        Config {
            noise: 0.0,
            mismatch: 0.0,
            faults,
            ..Config::default()
        }
    }

    /// A spin on slipping wheels: the gyro reads what the body turns, not what the wheels
    /// say (the wheels' difference over the track, which an encoder odometry would give).
    #[test]
    fn the_gyro_reads_the_body_turning_not_the_wheels() {
        let maze = room();
        let cfg = Config {
            slip: 0.5,
            ..quiet(Faults::NONE)
        };
        let mut w = World::new(&maze, &cfg);
        let (fwd, back) = (
            MotorCommand {
                duty: 120,
                forward: true,
            },
            MotorCommand {
                duty: 120,
                forward: false,
            },
        );
        for _ in 0..25 {
            w.inputs();
            w.advance((back, fwd));
        }
        let a0 = w.body.a;
        let gyro = w.inputs().frame.gyro_mrad_s as f64 / 1000.0;
        w.advance((back, fwd));
        let turned = (w.body.a - a0) / 0.020;
        let wheels = (w.body.vr - w.body.vl) / w.body.model.track_m;
        assert!(wheels > 1.0, "a spin: {wheels} rad/s by the wheels");
        assert!(
            (gyro - turned).abs() < 0.02 * turned,
            "the gyro {gyro} rad/s, the body {turned}"
        );
        assert!(
            gyro < 0.6 * wheels,
            "the gyro reads the wheels: {gyro} of {wheels}"
        );
    }

    /// A knock turns the body between two samples; the next frame's gyro reads it as a rate
    /// over the sample, clipped at the gyro's full scale (20 degrees in 20 ms would be 17
    /// rad/s: it reads 8.7, 10 degrees' worth), and the frame after reads rest again.
    #[test]
    fn a_knock_shows_on_the_gyro_clipped_at_its_full_scale() {
        let maze = room();
        let cfg = quiet(Faults::NONE.with(FaultKind::Bump, Level::Severe));
        let mut w = World::new(&maze, &cfg);
        let stop = MotorCommand {
            duty: 0,
            forward: true,
        };
        let mut knocks = 0;
        while w.t < 210.0 {
            let a0 = w.body.a;
            w.inputs();
            w.advance((stop, stop));
            if (w.body.a - a0).abs() > 0.3 {
                let gyro = w.inputs().frame.gyro_mrad_s as f64 / 1000.0;
                assert_eq!(
                    gyro.abs(),
                    (GYRO_FULL_SCALE_RAD_S * 1000.0).round() / 1000.0
                );
                assert_eq!(gyro.signum(), (w.body.a - a0).signum());
                w.advance((stop, stop));
                assert_eq!(w.inputs().frame.gyro_mrad_s, 0, "the knock read twice");
                knocks += 1;
            }
        }
        assert_eq!(knocks, 3, "three knocks at severe level");
    }
}
