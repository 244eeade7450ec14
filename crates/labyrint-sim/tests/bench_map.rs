//! The files the chip benchmarks read (`firmware/labyrint-firmware/benches/`): the half-explored
//! map it floods, the map of a best-strategy mission on `micromouse/86.maze` after 300 steps,
//! kept in the repository and checked here to be exactly what the simulator makes (regenerate
//! it with `LABYRINT_BLESS=1 cargo test -p labyrint-sim --test bench_map`), and its mazes.

use labyrint_core::{StopRule, Strategy};
use labyrint_maze::parse_file;
use labyrint_sim::cell::mission_after;
use std::path::Path;

#[test]
fn half_explored_bench_map_is_current() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let maze = parse_file(&root.join("../../../shared/mazes/micromouse/86.maze")).unwrap();
    let mission = mission_after(&maze, Strategy::Best, StopRule::Proven, 300);
    let bytes = mission.map().bytes();
    let (open, blocked, unexplored) = mission.map().counts();
    assert!(
        open > 100 && blocked > 100 && unexplored > 300,
        "{open} {blocked} {unexplored}"
    );
    let file = root.join("../../firmware/labyrint-firmware/benches/half-explored.map");
    if std::env::var_os("LABYRINT_BLESS").is_some() {
        std::fs::write(&file, bytes).unwrap();
    }
    let kept = std::fs::read(&file).expect("benches/half-explored.map missing: bless it");
    assert_eq!(
        kept.as_slice(),
        bytes.as_slice(),
        "regenerate with LABYRINT_BLESS=1"
    );
}

/// The decision benchmark's mazes are the corpus's, byte for byte (its expected decision
/// count is computed on the PC from the corpus files).
#[test]
fn decision_bench_mazes_are_the_corpus_files() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for m in ["tsea56-000", "tsea56-001", "tsea56-004"] {
        let kept = root.join(format!("../../firmware/labyrint-firmware/benches/{m}.maze"));
        let corpus = root.join(format!("../../../shared/mazes/tsea56/{m}.maze"));
        let (kept, corpus) = (
            std::fs::read(&kept).unwrap(),
            std::fs::read(&corpus).unwrap(),
        );
        assert!(kept == corpus, "benches/{m}.maze differs from the corpus");
    }
}
