//! The physics simulator: the robot in a maze, driven by the core's control module.
//!
//! - **World**: the maze file's cells, 0.4 m square; a blocked cell is a solid block, so a wall
//!   panel stands wherever an open cell meets a blocked one. Coordinates: `x` east, `y` north,
//!   metres; cell `(row, col)` spans `x` in `[0.4 col, 0.4 col + 0.4]`, `y` in
//!   `[-0.4 row - 0.4, -0.4 row]`.
//! - **Robot**: 0.25 m long, 0.20 m wide, track 0.17 m. Each side's wheel speed follows its
//!   PWM duty through a first-order motor (time constant 60 ms) with a dead band (duty 20) and
//!   saturation (0.6 m/s at duty 255), times a per-side gain (`1 +- mismatch`, sign by seed);
//!   optional wheel slip (the ground moves `1 - slip` of what the wheel turns).
//! - **Sensors**, every `T_s = 20 ms`: the four side IR sensors and the forward one by ray
//!   casting, through a Sharp-like distance-to-voltage curve, Gaussian noise, a 10-bit ADC and
//!   the core's linearisation table; a gyro with bias and noise; wheel encoders; the floor
//!   sensor over the goal's black square.
//! - **Collisions**: the robot's outline against blocked cells; a contact is counted and the
//!   robot stopped.
//! - **Ground truth** for scoring: lateral offset from the corridor's centre line in straight
//!   corridors, heading error, and every wall edge a side sensor passes (true junction edges).
//!
//! Deterministic: the same maze, settings and seed give the same run, bit for bit.

use crate::frame::Frame;
use labyrint_core::control::hal::{control_step, Hardware};
use labyrint_core::control::robot::{Inputs, MotorCommand, Params, Robot, State};
use labyrint_core::control::sensor::{
    front_mm, side_mm, SensorFrame, FRONT_C, FRONT_K, SIDE_C, SIDE_K, T_S_MS, UM_PER_TICK,
};
use labyrint_core::link::remote::RemoteLink;
use labyrint_core::{Mission, Phase, StopRule, Strategy, TimeModel};
use labyrint_maze::{Maze, Pos, Rng};
use std::time::Instant;

/// Cell side, m.
pub const CELL_M: f64 = 0.4;
/// Robot length and width, m.
pub const ROBOT_LENGTH_M: f64 = 0.25;
/// Robot width, m.
pub const ROBOT_WIDTH_M: f64 = 0.20;
/// Distance between the wheels, m.
pub const TRACK_M: f64 = 0.17;
/// Wheel speed at full duty with gain 1, m/s.
pub const FULL_SPEED_M_S: f64 = 0.6;
/// Duty below which a motor does not turn.
pub const DEAD_DUTY: f64 = 20.0;
/// Motor time constant, s.
pub const MOTOR_TAU_S: f64 = 0.06;
/// Physics step, s.
const DT: f64 = 0.001;

/// Settings of one physics run.
#[derive(Clone, Copy, Debug)]
pub struct Config {
    /// Seed of every random draw (noise, bias, mismatch sign).
    pub seed: u64,
    /// Motor gain mismatch: left `1 + m`, right `1 - m` (or the other way, by seed).
    pub mismatch: f64,
    /// Noise scale: 1 is the default sensor and gyro noise, 0 none.
    pub noise: f64,
    /// Wheel slip, 0 none.
    pub slip: f64,
    /// The control module's settings.
    pub params: Params,
    /// Exploration strategy.
    pub strategy: Strategy,
    /// Stop rule.
    pub stop: StopRule,
    /// Loading time at the start, s (the hand that presses the package-loaded button).
    pub load_s: f64,
    /// Simulated time after which the run is stopped as failed, s.
    pub time_limit_s: f64,
    /// Record the trajectory (for pictures).
    pub record: bool,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            seed: 1,
            mismatch: 0.05,
            noise: 1.0,
            slip: 0.0,
            params: Params::default(),
            strategy: Strategy::Best,
            stop: StopRule::Proven,
            load_s: TimeModel::DEFAULT.load_ms as f64 / 1000.0,
            time_limit_s: 3600.0,
            record: false,
        }
    }
}

