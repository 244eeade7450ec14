//! The firmware in simavr against the physics simulator.

use labyrint_maze::parse_file;
use labyrint_sim::physics::Config;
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

#[test]
fn tiny_mission_in_simavr() {
    let maze = parse_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mazes/handmade/tiny.maze"),
    )
    .unwrap();
    let t = std::time::Instant::now();
    let cfg = Config {
        time_limit_s: 120.0,
        ..Config::default()
    };
    let r = labyrint_hil::run(&maze, &cfg, &elf()).unwrap();
    eprintln!(
        "{:?} {:?} max {} mean {} stack {} frames {} dropped {} {:?}",
        r.physics.completed,
        r.physics.failure,
        r.cycles_per_step_max,
        r.cycles_per_step_mean,
        r.stack_free_min,
        r.status_frames,
        r.status_dropped,
        t.elapsed()
    );
    eprintln!(
        "{:?} sim {} transitions {:?}",
        r.physics.phase_s, r.physics.sim_s, r.physics.transitions
    );
}
