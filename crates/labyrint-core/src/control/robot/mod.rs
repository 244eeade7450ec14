//! The robot: the seed's hierarchical state machine (SPEC 4.1) and the one step function,
//! called every `T_s` with a sensor frame, answering with two motor commands.
//!
//! - **Mode**: [`Mode::Autonomous`] or [`Mode::Manual`].
//! - **Task**: from the cell-level [`Mission`] (Explore, Return, PickUp, Deliver).
//! - **State**: [`State`]: `drive_and_map`, `drive_forward`, `step_forward`, `stop`, the turns,
//!   `decide`, `pick_up`, `drop`. Each state is its own method returning the next state.
//!
//! This file holds the machine: the types of its levels, [`Robot::step`] and the transitions
//! that start a motion. The states' methods are grouped by what they do, and the robot's
//! sense of where it is has its own file:
//!
//! | file | holds |
//! | --- | --- |
//! | [`io`] | `Inputs`, `Params`, `MotorCommand`, `Telemetry`, `Output`, `ManualCommand` |
//! | `drive.rs` | `drive_and_map`, `drive_forward`, `step_forward`, `stop`; [`observe`] |
//! | `turn.rs` | `turn_left`, `turn_right`, `turn_around` |
//! | [`arc`] | `arc_left`, `arc_right`: quarter turns in motion on known routes |
//! | `tasks.rs` | `idle`, `decide`, `pick_up`, `drop`, `manual` |
//! | `tracking.rs` | odometry (`s` from the encoders), the gyro's yaw and bias, wall-edge corrections |
//! | `recentre.rs` | moving back to the cell's centre before a turn on the spot |
//! | `ease.rs` | easing off a side wall too near to turn beside (placed, or knocked) |
//! | `anchor.rs` | the heading re-anchored on the walls after a knock |
//! | `plausible.rs` | frames that passed the link's CRC but cannot be true, dropped as lost |
//! | `stall.rs` | the stall check, `recover` (back off, try again, or fail by name), the heading from the walls at rest |
//!
//! The larger parts of the step (the ease, the re-centring's steps, the re-anchoring, the
//! front sensor's check, the odometry) are marked `#[inline(never)]`: inlined into the
//! firmware's loop they made its code 6 KB larger (100.8 KB, over the 96 KB flash budget);
//! out of line, 94.8 KB, and the step's worst case 19,430 cycles of its 20,000 (97.8 KB and
//! 19,621 with the wall ahead's correction and the unsure sides). The junction detector's
//! update is out of line too: inlined, it took 2.9 KB of flash and 560 cycles of the step
//! (98,192 B and 19,890 cycles; out of line, 95,236 B and 19,332).

mod anchor;
pub mod arc;
mod drive;
mod ease;
pub mod io;
mod plausible;
mod recentre;
mod stall;
mod tasks;
mod tracking;
mod turn;

pub use drive::observe;
pub use io::{Inputs, ManualCommand, MotorCommand, Output, Params, Telemetry};
pub use tasks::CALIBRATION_SAMPLES;

use crate::control::checks::SensorChecks;
use crate::control::junction::JunctionDetector;
use crate::control::pd::PdTerms;
use crate::control::sensor::T_S_MS;
use crate::mapping::failure::Failure;
use crate::mapping::goal::{Bounds, Goal};
use crate::mapping::mission::{Mission, Motion};
use crate::mapping::observe::Observation;
use io::stopped;
use tracking::Tracking;
use turn::QUARTER_MRAD;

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
    /// Backing off after a stall, then trying the motion again.
    Recover,
    /// Moving back to the cell's centre before a turn on the spot.
    Recentre,
    /// A quarter turn left in motion, on a known route ([`arc`]).
    ArcLeft,
    /// A quarter turn right in motion, on a known route.
    ArcRight,
}

