//! The physics simulator: the robot in a maze, driven by the core's control module.
//!
//! | module | holds |
//! | --- | --- |
//! | [`world`] | the maze as 0.4 m blocks, coordinates, ray casting |
//! | [`body`] | the robot's outline, motors (dead band, saturation, time constant, mismatch), kinematics, slip, contacts |
//! | [`ir`] | the Sharp IR units' data-sheet timing (free-running, 38.3 +- 9.6 ms, held outputs) and beam width |
//! | [`model`] | the robot's build from its description: outline, track, motors, encoders, sensor positions, IR curves and tables |
//! | `sensors` | the side and front IR sensors (ray, Sharp-like curve, noise, 10-bit ADC, the core's table), gyro (the body's own turn, full scale 500 degrees/s), encoders, floor sensor |
//! | [`faults`] | fault models at two levels: placement, IR garbage / off / stuck / wrong panels, gyro drift, slip, a weak motor, false floor marks, lost and corrupted frames, knocks |
//! | `scoring` | ground truth: lateral offset and heading error in straight corridors, true junction edges against detected ones |
//!
//! This file couples them: [`World`] is one run's world (body, clock, scoring) that a control
//! module, in process ([`run`]) or on the simulated chip (`labyrint-hil`), drives through
//! [`World::inputs`], [`World::report`] and [`World::advance`]. The fault models
//! ([`faults`]) act through `sensors` and `body`, and on the link in [`run`].
//!
//! Deterministic: the same maze, settings and seed give the same run, bit for bit.

pub mod body;
pub mod faults;
pub mod ir;
pub mod model;
mod scoring;
mod sensors;
pub mod world;

use crate::frame::Frame;
use crate::goal::Briefing;
use body::{physics_step, Body, DT};
use faults::{FaultState, Faults};
use ir::{IrTiming, IrUnits};
use labyrint_core::control::hal::{control_step, Hardware};
use labyrint_core::control::robot::{Inputs, MotorCommand, Params, Robot, State};
use labyrint_core::control::sensor::{SensorFrame, T_S_MS};
use labyrint_core::link::remote::RemoteLink;
use labyrint_core::{Mission, Phase, StopRule, Strategy, TimeModel};
use labyrint_maze::{Maze, Pos, Rng};
use scoring::Scoring;
use sensors::{measure_units, sense};
use std::time::Instant;
use world::{cell_at, heading_angle, CELL_M};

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
    /// Faults ([`faults`]); by default the robot is placed at random in the start square.
    pub faults: Faults,
    /// The control module's settings.
    pub params: Params,
    /// Exploration strategy.
    pub strategy: Strategy,
    /// Stop rule.
    pub stop: StopRule,
    /// What the robot is told before it starts ([`crate::goal`]): nothing by default.
    pub brief: Briefing,
    /// Loading time at the start, s (the hand that presses the package-loaded button).
    pub load_s: f64,
    /// Simulated time after which the run is stopped as failed, s.
    pub time_limit_s: f64,
    /// Record the trajectory (for pictures).
    pub record: bool,
    /// The IR units' timing and beam ([`ir`]): the data sheets' by default.
    pub ir_timing: IrTiming,
    /// The robot's build ([`model`]): the built-in robot's by default. Its control
    /// settings go in `params` ([`labyrint_robot::Description::params`]).
    pub model: model::Model,
    /// The robot's name, as reports give it.
    pub robot: &'static str,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            seed: 1,
            mismatch: 0.05,
            noise: 1.0,
            slip: 0.0,
            faults: Faults::DEFAULT,
            params: Params::default(),
            strategy: Strategy::Best,
            stop: StopRule::Proven,
            brief: Briefing::default(),
            load_s: TimeModel::DEFAULT.load_ms as f64 / 1000.0,
            time_limit_s: 3600.0,
            record: false,
            ir_timing: IrTiming::DataSheet,
            model: model::Model::default(),
            robot: "default",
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
    /// What the robot knew of each maze cell at the moment it stopped exploring (`None`:
    /// it never did), for the picture of its proof ([`crate::proof`]).
    pub at_stop: Option<Vec<crate::proof::Seen>>,
    /// Samples the two figures above are taken over (0: no straight corridor was driven,
    /// and there are no figures).
    pub lateral_samples: u64,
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
    /// The mission ended exploring with its stop rule met: it claimed its route a shortest
    /// path.
    pub proven_claimed: bool,
    /// A claim that is false: the goal the robot believes in is not the maze's, or its
    /// shortest known start-goal length is not the true shortest path's.
    pub false_proof: bool,
    /// The run was ended by the time limit.
    pub timed_out: bool,
}

