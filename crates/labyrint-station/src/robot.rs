//! A simulated robot that speaks the link protocol: the core's control module in the physics
//! simulator's world, with the firmware's side of the link (decode commands, act on them, send
//! telemetry). The station talks to it exactly as to a real robot: bytes both ways.

use labyrint_core::robot::{Inputs, ManualCommand, Mode, Params, Robot, State};
use labyrint_core::{Failure, Mission, Phase, Task};
use labyrint_maze::Maze;
use labyrint_proto::{encode, Decoder, Drive, ToPc, ToRobot, MAX_FRAME, NO_CELL};
use labyrint_sim::physics::{Config, Report, World};

/// How long the package-loaded and start buttons are held for one command, ticks.
const PRESS_TICKS: u32 = 5;
/// Map rows sent at most per tick (the rest follow on the next ticks).
const ROWS_PER_TICK: usize = 4;

/// The robot's side of the link, in the simulator.
pub struct SimRobot<'a> {
    world: World<'a>,
    robot: Robot,
    decoder: Decoder<ToRobot>,
    seq: u8,
    tick: u32,
    start_until: Option<u32>,
    loaded_until: Option<u32>,
    started_at: Option<u32>,
    sent_rows: [[u8; 32]; 32],
    never_sent: bool,
    next_row: usize,
    last_gains: Option<ToPc>,
}

impl<'a> SimRobot<'a> {
    /// A robot at rest on the maze's start, waiting for the start command.
    pub fn new(maze: &'a Maze, cfg: &Config) -> SimRobot<'a> {
        let cfg = Config {
            time_limit_s: f64::INFINITY,
            ..*cfg
        };
        SimRobot {
            world: World::new(maze, &cfg),
            robot: Robot::new(Mission::new(cfg.strategy, cfg.stop), cfg.params),
            decoder: Decoder::new(),
            seq: 0,
            tick: 0,
            start_until: None,
            loaded_until: None,
            started_at: None,
            sent_rows: [[0; 32]; 32],
            never_sent: true,
            next_row: 0,
            last_gains: None,
        }
    }

    /// The control module (for tests).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The world (for tests).
    pub fn world(&self) -> &World<'a> {
        &self.world
    }

    /// One control period: the bytes that came over the link in, the telemetry frames out.
    pub fn tick(&mut self, rx: &[u8], tx: &mut Vec<u8>) {
        for &b in rx {
            if let Some(p) = self.decoder.push(b) {
                self.apply(p.msg);
            }
        }
        let now = self.tick;
        let mut inputs: Inputs = self.world.inputs();
        inputs.start = self.start_until.is_some_and(|t| now < t);
        inputs.loaded |= self.loaded_until.is_some_and(|t| now < t);
        let out = self.robot.step(&inputs);
        if self.started_at.is_none() && inputs.start && self.robot.state() != State::Idle {
            self.started_at = Some(now);
        }
        self.world.report(Report {
            state: self.robot.state(),
            phase: self.robot.mission().phase(),
            junction: out.telemetry.junction,
        });
        self.world.advance((out.left, out.right));
        let t = &out.telemetry;
        let f = inputs.frame;
        let signed = |m: labyrint_core::robot::MotorCommand| {
            if m.forward {
                m.duty as i16
            } else {
                -(m.duty as i16)
            }
        };
        let mission = self.robot.mission();
        let mut msgs = vec![
            ToPc::Sensors {
                side_mm: f.side_mm,
                front_mm: f.front_mm,
                gyro_mrad_s: f.gyro_mrad_s,
                enc_left: f.enc_left,
                enc_right: f.enc_right,
                on_goal: f.on_goal,
            },
            ToPc::Control {
                e_x: clamp16(t.pd.e_x),
                e_theta: clamp16(t.pd.e_theta),
                u: clamp16(t.pd.u),
                duty_left: signed(out.left),
                duty_right: signed(out.right),
            },
            ToPc::Status {
                mode: (t.mode == Mode::Manual) as u8,
                task: task_code(t.task),
                state: t.state as u8,
                phase: Phase::ALL
                    .iter()
                    .position(|&p| p == mission.phase())
                    .unwrap_or(0) as u8,
                cell: t.cell.index() as u16,
                heading: t.heading.code(),
                goal: mission.goal().map_or(NO_CELL, |c| c.index() as u16),
                target: mission.target().map_or(NO_CELL, |c| c.index() as u16),
                link_lost: t.link_lost,
                failure: t.failure.map_or(0, failure_code),
                mission_ms: self
                    .started_at
                    .map_or(0, |s| (now - s) * labyrint_core::sensor::T_S_MS),
            },
        ];
        let p = self.robot.params();
        let gains = ToPc::Gains {
            k_p: p.gains.k_p,
            k_d: p.gains.k_d,
            speed_mm_s: p.speed_mm_s.min(u16::MAX as u32) as u16,
            junction_mm_s: p.junction_mm_s.min(u16::MAX as u32) as u16,
        };
        if self.last_gains != Some(gains) || now % 25 == 0 {
            msgs.push(gains);
            self.last_gains = Some(gains);
        }
        if now % 10 == 0 {
            msgs.push(ToPc::Heartbeat {
                t_ms: now * labyrint_core::sensor::T_S_MS,
            });
        }
        if now % 25 == 0 {
            let s = self.decoder.stats();
            msgs.push(ToPc::LinkStats {
                rx_ok: s.ok.min(u16::MAX as u32) as u16,
                rx_dropped: s.dropped().min(u16::MAX as u32) as u16,
            });
        }
        // Map rows that changed since they were last sent, a few a tick.
        let bytes = mission.map().bytes();
        let mut sent = 0;
        for k in 0..32 {
            let r = (self.next_row + k) % 32;
            let row: [u8; 32] = bytes[r * 32..r * 32 + 32].try_into().unwrap_or([0; 32]);
            if self.never_sent || row != self.sent_rows[r] {
                msgs.push(ToPc::MapRow {
                    row: r as u8,
                    bytes: row,
                });
                self.sent_rows[r] = row;
                sent += 1;
                if sent == ROWS_PER_TICK && !self.never_sent {
                    self.next_row = (r + 1) % 32;
                    break;
                }
            }
        }
        self.never_sent = false;
        for m in msgs {
            let mut buf = [0u8; MAX_FRAME];
            let n = encode(&m, self.seq, &mut buf);
            self.seq = self.seq.wrapping_add(1);
            tx.extend_from_slice(&buf[..n]);
        }
        self.tick += 1;
    }

