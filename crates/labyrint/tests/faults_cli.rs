//! The reduced fault matrix (`labyrint faults`), its figures held: at course level every
//! `tsea56/` maze with one seed, at severe level the first 20. The thresholds are the
//! figures measured and documented in docs/reliability.md; a run ended by the time limit
//! or a false proof fails the test at either level.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn tsea56() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mazes/tsea56");
    assert!(dir.exists(), "maze corpus missing at {}", dir.display());
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "maze"))
        .collect();
    v.sort();
    assert_eq!(v.len(), 60);
    v
}

/// Runs the matrix; returns the rows by fault name.
fn matrix(mazes: &[PathBuf], level: &str) -> Vec<Value> {
    matrix_with(mazes, level, &["--seeds", "1"], 12)
}

/// Runs the matrix with more options, expecting `n_rows` rows.
fn matrix_with(mazes: &[PathBuf], level: &str, more: &[&str], n_rows: usize) -> Vec<Value> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_labyrint"));
    cmd.args(["faults", "--level", level, "--json"]);
    cmd.args(more);
    cmd.arg("--mazes");
    cmd.args(mazes);
    let out = cmd.output().expect("run labyrint faults");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON row"))
        .collect();
    assert_eq!(rows.len(), n_rows, "the clean row and the faults");
    for r in &rows {
        for k in [
            "fault",
            "level",
            "runs",
            "completed",
            "clean",
            "on_shortest",
            "contacts",
            "false_proofs",
            "time_limit_runs",
            "mean_overhead_pct",
        ] {
            assert!(r.get(k).is_some(), "row without {k}: {r}");
        }
    }
    rows
}

fn check(rows: &[Value], min_clean: &[(&str, u64)], level: &str) {
    for r in rows {
        let fault = r["fault"].as_str().unwrap();
        let n = |k: &str| r[k].as_u64().unwrap();
        assert_eq!(
            n("time_limit_runs"),
            0,
            "{fault} {level}: ended by the time limit"
        );
        let want = min_clean
            .iter()
            .find(|(f, _)| *f == fault)
            .unwrap_or_else(|| panic!("no threshold for {fault}"))
            .1;
        assert!(
            n("clean") >= want,
            "{fault} {level}: {} of {} clean, documented {want}: {r}",
            n("clean"),
            n("runs")
        );
    }
}

#[test]
fn course_level_faults_over_every_tsea56_maze() {
    let rows = matrix(&tsea56(), "course");
    for r in &rows {
        assert_eq!(r["runs"], 60);
        assert_eq!(r["false_proofs"], 0, "a false proof at course level: {r}");
    }
    check(
        &rows,
        &[
            ("none", 60),
            ("placement", 60),
            ("ir-garbage", 60),
            ("ir-off", 60),
            ("ir-stuck", 60),
            // 59 before a sensor's edge in stages was one edge (`junction::SAME_EDGE_SAMPLES`).
            ("ir-wrong", 60),
            ("gyro-drift", 60),
            ("slip", 60),
            ("motor-weak", 60),
            ("floor-false", 60),
            ("frames", 60),
            // 59 before a side's word by the roll (`anchor::DRIFT_MM`).
            ("bump", 60),
        ],
        "course",
    );
}

#[test]
fn severe_level_faults_over_twenty_tsea56_mazes() {
    let rows = matrix(&tsea56()[..20], "severe");
    for r in &rows {
        assert_eq!(r["false_proofs"], 0, "a false proof at severe level: {r}");
    }
    check(
        &rows,
        &[
            ("none", 20),
            ("placement", 20),
            ("ir-garbage", 20),
            ("ir-off", 20),
            // 19 before a sensor's edge in stages was one edge.
            ("ir-stuck", 20),
            ("ir-wrong", 20),
            // `tsea56-005` with a drifting gyro: on the way home, arcs one after another
            // with little wall between them, and no stand-still to measure the bias again,
            // left the robot 7 degrees askew at the last turn on the spot; it stopped away
            // from the start (since arcs need a wall beside the straight before them, which
            // changed which turns are arcs; the whole matrix's row 97.2 % clean).
            ("gyro-drift", 19),
            ("slip", 20),
            ("motor-weak", 20),
            ("floor-false", 20),
            ("frames", 20),
            // Three knocks of 6 cm and 20 degrees, of which the gyro reads 10 (its full scale,
            // docs/reliability.md): 10 before the gyro read the body, 9 before a side's word
            // by the roll; 16 before a sensor's edge in stages was one edge.
            ("bump", 17),
        ],
        "severe",
    );
}

/// The placements, dead and frozen sensors that only seeds 2 and 3 bring (a body touching
/// the start square's side wall, the front sensor among those off in bursts, a burst over
/// the start), and the corrupted frames that pass the link's CRC (one in 256 of those with
/// two or three bytes changed: a few of these 60 runs), at the judged mismatch of +-10 %.
#[test]
fn severe_sensor_and_placement_faults_over_three_seeds() {
    let rows = matrix_with(
        &tsea56()[..20],
        "severe",
        &[
            "--seeds",
            "3",
            "--mismatch",
            "0.10",
            "--only",
            "placement,ir-off,ir-stuck,frames",
        ],
        5,
    );
    for r in &rows {
        assert_eq!(r["runs"], 60);
        assert_eq!(r["false_proofs"], 0, "a false proof at severe level: {r}");
    }
    check(
        &rows,
        &[
            ("none", 60),
            ("placement", 58),
            ("ir-off", 60),
            ("ir-stuck", 58),
            ("frames", 60),
        ],
        "severe",
    );
}

/// Three knocks of 6 cm and 20 degrees (`bump` severe) over every `tsea56/` maze, three
/// seeds, +-10 %: the row the issue judges, held to its figure (137 of 180 clean;
/// docs/reliability.md). Seen failing with the knocked robot at its exploring speed instead
/// of a third of it (128), and with the simulated gyro reading the wheels again (54).
#[test]
fn severe_knocks_over_every_tsea56_maze_and_three_seeds() {
    let rows = matrix_with(
        &tsea56(),
        "severe",
        &["--seeds", "3", "--mismatch", "0.10", "--only", "bump"],
        2,
    );
    for r in &rows {
        assert_eq!(r["runs"], 180);
        assert_eq!(r["false_proofs"], 0, "a false proof at severe level: {r}");
        assert_eq!(
            r["time_limit_runs"], 0,
            "a run ended by the time limit: {r}"
        );
    }
    check(&rows, &[("none", 180), ("bump", 137)], "severe");
}

/// `--run-speed` takes the matrix to a run speed (to measure what a faster default would
/// cost) and is held to the robot's range.
#[test]
fn the_matrix_at_a_run_speed() {
    let mazes = &tsea56()[6..7];
    let out = Command::new(env!("CARGO_BIN_EXE_labyrint"))
        .args([
            "faults", "--level", "course", "--only", "bump", "--seeds", "1",
        ])
        .args(["--run-speed", "450", "--mazes"])
        .args(mazes)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("speed 300 mm/s, run 450 mm/s"), "{text}");
    let out = Command::new(env!("CARGO_BIN_EXE_labyrint"))
        .args(["faults", "--run-speed", "541", "--mazes"])
        .args(mazes)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--run-speed 541: from the exploring speed (300 mm/s) to 540 mm/s"),
        "{err}"
    );
}