impl State {
    /// Every state, in the order of their codes (`state as u8`).
    pub const ALL: [State; 18] = [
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
        State::Recover,
        State::Recentre,
        State::ArcLeft,
        State::ArcRight,
    ];

    /// The state with this code, as sent on the status link.
    pub fn from_code(code: u8) -> Option<State> {
        State::ALL.get(code as usize).copied()
    }
}

/// Where the robot reads a cell's walls while rolling: this far before its centre, mm.
pub const DECIDE_BEFORE_MM: i32 = 70;
/// In [`Mode::Manual`], the motors stop when no command or heartbeat came over the link for
/// this long, ms: two of the ground station's heartbeats (one every 100 ms) missed. The robot
/// then stands still within 500 ms of losing the link, the wheels' run-down included.
pub const LINK_TIMEOUT_MS: u16 = 200;

/// Ticks (1.2 s) the robot stands before it looks again at a reading that contradicts the
/// map.
pub const LOOK_AGAIN_TICKS: u8 = 60;

/// Ticks the wheels stand still before the gyro's reading counts as its bias.
const STILL_TICKS: u8 = 20;
/// ... and while its reading is within this of the bias, mrad/s (four times the noise).
const STILL_RATE_MRAD_S: i32 = 20;

/// The control module.
pub struct Robot {
    mission: Mission,
    params: Params,
    mode: Mode,
    state: State,
    /// Motion to carry out once stopped on the centre.
    pending: Option<Motion>,
    /// A decision the mission left pending, with the observation it began with.
    planning: Option<Observation>,
    /// The next cell's walls were read for this segment.
    decided: bool,
    /// On a known route: cells of the straight beyond the centre this segment ends at (the
    /// robot stops on the centre that many cells on, and may run until it must brake).
    run_end: u8,
    /// Odometry, yaw and cell tracking.
    track: Tracking,
    v_ref_mm_s: i32,
    /// The heading the walls last gave (the corridor's direction), mrad.
    yaw_goal_mrad: i32,
    /// The steering trim's integral: 256 times the trim, duty steps.
    trim_acc: i32,
    turn_start_mrad: i32,
    turn_target_mrad: i32,
    settle: u8,
    wait_steps: u16,
    junction: JunctionDetector,
    /// Samples since the last junction edge.
    quiet: u8,
    manual: ManualCommand,
    /// Milliseconds since the link was last heard.
    link_quiet_ms: u16,
    failure: Option<Failure>,
    /// The sensor checks' memory.
    checks: SensorChecks,
    /// The side sensors the checks last found faulty.
    faulty: [bool; 4],
    /// The stall check.
    stall: stall::Stall,
    /// The re-centring manoeuvre under way.
    recentring: recentre::Recentre,
    /// The re-anchoring of the heading on the walls.
    anchor: anchor::Anchor,
    /// Ticks in a row the wheels have not turned.
    still_ticks: u8,
    /// Whether the last tick drove a motor.
    driven: bool,
    /// Ticks left to stand before looking again at what contradicted the map.
    look_wait: u8,
    /// This decision's observation was looked at again.
    looked_again: bool,
    /// The robot rolled in on the centre it decides on (braked to it, no motion pending:
    /// what it saw on the move contradicted the map), its PD law centring it on the walls
    /// it passed; taken by the decision's re-centring check.
    rolled: bool,
    /// The robot eased off a side wall since its last motion.
    eased: bool,
    /// Per side (left, right), the travel over which its lone sensor (the other faulty) has
    /// read no wall, um.
    lone_open_um: [i32; 2],
    /// The start button was pressed; the robot starts once the gyro's bias is measured.
    start_pressed: bool,
    /// Where the next straight starts from, past the centre, um: a sideways offset there
    /// was no room to drive off before a quarter turn, along the corridor after it.
    along_um: i32,
    /// Frames dropped as implausible ([`Robot::plausible`]), in all and in a row.
    implausible_frames: u16,
    implausible_run: u8,
    /// An arc decided for the end of this straight, waiting for its start.
    arc: Option<crate::mapping::cell::Turn>,
    /// The decision under way was taken where an arc may follow ([`arc::ARC_READ_MM`]).
    arc_read: bool,
    /// The decision under way is an arc's follow-up (the turn cell's next motion).
    follow: bool,
    /// The arc's outer and inner wheel duties, and its steering trim.
    arc_duty: (u8, u8),
    arc_trim: i16,
    /// What the robot knows of its place in the corridor since its last arc, bits: the
    /// position along it ([`ALONG`]: set by a wall edge, or by a start from rest on a centre;
    /// an arc begun from odometry alone after another arc starts where the last one's error
    /// left it) and across it ([`ACROSS`]: a wall beside the robot centred it since its last
    /// start or arc; across open floor the robot holds its line by gyro and encoders, and an
    /// arc turns what it drifted sideways into an error along the next corridor:
    /// `generated/sparse-022`, seed 3, drove 111 mm off the line into an arc, ended the next
    /// 200 mm short, and stalled on a post). An arc needs both.
    anchored: u8,
}

