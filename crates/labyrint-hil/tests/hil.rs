//! The firmware in simavr against the physics simulator: whole missions, the same delivered
//! route as the PC simulation on the same maze and seed, no wall contact, and the firmware's
//! own figures within budget: the whole tick at most half of `T_s` with no overrun and no
//! missed tick, no telemetry frame lost or dropped, static RAM and stack within 8 KB.
//!
//! The checks are shown to fail: the firmware built with feature `inject-overrun` (one tick
//! 500,000 cycles longer) and a telemetry stream with one frame taken out must both be caught.
//!
//! Needs the firmware ELFs and `avr-size`: `cargo xtask firmware` builds both ELFs
//! (`cargo xtask ci` does so before the tests).

use labyrint_hil::{HilRun, Session};
use labyrint_maze::{parse_file, Maze};
use labyrint_proto::{Decoder, ToPc};
use labyrint_sim::physics::{self, Config};
use std::path::{Path, PathBuf};

/// The worst whole tick allowed: half of `T_s` (20 ms at 20 MHz).
const TICK_BUDGET_CYCLES: u64 = 200_000;
/// Static RAM and peak stack together.
const RAM_BUDGET_BYTES: u32 = 8 * 1024;

mod common;
use common::firmware;

fn elf() -> PathBuf {
    firmware("release")
}

/// `.data + .bss` of the ELF, as `avr-size` measures it (a test that fails loudly where
/// `avr-size` is missing).
fn static_ram(elf: &Path) -> u32 {
    labyrint_hil::static_ram(elf).unwrap_or_else(|e| panic!("{e}"))
}

fn load(maze: &str) -> Maze {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/mazes")
        .join(maze);
    parse_file(&file).unwrap()
}

fn config() -> Config {
    Config {
        time_limit_s: 600.0,
        ..Config::default()
    }
}

/// Every budget the firmware's figures must hold; the list of those broken.
fn budgets(hil: &HilRun, static_ram: u32) -> Vec<String> {
    let mut broken = Vec::new();
    let mut check = |ok: bool, what: String| {
        if !ok {
            broken.push(what);
        }
    };
    check(
        hil.status_frames > 0 && hil.cycles_per_step_max > 0,
        format!("no step measured ({} Chip frames)", hil.status_frames),
    );
    check(
        hil.tick_max_cycles <= TICK_BUDGET_CYCLES,
        format!(
            "whole tick {} cycles, over {TICK_BUDGET_CYCLES}",
            hil.tick_max_cycles
        ),
    );
    check(
        hil.tick_max_cycles >= hil.cycles_per_step_max,
        format!(
            "whole tick {} shorter than the step inside it, {}",
            hil.tick_max_cycles, hil.cycles_per_step_max
        ),
    );
    check(
        hil.tick_overruns == 0,
        format!("{} tick overruns", hil.tick_overruns),
    );
    check(
        hil.ticks_missed == 0,
        format!("{} ticks missed", hil.ticks_missed),
    );
    check(
        hil.status_dropped == 0,
        format!("{} telemetry frames malformed", hil.status_dropped),
    );
    check(
        hil.status_frames_gaps == 0,
        format!(
            "{} telemetry frames lost (sequence gaps)",
            hil.status_frames_gaps
        ),
    );
    check(
        hil.frames_dropped == 0,
        format!(
            "{} telemetry frames dropped on the chip",
            hil.frames_dropped
        ),
    );
    let peak = hil.stack_peak_bytes(static_ram);
    check(
        static_ram + peak <= RAM_BUDGET_BYTES,
        format!("static RAM {static_ram} B + peak stack {peak} B over {RAM_BUDGET_BYTES}"),
    );
    broken
}

