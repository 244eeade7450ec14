//! The control module: the seed's hierarchical state machine (SPEC 4.1) and the one step
//! function, called every `T_s` with a sensor frame, answering with two motor commands.
//!
//! - **Mode**: [`Mode::Autonomous`] or [`Mode::Manual`].
//! - **Task**: from the cell-level [`Mission`] (Explore, Return, PickUp, Deliver).
//! - **State**: [`State`]: `drive_and_map`, `drive_forward`, `step_forward`, `stop`, the turns,
//!   `decide`, `pick_up`, `drop`. Each state is its own method returning the next state.
//!
//! Driving from cell to cell: the robot keeps `s`, its distance past the centre of the cell it
//! last stood in, from the wheel encoders. 70 mm before the next centre it reads the walls of
//! that cell and the corridor ahead, hands them to the mission and gets the next motion; a
//! further cell forward keeps it rolling, anything else brakes it to a stop on the centre.
//! Wall edges seen by the junction detector stand on cell boundaries and correct `s`; so does
//! the front wall when it stops before one. Turns are measured with the gyro. In corridors the
//! PD law centres the robot; in junctions (`step_forward`) it is off and the gyro holds the
//! heading the walls last gave.

use crate::cell::{Cell, Heading, Turn};
use crate::junction::{JunctionDetector, DEFAULT_THRESHOLD_MM_S};
use crate::mission::{Failure, Mission, Motion, Task};
use crate::observe::Observation;
use crate::pd::{apply, pd, Gains, PdTerms, WALL_MM};
use crate::sensor::{SensorFrame, D_MM, T_S_MS, UM_PER_TICK};
use crate::time::CELL_MM;

/// The top level of the state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// The mission drives.
    Autonomous,
    /// The PC drives (SPEC 1).
    Manual,
}

/// The elementary behaviours (SPEC 4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum State {
    /// Waiting for the start button (gyro bias is measured meanwhile).
    Idle,
    /// At rest on a cell centre: read the walls, ask the mission.
    Decide,
    /// Exploring along a corridor: PD centring on, mapping at each cell.
    DriveAndMap,
    /// Along a known corridor (returning, delivering): PD centring on.
    DriveForward,
    /// Through a junction: centring off, heading held by the gyro.
    StepForward,
    /// Braking to rest on the next cell centre.
    Stop,
    /// Turning 90 degrees left on the spot.
    TurnLeft,
    /// Turning 90 degrees right on the spot.
    TurnRight,
    /// Turning 180 degrees on the spot.
    TurnAround,
    /// At the start, waiting for the package-loaded button.
    PickUp,
    /// Leaving the package in the goal cell.
    Drop,
    /// Mission over: motors off.
    Done,
    /// The mission failed: motors off.
    Failed,
    /// Driven by manual commands.
    Manual,
}

impl State {
    /// Every state, in the order of their codes (`state as u8`).
    pub const ALL: [State; 14] = [
        State::Idle,
        State::Decide,
        State::DriveAndMap,
        State::DriveForward,
        State::StepForward,
        State::Stop,
        State::TurnLeft,
        State::TurnRight,
        State::TurnAround,
        State::PickUp,
        State::Drop,
        State::Done,
        State::Failed,
        State::Manual,
    ];

    /// The state with this code, as sent on the status link.
    pub fn from_code(code: u8) -> Option<State> {
        State::ALL.get(code as usize).copied()
    }
}

/// Manual drive commands (from the PC link).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ManualCommand {
    /// Both motors forward at this duty.
    Forward(u8),
    /// Both motors backward at this duty.
    Back(u8),
    /// Spin left at this duty.
    Left(u8),
    /// Spin right at this duty.
    Right(u8),
    /// Motors off.
    Stop,
}