/// [`Robot`]'s `anchored`: the position along the corridor is known.
const ALONG: u8 = 1;
/// [`Robot`]'s `anchored`: the position across the corridor is known.
const ACROSS: u8 = 2;

impl Robot {
    /// A robot about to run `mission`, waiting for the start button.
    pub fn new(mission: Mission, params: Params) -> Robot {
        Robot {
            mission,
            params,
            mode: Mode::Autonomous,
            state: State::Idle,
            pending: None,
            planning: None,
            decided: false,
            run_end: 0,
            track: Tracking::default(),
            v_ref_mm_s: 0,
            yaw_goal_mrad: 0,
            trim_acc: 0,
            turn_start_mrad: 0,
            turn_target_mrad: 0,
            settle: 0,
            wait_steps: 0,
            junction: JunctionDetector::default(),
            quiet: 0,
            manual: ManualCommand::Stop,
            link_quiet_ms: 0,
            failure: None,
            checks: SensorChecks::default(),
            faulty: [false; 4],
            stall: stall::Stall::default(),
            recentring: recentre::Recentre::default(),
            anchor: anchor::Anchor::default(),
            still_ticks: 0,
            driven: false,
            look_wait: 0,
            looked_again: false,
            rolled: false,
            eased: false,
            lone_open_um: [0; 2],
            start_pressed: false,
            along_um: 0,
            implausible_frames: 0,
            implausible_run: 0,
            arc: None,
            arc_read: false,
            follow: false,
            arc_duty: (0, 0),
            arc_trim: 0,
            anchored: 0,
        }
    }

    /// The mission (map, pose, task).
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// Tells the mission where the goal is before it starts (known-goal mode): taken only
    /// while the robot stands idle and the mission has seen nothing yet.
    pub fn brief(&mut self, goal: Goal, bounds: Option<Bounds>) -> bool {
        self.state == State::Idle && self.mission.tell(goal, bounds)
    }

    /// Why the robot failed, if it did: its own reason (a stall) or the mission's.
    pub fn failure(&self) -> Option<Failure> {
        self.failure.or(self.mission.failure())
    }

    /// The mission, taken out of a robot that is done with it (for reports that need to
    /// fill its map).
    pub fn into_mission(self) -> Mission {
        self.mission
    }