/// The result of one physics run.
#[derive(Clone, Debug, Default)]
pub struct PhysicsRun {
    /// Back on the start, mission done.
    pub completed: bool,
    /// Why not.
    pub failure: Option<String>,
    /// Seconds per phase, in [`Phase::ALL`] order.
    pub phase_s: [f64; 5],
    /// Wall contacts.
    pub collisions: u32,
    /// The delivered route's cells, maze terms, start first.
    pub route: Vec<Pos>,
    /// RMS lateral offset in straight corridors (walls on both sides), from the second
    /// corridor cell of each straight run on, m.
    pub rms_lateral_m: f64,
    /// Largest such offset, m.
    pub max_lateral_m: f64,
    /// RMS heading error in the same samples, rad.
    pub rms_heading_rad: f64,
    /// Wall edges passed by a side sensor while driving straight (ground truth).
    pub junctions_true: u32,
    /// Junction edges the control module detected.
    pub junctions_detected: u32,
    /// Detections with no true edge near them.
    pub junctions_false: u32,
    /// True edges with no detection near them.
    pub junctions_missed: u32,
    /// The path driven, maze cell units (x east, y south), every 0.1 s if recorded.
    pub trajectory: Vec<(f64, f64)>,
    /// For each maze cell (row-major), whether the robot knew it at the end.
    pub known: Vec<bool>,
    /// Host seconds the simulation took.
    pub sim_wall_s: f64,
    /// Simulated seconds.
    pub sim_s: f64,
    /// Every distinct change of state the control module made, in first-seen order.
    pub transitions: Vec<(State, State)>,
}

impl PhysicsRun {
    /// Total mission time, s.
    pub fn mission_s(&self) -> f64 {
        self.phase_s.iter().sum()
    }
}

/// The simulated world and robot body.
struct Body {
    x: f64,
    y: f64,
    a: f64,
    vl: f64,
    vr: f64,
    gain_l: f64,
    gain_r: f64,
    travel_l: f64,
    travel_r: f64,
    in_contact: bool,
}

fn cell_at(x: f64, y: f64) -> (isize, isize) {
    (
        (-y / CELL_M).floor() as isize,
        (x / CELL_M).floor() as isize,
    )
}

fn blocked(maze: &Maze, x: f64, y: f64) -> bool {
    let (r, c) = cell_at(x, y);
    !maze.is_open_at(r, c)
}

/// Distance from `(x, y)` along direction `a` to the first blocked cell, up to `max` m.
pub fn ray(maze: &Maze, x: f64, y: f64, a: f64, max: f64) -> f64 {
    // Grid traversal (Amanatides-Woo) in cell units with rows growing southward.
    let (gx, gy) = (x / CELL_M, -y / CELL_M);
    let (dx, dy) = (a.cos(), -a.sin());
    let (mut col, mut row) = (gx.floor() as isize, gy.floor() as isize);
    if !maze.is_open_at(row, col) {
        return 0.0;
    }
    let step_c: isize = if dx > 0.0 { 1 } else { -1 };
    let step_r: isize = if dy > 0.0 { 1 } else { -1 };
    let inv = |d: f64| {
        if d.abs() < 1e-12 {
            f64::INFINITY
        } else {
            1.0 / d.abs()
        }
    };
    let (tdc, tdr) = (inv(dx), inv(dy));
    let mut tc = if dx > 0.0 {
        (col as f64 + 1.0 - gx) * tdc
    } else {
        (gx - col as f64) * tdc
    };
    let mut tr = if dy > 0.0 {
        (row as f64 + 1.0 - gy) * tdr
    } else {
        (gy - row as f64) * tdr
    };
    let max_cells = max / CELL_M;
    loop {
        let t = if tc < tr {
            col += step_c;
            let t = tc;
            tc += tdc;
            t
        } else {
            row += step_r;
            let t = tr;
            tr += tdr;
            t
        };
        if t > max_cells {
            return max;
        }
        if !maze.is_open_at(row, col) {
            return t * CELL_M;
        }
    }
}

/// One Sharp-like reading: true distance in m to the sensor module's millimetres.
fn reading(rng: &mut Rng, noise: f64, d_m: f64, k: u32, c: u32, min_mm: f64, side: bool) -> u16 {
    let d_mm = (d_m * 1000.0).max(min_mm);
    let mv = k as f64 / (d_mm + c as f64);
    let mv = mv * (1.0 + noise * 0.012 * rng.gauss()) + noise * 4.0 * rng.gauss();
    let adc = (mv * 1023.0 / 5000.0).round().clamp(0.0, 1023.0) as u16;
    if side {
        side_mm(adc)
    } else {
        front_mm(adc)
    }
}

