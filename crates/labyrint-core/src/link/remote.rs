//! The robot's side of the PC link (the ground station), in the `labyrint-proto` protocol:
//! commands in, acted on; telemetry out, every control step. The firmware and the simulated
//! robot of the station both use this, so a command means the same on either.
//!
//! No memory for the map: its rows go out round-robin, a few a step (the whole map every
//! `32 / rows_per_step` steps), so that a change reaches the station within that time.

use crate::control::hal::{ChipStats, PcLink};
use crate::control::robot::{Inputs, ManualCommand, Mode, MotorCommand, Output, Params, Robot};
use crate::control::sensor::T_S_MS;
use crate::control::settings::{Request, Source};
use crate::mapping::goal::{Bounds, Goal, GOAL_CELLS};
use crate::mapping::mission::Phase;
use crate::{Cell, Failure, Task};
use labyrint_proto::{encode, Decoder, Drive, ToPc, ToRobot, MAX_FRAME, NO_CELL};

/// Steps a button command from the PC is held for.
const PRESS_STEPS: u8 = 5;

/// The robot's end of the link.
pub struct RemoteLink {
    decoder: Decoder<ToRobot>,
    seq: u8,
    step: u32,
    start_steps: u8,
    loaded_steps: u8,
    started_at: Option<u32>,
    next_row: u8,
    rows_per_step: u8,
    last_gains: Option<(i16, i16, u16, u16, u16)>,
    phase_ms: [u32; 5],
    last_phase: u8,
    /// The robot's defaults (its description's), for "restore defaults".
    defaults: Params,
    /// Where the settings in force came from.
    source: Source,
    /// What the PC asked of the settings, not yet handed on.
    request: Option<Request>,
    /// The PC asked for a reset.
    reboot: bool,
    last_settings: Option<(Source, bool)>,
}

impl RemoteLink {
    /// A link that sends `rows_per_step` map rows each step (taken within 1 to 32).
    pub fn new(rows_per_step: u8) -> RemoteLink {
        let rows_per_step = rows_per_step.clamp(1, 32);
        RemoteLink {
            decoder: Decoder::new(),
            seq: 0,
            step: 0,
            start_steps: 0,
            loaded_steps: 0,
            started_at: None,
            next_row: 0,
            rows_per_step,
            last_gains: None,
            phase_ms: [0; 5],
            last_phase: 0,
            defaults: Params::default(),
            source: Source::Blank,
            request: None,
            reboot: false,
            last_settings: None,
        }
    }

    /// At boot: the robot's defaults (those "restore defaults" goes back to) and where the
    /// settings it started with came from ([`crate::control::settings::decode`]).
    pub fn boot(&mut self, defaults: Params, source: Source) {
        self.defaults = defaults;
        self.source = source;
    }

    /// Whether the PC asked for a reset (the firmware stops feeding its watchdog).
    pub fn reboot_requested(&self) -> bool {
        self.reboot
    }

    #[inline(never)] // out of line on the chip: the main loop stays smaller
    fn apply(&mut self, cmd: ToRobot, robot: &mut Robot) {
        robot.link_heard();
        let mut p = *robot.params();
        match cmd {
            ToRobot::SetMode { manual } => robot.set_mode(if manual {
                Mode::Manual
            } else {
                Mode::Autonomous
            }),
            ToRobot::Drive { motion, speed } => robot.manual(match motion {
                Drive::Forward => ManualCommand::Forward(speed),
                Drive::Back => ManualCommand::Back(speed),
                Drive::Left => ManualCommand::Left(speed),
                Drive::Right => ManualCommand::Right(speed),
                Drive::Stop => ManualCommand::Stop,
            }),
            // Settings out of their ranges are refused (the status frames keep telling the
            // ones in force), as the command line refuses them.
            ToRobot::SetGains { k_p, k_d }
                if Params::K_P.contains(&k_p) && Params::K_D.contains(&k_d) =>
            {
                p.gains.k_p = k_p;
                p.gains.k_d = k_d;
                robot.set_params(p);
            }
            ToRobot::SetSpeed { mm_s } if p.speed_range().contains(&(mm_s as u32)) => {
                p.speed_mm_s = mm_s as u32;
                // The known routes are never slower than exploring.
                p.run_speed_mm_s = p.run_speed_mm_s.max(p.speed_mm_s);
                robot.set_params(p);
            }
            ToRobot::SetRunSpeed { mm_s } if p.run_speed_range().contains(&(mm_s as u32)) => {
                p.run_speed_mm_s = mm_s as u32;
                robot.set_params(p);
            }
            ToRobot::SetProfile {
                accel_mm_s2,
                brake_mm_s2,
                turn_duty,
            } if Params::ACCEL_MM_S2.contains(&(accel_mm_s2 as u32))
                && Params::ACCEL_MM_S2.contains(&(brake_mm_s2 as u32))
                && p.turn_duty_range().contains(&turn_duty) =>
            {
                p.accel_mm_s2 = accel_mm_s2 as u32;
                p.brake_mm_s2 = brake_mm_s2 as u32;
                p.turn_duty = turn_duty;
                robot.set_params(p);
            }
            ToRobot::SetGains { .. }
            | ToRobot::SetSpeed { .. }
            | ToRobot::SetRunSpeed { .. }
            | ToRobot::SetProfile { .. } => {}
            ToRobot::SetJunction { mm_s } => {
                p.junction_mm_s = mm_s as u32;
                robot.set_params(p);
            }
            ToRobot::StartMission => self.start_steps = PRESS_STEPS,
            ToRobot::PackageLoaded => self.loaded_steps = PRESS_STEPS,
            ToRobot::Heartbeat => {}
            ToRobot::SaveSettings => {
                self.request = Some(Request::Save);
                self.source = Source::Saved;
            }
            ToRobot::RestoreDefaults => {
                robot.set_params(self.defaults);
                self.request = Some(Request::Restore);
                self.source = Source::Restored;
            }
            ToRobot::Reboot => self.reboot = true,
            ToRobot::Brief { goal, cells, side } => brief(robot, &goal, cells, side),
        }
    }

