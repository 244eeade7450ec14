//! Cycle benchmarks of `labyrint-core` on the ATmega1284P, run in simavr by
//! `cargo xtask avr-bench`.
//!
//! Each measured piece of code is framed by PA0 going high and low; the benchmark's number
//! stands on PA1..PA4 meanwhile, so the runner on the PC, counting simavr's cycles between the
//! edges, knows which benchmark a pulse belongs to. After the last one, the number 15.
//!
//! | id | benchmark |
//! | --- | --- |
//! | 1 | full flood fill of an empty (all open) 32 x 32 map |
//! | 2 | early-stop flood on a half-explored corpus map (`benches/half-explored.map`) |
//! | 3 | the proof check (two fills) on that map |
//! | 4 | the planner's decision at each cell of whole cell-level missions on `tsea56-000`, `-001` and `-004` (`benches/`; `-004` the worst tick of the corpus before decisions were sliced, among the tightest after): the part of it that one control tick runs ([`Mission::begin`]) |
//! | 5 | the control step in a corridor |
//! | 6 | the control step at a junction (an opening on both sides) |
//! | 7 | one pulse per random fill on which the chip's fill was checked against the portable one |
//! | 8 | one pulse per check that found a difference (map byte, [`Fill`] field or error) |
//! | 9 | one pulse after each mission of benchmark 4 that finished (`Motion::Done`) |
//! | 10 | one pulse after each mission of benchmark 4 that failed or ran out of decisions |
//! | 11 | each later part of a decision that yielded ([`Mission::resume`]), in its own tick |
//! | 12 | as 4, on the micromouse maze `benches/micromouse-13ye.maze` with the goal told (the micromouse rules: the centre's four cells and the maze's bounds) |
//! | 13 | as 11, for the decisions of 12 |
//!
//! The runner fails unless every benchmark pulsed, every mission of benchmarks 4 and 12
//! finished and timed as many decisions as the same missions make on the PC.
#![no_std]
#![no_main]

use avr_device::atmega1284p::Peripherals;
use core::hint::black_box;
use core::task::Poll;
use labyrint_core::control::robot::{Inputs, Params, Robot, CALIBRATION_SAMPLES};
use labyrint_core::{
    Bounds, Cell, FillMode, Flood, Goal, Heading, Knowledge, Map, Mission, Motion, Observation,
    Proof, SensorFrame, Stop, StopRule, Strategy, Turn,
};

static HALF: &[u8; 1024] = include_bytes!("../../benches/half-explored.map");
/// The decision benchmark's mazes, in the order `cargo xtask avr-bench` names them.
static MAZES: [&str; 3] = [
    include_str!("../../benches/tsea56-000.maze"),
    include_str!("../../benches/tsea56-001.maze"),
    include_str!("../../benches/tsea56-004.maze"),
];
/// The told-goal decision benchmark's maze (16 x 16 micromouse cells, 31 x 31 whole cells).
static KNOWN: &str = include_str!("../../benches/micromouse-13ye.maze");

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

struct Bench {
    dp: Peripherals,
    id: u8,
}

impl Bench {
    fn id(&mut self, id: u8) {
        self.id = id << 1;
        self.dp.PORTA.porta().write(|w| unsafe { w.bits(self.id) });
    }

    /// One short pulse with id `id`, then back to the current id.
    fn pulse(&mut self, id: u8) {
        let keep = self.id;
        self.id(id);
        self.measure(|| ());
        self.id = keep;
        self.dp.PORTA.porta().write(|w| unsafe { w.bits(keep) });
    }

    fn measure<T>(&self, f: impl FnOnce() -> T) -> T {
        self.dp
            .PORTA
            .porta()
            .write(|w| unsafe { w.bits(self.id | 1) });
        let r = f();
        self.dp.PORTA.porta().write(|w| unsafe { w.bits(self.id) });
        black_box(r)
    }
}

/// An embedded maze, as a grid: open cells, start, heading, goal.
struct Grid {
    text: &'static str,
    rows: i16,
    cols: i16,
}

impl Grid {
    fn at(&self, r: i16, c: i16) -> u8 {
        if r < 0 || c < 0 || r >= self.rows || c >= self.cols {
            return b'#';
        }
        let mut row = 0;
        for line in self.text.lines().filter(|l| !l.starts_with(';')) {
            if row == r {
                return line.as_bytes().get(c as usize).copied().unwrap_or(b'#');
            }
            row += 1;
        }
        b'#'
    }

    fn open(&self, r: i16, c: i16) -> bool {
        self.at(r, c) != b'#'
    }