impl PhysicsRun {
    /// Total mission time, s.
    pub fn mission_s(&self) -> f64 {
        self.phase_s.iter().sum()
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
    faults: FaultState,
    ir: IrUnits,
    body: Body,
    bias: f64,
    t: f64,
    sample: u64,
    pickup_since: Option<f64>,
    last_state: State,
    last_phase: Phase,
    scoring: Scoring,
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
        let mut body = Body {
            model: cfg.model,
            x: start.col as f64 * CELL_M + CELL_M / 2.0,
            y: -(start.row as f64 * CELL_M + CELL_M / 2.0),
            a: heading_angle(maze.heading()),
            vl: 0.0,
            vr: 0.0,
            gl: 0.0,
            gr: 0.0,
            gain_l: 1.0 + sign * cfg.mismatch,
            gain_r: 1.0 - sign * cfg.mismatch,
            travel_l: 0.0,
            travel_r: 0.0,
            in_contact: false,
            w: 0.0,
            knock_rad: 0.0,
        };
        let bias = cfg.noise * 0.02 * rng.gauss();
        let mut faults = FaultState::new(cfg.faults, cfg.seed, maze);
        faults.place(&mut body);
        World {
            maze,
            cfg: *cfg,
            rng,
            faults,
            ir: IrUnits::new(cfg.ir_timing, cfg.seed),
            scoring: Scoring::new(&body, cfg.ir_timing),
            body,
            bias,
            t: 0.0,
            sample: 0,
            pickup_since: None,
            last_state: State::Idle,
            last_phase: Phase::Explore,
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

    /// Wall contacts so far.
    pub fn contacts(&self) -> u32 {
        self.out.collisions
    }

    /// The body's true pose: maze cell units (x east, y south) and heading, rad (east 0,
    /// counter-clockwise).
    pub fn pose(&self) -> (f64, f64, f64) {
        (self.body.x / CELL_M, -self.body.y / CELL_M, self.body.a)
    }

    /// `frame` as the sensor link delivers it: with the `frames` fault, lost (`None`) or
    /// corrupted on the wire and read back.
    pub fn over_link(&mut self, frame: SensorFrame) -> Option<SensorFrame> {
        self.faults.link(frame)
    }

    /// This sample's sensor frame and buttons: the start button is pressed from 0.2 s on,
    /// the package-loaded button once the robot has waited the loading time in `pick_up`.
    pub fn inputs(&mut self) -> Inputs {
        let f = sense(
            self.maze,
            &self.body,
            (&mut self.rng, self.cfg.noise),
            self.bias,
            self.t,
            (&mut self.ir, &mut self.faults),
        );
        self.body.knock_rad = 0.0;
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
        let out = &mut self.out;
        if state != self.last_state && !out.transitions.contains(&(self.last_state, state)) {
            out.transitions.push((self.last_state, state));
        }
        if state == State::PickUp {
            self.pickup_since.get_or_insert(self.t);
        } else {
            self.pickup_since = None;
        }
        // The delivery lasts until the robot drops the package in the goal: the mission turns
        // to the way home when it decides to drop it, which on a known route it may do before
        // the goal cell (where an arc may follow, 240 mm before its centre); the drive into
        // the cell is still the delivery's, and so are the cells it enters.
        let phase = if self.last_phase == Phase::Deliver
            && r.phase != Phase::Deliver
            && state != State::Drop
        {
            Phase::Deliver
        } else {
            r.phase
        };
        if self.clock(state, phase) {
            self.delivering = phase == Phase::Deliver;
        }
        let (maze, body, out) = (self.maze, &self.body, &mut self.out);
        // Ground truth in straight driving.
        self.scoring
            .sample(maze, body, state, self.last_state, self.sample, r.junction);
        self.last_state = state;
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
        matches!(state, State::Done | State::Failed) || self.time_up()
    }

    /// The phase clock, from the start button until the mission is over: this sample counts
    /// to `phase`. Returns whether it ran.
    fn clock(&mut self, state: State, phase: Phase) -> bool {
        if self.t < START_AT_S || matches!(state, State::Done | State::Failed) {
            return false;
        }
        let i = Phase::ALL.iter().position(|&p| p == phase).unwrap_or(0);
        self.out.phase_s[i] += T_S_MS as f64 / 1000.0;
        self.last_phase = phase;
        true
    }

    /// Whether the time limit is reached; if so the run's failure says so.
    fn time_up(&mut self) -> bool {
        if self.t <= self.cfg.time_limit_s {
            return false;
        }
        self.out.failure = Some(format!("time limit of {} s reached", self.cfg.time_limit_s));
        self.out.timed_out = true;
        true
    }

    /// A tick in which the control module got no frame: only the clocks go on. Returns
    /// whether the time limit is reached.
    pub fn report_idle(&mut self) -> bool {
        self.clock(self.last_state, self.last_phase);
        self.time_up()
    }

    /// The physics until the next sample, with these motor commands.
    pub fn advance(&mut self, cmds: (MotorCommand, MotorCommand)) {
        let steps = (T_S_MS as f64 / 1000.0 / DT).round() as usize;
        let slip = self.cfg.slip + self.faults.slip(self.t);
        let torque = self.faults.torque(self.t);
        for k in 0..steps {
            physics_step(
                self.maze,
                &mut self.body,
                cmds,
                (slip, torque),
                &mut self.out.collisions,
            );
            let t = self.t + (k + 1) as f64 * DT;
            measure_units(
                self.maze,
                &self.body,
                t,
                &mut self.ir,
                &mut self.rng,
                &self.faults,
            );
        }
        self.faults.bump(self.t, self.maze, &mut self.body);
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
        self.scoring.finish(out);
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
    /// The world's frame as the link delivers it: with the `frames` fault, lost or
    /// corrupted on the wire (the buttons are wired, not on the link).
    fn sensor_frame(&mut self) -> Option<SensorFrame> {
        let i = self.world.inputs();
        self.buttons = (i.start, i.loaded);
        self.world.over_link(i.frame)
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
    let mission = cfg.brief.brief(maze, Mission::new(cfg.strategy, cfg.stop));
    let mut robot = Robot::new(mission, cfg.params);
    let mut link = RemoteLink::new(1);
    let mut cmds = Default::default();
    let mut at_stop = None;
    loop {
        let mut hw = SimHardware {
            world: &mut world,
            buttons: (false, false),
            cmds,
        };
        let Some(o) = control_step(&mut robot, &mut link, &mut hw) else {
            // No frame this tick (lost on the link): the motors keep their commands.
            if world.report_idle() {
                break;
            }
            world.advance(cmds);
            continue;
        };
        cmds = hw.cmds;
        if at_stop.is_none() && robot.mission().phase() != Phase::Explore {
            at_stop = Some(frame.seen(maze, robot.mission().map()));
        }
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
    let failure = robot.failure().map(|f| frame.failure_text(&f, maze));
    let mut mission = robot.into_mission();
    let (claimed, false_proof) = claim(maze, &cfg.brief, &mut mission);
    let map = mission.map();
    let mut out = world.finish(failure, |p| !map.is_unexplored(frame.to_map(p)));
    out.proven_claimed = claimed;
    out.false_proof = false_proof;
    out.at_stop = at_stop;
    out
}

/// Whether the mission claimed its route a shortest path, and whether that claim is false
/// against the maze file (the robot's goal is none of the goal's cells as `brief` has them,
/// or its shortest known start-goal length is not the true shortest).
pub fn claim(maze: &Maze, brief: &Briefing, mission: &mut Mission) -> (bool, bool) {
    if !mission.claimed() {
        return (false, false);
    }
    let frame = Frame::of(maze);
    // Judged as it was made: the goal and length at the claim (the map may change after,
    // on the way home), else the map as it ends.
    let (goal, length) = match mission.claim() {
        Some((g, Some(len))) => (Some(g), Some(len)),
        _ => (
            mission.goal(),
            mission.proof().ok().flatten().and_then(|p| p.pessimistic),
        ),
    };
    let right_goal = goal.is_some_and(|g| brief.goal(maze).iter().any(|&p| frame.to_map(p) == g));
    let right_length = length.map(u32::from) == brief.shortest(maze);
    (true, !(right_goal && right_length))
}