    fn frame(&mut self, msg: &ToPc, send: &mut impl FnMut(&[u8])) {
        let mut buf = [0u8; MAX_FRAME];
        let n = encode(msg, self.seq, &mut buf);
        self.seq = self.seq.wrapping_add(1);
        send(&buf[..n]);
    }
}

/// A `Brief` taken in: the robot told its goal (the decoder checked the counts; a robot
/// already on its way ignores it). Out of line: it runs once a mission.
#[inline(never)]
fn brief(robot: &mut Robot, goal: &[[i8; 2]; 4], cells: u8, side: u8) {
    let mut told = [Cell::ORIGIN; GOAL_CELLS];
    for (t, &[ahead, right]) in told.iter_mut().zip(goal) {
        *t = Goal::offset(ahead as i16, right as i16);
    }
    if let Some(g) = Goal::told(&told[..(cells as usize).min(GOAL_CELLS)]) {
        robot.brief(g, Bounds::micromouse(side));
    }
}

/// The link's message that tells a robot `goal` (and `bounds`) before it starts: the goal
/// cells as offsets in the robot's own frame ([`Goal::offset_of`]).
pub fn brief_message(goal: &Goal, bounds: Option<Bounds>) -> ToRobot {
    let mut cells = [[0i8; 2]; 4];
    for (slot, &c) in cells.iter_mut().zip(goal.cells()) {
        let (ahead, right) = Goal::offset_of(c);
        *slot = [ahead as i8, right as i8];
    }
    ToRobot::Brief {
        goal: cells,
        cells: goal.cells().len() as u8,
        side: bounds.map_or(0, |b| b.side()),
    }
}

impl PcLink for RemoteLink {
    fn settings_request(&mut self) -> Option<Request> {
        self.request.take()
    }

    fn receive(&mut self, byte: u8, robot: &mut Robot) {
        if let Some(p) = self.decoder.push(byte) {
            self.apply(p.msg, robot);
        }
    }

    /// Held for a few steps per command.
    fn buttons(&self) -> (bool, bool) {
        (self.start_steps > 0, self.loaded_steps > 0)
    }

