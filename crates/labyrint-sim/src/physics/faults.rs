//! Fault models: what a real course does to the robot that the nominal model does not.
//!
//! Each fault has two levels, [`Level::Course`] (what a real course gives) and
//! [`Level::Severe`]; the kinds are named after PX4's failure types where they fit (off,
//! stuck, garbage, wrong). Deterministic for a seed: the faults draw from their own random
//! stream (the run's seed mixed with a constant), so a faulted run sees the same sensor noise
//! as the clean run of the same seed.
//!
//! | fault | `course` | `severe` |
//! | --- | --- | --- |
//! | `placement` | offset +-5 cm, angle +-8 deg, body inside the start square | body touching the square's edge, +-15 deg |
//! | `ir-garbage` | 0.5 % of IR samples a random ADC value | 3 % |
//! | `ir-off` | one side sensor reads nothing in range all run | that, plus another off in 1 s bursts every 10 s |
//! | `ir-stuck` | one side sensor frozen from a random time on | one per side |
//! | `ir-wrong` | 10 % of wall panels read 20 % far | 25 % of panels 35 % far |
//! | `gyro-drift` | the bias drifts 10 mrad/s over 5 min after the idle calibration | 40 mrad/s |
//! | `slip` | 5 % of the wheels' travel lost in 0.5 s bursts every 10 s | 15 % every 5 s |
//! | `motor-weak` | one side loses 10 % of its torque over 5 min | 25 % |
//! | `floor-false` | one 5 x 5 cm dark mark where there is no goal | three |
//! | `frames` | 1 % of sensor frames lost, 0.5 % corrupted on the link | 5 % lost, 2 % corrupt |
//! | `bump` | one knock at a random time: 3 cm and 10 deg | three, 6 cm and 20 deg |
//!
//! A corrupted frame has one to three of its bytes replaced on the wire and goes through the
//! core's sensor-frame reader (sync, CRC-8): what the reader lets through is what the robot
//! gets. Random times fall between 5 s and 120 s of the run (bumps: 10 s to 150 s, severe to
//! 200 s), inside every mission of the corpus.

use super::body::{body_hits, Body};
use super::model::Model;
use super::world::CELL_M;
use labyrint_core::link::sensor::{sensor_frame, SensorReader, SENSOR_SYNC};
use labyrint_core::SensorFrame;
use labyrint_maze::{Maze, Pos, Rng};
use std::f64::consts::PI;

/// How hard a fault is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Level {
    /// What a real course gives.
    Course,
    /// Harder than a course should be.
    Severe,
}

impl Level {
    /// Both levels.
    pub const ALL: [Level; 2] = [Level::Course, Level::Severe];

    /// `course` or `severe`.
    pub fn name(self) -> &'static str {
        match self {
            Level::Course => "course",
            Level::Severe => "severe",
        }
    }

    /// The level of a name.
    ///
    /// # Errors
    ///
    /// If `s` is neither `course` nor `severe`.
    pub fn parse(s: &str) -> Result<Level, String> {
        match s {
            "course" => Ok(Level::Course),
            "severe" => Ok(Level::Severe),
            _ => Err(format!("level {s:?}: expected course or severe")),
        }
    }
}

/// The kinds of fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FaultKind {
    /// The robot's pose in the start square.
    Placement,
    /// IR samples replaced by random ADC values.
    IrGarbage,
    /// IR sensors that read nothing in range.
    IrOff,
    /// IR sensors frozen at their value.
    IrStuck,
    /// Wall panels that read far (dark or shiny).
    IrWrong,
    /// The gyro's bias changes after the calibration.
    GyroDrift,
    /// The wheels turn, the robot moves less.
    Slip,
    /// One side loses torque.
    MotorWeak,
    /// Dark marks on the floor where there is no goal.
    FloorFalse,
    /// Sensor frames lost or corrupted on the link.
    Frames,
    /// The robot is knocked.
    Bump,
}