/// Settings a user tunes (SPEC 4.2: the gains are found by experiment).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Params {
    /// The PD gains.
    pub gains: Gains,
    /// Cruise speed, mm/s.
    pub speed_mm_s: u32,
    /// Acceleration, mm/s^2.
    pub accel_mm_s2: u32,
    /// Braking, mm/s^2.
    pub brake_mm_s2: u32,
    /// Junction threshold on `Dx_v`, `Dx_h`, mm/s.
    pub junction_mm_s: u32,
    /// Duty of both motors when turning on the spot.
    pub turn_duty: u8,
    /// Heading hold in `step_forward`: duty steps per radian of heading error.
    pub heading_gain: i32,
    /// Duty below which the motors do not turn (feed-forward).
    pub dead_duty: u8,
    /// Wheel speed at full duty, mm/s (feed-forward).
    pub full_speed_mm_s: u32,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            gains: Gains::default(),
            speed_mm_s: 300,
            accel_mm_s2: 600,
            brake_mm_s2: 900,
            junction_mm_s: DEFAULT_THRESHOLD_MM_S,
            turn_duty: 90,
            heading_gain: 400,
            dead_duty: 20,
            full_speed_mm_s: 600,
        }
    }
}

/// One motor's command: an 8-bit PWM duty and a direction bit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MotorCommand {
    /// PWM duty.
    pub duty: u8,
    /// Direction bit: forward when set.
    pub forward: bool,
}

/// Buttons and link commands that come with a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Inputs {
    /// The sensor module's frame.
    pub frame: SensorFrame,
    /// The autonomous-start button is pressed.
    pub start: bool,
    /// The package-loaded button is pressed.
    pub loaded: bool,
}

/// What the control module tells the world each step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Telemetry {
    /// Mode.
    pub mode: Mode,
    /// Task of the mission.
    pub task: Task,
    /// State.
    pub state: State,
    /// The cell the robot is in or heading for, map terms.
    pub cell: Cell,
    /// Its heading, map terms.
    pub heading: Heading,
    /// The PD law's terms this step.
    pub pd: PdTerms,
    /// Distance past the last cell centre, mm.
    pub s_mm: i32,
    /// A junction edge was detected this step (left, right).
    pub junction: (bool, bool),
    /// The observation and motion of a decision taken this step.
    pub decision: Option<(Observation, Motion)>,
    /// Why the mission failed, if it did.
    pub failure: Option<Failure>,
    /// Manual mode stopped the motors: the link went quiet ([`LINK_TIMEOUT_MS`]).
    pub link_lost: bool,
}

/// The step function's answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Output {
    /// Left motor.
    pub left: MotorCommand,
    /// Right motor.
    pub right: MotorCommand,
    /// Telemetry.
    pub telemetry: Telemetry,
}

/// Where the robot reads a cell's walls while rolling: this far before its centre, mm.
pub const DECIDE_BEFORE_MM: i32 = 70;
/// Side sensors sit this far before and behind the robot's centre, mm.
const HALF_D: i32 = D_MM as i32 / 2;
/// In [`Mode::Manual`], the motors stop when no command or heartbeat came over the link for
/// this long, ms: two of the ground station's heartbeats (one every 100 ms) missed. The robot
/// then stands still within 500 ms of losing the link, the wheels' run-down included.
pub const LINK_TIMEOUT_MS: u16 = 200;

/// Half a turn and a quarter turn, mrad.
const QUARTER_MRAD: i32 = 1571;

/// The control module.
pub struct Robot {
    mission: Mission,
    params: Params,
    mode: Mode,
    state: State,
    /// Motion to carry out once stopped on the centre.
    pending: Option<Motion>,
    /// The next cell's walls were read for this segment.
    decided: bool,
    s_um: i32,
    last_enc: Option<(u16, u16)>,
    v_ref_mm_s: i32,
    yaw_urad: i32,
    yaw_mrad: i32,
    yaw_goal_mrad: i32,
    turn_start_mrad: i32,
    turn_target_mrad: i32,
    settle: u8,
    bias_sum: i32,
    bias_n: i32,
    bias: i32,
    wait_steps: u16,
    junction: JunctionDetector,
    /// Samples since the last junction edge.
    quiet: u8,
    manual: ManualCommand,
    /// Milliseconds since the link was last heard.
    link_quiet_ms: u16,
    failure: Option<Failure>,
}