    /// [`ToPc::Chip`] last.
    fn telemetry(
        &mut self,
        robot: &Robot,
        inputs: &Inputs,
        out: &Output,
        chip: ChipStats,
        mut send: impl FnMut(&[u8]),
    ) {
        let now = self.step;
        let t = &out.telemetry;
        if self.started_at.is_none() && inputs.start && t.state != crate::State::Idle {
            self.started_at = Some(now);
        }
        let f = &inputs.frame;
        self.frame(
            &ToPc::Sensors {
                side_mm: f.side_mm,
                front_mm: f.front_mm,
                gyro_mrad_s: f.gyro_mrad_s,
                enc_left: f.enc_left,
                enc_right: f.enc_right,
                on_goal: f.on_goal,
            },
            &mut send,
        );
        self.frame(
            &ToPc::Control {
                e_x: clamp16(t.pd.e_x),
                e_theta: clamp16(t.pd.e_theta),
                u: clamp16(t.pd.u),
                duty_left: signed(out.left),
                duty_right: signed(out.right),
            },
            &mut send,
        );
        let mission = robot.mission();
        let phase = Phase::ALL
            .iter()
            .position(|&p| p == mission.phase())
            .unwrap_or(0) as u8;
        // The phase clock: from the start button until the mission is over.
        let running = self.started_at.is_some()
            && !matches!(t.state, crate::State::Done | crate::State::Failed);
        if running {
            let p = &mut self.phase_ms[phase as usize % 5];
            *p = p.saturating_add(T_S_MS);
        }
        self.frame(
            &ToPc::Status {
                mode: (t.mode == Mode::Manual) as u8,
                task: task_code(t.task),
                state: t.state as u8,
                phase,
                cell: t.cell.index() as u16,
                heading: t.heading.code(),
                goal: mission.goal().map_or(NO_CELL, |c| c.index() as u16),
                target: mission.target().map_or(NO_CELL, |c| c.index() as u16),
                link_lost: t.link_lost,
                failure: t.failure.map_or(0, failure_code),
                // The phases' sum: it stops with the mission, as the phase clock does.
                mission_ms: self.phase_ms.iter().fold(0u32, |a, &b| a.saturating_add(b)),
            },
            &mut send,
        );
        if phase != self.last_phase || now % 25 == 15 {
            self.last_phase = phase;
            let [explore_ms, return_ms, pickup_ms, deliver_ms, home_ms] = self.phase_ms;
            self.frame(
                &ToPc::PhaseTimes {
                    explore_ms,
                    return_ms,
                    pickup_ms,
                    deliver_ms,
                    home_ms,
                },
                &mut send,
            );
        }
        let bytes = mission.map().bytes();
        let mut sent = 0;
        while sent < self.rows_per_step {
            sent += 1;
            let r = self.next_row as usize % 32;
            let mut row = [0u8; 32];
            row.copy_from_slice(&bytes[r * 32..r * 32 + 32]);
            self.frame(
                &ToPc::MapRow {
                    row: r as u8,
                    bytes: row,
                },
                &mut send,
            );
            self.next_row = ((r + 1) % 32) as u8;
        }
        let p = robot.params();
        let gains = (
            p.gains.k_p,
            p.gains.k_d,
            p.speed_mm_s.min(u16::MAX as u32) as u16,
            p.junction_mm_s.min(u16::MAX as u32) as u16,
            p.run_speed_mm_s.min(u16::MAX as u32) as u16,
        );
        if self.last_gains != Some(gains) || now % 25 == 0 {
            self.last_gains = Some(gains);
            self.frame(
                &ToPc::Gains {
                    k_p: gains.0,
                    k_d: gains.1,
                    speed_mm_s: gains.2,
                    junction_mm_s: gains.3,
                    run_speed_mm_s: gains.4,
                    // (A new profile shows within the half second of the frame's period:
                    // compared for a change too, it cost the chip 208 B of flash.)
                    accel_mm_s2: p.accel_mm_s2.min(u16::MAX as u32) as u16,
                    brake_mm_s2: p.brake_mm_s2.min(u16::MAX as u32) as u16,
                    turn_duty: p.turn_duty,
                },
                &mut send,
            );
        }
        if now % 10 == 0 {
            self.frame(&ToPc::Heartbeat { t_ms: now * T_S_MS }, &mut send);
        }
        let settings = (self.source, chip.saving);
        if self.last_settings != Some(settings) || now % 25 == 20 {
            self.last_settings = Some(settings);
            self.frame(
                &ToPc::Settings {
                    source: settings.0.code(),
                    saving: settings.1,
                },
                &mut send,
            );
        }
        if now % 25 == 5 {
            let s = self.decoder.stats();
            self.frame(
                &ToPc::LinkStats {
                    rx_ok: s.ok.min(u16::MAX as u32) as u16,
                    rx_dropped: s.dropped().min(u16::MAX as u32) as u16,
                },
                &mut send,
            );
        }
        self.frame(
            &ToPc::Chip {
                step_ticks: chip.step_ticks,
                stack_free: chip.stack_free,
                junction_left: t.junction.0,
                junction_right: t.junction.1,
                tick_cycles: chip.tick_cycles,
                tick_max_cycles: chip.tick_max_cycles,
                tick_overruns: chip.tick_overruns,
                ticks_missed: chip.ticks_missed,
                frames_dropped: chip.frames_dropped,
                reset_cause: chip.reset_cause,
                sensor_corrupt: chip.sensor_corrupt,
                sensor_lost: chip.sensor_lost,
            },
            &mut send,
        );
        self.step = now.wrapping_add(1);
        self.start_steps = self.start_steps.saturating_sub(1);
        self.loaded_steps = self.loaded_steps.saturating_sub(1);
    }
}