    /// The gyro's yaw since the start and the heading the walls last gave (the one it
    /// holds), mrad.
    pub fn yaw_mrad(&self) -> (i32, i32) {
        (self.track.yaw_mrad, self.yaw_goal_mrad)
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
            self.start_pressed = false;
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

    /// A tick passed without a sensor frame (lost or corrupted on the link): the next
    /// frame's yaw rate is integrated over the ticks missed too, so that the heading is not
    /// short of a turn's worth of lost frames.
    pub fn frame_missed(&mut self) {
        self.track.frame_missed();
    }

    /// One control step: a frame in, two motor commands and telemetry out.
    pub fn step(&mut self, inputs: &Inputs) -> Output {
        // A knock the gyro saw: its rate changed in one frame by more than the motors can
        // change it (`anchor::KNOCK_RATE_STEP_MRAD_S`).
        let knock = self
            .track
            .rate_step(&inputs.frame)
            .is_some_and(|d| d.abs() > anchor::KNOCK_RATE_STEP_MRAD_S);
        self.anchor.knocked |= knock;
        let (rate, ds_um) = self.track.update(&inputs.frame, self.params.geometry());
        // Standing still on the way (after a stop, a turn's settling, a decision, the
        // pick-up): the gyro reads its bias; after a few ticks, once the wheels have run down.
        // (Motors off since the last tick, and a reading within the gyro's noise of the bias:
        // a spin starting shows on the gyro a tick before it shows on the encoders.)
        if self.track.wheels_um() == (0, 0) && !self.driven && self.mode == Mode::Autonomous {
            self.still_ticks = self.still_ticks.saturating_add(1);
            if self.still_ticks > STILL_TICKS
                && self.state != State::Idle
                && rate.abs() < STILL_RATE_MRAD_S
            {
                self.track.still(inputs.frame.gyro_mrad_s);
            }
        } else {
            self.still_ticks = 0;
        }
        // Every IR reading checked before use (outliers, dead and stuck sensors, the goal).
        let checked = self.checks.check(&inputs.frame, ds_um);
        self.faulty = checked.faulty;
        let f = &checked.frame;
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
            s_mm: self.track.s_mm(),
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
            State::TurnLeft | State::TurnRight | State::TurnAround => self.turn(rate, knock),
            State::Recover => self.recover(f),
            State::Recentre => self.recentre(f, rate),
            State::ArcLeft | State::ArcRight if cfg!(feature = "arcs") => {
                self.arc_report(f, &mut tele);
                self.arc()
            }
            State::ArcLeft | State::ArcRight => (stopped(), stopped()),
            State::PickUp => self.pick_up(inputs),
            State::Drop => self.drop_package(),
            State::Done | State::Failed => (stopped(), stopped()),
            State::Manual => self.manual_drive(),
        };
        let moving = matches!(
            self.state,
            State::DriveAndMap
                | State::DriveForward
                | State::StepForward
                | State::Stop
                | State::TurnLeft
                | State::TurnRight
                | State::TurnAround
                | State::Recentre
                | State::ArcLeft
                | State::ArcRight
        );
        let (left, right) = if moving && self.mode == Mode::Autonomous {
            self.check_stall((left, right), self.track.wheels_um())
        } else {
            (left, right)
        };
        self.driven = left.duty > 0 || right.duty > 0;
        tele.state = self.state;
        tele.task = self.mission.task();
        tele.failure = self.failure;
        Output {
            left,
            right,
            telemetry: tele,
        }
    }

    fn fail(&mut self, e: Failure) {
        self.failure = Some(e);
        self.state = State::Failed;
    }

    /// The state that carries out `motion` from rest on a centre.
    fn start_motion(&mut self, motion: Motion) -> State {
        self.eased = false;
        if cfg!(feature = "arcs") {
            // From rest: no arc is waiting (a mode change or a stall may have left one).
            self.arc = None;
        }
        match motion {
            Motion::Forward => {
                // From rest on the centre of the decision's cell: its straight ends
                // `straight` cells on, one of them this segment's.
                self.run_end = self.mission.straight().saturating_sub(1);
                self.track.s_um = core::mem::take(&mut self.along_um);
                self.anchored = ALONG;
                self.lone_open_um = [0; 2];
                self.decided = false;
                self.junction.reset();
                self.anchor.drive_begins();
                self.drive_state()
            }
            Motion::Turn(t) => self.begin_turn(t),
            Motion::Load => {
                self.along_um = 0;
                self.wait_steps = 0;
                State::PickUp
            }
            Motion::Drop => {
                self.along_um = 0;
                self.wait_steps = 0;
                State::Drop
            }
            Motion::Done => State::Done,
        }
    }
}