impl Robot {
    /// A robot about to run `mission`, waiting for the start button.
    pub fn new(mission: Mission, params: Params) -> Robot {
        Robot {
            mission,
            params,
            mode: Mode::Autonomous,
            state: State::Idle,
            pending: None,
            decided: false,
            s_um: 0,
            last_enc: None,
            v_ref_mm_s: 0,
            yaw_urad: 0,
            yaw_mrad: 0,
            yaw_goal_mrad: 0,
            turn_start_mrad: 0,
            turn_target_mrad: 0,
            settle: 0,
            bias_sum: 0,
            bias_n: 0,
            bias: 0,
            wait_steps: 0,
            junction: JunctionDetector::default(),
            quiet: 0,
            manual: ManualCommand::Stop,
            link_quiet_ms: 0,
            failure: None,
        }
    }

    /// The mission (map, pose, task).
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// The state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The tunable settings.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Changes the settings at run time (gains, speed, thresholds).
    pub fn set_params(&mut self, params: Params) {
        self.params = params;
    }

    /// Switches mode. Into Manual the motors stop until a command comes; back to Autonomous
    /// the robot waits for the start button again.
    pub fn set_mode(&mut self, mode: Mode) {
        self.link_heard();
        if mode != self.mode {
            self.mode = mode;
            self.manual = ManualCommand::Stop;
            self.state = match mode {
                Mode::Manual => State::Manual,
                Mode::Autonomous => State::Idle,
            };
        }
    }

    /// A manual drive command (used in Manual mode only). It counts as hearing the link.
    pub fn manual(&mut self, cmd: ManualCommand) {
        self.manual = cmd;
        self.link_heard();
    }

    /// Something good came over the link (any command, or a heartbeat): Manual mode keeps
    /// driving for another [`LINK_TIMEOUT_MS`].
    pub fn link_heard(&mut self) {
        self.link_quiet_ms = 0;
    }

    /// Whether Manual mode has stopped the motors for want of the link.
    pub fn link_lost(&self) -> bool {
        self.mode == Mode::Manual && self.link_quiet_ms >= LINK_TIMEOUT_MS
    }

    /// One control step: a frame in, two motor commands and telemetry out.
    pub fn step(&mut self, inputs: &Inputs) -> Output {
        let f = &inputs.frame;
        // Odometry: distance along the track from the encoders' mean.
        let (dl, dr) = match self.last_enc.replace((f.enc_left, f.enc_right)) {
            Some((l, r)) => (
                f.enc_left.wrapping_sub(l) as i16 as i32,
                f.enc_right.wrapping_sub(r) as i16 as i32,
            ),
            None => (0, 0),
        };
        self.s_um += (dl + dr) * UM_PER_TICK as i32 / 2;
        let rate = f.gyro_mrad_s as i32 - self.bias;
        // Integrate in microradians (mrad/s x ms), so no fraction of a step is lost.
        self.yaw_urad += rate * T_S_MS as i32;
        self.yaw_mrad = self.yaw_urad / 1000;
        self.link_quiet_ms = self.link_quiet_ms.saturating_add(T_S_MS as u16);
        if self.link_lost() {
            // The link watchdog: a robot driven by hand must not drive on blind.
            self.manual = ManualCommand::Stop;
        }
        let mut tele = Telemetry {
            mode: self.mode,
            task: self.mission.task(),
            state: self.state,
            cell: self.mission.pose().0,
            heading: self.mission.pose().1,
            pd: PdTerms::default(),
            s_mm: self.s_um / 1000,
            junction: (false, false),
            decision: None,
            failure: self.failure,
            link_lost: self.link_lost(),
        };
        let (left, right) = match self.state {
            State::Idle => self.idle(inputs),
            State::Decide => self.decide(f, &mut tele),
            State::DriveAndMap | State::DriveForward | State::StepForward | State::Stop => {
                self.drive(f, &mut tele)
            }
            State::TurnLeft | State::TurnRight | State::TurnAround => self.turn(rate),
            State::PickUp => self.pick_up(inputs),
            State::Drop => self.drop_package(),
            State::Done | State::Failed => (stopped(), stopped()),
            State::Manual => self.manual_drive(),
        };
        tele.state = self.state;
        tele.task = self.mission.task();
        tele.failure = self.failure;
        Output {
            left,
            right,
            telemetry: tele,
        }
    }