impl FaultKind {
    /// Every kind, in the order of the fault matrix.
    pub const ALL: [FaultKind; 11] = [
        FaultKind::Placement,
        FaultKind::IrGarbage,
        FaultKind::IrOff,
        FaultKind::IrStuck,
        FaultKind::IrWrong,
        FaultKind::GyroDrift,
        FaultKind::Slip,
        FaultKind::MotorWeak,
        FaultKind::FloorFalse,
        FaultKind::Frames,
        FaultKind::Bump,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::Placement => "placement",
            FaultKind::IrGarbage => "ir-garbage",
            FaultKind::IrOff => "ir-off",
            FaultKind::IrStuck => "ir-stuck",
            FaultKind::IrWrong => "ir-wrong",
            FaultKind::GyroDrift => "gyro-drift",
            FaultKind::Slip => "slip",
            FaultKind::MotorWeak => "motor-weak",
            FaultKind::FloorFalse => "floor-false",
            FaultKind::Frames => "frames",
            FaultKind::Bump => "bump",
        }
    }

    /// What the fault does at `level`, in a few words.
    pub fn describe(self, level: Level) -> &'static str {
        use FaultKind::*;
        use Level::*;
        match (self, level) {
            (Placement, Course) => "start pose offset +-5 cm, angle +-8 deg",
            (Placement, Severe) => "body touching the start square's edge, +-15 deg",
            (IrGarbage, Course) => "0.5 % of IR samples a random ADC value",
            (IrGarbage, Severe) => "3 % of IR samples a random ADC value",
            (IrOff, Course) => "one side sensor dead all run",
            (IrOff, Severe) => "one side sensor dead, another off 1 s in every 10 s",
            (IrStuck, Course) => "one side sensor frozen from a random time on",
            (IrStuck, Severe) => "one sensor a side frozen from random times on",
            (IrWrong, Course) => "10 % of panels read 20 % far",
            (IrWrong, Severe) => "25 % of panels read 35 % far",
            (GyroDrift, Course) => "gyro bias drifts 10 mrad/s over 5 min",
            (GyroDrift, Severe) => "gyro bias drifts 40 mrad/s over 5 min",
            (Slip, Course) => "5 % of travel lost 0.5 s in every 10 s",
            (Slip, Severe) => "15 % of travel lost 0.5 s in every 5 s",
            (MotorWeak, Course) => "one side loses 10 % torque over 5 min",
            (MotorWeak, Severe) => "one side loses 25 % torque over 5 min",
            (FloorFalse, Course) => "one 5 x 5 cm dark mark off the goal",
            (FloorFalse, Severe) => "three 5 x 5 cm dark marks off the goal",
            (Frames, Course) => "1 % of sensor frames lost, 0.5 % corrupted",
            (Frames, Severe) => "5 % of sensor frames lost, 2 % corrupted",
            (Bump, Course) => "one knock: 3 cm and 10 deg",
            (Bump, Severe) => "three knocks: 6 cm and 20 deg",
        }
    }

    /// The kind of a name.
    ///
    /// # Errors
    ///
    /// If no fault has that name; the message lists them.
    pub fn parse(s: &str) -> Result<FaultKind, String> {
        FaultKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = FaultKind::ALL.iter().map(|k| k.name()).collect();
                format!("fault {s:?}: expected one of {}", names.join(", "))
            })
    }
}

/// The faults of one run: for each kind, off or its level.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Faults([Option<Level>; FaultKind::ALL.len()]);

impl Faults {
    /// No fault at all (the robot centred in the start square).
    pub const NONE: Faults = Faults([None; FaultKind::ALL.len()]);

    /// What every run gets unless told otherwise: random placement at course level, as the
    /// course rules allow (anywhere in the start square, all parts inside its edges).
    pub const DEFAULT: Faults = {
        let mut f = [None; FaultKind::ALL.len()];
        f[FaultKind::Placement as usize] = Some(Level::Course);
        Faults(f)
    };

    /// The level of `kind`, if it is on.
    pub fn get(&self, kind: FaultKind) -> Option<Level> {
        self.0[kind as usize]
    }

    /// Sets `kind` to `level` (`None`: off).
    pub fn set(&mut self, kind: FaultKind, level: Option<Level>) {
        self.0[kind as usize] = level;
    }

    /// These faults with `kind` at `level`.
    pub fn with(mut self, kind: FaultKind, level: Level) -> Faults {
        self.set(kind, Some(level));
        self
    }