/// What the control module reported in one step, for the world's bookkeeping.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Report {
    /// Its state after the step.
    pub state: State,
    /// The mission's phase.
    pub phase: Phase,
    /// Junction edges it detected this step (left, right).
    pub junction: (bool, bool),
}

/// The simulated world of one run: the maze, the robot's body, the clock and the scoring.
/// A control module, in process ([`run`]) or on the simulated chip (`labyrint-hil`), is
/// coupled to it through [`World::inputs`], [`World::report`] and [`World::advance`].
pub struct World<'a> {
    maze: &'a Maze,
    cfg: Config,
    rng: Rng,
    body: Body,
    bias: f64,
    t: f64,
    sample: u64,
    pickup_since: Option<f64>,
    lateral_sq: f64,
    heading_sq: f64,
    lateral_n: u64,
    straight_since: (f64, f64),
    last_state: State,
    truth: Edges,
    last_cell: (isize, isize),
    delivering: bool,
    started: Instant,
    out: PhysicsRun,
}

/// When the start button is pressed, s.
const START_AT_S: f64 = 0.2;

impl<'a> World<'a> {
    /// The robot at rest on the maze's start, facing its start heading.
    pub fn new(maze: &'a Maze, cfg: &Config) -> World<'a> {
        let mut rng = Rng::new(cfg.seed);
        let sign = if rng.chance(0.5) { 1.0 } else { -1.0 };
        let start = maze.start();
        let body = Body {
            x: start.col as f64 * CELL_M + CELL_M / 2.0,
            y: -(start.row as f64 * CELL_M + CELL_M / 2.0),
            a: heading_angle(maze.heading()),
            vl: 0.0,
            vr: 0.0,
            gain_l: 1.0 + sign * cfg.mismatch,
            gain_r: 1.0 - sign * cfg.mismatch,
            travel_l: 0.0,
            travel_r: 0.0,
            in_contact: false,
        };
        let bias = cfg.noise * 0.02 * rng.gauss();
        World {
            maze,
            cfg: *cfg,
            rng,
            straight_since: (body.x, body.y),
            body,
            bias,
            t: 0.0,
            sample: 0,
            pickup_since: None,
            lateral_sq: 0.0,
            heading_sq: 0.0,
            lateral_n: 0,
            last_state: State::Idle,
            truth: Edges::default(),
            last_cell: (start.row as isize, start.col as isize),
            delivering: false,
            started: Instant::now(),
            out: PhysicsRun::default(),
        }
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.t
    }

    /// This sample's sensor frame and buttons: the start button is pressed from 0.2 s on,
    /// the package-loaded button once the robot has waited the loading time in `pick_up`.
    pub fn inputs(&mut self) -> Inputs {
        let f = sense(
            self.maze,
            &self.body,
            &mut self.rng,
            self.cfg.noise,
            self.bias,
        );
        Inputs {
            frame: f,
            start: self.t >= START_AT_S,
            loaded: self
                .pickup_since
                .is_some_and(|s| self.t - s >= self.cfg.load_s),
        }
    }

    /// Takes note of what the control module did this sample. Returns whether the run is
    /// over (mission done or failed, or the time limit reached).
    pub fn report(&mut self, r: Report) -> bool {
        let state = r.state;
        let (maze, body, out) = (self.maze, &self.body, &mut self.out);
        if state != self.last_state && !out.transitions.contains(&(self.last_state, state)) {
            out.transitions.push((self.last_state, state));
        }
        if state == State::PickUp {
            self.pickup_since.get_or_insert(self.t);
        } else {
            self.pickup_since = None;
        }
        // Phase clock, from the start button.
        if self.t >= START_AT_S && state != State::Done && state != State::Failed {
            let i = Phase::ALL.iter().position(|&p| p == r.phase).unwrap_or(0);
            out.phase_s[i] += T_S_MS as f64 / 1000.0;
            self.delivering = r.phase == Phase::Deliver;
        }
        // Ground truth in straight driving.
        let driving = |s: State| {
            matches!(
                s,
                State::DriveAndMap | State::DriveForward | State::StepForward
            )
        };
        if !driving(state) || state != self.last_state && !driving(self.last_state) {
            self.straight_since = (body.x, body.y);
        }
        self.last_state = state;
        if !driving(state) {
            self.truth.pause();
        } else {
            self.truth.sample(maze, body, self.sample, r.junction);
            let axis = (body.a / std::f64::consts::FRAC_PI_2).round() * std::f64::consts::FRAC_PI_2;
            let (row, col) = cell_at(body.x, body.y);
            let (cx, cy) = (col as f64 * CELL_M + 0.2, -(row as f64 * CELL_M + 0.2));
            let (ux, uy) = (axis.cos(), axis.sin());
            let lateral = -(body.x - cx) * uy + (body.y - cy) * ux;
            let side = |s: f64| blocked(maze, cx - uy * s * CELL_M, cy + ux * s * CELL_M);
            // Straight corridors only, after their first cell (the PD needs one to take over
            // from a turn, a junction or a room).
            if !(side(1.0) && side(-1.0)) {
                self.straight_since = (body.x, body.y);
            }
            let (sx, sy) = self.straight_since;
            let moved = ((body.x - sx).powi(2) + (body.y - sy).powi(2)).sqrt();
            if moved > CELL_M && state != State::StepForward {
                self.lateral_sq += lateral * lateral;
                self.heading_sq += (body.a - axis).powi(2);
                self.lateral_n += 1;
                out.max_lateral_m = out.max_lateral_m.max(lateral.abs());
            }
        }
        if self.cfg.record && self.sample % 5 == 0 {
            out.trajectory.push((body.x / CELL_M, -body.y / CELL_M));
        }
        // The delivered route: cells entered while delivering.
        let here = cell_at(body.x, body.y);
        let pos = Pos::new(here.0.max(0) as usize, here.1.max(0) as usize);
        if self.delivering && out.route.is_empty() {
            out.route.push(pos);
        }
        if here != self.last_cell {
            if self.delivering {
                out.route.push(pos);
            }
            self.last_cell = here;
        }
        if matches!(state, State::Done | State::Failed) {
            return true;
        }
        if self.t > self.cfg.time_limit_s {
            out.failure = Some(format!("time limit of {} s reached", self.cfg.time_limit_s));
            return true;
        }
        false
    }

    /// The physics until the next sample, with these motor commands.
    pub fn advance(&mut self, cmds: (MotorCommand, MotorCommand)) {
        let steps = (T_S_MS as f64 / 1000.0 / DT).round() as usize;
        for _ in 0..steps {
            physics_step(
                self.maze,
                &mut self.body,
                cmds,
                self.cfg.slip,
                &mut self.out.collisions,
            );
        }
        self.t += T_S_MS as f64 / 1000.0;
        self.sample += 1;
    }

    /// The run's result. `failure` is the control module's own reason, if it gave one;
    /// `known(pos)` says whether the robot knew a maze cell at the end.
    pub fn finish(mut self, failure: Option<String>, known: impl Fn(Pos) -> bool) -> PhysicsRun {
        let maze = self.maze;
        let start = maze.start();
        let out = &mut self.out;
        out.sim_s = self.t;
        let at_start =
            cell_at(self.body.x, self.body.y) == (start.row as isize, start.col as isize);
        out.completed = self.last_state == State::Done && at_start;
        if out.failure.is_none() {
            out.failure = failure.or_else(|| {
                (self.last_state == State::Done && !at_start)
                    .then(|| "stopped away from the start".into())
            });
            if !out.completed && out.failure.is_none() {
                out.failure = Some(format!("ended in state {:?}", self.last_state));
            }
        }
        if self.lateral_n > 0 {
            out.rms_lateral_m = (self.lateral_sq / self.lateral_n as f64).sqrt();
            out.rms_heading_rad = (self.heading_sq / self.lateral_n as f64).sqrt();
        }
        let (tr, det, fa, mi) = self.truth.score();
        (
            out.junctions_true,
            out.junctions_detected,
            out.junctions_false,
            out.junctions_missed,
        ) = (tr, det, fa, mi);
        out.known = (0..maze.rows())
            .flat_map(|r| (0..maze.cols()).map(move |c| Pos::new(r, c)))
            .map(known)
            .collect();
        out.sim_wall_s = self.started.elapsed().as_secs_f64();
        self.out
    }
}

/// The simulator's side of [`Hardware`]: the world's frame and buttons in, the motor
/// commands out (the status is the firmware's concern; here the world reads the robot).
struct SimHardware<'w, 'a> {
    world: &'w mut World<'a>,
    buttons: (bool, bool),
    cmds: (MotorCommand, MotorCommand),
}

impl Hardware for SimHardware<'_, '_> {
    fn sensor_frame(&mut self) -> Option<SensorFrame> {
        let i = self.world.inputs();
        self.buttons = (i.start, i.loaded);
        Some(i.frame)
    }