    /// `Idle`: measure the gyro's bias at rest until the start button.
    fn idle(&mut self, inputs: &Inputs) -> (MotorCommand, MotorCommand) {
        self.bias_sum += inputs.frame.gyro_mrad_s as i32;
        self.bias_n += 1;
        if inputs.start {
            if self.bias_n > 0 {
                self.bias = self.bias_sum / self.bias_n;
            }
            self.yaw_urad = 0;
            self.yaw_mrad = 0;
            self.yaw_goal_mrad = 0;
            self.state = State::Decide;
        }
        (stopped(), stopped())
    }

    /// `decide`: at rest on a centre, read the walls and ask the mission.
    fn decide(&mut self, f: &SensorFrame, tele: &mut Telemetry) -> (MotorCommand, MotorCommand) {
        let obs = observe(f, 0);
        match self.mission.step(&obs) {
            Ok(motion) => {
                tele.decision = Some((obs, motion));
                self.state = self.start_motion(motion);
            }
            Err(e) => self.fail(e),
        }
        (stopped(), stopped())
    }

    fn fail(&mut self, e: Failure) {
        self.failure = Some(e);
        self.state = State::Failed;
    }

    /// The state that carries out `motion` from rest on a centre.
    fn start_motion(&mut self, motion: Motion) -> State {
        match motion {
            Motion::Forward => {
                self.s_um = 0;
                self.decided = false;
                self.junction.reset();
                self.drive_state()
            }
            Motion::Turn(t) => {
                let q = match t {
                    Turn::Left => 1,
                    Turn::Right => -1,
                    Turn::Around => 2,
                    Turn::Straight => 0,
                };
                self.turn_start_mrad = self.yaw_mrad;
                self.turn_target_mrad = self.yaw_goal_mrad + q * QUARTER_MRAD;
                self.yaw_goal_mrad = self.turn_target_mrad;
                self.settle = 0;
                match t {
                    Turn::Left => State::TurnLeft,
                    Turn::Right => State::TurnRight,
                    Turn::Around => State::TurnAround,
                    Turn::Straight => State::Decide,
                }
            }
            Motion::Load => {
                self.wait_steps = 0;
                State::PickUp
            }
            Motion::Drop => {
                self.wait_steps = 0;
                State::Drop
            }
            Motion::Done => State::Done,
        }
    }

    fn drive_state(&self) -> State {
        if self.mission.task() == Task::Explore {
            State::DriveAndMap
        } else {
            State::DriveForward
        }
    }