fn mission(maze: &str) {
    let maze_data = load(maze);
    let cfg = config();
    let hil = labyrint_hil::run(&maze_data, &cfg, &elf()).unwrap();
    let pc = physics::run(&maze_data, &cfg);
    let r = &hil.physics;
    assert!(r.completed, "{maze}: {:?}", r.failure);
    assert_eq!(r.collisions, 0, "{maze}");
    assert_eq!(
        r.route, pc.route,
        "{maze}: the same delivered route as the PC simulation"
    );
    assert_eq!(
        (r.route.len() - 1) as u32,
        maze_data.shortest_path().unwrap(),
        "{maze}: a true shortest path"
    );
    let statics = static_ram(&elf());
    let broken = budgets(&hil, statics);
    eprintln!(
        "{maze}: {:.1} s simulated in {:.1} s, whole tick max {} cycles ({} overruns, {} missed), step max {} mean {:.0} cycles, stack peak {} B + static {statics} B, telemetry {} frames, {} gaps, {} dropped on the chip",
        r.sim_s,
        r.sim_wall_s,
        hil.tick_max_cycles,
        hil.tick_overruns,
        hil.ticks_missed,
        hil.cycles_per_step_max,
        hil.cycles_per_step_mean,
        hil.stack_peak_bytes(statics),
        hil.status_frames,
        hil.status_frames_gaps,
        hil.frames_dropped
    );
    assert!(broken.is_empty(), "{maze}: {broken:?}");
}

#[test]
fn tiny() {
    mission("handmade/tiny.maze");
}

#[test]
fn corridor() {
    mission("handmade/corridor.maze");
}

#[test]
fn two_routes() {
    mission("handmade/two-routes.maze");
}

#[test]
fn tsea56_017() {
    mission("tsea56/tsea56-017.maze");
}

#[test]
fn tsea56_036() {
    mission("tsea56/tsea56-036.maze");
}

#[test]
fn tsea56_015() {
    mission("tsea56/tsea56-015.maze");
}

/// Before decisions were sliced its worst tick was 598,016 cycles (5 overruns): the
/// optimistic fills flood most of the unexplored torus around the maze. Sliced, it is among
/// the tightest of the corpus (164,032 cycles; the worst, `-002`, 166,144).
#[test]
fn tsea56_004() {
    mission("tsea56/tsea56-004.maze");
}

/// Before decisions were sliced: 530,304 cycles and 24 overruns.
#[test]
fn tsea56_022() {
    mission("tsea56/tsea56-022.maze");
}

/// Turns on the spot on the chip: the firmware built for the built-in robot turning on the
/// spot (profile `spot`, without feature `arcs`: `cargo xtask firmware` builds it beside the
/// release one, which turns in arcs) delivers on `tsea56-006` along the PC's route, a true
/// shortest path, with no contact and within every budget; its delivery is the PC's with
/// turns on the spot (measured 16.2 s, the PC 16.4), and the arcs' (the release firmware's) a
/// fifth shorter (12.8 s). Seen failing with the release ELF: 12.8 s on the chip.
#[test]
fn spot_turns_on_the_chip() {
    let maze = load("tsea56/tsea56-006.maze");
    let arcs = physics::run(&maze, &config());
    let mut cfg = config();
    cfg.params.arc_turns = false;
    let elf = firmware("spot");
    let hil = labyrint_hil::run(&maze, &cfg, &elf).unwrap();
    let pc = physics::run(&maze, &cfg);
    let r = &hil.physics;
    assert!(r.completed, "{:?}", r.failure);
    assert_eq!(r.collisions, 0);
    assert_eq!(r.route, pc.route, "the PC's route with turns on the spot");
    assert_eq!(r.route, arcs.route, "the arcs' route");
    let (chip, spot, arcs) = (r.phase_s[3], pc.phase_s[3], arcs.phase_s[3]);
    eprintln!(
        "delivery: chip turning on the spot {chip:.2} s, PC on the spot {spot:.2} s, PC with arcs {arcs:.2} s"
    );
    assert!(
        (chip - spot).abs() <= 0.03 * spot,
        "delivery on the chip {chip:.2} s, on the PC {spot:.2} s"
    );
    assert!(
        arcs <= 0.85 * chip,
        "delivery with arcs {arcs:.2} s, on the chip turning on the spot {chip:.2} s"
    );
    let broken = budgets(&hil, static_ram(&elf));
    assert!(broken.is_empty(), "{broken:?}");
}