    fn buttons(&mut self) -> (bool, bool) {
        self.buttons
    }

    fn set_motors(&mut self, left: MotorCommand, right: MotorCommand) {
        self.cmds = (left, right);
    }

    /// The telemetry has no reader in a batch run.
    fn send_pc(&mut self, _: &[u8]) {}
}

/// Simulates a whole mission in the physics simulator, the control module in process.
pub fn run(maze: &Maze, cfg: &Config) -> PhysicsRun {
    let frame = Frame::of(maze);
    let mut world = World::new(maze, cfg);
    let mut robot = Robot::new(Mission::new(cfg.strategy, cfg.stop), cfg.params);
    let mut link = RemoteLink::new(1);
    loop {
        let mut hw = SimHardware {
            world: &mut world,
            buttons: (false, false),
            cmds: Default::default(),
        };
        let Some(o) = control_step(&mut robot, &mut link, &mut hw) else {
            break;
        };
        let cmds = hw.cmds;
        let over = world.report(Report {
            state: robot.state(),
            phase: robot.mission().phase(),
            junction: o.telemetry.junction,
        });
        if over {
            break;
        }
        world.advance(cmds);
    }
    let failure = robot.mission().failure().map(|f| f.to_string());
    let map = robot.mission().map();
    world.finish(failure, |p| !map.is_unexplored(frame.to_map(p)))
}

fn heading_angle(h: labyrint_core::Heading) -> f64 {
    use labyrint_core::Heading::*;
    match h {
        North => std::f64::consts::FRAC_PI_2,
        East => 0.0,
        South => -std::f64::consts::FRAC_PI_2,
        West => std::f64::consts::PI,
    }
}

/// Sensor positions in the robot frame (x forward, y left), and their directions.
const SIDE_SENSORS: [(f64, f64, f64); 4] = [
    (0.06, 0.10, std::f64::consts::FRAC_PI_2), // x_v1: left front
    (-0.06, 0.10, std::f64::consts::FRAC_PI_2), // x_v2: left rear
    (-0.06, -0.10, -std::f64::consts::FRAC_PI_2), // x_h1: right rear
    (0.06, -0.10, -std::f64::consts::FRAC_PI_2), // x_h2: right front
];

fn world(body: &Body, fx: f64, fy: f64) -> (f64, f64) {
    let (c, s) = (body.a.cos(), body.a.sin());
    (body.x + fx * c - fy * s, body.y + fx * s + fy * c)
}

fn sense(maze: &Maze, body: &Body, rng: &mut Rng, noise: f64, bias: f64) -> SensorFrame {
    let mut side = [0u16; 4];
    for (i, &(fx, fy, dir)) in SIDE_SENSORS.iter().enumerate() {
        let (sx, sy) = world(body, fx, fy);
        let d = ray(maze, sx, sy, body.a + dir, 0.6);
        side[i] = reading(rng, noise, d, SIDE_K, SIDE_C, 40.0, true);
    }
    let d = ray(maze, body.x, body.y, body.a, 1.2);
    let front = reading(rng, noise, d, FRONT_K, FRONT_C, 100.0, false);
    let rate = (body.vr - body.vl) / TRACK_M + bias + noise * 0.005 * rng.gauss();
    let tick = UM_PER_TICK as f64 / 1e6;
    let goal = maze.goal();
    let (r, c) = cell_at(body.x, body.y);
    SensorFrame {
        side_mm: side,
        front_mm: front,
        gyro_mrad_s: (rate * 1000.0).round().clamp(-32000.0, 32000.0) as i16,
        enc_left: ((body.travel_l / tick).floor() as i64).rem_euclid(65536) as u16,
        enc_right: ((body.travel_r / tick).floor() as i64).rem_euclid(65536) as u16,
        on_goal: (r, c) == (goal.row as isize, goal.col as isize),
    }
}

fn motor_target(cmd: MotorCommand, gain: f64) -> f64 {
    let duty = cmd.duty as f64;
    let v = if duty <= DEAD_DUTY {
        0.0
    } else {
        gain * FULL_SPEED_M_S * (duty - DEAD_DUTY) / (255.0 - DEAD_DUTY)
    };
    if cmd.forward {
        v
    } else {
        -v
    }
}

fn physics_step(
    maze: &Maze,
    b: &mut Body,
    cmds: (MotorCommand, MotorCommand),
    slip: f64,
    contacts: &mut u32,
) {
    let k = DT / MOTOR_TAU_S;
    b.vl += (motor_target(cmds.0, b.gain_l) - b.vl) * k;
    b.vr += (motor_target(cmds.1, b.gain_r) - b.vr) * k;
    b.travel_l += b.vl * DT;
    b.travel_r += b.vr * DT;
    let ground = 1.0 - slip;
    let v = (b.vl + b.vr) / 2.0 * ground;
    let w = (b.vr - b.vl) / TRACK_M * ground;
    let (px, py, pa) = (b.x, b.y, b.a);
    b.x += v * b.a.cos() * DT;
    b.y += v * b.a.sin() * DT;
    b.a += w * DT;
    let (hl, hw) = (ROBOT_LENGTH_M / 2.0, ROBOT_WIDTH_M / 2.0);
    let outline = [
        (hl, hw),
        (hl, -hw),
        (-hl, hw),
        (-hl, -hw),
        (hl, 0.0),
        (-hl, 0.0),
        (0.0, hw),
        (0.0, -hw),
    ];
    let hit = outline.iter().any(|&(fx, fy)| {
        let (x, y) = world(b, fx, fy);
        blocked(maze, x, y)
    });
    if hit {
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

/// True wall edges passed by the side sensors, and the detector's events, for scoring.
#[derive(Default)]
struct Edges {
    /// Last wall state seen by each side sensor (true: wall within 0.2 m beside it).
    last: Option<[bool; 4]>,
    /// Samples at which a true edge was passed, per side (left, right).
    truth: [Vec<u64>; 2],
    /// Samples at which the detector fired, per side.
    detected: [Vec<u64>; 2],
}

impl Edges {
    /// Not driving straight: the next sample starts afresh.
    fn pause(&mut self) {
        self.last = None;
    }

    fn sample(&mut self, maze: &Maze, body: &Body, sample: u64, det: (bool, bool)) {
        // Ground truth: is the cell beside each sensor blocked?
        let walls: [bool; 4] = std::array::from_fn(|i| {
            let (fx, fy, dir) = SIDE_SENSORS[i];
            let (sx, sy) = world(body, fx, fy);
            let a = body.a + dir;
            blocked(maze, sx + 0.2 * a.cos(), sy + 0.2 * a.sin())
        });
        if let Some(last) = self.last {
            for (i, side) in [(0usize, 0usize), (1, 0), (2, 1), (3, 1)] {
                if walls[i] != last[i] {
                    self.truth[side].push(sample);
                }
            }
        }
        self.last = Some(walls);
        // One edge may push the rate over the threshold two samples running: one event.
        for (side, fired) in [(0, det.0), (1, det.1)] {
            let v = &mut self.detected[side];
            if fired && v.last().is_none_or(|&l| sample > l + 2) {
                v.push(sample);
            }
        }
    }

    /// (true, detected, false, missed): a detection within 3 samples of a true edge on the
    /// same side matches it.
    fn score(&self) -> (u32, u32, u32, u32) {
        let near = |a: u64, b: u64| a.abs_diff(b) <= 3;
        let mut fa = 0;
        let mut mi = 0;
        for side in 0..2 {
            fa += self.detected[side]
                .iter()
                .filter(|&&d| !self.truth[side].iter().any(|&t| near(d, t)))
                .count();
            mi += self.truth[side]
                .iter()
                .filter(|&&t| !self.detected[side].iter().any(|&d| near(d, t)))
                .count();
        }
        let tr = self.truth[0].len() + self.truth[1].len();
        let det = self.detected[0].len() + self.detected[1].len();
        (tr as u32, det as u32, fa as u32, mi as u32)
    }
}