    fn observe(&self, r: i16, c: i16, h: Heading) -> Observation {
        let d = |h: Heading| h.delta();
        let side = |t: Turn| {
            let (dr, dc) = d(h.turned(t));
            !self.open(r + dr, c + dc)
        };
        let (dr, dc) = d(h);
        let mut ahead = 0;
        while ahead < 2 && self.open(r + dr * (ahead + 1), c + dc * (ahead + 1)) {
            ahead += 1;
        }
        Observation {
            left_blocked: side(Turn::Left),
            right_blocked: side(Turn::Right),
            ahead_open: ahead as u8,
            ahead_blocked: !self.open(r + dr * (ahead + 1), c + dc * (ahead + 1)),
            on_goal: self.at(r, c) == b'G',
            blind: (false, false),
        }
    }
}

#[avr_device::entry]
fn main() -> ! {
    let dp = Peripherals::take().unwrap();
    dp.PORTA.ddra().write(|w| unsafe { w.bits(0b1_1111) });
    let mut b = Bench { dp, id: 0 };
    // One function each, never inlined, so that their maps and missions share the stack.
    bench_fills(&mut b);
    bench_decisions(&mut b);
    bench_control(&mut b);
    b.id(7);
    check_fills(&mut b);
    b.id(15);
    loop {}
}

/// Benchmarks 1 to 3: the fills and the proof.
#[inline(never)]
fn bench_fills(b: &mut Bench) {
    let mut flood = Flood::new();
    b.id(1);
    let mut map = Map::new();
    for i in 0..1024 {
        map.set(Cell::from_index(i), Knowledge::Open);
    }
    b.measure(|| {
        flood
            .fill(&mut map, Cell::new(0, 0), FillMode::Known, Stop::Full)
            .ok()
    });

    b.id(2);
    let mut half = Map::from_bytes(*HALF);
    b.measure(|| {
        flood
            .fill(
                &mut half,
                Cell::ORIGIN,
                FillMode::Known,
                Stop::FirstUnexplored,
            )
            .ok()
    });

    b.id(3);
    // The goal: the known-open cell farthest down the map (any far cell will do).
    let goal = (0..1024u16)
        .rev()
        .map(Cell::from_index)
        .find(|&c| half.is_open(c))
        .unwrap_or(Cell::ORIGIN);
    b.measure(|| Proof::check(&mut flood, &mut half, Cell::ORIGIN, goal).ok());
}

/// Benchmark 4: every decision of whole cell-level missions, one part a tick.
#[inline(never)]
fn bench_decisions(b: &mut Bench) {
    for text in MAZES {
        bench_mission(b, text, None);
    }
    let told = Goal::micromouse_centre(16).map(|g| (g, Bounds::micromouse(16)));
    bench_mission(b, KNOWN, told);
}

/// One mission of benchmark 4, or with the goal told, of benchmark 12.
#[inline(never)]
fn bench_mission(b: &mut Bench, text: &'static str, told: Option<(Goal, Option<Bounds>)>) {
    let (first, later) = if told.is_some() { (12, 13) } else { (4, 11) };
    b.id(first);
    let mut grid = Grid {
        text,
        rows: 0,
        cols: 0,
    };
    let (mut r, mut c, mut h) = (0i16, 0i16, Heading::North);
    for (row, line) in text.lines().filter(|l| !l.starts_with(';')).enumerate() {
        grid.rows = row as i16 + 1;
        grid.cols = line.len() as i16;
        for (col, ch) in line.bytes().enumerate() {
            if let Some(k) = b"^>v<".iter().position(|&s| s == ch) {
                (r, c, h) = (row as i16, col as i16, Heading::from_code(k as u8));
            }
        }
    }
    let mut mission = Mission::new(Strategy::Best, StopRule::Proven);
    if let Some((goal, bounds)) = told {
        mission = mission.with_goal(goal, bounds);
    }
    let mut heading_maze = h;
    let mut finished = false;
    for _ in 0..3000 {
        let obs = grid.observe(r, c, heading_maze);
        let mut poll = b.measure(|| mission.begin(&obs));
        while poll.is_pending() {
            b.id(later);
            poll = b.measure(|| mission.resume());
            b.id(first);
        }
        let Poll::Ready(motion) = poll else {
            break;
        };
        match motion {
            Ok(Motion::Forward) => {
                let (dr, dc) = heading_maze.delta();
                (r, c) = (r + dr, c + dc);
            }
            Ok(Motion::Turn(t)) => heading_maze = heading_maze.turned(t),
            Ok(Motion::Done) => {
                finished = true;
                break;
            }
            Err(_) => break,
            Ok(_) => {}
        }
    }
    b.pulse(if finished { 9 } else { 10 });
}