    /// `drive_and_map`, `drive_forward`, `step_forward` and `stop`: rolling toward the next
    /// centre.
    fn drive(&mut self, f: &SensorFrame, tele: &mut Telemetry) -> (MotorCommand, MotorCommand) {
        let p = self.params;
        let cell = CELL_MM as i32;
        let (jl, jr) = self.junction.update(f.side_mm, p.junction_mm_s);
        tele.junction = (jl.is_some(), jr.is_some());
        // A wall edge stands on the boundary halfway to the next centre.
        for e in [jl, jr].into_iter().flatten() {
            let s = self.s_um / 1000;
            let at = if e.front { s + HALF_D } else { s - HALF_D };
            if (at - cell / 2).abs() < 60 {
                let corrected = if e.front {
                    cell / 2 - HALF_D
                } else {
                    cell / 2 + HALF_D
                };
                self.s_um = corrected * 1000;
            }
        }
        let s = self.s_um / 1000;
        // Read the next cell and decide, 70 mm before its centre.
        if !self.decided && s >= cell - DECIDE_BEFORE_MM && self.state != State::Stop {
            self.decided = true;
            let obs = observe(f, DECIDE_BEFORE_MM);
            match self.mission.step(&obs) {
                Ok(Motion::Forward) => tele.decision = Some((obs, Motion::Forward)),
                Ok(m) => {
                    tele.decision = Some((obs, m));
                    self.pending = Some(m);
                    self.state = State::Stop;
                }
                Err(e) => {
                    self.fail(e);
                    return (stopped(), stopped());
                }
            }
        }
        // Past the centre while rolling on: the next segment.
        if s >= cell && self.state != State::Stop {
            self.s_um -= cell * 1000;
            self.decided = false;
        }
        // Speed profile: accelerate to cruise, or brake to rest on the centre.
        let mut v_max = p.speed_mm_s as i32;
        if self.state == State::Stop {
            let mut to_go = cell - self.s_um / 1000;
            if f.front_mm < 450 {
                // A wall ahead: the centre is 200 mm from it.
                to_go = to_go.min(f.front_mm as i32 - cell / 2);
            }
            if to_go <= 2 || (self.v_ref_mm_s == 0 && to_go < 20) {
                return self.arrive();
            }
            let brake = crate::time::isqrt(2 * p.brake_mm_s2 as u64 * to_go.max(0) as u64) as i32;
            v_max = v_max.min(brake.max(40));
        }
        let step = (p.accel_mm_s2 as i32 * T_S_MS as i32 / 1000).max(1);
        self.v_ref_mm_s = (self.v_ref_mm_s + step).min(v_max);
        let v = duty_for(&p, self.v_ref_mm_s);
        let terms = pd(v, f.side_mm, p.gains);
        tele.pd = terms;
        let wall_beside = terms.walls.0 || terms.walls.1;
        let u = if wall_beside && self.state != State::StepForward {
            // The walls give the corridor's direction: e_theta = -2 d theta, so the corridor
            // lies at yaw + e_theta / 2d. Follow it slowly: this is the heading the gyro holds
            // through the next junction and the base of the next turn.
            // Only on steady walls: next to an edge one sensor of a pair reads half the gap.
            if self.quiet >= 3 && terms.e_theta.abs() < 40 {
                let corridor = self.yaw_mrad + terms.e_theta * 1000 / (2 * D_MM as i32);
                self.yaw_goal_mrad += (corridor - self.yaw_goal_mrad) / 8;
            }
            terms.u
        } else {
            let err = self.yaw_mrad - self.yaw_goal_mrad;
            (-(p.heading_gain * err) / 1000).clamp(-(v as i32) / 2, v as i32 / 2)
        };
        // State changes on junction edges: centring off in junctions, back on after.
        if self.state != State::Stop {
            let any_edge = jl.is_some() || jr.is_some();
            self.quiet = if any_edge {
                0
            } else {
                self.quiet.saturating_add(1)
            };
            self.state = match self.state {
                State::DriveAndMap | State::DriveForward if any_edge => State::StepForward,
                // On the far side: no edge for a few samples and a whole wall beside us.
                State::StepForward if self.quiet >= 3 && wall_beside => self.drive_state(),
                other => other,
            };
        }
        let (l, r) = apply(v, u);
        (forward(l), forward(r))
    }

    /// On the centre: carry out the pending motion.
    fn arrive(&mut self) -> (MotorCommand, MotorCommand) {
        self.v_ref_mm_s = 0;
        self.s_um = 0;
        self.decided = false;
        self.state = match self.pending.take() {
            Some(m) => self.start_motion(m),
            None => State::Decide,
        };
        (stopped(), stopped())
    }

    /// The turns: spin until the gyro says the target heading is reached, then settle.
    fn turn(&mut self, rate: i32) -> (MotorCommand, MotorCommand) {
        let to_go = self.turn_target_mrad - self.yaw_mrad;
        // Stop early by what the spin-down will still turn (about 60 ms at this rate).
        let lead = rate * 60 / 1000;
        let remaining = to_go - lead;
        let done = if self.turn_target_mrad >= self.turn_start_mrad {
            remaining <= 0
        } else {
            remaining >= 0
        };
        if done || self.settle > 0 {
            self.settle += 1;
            if self.settle > 8 && rate.abs() < 60 {
                self.junction.reset();
                self.state = State::Decide;
            }
            return (stopped(), stopped());
        }
        let d = self.params.turn_duty;
        if to_go > 0 {
            (backward(d), forward(d))
        } else {
            (forward(d), backward(d))
        }
    }