/// A test's inputs: these side readings, gyro and encoders, nothing ahead within range, no
/// button.
#[cfg(test)]
pub(crate) fn inputs_of(
    side_mm: [u16; 4],
    gyro_mrad_s: i16,
    (enc_left, enc_right): (u16, u16),
) -> Inputs {
    Inputs {
        frame: crate::control::sensor::SensorFrame {
            side_mm,
            front_mm: 800,
            gyro_mrad_s,
            enc_left,
            enc_right,
            on_goal: false,
        },
        ..Inputs::default()
    }
}

#[cfg(test)]
mod tests {
    use super::io::{backward, forward};
    use super::*;
    use crate::control::sensor::SensorFrame;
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

    /// A robot that stood still long enough for its gyro's calibration.
    fn calibrated() -> Robot {
        let mut r = robot();
        let inputs = Inputs {
            frame: corridor_frame(),
            ..Inputs::default()
        };
        for _ in 0..CALIBRATION_SAMPLES {
            r.step(&inputs);
        }
        r
    }

    /// Knocked since its last centre, the robot creeps at a third of its exploring speed
    /// (`anchor::KNOCKED_SPEED_DIVISOR`); otherwise it sets off to the exploring speed.
    #[test]
    fn a_knocked_robot_creeps() {
        let speed = Params::default().speed_mm_s as i32;
        for knocked in [false, true] {
            let mut r = calibrated();
            let start = Inputs {
                frame: corridor_frame(),
                start: true,
                ..Inputs::default()
            };
            r.step(&start);
            let corridor = Inputs {
                frame: corridor_frame(),
                ..Inputs::default()
            };
            while r.state != State::DriveAndMap {
                r.step(&corridor);
            }
            // Knocked on its way (a knock clears on the next centre). Standing in its
            // corridor, the encoders not counting (a second: within the stall check's two),
            // the speed profile ramps up to where it is held.
            r.anchor.knocked = knocked;
            for _ in 0..50 {
                r.step(&corridor);
            }
            assert_eq!(r.state, State::DriveAndMap);
            let want = if knocked { speed / 3 } else { speed };
            assert_eq!(r.v_ref_mm_s, want, "knocked: {knocked}");
        }
    }

    #[test]
    fn a_start_pressed_at_once_waits_for_the_gyro_calibration() {
        let mut r = robot();
        let mut inputs = Inputs {
            frame: corridor_frame(),
            start: true,
            ..Inputs::default()
        };
        // Pressed for one sample, 0.1 s after power-on: the robot stands, motors off, until
        // the calibration's samples are in, then sets off.
        for _ in 0..5 {
            r.step(&Inputs {
                start: false,
                ..inputs
            });
        }
        let o = r.step(&inputs);
        assert_eq!((o.telemetry.state, o.left.duty), (State::Idle, 0));
        inputs.start = false;
        for _ in 6..CALIBRATION_SAMPLES - 1 {
            let o = r.step(&inputs);
            assert_eq!((o.telemetry.state, o.left.duty), (State::Idle, 0));
        }
        assert_eq!(r.step(&inputs).telemetry.state, State::Decide);
    }

    #[test]
    fn idle_waits_for_the_start_button_with_motors_off() {
        let mut r = calibrated();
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
        assert!(obs.left_blocked && obs.right_blocked && obs.ahead_open == 1);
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
        let mut r = calibrated();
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
    fn state_codes_round_trip() {
        for s in State::ALL {
            assert_eq!(State::from_code(s as u8), Some(s));
        }
        assert_eq!(State::from_code(200), None);
    }
}
