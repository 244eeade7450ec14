//! The sensors, sampled every `T_s = 20 ms`: the four side IR units and the forward one, each
//! holding its last measurement (see [`super::ir`]: data-sheet timing, a beam with a width),
//! through a Sharp-like distance-to-voltage curve (within the GP2D120's band: 0.36 V at 30 cm,
//! 2.5 V at 4 cm), Gaussian noise, a 10-bit ADC and the core's linearisation table; a gyro with bias and noise; wheel encoders; the floor
//! sensor over the goal's black square. The run's faults (`faults`) act on the ray (panels
//! that read far, a sensor that is off), on the ADC value (garbage, a frozen sensor), on the
//! gyro's bias and on the floor (dark marks).

use super::body::Body;
use super::faults::FaultState;
use super::ir::{measure, IrUnits};
use super::model::IrModel;
use super::world::cell_at;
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
    let rate = (body.vr - body.vl) / body.model.track_m + bias + noise * 0.005 * rng.gauss();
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