fn clamp16(v: i32) -> i16 {
    v.clamp(i16::MIN as i32, i16::MAX as i32) as i16
}

fn signed(m: MotorCommand) -> i16 {
    if m.forward {
        m.duty as i16
    } else {
        -(m.duty as i16)
    }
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
        Failure::Stalled { .. } => 7,
        Failure::Inconsistent { .. } => 8,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Mission, StopRule, Strategy};

    fn send(link: &mut RemoteLink, robot: &mut Robot, msg: &ToRobot) {
        let mut buf = [0u8; MAX_FRAME];
        let n = encode(msg, 0, &mut buf);
        for &b in &buf[..n] {
            link.receive(b, robot);
        }
    }

    #[test]
    fn settings_out_of_range_are_refused() {
        let mut robot = Robot::new(
            Mission::new(Strategy::Best, StopRule::Proven),
            Params::default(),
        );
        let mut link = RemoteLink::new(1);
        send(&mut link, &mut robot, &ToRobot::SetSpeed { mm_s: 450 });
        send(
            &mut link,
            &mut robot,
            &ToRobot::SetGains { k_p: 400, k_d: 700 },
        );
        let kept = *robot.params();
        assert_eq!(
            (kept.speed_mm_s, kept.gains.k_p, kept.gains.k_d),
            (450, 400, 700)
        );
        // The run speed: from the cruise speed to 540 (9/10 of 600 mm/s at full duty).
        send(&mut link, &mut robot, &ToRobot::SetRunSpeed { mm_s: 540 });
        assert_eq!(robot.params().run_speed_mm_s, 540);
        send(&mut link, &mut robot, &ToRobot::SetRunSpeed { mm_s: 460 });
        // The profile: accelerations 100 to 5000 mm/s^2, the turn duty from 30 (10 above
        // the dead band of 20) to 255.
        send(
            &mut link,
            &mut robot,
            &ToRobot::SetProfile {
                accel_mm_s2: 1200,
                brake_mm_s2: 100,
                turn_duty: 30,
            },
        );
        let kept = *robot.params();
        assert_eq!(kept.run_speed_mm_s, 460);
        assert_eq!(
            (kept.accel_mm_s2, kept.brake_mm_s2, kept.turn_duty),
            (1200, 100, 30)
        );
        let profile = |accel_mm_s2, brake_mm_s2, turn_duty| ToRobot::SetProfile {
            accel_mm_s2,
            brake_mm_s2,
            turn_duty,
        };
        for bad in [
            profile(99, 900, 90),
            profile(600, 5001, 90),
            profile(600, 900, 29),
            ToRobot::SetRunSpeed { mm_s: 449 },
            ToRobot::SetRunSpeed { mm_s: 541 },
            ToRobot::SetSpeed { mm_s: 20 },
            ToRobot::SetSpeed { mm_s: 601 },
            ToRobot::SetGains { k_p: -1, k_d: 700 },
            ToRobot::SetGains {
                k_p: 400,
                k_d: 2401,
            },
        ] {
            send(&mut link, &mut robot, &bad);
            assert_eq!(*robot.params(), kept, "{bad:?} taken");
        }
        // A cruise speed over the run speed takes the run speed with it.
        send(&mut link, &mut robot, &ToRobot::SetSpeed { mm_s: 500 });
        assert_eq!(robot.params().run_speed_mm_s, 500);
    }

    #[test]
    fn a_brief_tells_an_idle_mission_its_goal_and_bounds() {
        let mut robot = Robot::new(
            Mission::new(Strategy::Best, StopRule::Proven),
            Params::default(),
        );
        let mut link = RemoteLink::new(1);
        let goal = Goal::micromouse_centre(16).unwrap();
        send(
            &mut link,
            &mut robot,
            &brief_message(&goal, Bounds::micromouse(16)),
        );
        let known = robot.mission().known();
        assert_eq!(known.goal_cells(), Some(&goal));
        // The bounds: the cell behind the start is outside.
        let behind = Goal::offset(-1, 0);
        assert_eq!(
            robot.mission().map().knowledge(behind),
            crate::Knowledge::Blocked
        );
        // Once the mission has seen a cell, a brief is ignored.
        let mut m = Mission::new(Strategy::Best, StopRule::Proven);
        let obs = crate::Observation {
            left_blocked: true,
            right_blocked: true,
            ahead_open: 1,
            ahead_blocked: false,
            on_goal: false,
            blind: (false, false),
        };
        let _ = m.step(&obs);
        assert!(!m.tell(goal, None));
        assert!(m.known().goal_cells().is_none());
    }
}