    /// The faults that are on.
    pub fn on(&self) -> impl Iterator<Item = (FaultKind, Level)> + '_ {
        FaultKind::ALL
            .into_iter()
            .filter_map(|k| self.get(k).map(|l| (k, l)))
    }

    /// Parses `KIND` or `KIND=LEVEL` (the level defaults to `course`).
    ///
    /// # Errors
    ///
    /// If the kind or the level is unknown.
    pub fn parse_one(s: &str) -> Result<(FaultKind, Level), String> {
        let (k, l) = match s.split_once('=') {
            Some((k, l)) => (k, Level::parse(l)?),
            None => (s, Level::Course),
        };
        Ok((FaultKind::parse(k)?, l))
    }
}

/// A random time in `[lo, hi)` seconds.
fn time_in(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.unit()
}

/// What the faults of one run decided at its start, and their state as it goes.
pub(crate) struct FaultState {
    faults: Faults,
    rng: Rng,
    /// Sensor (0..4 side, 4 front) dead all run.
    off: Option<usize>,
    /// Sensor off in bursts, and the bursts' phase, s.
    off_bursts: Option<(usize, f64)>,
    /// Sensors frozen from a time on, with their frozen reading once taken.
    stuck: Vec<(usize, f64, Option<u16>)>,
    /// Panels that read far: fraction, factor, salt of the panel hash.
    wrong: Option<(f64, f64, u64)>,
    /// Gyro drift, rad/s per s.
    drift: f64,
    /// Slip bursts: loss, period, phase.
    slip: Option<(f64, f64, f64)>,
    /// The weak side (true: left) and its full loss.
    weak: Option<(bool, f64)>,
    /// Dark marks, world centres.
    marks: Vec<(f64, f64)>,
    /// Frames lost and corrupted, probabilities.
    frames: Option<(f64, f64)>,
    reader: SensorReader,
    /// Knocks still to come: time, distance, angle.
    bumps: Vec<(f64, f64, f64)>,
}

/// The start square's half side, m.
const HALF_CELL: f64 = CELL_M / 2.0;

/// Half extents of the body's bounding box rotated by `a`, along x and y.
fn half_extents(m: &Model, a: f64) -> (f64, f64) {
    let (hl, hw) = (m.length_m / 2.0, m.width_m / 2.0);
    let (c, s) = (a.cos().abs(), a.sin().abs());
    (hl * c + hw * s, hl * s + hw * c)
}