    fn apply(&mut self, cmd: ToRobot) {
        self.robot.link_heard();
        let now = self.tick;
        let mut p: Params = *self.robot.params();
        match cmd {
            ToRobot::SetMode { manual } => self.robot.set_mode(if manual {
                Mode::Manual
            } else {
                Mode::Autonomous
            }),
            ToRobot::Drive { motion, speed } => self.robot.manual(match motion {
                Drive::Forward => ManualCommand::Forward(speed),
                Drive::Back => ManualCommand::Back(speed),
                Drive::Left => ManualCommand::Left(speed),
                Drive::Right => ManualCommand::Right(speed),
                Drive::Stop => ManualCommand::Stop,
            }),
            ToRobot::SetGains { k_p, k_d } => {
                p.gains.k_p = k_p;
                p.gains.k_d = k_d;
                self.robot.set_params(p);
            }
            ToRobot::SetSpeed { mm_s } => {
                p.speed_mm_s = mm_s as u32;
                self.robot.set_params(p);
            }
            ToRobot::SetJunction { mm_s } => {
                p.junction_mm_s = mm_s as u32;
                self.robot.set_params(p);
            }
            ToRobot::StartMission => self.start_until = Some(now + PRESS_TICKS),
            ToRobot::PackageLoaded => self.loaded_until = Some(now + PRESS_TICKS),
            ToRobot::Heartbeat => {}
        }
    }
}

fn clamp16(v: i32) -> i16 {
    v.clamp(i16::MIN as i32, i16::MAX as i32) as i16
}

/// The code of a task in [`ToPc::Status`].
pub fn task_code(t: Task) -> u8 {
    match t {
        Task::Explore => 0,
        Task::Return => 1,
        Task::PickUp => 2,
        Task::Deliver => 3,
        Task::Done => 4,
    }
}

/// The code of a failure in [`ToPc::Status`] (0 is none).
pub fn failure_code(f: Failure) -> u8 {
    match f {
        Failure::Loop { .. } => 1,
        Failure::GoalNotFound => 2,
        Failure::Unprovable => 3,
        Failure::NoRoute(_) => 4,
        Failure::Flood(_) => 5,
        Failure::Route(_) => 6,
        _ => 7,
    }
}