    /// `pick_up`: wait for the package-loaded button (re-measuring the gyro's bias).
    fn pick_up(&mut self, inputs: &Inputs) -> (MotorCommand, MotorCommand) {
        self.wait_steps = self.wait_steps.saturating_add(1);
        if inputs.loaded && self.wait_steps > 5 {
            self.state = State::Decide;
        }
        (stopped(), stopped())
    }

    /// `drop`: release the package (half a second), then go on.
    fn drop_package(&mut self) -> (MotorCommand, MotorCommand) {
        self.wait_steps = self.wait_steps.saturating_add(1);
        if self.wait_steps as u32 * T_S_MS >= 500 {
            self.state = State::Decide;
        }
        (stopped(), stopped())
    }

    fn manual_drive(&mut self) -> (MotorCommand, MotorCommand) {
        match self.manual {
            ManualCommand::Forward(d) => (forward(d), forward(d)),
            ManualCommand::Back(d) => (backward(d), backward(d)),
            ManualCommand::Left(d) => (backward(d), forward(d)),
            ManualCommand::Right(d) => (forward(d), backward(d)),
            ManualCommand::Stop => (stopped(), stopped()),
        }
    }
}

/// The cell-level observation from a frame, the robot's centre `offset` mm before the
/// centre of the cell it reads.
pub fn observe(f: &SensorFrame, offset_mm: i32) -> Observation {
    // The front sensor of each pair (x_v1 left, x_h2 right) decides: at the reading point it
    // is the one nearer the cell's centre (the rear one is 130 mm before it, near the edge).
    let [v1, _, _, h2] = f.side_mm;
    let d = f.front_mm as i32;
    let (ahead_open, ahead_blocked) = if d < 400 + offset_mm {
        (0, true)
    } else if d < (730 + offset_mm).min(770) {
        (1, true)
    } else {
        (2, false)
    };
    Observation {
        left_blocked: v1 < WALL_MM,
        right_blocked: h2 < WALL_MM,
        ahead_open,
        ahead_blocked,
        on_goal: f.on_goal,
    }
}

/// The duty that the feed-forward model gives for a wheel speed.
fn duty_for(p: &Params, v_mm_s: i32) -> u8 {
    if v_mm_s <= 0 {
        return 0;
    }
    let span = 255 - p.dead_duty as i32;
    (p.dead_duty as i32 + v_mm_s * span / p.full_speed_mm_s.max(1) as i32).clamp(0, 255) as u8
}

const fn stopped() -> MotorCommand {
    MotorCommand {
        duty: 0,
        forward: true,
    }
}

const fn forward(duty: u8) -> MotorCommand {
    MotorCommand {
        duty,
        forward: true,
    }
}

