//! The firmware in simavr against the physics simulator: whole missions, the same delivered
//! route as the PC simulation on the same maze and seed, no wall contact, and the firmware's
//! own cycle and stack figures within budget.
//!
//! Needs the firmware ELF: `cargo xtask firmware` builds it (`cargo xtask ci` does so before
//! the tests).

use labyrint_maze::parse_file;
use labyrint_sim::physics::{self, Config};
use std::path::{Path, PathBuf};

fn elf() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../firmware/target/avr-none/release/labyrint-firmware.elf");
    assert!(
        p.is_file(),
        "firmware ELF missing at {}: run `cargo xtask firmware` first",
        p.display()
    );
    p
}

/// Static RAM of the firmware (`.data + .bss`), bytes: checked against `avr-size` by
/// `cargo xtask firmware`; 433 at the time of writing (the serial links' interrupt rings).
const STATIC_RAM_MAX: u32 = 512;

fn mission(maze: &str) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/mazes")
        .join(maze);
    let maze_data = parse_file(&file).unwrap();
    let cfg = Config {
        time_limit_s: 600.0,
        ..Config::default()
    };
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
    assert_eq!(hil.status_dropped, 0);
    assert!(
        hil.cycles_per_step_max > 0 && hil.cycles_per_step_max < 400_000,
        "{maze}: a step fits T_s"
    );
    let peak = hil.stack_peak_bytes(STATIC_RAM_MAX);
    assert!(
        STATIC_RAM_MAX + peak <= 8 * 1024,
        "{maze}: static RAM + stack {peak}"
    );
    eprintln!(
        "{maze}: {:.1} s simulated in {:.1} s, steps max {} mean {:.0} cycles, stack peak {} B",
        r.sim_s, r.sim_wall_s, hil.cycles_per_step_max, hil.cycles_per_step_mean, peak
    );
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