/// The firmware with one tick 500,000 cycles longer (feature `inject-overrun`, tick 300):
/// the whole-tick checks catch it, as an overrun and a tick far over budget.
#[test]
fn an_injected_long_tick_fails_the_budgets() {
    let elf = firmware("inject");
    let maze = load("handmade/corridor.maze");
    let hil = labyrint_hil::run(&maze, &config(), &elf).unwrap();
    assert!(hil.physics.completed, "{:?}", hil.physics.failure);
    assert!(
        hil.tick_max_cycles >= 500_000,
        "the long tick measured as {} cycles",
        hil.tick_max_cycles
    );
    assert!(hil.tick_overruns >= 1, "no overrun counted");
    let broken = budgets(&hil, static_ram(&elf));
    eprintln!("injected overrun: {broken:?}");
    assert!(
        broken.iter().any(|b| b.contains("whole tick"))
            && broken.iter().any(|b| b.contains("overrun")),
        "{broken:?}"
    );
}

/// A telemetry frame taken out of the firmware's stream shows as one sequence gap, which the
/// budgets refuse.
#[test]
fn a_lost_telemetry_frame_shows_as_a_gap() {
    let maze = load("handmade/tiny.maze");
    let mut s = Session::new(&maze, &config(), &elf()).unwrap();
    let mut bytes = Vec::new();
    for _ in 0..100 {
        if s.step(&[], true, &mut bytes) {
            break;
        }
    }
    let whole = s.finish();
    assert_eq!(whole.status_frames_gaps, 0, "the stream as sent");
    // Frames end with 0x00: take the 50th out.
    let frames: Vec<&[u8]> = bytes.split_inclusive(|&b| b == 0).collect();
    assert!(frames.len() > 100, "{} frames", frames.len());
    let mut decoder = Decoder::<ToPc>::new();
    for (i, f) in frames.iter().enumerate() {
        if i != 50 {
            for &b in *f {
                decoder.push(b);
            }
        }
    }
    let stats = decoder.stats();
    assert_eq!(stats.seq_gaps, 1, "{stats:?}");
    let lost = HilRun {
        status_frames_gaps: stats.seq_gaps,
        ..whole
    };
    let broken = budgets(&lost, static_ram(&elf()));
    assert!(
        broken.iter().any(|b| b.contains("sequence gaps")),
        "{broken:?}"
    );
}

/// The sensor link with 2 % of its bytes replaced by random ones on the way (a third of the
/// frames broken): the firmware counts what its CRC refused and the ticks that came without
/// a frame, sends the counts and its reset cause, and still completes the mission on the PC
/// simulation's route, within every budget.
#[test]
fn a_corrupted_sensor_link() {
    let name = "handmade/two-routes.maze";
    let maze = load(name);
    let cfg = config();
    let mut s = Session::new(&maze, &cfg, &elf()).unwrap();
    s.corrupt_link(0.02, 7);
    let mut sink = Vec::new();
    while !s.step(&[], true, &mut sink) {
        sink.clear();
    }
    let hil = s.finish();
    let pc = physics::run(&maze, &cfg);
    let r = &hil.physics;
    eprintln!(
        "corrupted link: {} bytes corrupted, {} frames refused by the CRC, {} ticks without a frame, reset cause {:#04x}, {:.1} s simulated",
        hil.bytes_corrupted, hil.sensor_corrupt, hil.sensor_lost, hil.reset_cause, r.sim_s
    );
    assert!(r.completed, "{:?}", r.failure);
    assert_eq!(r.collisions, 0);
    assert_eq!(r.route, pc.route, "the PC simulation's route");
    assert!(hil.bytes_corrupted > 1000, "{}", hil.bytes_corrupted);
    assert_eq!(hil.reset_cause, 0x01, "a power-on reset in simavr");
    // Most broken frames fail their CRC; a broken sync byte loses the frame without one.
    assert!(
        hil.sensor_corrupt as u64 >= hil.bytes_corrupted / 4,
        "{} CRC failures for {} bytes",
        hil.sensor_corrupt,
        hil.bytes_corrupted
    );
    assert!(
        hil.sensor_lost >= hil.sensor_corrupt / 2,
        "{}",
        hil.sensor_lost
    );
    let broken = budgets(&hil, static_ram(&elf()));
    assert!(broken.is_empty(), "{broken:?}");
}