const fn backward(duty: u8) -> MotorCommand {
    MotorCommand {
        duty,
        forward: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{StopRule, Strategy};

    fn robot() -> Robot {
        Robot::new(
            Mission::new(Strategy::Best, StopRule::Proven),
            Params::default(),
        )
    }

    fn corridor_frame() -> SensorFrame {
        SensorFrame {
            side_mm: [100; 4],
            front_mm: 800,
            ..SensorFrame::default()
        }
    }

    #[test]
    fn idle_waits_for_the_start_button_with_motors_off() {
        let mut r = robot();
        let mut inputs = Inputs {
            frame: corridor_frame(),
            ..Inputs::default()
        };
        for _ in 0..5 {
            let o = r.step(&inputs);
            assert_eq!(o.telemetry.state, State::Idle);
            assert_eq!((o.left.duty, o.right.duty), (0, 0));
        }
        inputs.start = true;
        assert_eq!(r.step(&inputs).telemetry.state, State::Decide);
        // Decide reads the corridor ahead and sets off.
        let o = r.step(&inputs);
        assert_eq!(o.telemetry.state, State::DriveAndMap);
        let (obs, motion) = o.telemetry.decision.unwrap();
        assert!(obs.left_blocked && obs.right_blocked && obs.ahead_open == 2);
        assert_eq!(motion, Motion::Forward);
        // And accelerates, centred: equal duties in the middle of the corridor.
        let o = r.step(&inputs);
        assert!(o.left.duty > 0 && o.left.duty == o.right.duty && o.left.forward);
    }

    #[test]
    fn manual_mode_stops_when_the_link_goes_quiet() {
        let mut r = robot();
        r.set_mode(Mode::Manual);
        let inputs = Inputs {
            frame: corridor_frame(),
            ..Inputs::default()
        };
        r.manual(ManualCommand::Forward(100));
        let quiet_steps = (LINK_TIMEOUT_MS as u32 / T_S_MS) as usize;
        for i in 1..quiet_steps {
            let o = r.step(&inputs);
            assert_eq!(o.left, forward(100), "step {i}");
            assert!(!o.telemetry.link_lost);
        }
        let o = r.step(&inputs);
        assert_eq!((o.left, o.right), (stopped(), stopped()));
        assert!(o.telemetry.link_lost);
        // Stays stopped, even when the link comes back, until a new command.
        r.link_heard();
        let o = r.step(&inputs);
        assert_eq!(o.left, stopped());
        assert!(!o.telemetry.link_lost);
        // A heartbeat a tick keeps a command alive for as long as they come.
        r.manual(ManualCommand::Left(80));
        for _ in 0..3 * quiet_steps {
            r.link_heard();
            assert_eq!(r.step(&inputs).right, forward(80));
        }
    }

    #[test]
    fn autonomous_mode_drives_on_without_the_link() {
        let mut r = robot();
        let inputs = Inputs {
            frame: corridor_frame(),
            start: true,
            ..Inputs::default()
        };
        for i in 0..100u16 {
            let mut f = inputs;
            f.frame.enc_left = i * 11;
            f.frame.enc_right = i * 11;
            let o = r.step(&f);
            assert!(!o.telemetry.link_lost);
            if i > 5 {
                assert!(o.left.duty > 0, "step {i}: {:?}", o.telemetry.state);
            }
        }
    }

    #[test]
    fn manual_mode_follows_commands_and_returns_to_idle() {
        let mut r = robot();
        r.set_mode(Mode::Manual);
        let inputs = Inputs {
            frame: corridor_frame(),
            ..Inputs::default()
        };
        assert_eq!(r.step(&inputs).telemetry.state, State::Manual);
        r.manual(ManualCommand::Forward(100));
        let o = r.step(&inputs);
        assert_eq!((o.left, o.right), (forward(100), forward(100)));
        r.manual(ManualCommand::Left(80));
        let o = r.step(&inputs);
        assert_eq!((o.left, o.right), (backward(80), forward(80)));
        r.manual(ManualCommand::Back(60));
        assert_eq!(r.step(&inputs).left, backward(60));
        r.manual(ManualCommand::Right(70));
        assert_eq!(r.step(&inputs).right, backward(70));
        r.manual(ManualCommand::Stop);
        assert_eq!(r.step(&inputs).left.duty, 0);
        r.set_mode(Mode::Autonomous);
        assert_eq!(r.step(&inputs).telemetry.state, State::Idle);
    }

    #[test]
    fn observation_thresholds() {
        let mut f = corridor_frame();
        f.front_mm = 210;
        let o = observe(&f, 0);
        assert_eq!((o.ahead_open, o.ahead_blocked), (0, true));
        f.front_mm = 600;
        assert_eq!(observe(&f, 0).ahead_open, 1);
        f.front_mm = 670;
        assert_eq!(observe(&f, DECIDE_BEFORE_MM).ahead_open, 1);
        f.front_mm = 800;
        assert_eq!(observe(&f, DECIDE_BEFORE_MM).ahead_open, 2);
        f.side_mm = [300, 300, 100, 100];
        let o = observe(&f, 0);
        assert!(!o.left_blocked && o.right_blocked);
    }

    #[test]
    fn state_codes_round_trip() {
        for s in State::ALL {
            assert_eq!(State::from_code(s as u8), Some(s));
        }
        assert_eq!(State::from_code(200), None);
    }

    #[test]
    fn duty_feed_forward_never_overflows() {
        let p = Params::default();
        assert_eq!(duty_for(&p, 0), 0);
        assert_eq!(duty_for(&p, 10_000), 255);
        assert_eq!(duty_for(&p, 300) as u32, 20 + 300 * 235 / 600);
    }
}