impl FaultState {
    pub(crate) fn new(faults: Faults, seed: u64, maze: &Maze) -> FaultState {
        let mut rng = Rng::new(seed ^ 0xFA17_5EED_0DD5_1DE5);
        let mut st = FaultState {
            faults,
            off: None,
            off_bursts: None,
            stuck: Vec::new(),
            wrong: None,
            drift: 0.0,
            slip: None,
            weak: None,
            marks: Vec::new(),
            frames: None,
            reader: SensorReader::new(SENSOR_SYNC),
            bumps: Vec::new(),
            rng: Rng::new(0),
        };
        let sev = |k| faults.get(k) == Some(Level::Severe);
        if faults.get(FaultKind::IrOff).is_some() {
            let dead = rng.below(4) as usize;
            st.off = Some(dead);
            if sev(FaultKind::IrOff) {
                let other = (dead + 1 + rng.below(4) as usize) % 5;
                st.off_bursts = Some((other, time_in(&mut rng, 0.0, 10.0)));
            }
        }
        if faults.get(FaultKind::IrStuck).is_some() {
            if sev(FaultKind::IrStuck) {
                // One of the left pair (0, 1) and one of the right pair (2, 3).
                for pair in [0, 2] {
                    let i = pair + rng.below(2) as usize;
                    st.stuck.push((i, time_in(&mut rng, 5.0, 120.0), None));
                }
            } else {
                let i = rng.below(4) as usize;
                st.stuck.push((i, time_in(&mut rng, 5.0, 120.0), None));
            }
        }
        if faults.get(FaultKind::IrWrong).is_some() {
            let (frac, factor) = if sev(FaultKind::IrWrong) {
                (0.25, 1.35)
            } else {
                (0.10, 1.20)
            };
            st.wrong = Some((frac, factor, rng.next_u64()));
        }
        if faults.get(FaultKind::GyroDrift).is_some() {
            let total = if sev(FaultKind::GyroDrift) {
                0.040
            } else {
                0.010
            };
            let sign = if rng.chance(0.5) { 1.0 } else { -1.0 };
            st.drift = sign * total / 300.0;
        }
        if faults.get(FaultKind::Slip).is_some() {
            let (loss, period) = if sev(FaultKind::Slip) {
                (0.15, 5.0)
            } else {
                (0.05, 10.0)
            };
            st.slip = Some((loss, period, time_in(&mut rng, 0.0, period)));
        }
        if faults.get(FaultKind::MotorWeak).is_some() {
            let loss = if sev(FaultKind::MotorWeak) {
                0.25
            } else {
                0.10
            };
            st.weak = Some((rng.chance(0.5), loss));
        }
        if faults.get(FaultKind::FloorFalse).is_some() {
            let n = if sev(FaultKind::FloorFalse) { 3 } else { 1 };
            let goal = maze.goal();
            let mut cells: Vec<Pos> = (0..maze.rows())
                .flat_map(|r| (0..maze.cols()).map(move |c| Pos::new(r, c)))
                .filter(|&p| maze.is_open(p) && p != goal && p != maze.start())
                .collect();
            rng.shuffle(&mut cells);
            for p in cells.into_iter().take(n) {
                // Near the centre, where the robot's floor sensor passes.
                let x = p.col as f64 * CELL_M + HALF_CELL + time_in(&mut rng, -0.02, 0.02);
                let y = -(p.row as f64 * CELL_M + HALF_CELL) + time_in(&mut rng, -0.02, 0.02);
                st.marks.push((x, y));
            }
        }
        if faults.get(FaultKind::Frames).is_some() {
            st.frames = Some(if sev(FaultKind::Frames) {
                (0.05, 0.02)
            } else {
                (0.01, 0.005)
            });
        }
        if faults.get(FaultKind::Bump).is_some() {
            let (n, d, a, until) = if sev(FaultKind::Bump) {
                (3, 0.06, 20f64.to_radians(), 200.0)
            } else {
                (1, 0.03, 10f64.to_radians(), 150.0)
            };
            for _ in 0..n {
                let t = time_in(&mut rng, 10.0, until);
                st.bumps.push((t, d, a));
            }
            st.bumps.sort_by(|a, b| b.0.total_cmp(&a.0));
        }
        st.rng = rng;
        st
    }

    /// The start pose: `body` stands centred on the start cell; placement moves it.
    pub(crate) fn place(&mut self, body: &mut Body) {
        let Some(level) = self.faults.get(FaultKind::Placement) else {
            return;
        };
        let rng = &mut self.rng;
        let (max_angle, edge) = match level {
            Level::Course => (8f64.to_radians(), false),
            Level::Severe => (15f64.to_radians(), true),
        };
        let da = time_in(rng, -max_angle, max_angle);
        let a = body.a + da;
        // The body's box, rotated, must stay inside the square: 1 mm to spare.
        let (ex, ey) = half_extents(&body.model, a);
        // (A body too big to turn so in the square gets no room: it stands centred.)
        let room_x = (HALF_CELL - ex - 0.001).max(0.0);
        let room_y = (HALF_CELL - ey - 0.001).max(0.0);
        let (dx, dy) = if edge {
            // Touching one edge of the square, anywhere along it.
            let side = rng.below(4);
            let along_x = time_in(rng, -room_x, room_x);
            let along_y = time_in(rng, -room_y, room_y);
            match side {
                0 => (room_x, along_y),
                1 => (-room_x, along_y),
                2 => (along_x, room_y),
                _ => (along_x, -room_y),
            }
        } else {
            (
                time_in(rng, -0.05, 0.05).clamp(-room_x, room_x),
                time_in(rng, -0.05, 0.05).clamp(-room_y, room_y),
            )
        };
        body.x += dx;
        body.y += dy;
        body.a = a;
    }

    /// Whether IR sensor `i` (0..4 side, 4 front) reads nothing in range at `t`.
    pub(crate) fn ir_off(&self, i: usize, t: f64) -> bool {
        self.off == Some(i)
            || self
                .off_bursts
                .is_some_and(|(j, phase)| j == i && (t + phase).rem_euclid(10.0) < 1.0)
    }