/// Benchmarks 5 and 6: the control step.
#[inline(never)]
fn bench_control(b: &mut Bench) {
    b.id(5);
    let mut robot = Robot::new(
        Mission::new(Strategy::Best, StopRule::Proven),
        Params::default(),
    );
    let mut frame = SensorFrame {
        side_mm: [100; 4],
        front_mm: 800,
        ..SensorFrame::default()
    };
    let mut inputs = Inputs {
        frame,
        start: false,
        loaded: false,
    };
    // The gyro's calibration at rest first (not measured): the robot sets off only once it
    // is done, and the frames measured are to drive.
    for _ in 0..CALIBRATION_SAMPLES {
        robot.step(&inputs);
    }
    inputs.start = true;
    for i in 0..30u16 {
        inputs.frame.enc_left = i * 11;
        inputs.frame.enc_right = i * 11;
        b.measure(|| robot.step(&inputs));
    }

    b.id(6);
    for i in 30..60u16 {
        frame.side_mm = if i % 4 < 2 {
            [300, 100, 100, 300]
        } else {
            [300, 300, 300, 300]
        };
        frame.enc_left = i * 11;
        frame.enc_right = i * 11;
        inputs.frame = frame;
        b.measure(|| robot.step(&inputs));
    }
}

/// The random maps of the check: 16-bit xorshift.
struct Rng(u16);

impl Rng {
    fn next(&mut self) -> u16 {
        self.0 ^= self.0 << 7;
        self.0 ^= self.0 >> 9;
        self.0 ^= self.0 << 8;
        self.0
    }
}

/// `Flood::fill` (assembly on this chip) against `Flood::fill_portable` on random maps of
/// every density, in both modes and all three stops: the same map bytes and the same result;
/// and full fills with a queue of 8 cells, which runs full, against the same.
#[inline(never)]
fn check_fills(b: &mut Bench) {
    let mut flood = Flood::new();
    let mut rng = Rng(0xACE1);
    let mut reference = Flood::new();
    let mut tiny = Flood::with_queue_limit(8);
    for round in 0..56u16 {
        // Blocked and unexplored shares from 0 to 7/16 each; some maps all open. The last
        // rounds are serpentines (paths of some 500 cells: distances wrap modulo 126).
        let blocked = (round % 8) as u16;
        let unexplored = (round / 8 % 4) as u16 * 2;
        let serpentine = round >= 48;
        let mut map = Map::new();
        for i in 0..1024 {
            let (row, col) = (i / 32, i % 32);
            let r = rng.next() & 15;
            let k = if serpentine {
                let gap = if row % 4 == 1 { 0 } else { 30 };
                if (row % 2 == 1 && col != gap) || col == 31 {
                    Knowledge::Blocked
                } else if r < blocked / 4 {
                    Knowledge::Unexplored
                } else {
                    Knowledge::Open
                }
            } else if r < blocked {
                Knowledge::Blocked
            } else if r < blocked + unexplored {
                Knowledge::Unexplored
            } else {
                Knowledge::Open
            };
            map.set(Cell::from_index(i), k);
        }
        let source = Cell::from_index(rng.next() & 1023);
        let target = Cell::from_index(rng.next() & 1023);
        for mode in [FillMode::Known, FillMode::Optimistic] {
            for stop in [Stop::Full, Stop::FirstUnexplored, Stop::Target(target)] {
                let mut a = map.clone();
                let mut r = map.clone();
                b.pulse(7);
                let got = flood.fill(&mut a, source, mode, stop);
                let want = reference.fill_portable(&mut r, source, mode, stop);
                if got != want || a != r {
                    b.pulse(8);
                }
                if stop == Stop::Full {
                    // A queue of 8 cells runs full: the assembly loop hands over to the
                    // portable one, which goes on level by level. The same numbers.
                    let mut s = map.clone();
                    b.pulse(7);
                    let small = tiny.fill(&mut s, source, mode, stop);
                    let same = match (small, want) {
                        (Ok(x), Ok(y)) => x.reached == y.reached && x.max_dist == y.max_dist,
                        (x, y) => x == y,
                    };
                    if !same || s != r {
                        b.pulse(8);
                    }
                }
                // Leave numbers in: the next fill must clear them.
                map = a;
            }
        }
    }
}