/// A 4 x 4 micromouse maze in whole cells (posts `#` at odd row and column), the start in
/// its south-west corner facing north; the file's `G` is a centre cell six moves away, the
/// nearest centre cell (row 4, column 2) four.
const MICRO: &str = "...#...\n.#.#.#.\n.#G....\n##.#.#.\n...#...\n.#.#.#.\n^......\n";

/// The firmware told the goal over the PC link (`Brief`, as the station sends it): under the
/// micromouse rules it delivers to the nearest centre cell, on the PC's route; seeing the
/// goal, to the file's `G`. Seen failing with the briefing's frame not sent.
#[test]
fn a_told_goal_over_the_link() {
    use labyrint_sim::goal::{Briefing, Rules};
    let maze = labyrint_maze::parse("micro", MICRO).unwrap();
    let brief = Briefing::new(&maze, None, Rules::Micromouse).unwrap();
    let cfg = Config { brief, ..config() };
    let hil = labyrint_hil::run(&maze, &cfg, &elf()).unwrap();
    let pc = physics::run(&maze, &cfg);
    let r = &hil.physics;
    assert!(r.completed, "{:?}", r.failure);
    assert_eq!(r.collisions, 0);
    assert_eq!(r.route, pc.route, "the PC simulation's route");
    assert_eq!((r.route.len() - 1) as u32, brief.shortest(&maze).unwrap());
    assert_eq!(
        r.route.len() - 1,
        4,
        "to the nearest centre cell: {:?}",
        r.route
    );
    assert!(brief.is_goal(&maze, *r.route.last().unwrap()));
    let seen = labyrint_hil::run(&maze, &config(), &elf()).unwrap();
    assert_eq!(seen.physics.route.len() - 1, 6, "to the file's G");
    let broken = budgets(&hil, static_ram(&elf()));
    assert!(broken.is_empty(), "{broken:?}");
}

/// A full duty is full: driven by hand at 255 (the compare registers at MAX) the pins are
/// read as 255, as the data sheet has the output high all the period. Below MAX the output
/// is high for `OCR + 1` of the 256 counts (fast PWM): 254 reads as 255, 127 as 128.
/// simavr clears the pin at MAX; before the harness took the data sheet's word there, 255
/// read as 0, and a firmware with a run speed of 540 mm/s, whose PD law takes a wheel to
/// full duty, spun into the wall on `tsea56-017` (22 contacts; the PC's run was clean).
#[test]
fn a_full_duty_is_read_as_full() {
    use labyrint_proto::{encode, Drive, ToRobot, MAX_FRAME};
    let maze = load("handmade/tiny.maze");
    for (speed, read) in [(255u8, 255u8), (254, 255), (127, 128)] {
        let mut s = Session::new(&maze, &config(), &elf()).unwrap();
        let mut sink = Vec::new();
        let frame = |msg: ToRobot, seq: u8| {
            let mut buf = [0u8; MAX_FRAME];
            let n = encode(&msg, seq, &mut buf);
            buf[..n].to_vec()
        };
        s.step(
            &frame(ToRobot::SetMode { manual: true }, 0),
            false,
            &mut sink,
        );
        for k in 0..20u8 {
            let drive = ToRobot::Drive {
                motion: Drive::Forward,
                speed,
            };
            s.step(&frame(drive, k.wrapping_add(1)), false, &mut sink);
        }
        let (l, r) = s.commands();
        assert_eq!((l.duty, r.duty), (read, read), "driven at {speed}");
        assert!(l.forward && r.forward, "driven forward at {speed}");
    }
}