    /// How much farther than it is a panel reads (1: true), the panel named by its blocked
    /// cell and face.
    pub(crate) fn panel_factor(&self, panel: (isize, isize, u8)) -> f64 {
        let Some((frac, factor, salt)) = self.wrong else {
            return 1.0;
        };
        let (r, c, f) = panel;
        let mut h = Rng::new(
            salt ^ (r as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
                ^ (c as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
                ^ (f as u64).wrapping_mul(0x1656_67B1_9E37_79F9),
        );
        if h.unit() < frac {
            factor
        } else {
            1.0
        }
    }

    /// Sensor `i`'s ADC value at `t` after garbage and sticking.
    pub(crate) fn adc(&mut self, i: usize, t: f64, adc: u16) -> u16 {
        let mut v = adc;
        if let Some(level) = self.faults.get(FaultKind::IrGarbage) {
            let p = match level {
                Level::Course => 0.005,
                Level::Severe => 0.03,
            };
            if self.rng.chance(p) {
                v = self.rng.below(1024) as u16;
            }
        }
        for (j, from, frozen) in &mut self.stuck {
            if *j == i && t >= *from {
                v = *frozen.get_or_insert(v);
            }
        }
        v
    }

    /// The gyro's bias added since the calibration, rad/s, at `t`.
    pub(crate) fn gyro_drift(&self, t: f64) -> f64 {
        self.drift * t
    }

    /// The share of the wheels' travel lost to slip at `t`.
    pub(crate) fn slip(&self, t: f64) -> f64 {
        match self.slip {
            Some((loss, period, phase)) if (t + phase).rem_euclid(period) < 0.5 => loss,
            _ => 0.0,
        }
    }

    /// The motors' torque factors (left, right) at `t`.
    pub(crate) fn torque(&self, t: f64) -> (f64, f64) {
        match self.weak {
            Some((left, loss)) => {
                let k = 1.0 - loss * (t / 300.0).min(1.0);
                if left {
                    (k, 1.0)
                } else {
                    (1.0, k)
                }
            }
            None => (1.0, 1.0),
        }
    }

    /// Whether the floor sensor at `(x, y)` sees a dark mark.
    pub(crate) fn dark_mark(&self, x: f64, y: f64) -> bool {
        self.marks
            .iter()
            .any(|&(mx, my)| (x - mx).abs() <= 0.025 && (y - my).abs() <= 0.025)
    }

    /// The frame as it arrives over the link: lost, or corrupted on the wire and read back
    /// by the core's reader (which mostly drops it), or whole.
    pub(crate) fn link(&mut self, f: SensorFrame) -> Option<SensorFrame> {
        let Some((lost, corrupt)) = self.frames else {
            return Some(f);
        };
        if self.rng.chance(lost) {
            return None;
        }
        let mut bytes = f.to_bytes();
        if self.rng.chance(corrupt) {
            let n = 1 + self.rng.below(3);
            for _ in 0..n {
                let i = self.rng.below(bytes.len() as u64) as usize;
                bytes[i] = self.rng.below(256) as u8;
            }
        }
        let mut out = None;
        for b in bytes {
            if let Some(Ok(p)) = self.reader.push(b) {
                out = Some(sensor_frame(&p));
            }
        }
        out
    }

    /// A knock, if one is due at `t`: the body pushed and turned, to a pose clear of the
    /// walls (the push is shortened or reversed if it would put the body into one).
    pub(crate) fn bump(&mut self, t: f64, maze: &Maze, body: &mut Body) {
        while self.bumps.last().is_some_and(|b| b.0 <= t) {
            let Some((_, d, a)) = self.bumps.pop() else {
                break;
            };
            let dir = time_in(&mut self.rng, -PI, PI);
            let turn = if self.rng.chance(0.5) { a } else { -a };
            for k in [1.0, -1.0, 0.5, -0.5, 0.0] {
                let (x, y, ang) = (
                    body.x + k * d * dir.cos(),
                    body.y + k * d * dir.sin(),
                    body.a + turn,
                );
                let trial = Body {
                    x,
                    y,
                    a: ang,
                    ..*body
                };
                if !body_hits(maze, &trial) {
                    (body.x, body.y, body.a) = (x, y, ang);
                    body.knock_rad += turn;
                    break;
                }
            }
        }
    }
}
