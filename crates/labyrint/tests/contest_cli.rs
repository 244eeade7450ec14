//! Competition day end to end: `labyrint contest` on the built-in maze and on generated
//! contest courses, the 10-minute rule enforced, numbered starts and the rules checked.

use std::path::PathBuf;
use std::process::{Command, Output};

fn labyrint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_labyrint"))
        .args(args)
        .output()
        .expect("run labyrint")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("labyrint-contest-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn contest(args: &[&str]) -> (Output, serde_json::Value) {
    let mut all = vec!["contest", "--json"];
    all.extend_from_slice(args);
    let out = labyrint(&all);
    let json = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    (out, json)
}

/// Every run done, within 10 minutes, on a true shortest path, without contact; the total
/// the sum of the runs.
fn assert_clean(json: &serde_json::Value, what: &str) {
    let runs = json["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3, "{what}: three runs");
    let mut sum = 0.0;
    for r in runs {
        assert_eq!(r["completed"], true, "{what}: {r}");
        assert_eq!(r["within_limit"], true, "{what}: {r}");
        assert_eq!(r["on_shortest"], true, "{what}: {r}");
        assert_eq!(r["contacts"], 0, "{what}: {r}");
        assert!(r["mission_time_s"].as_f64().unwrap() <= 600.0);
        sum += r["mission_time_s"].as_f64().unwrap();
    }
    let total = json["total_time_s"].as_f64().unwrap();
    assert!(
        (total - sum).abs() < 0.002,
        "{what}: total {total}, runs {sum}"
    );
    assert_eq!(json["valid"], true, "{what}");
}

#[test]
fn the_contest_on_the_built_in_maze_is_valid() {
    let (out, json) = contest(&[]);
    assert!(out.status.success());
    assert_clean(&json, "built-in");
    let starts: Vec<u64> = json["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["start"].as_u64().unwrap())
        .collect();
    assert_eq!(starts, vec![1, 2, 3]);
    // The table says the same.
    let out = labyrint(&["contest"]);
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("valid (every run done within 10 minutes)"),
        "{table}"
    );
}

#[test]
fn the_contest_with_another_robot_is_that_robot_s() {
    let robot = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/narrow.toml");
    let (out, json) = contest(&["--robot", robot.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_clean(&json, "narrow");
    assert_eq!(json["robot"], "narrow");
    // Its own cruise speed, and its own (slower) times than the built-in robot's.
    assert_eq!(json["speed_mm_s"], 250);
    let (_, builtin) = contest(&[]);
    assert_eq!(builtin["robot"], "default");
    assert!(
        json["total_time_s"].as_f64().unwrap() > builtin["total_time_s"].as_f64().unwrap(),
        "{json}"
    );
    // Its own body, not only its speed: the built-in robot at 250 mm/s drives otherwise.
    let (_, same_speed) = contest(&["--speed", "250"]);
    assert_ne!(
        json["total_time_s"], same_speed["total_time_s"],
        "the narrow robot's contest is the built-in robot's at its speed"
    );
    // A description that is refused stops the contest with its place.
    let bad = temp("robot").join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\n").unwrap();
    let out = labyrint(&["contest", "--robot", bad.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("bad.toml:"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn generated_contest_courses_follow_the_rules_and_run_valid() {
    let dir = temp("courses");
    let out = labyrint(&[
        "maze",
        "gen",
        "--course",
        "--seed",
        "40",
        "--count",
        "8",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let out = labyrint(&["maze", "check", "--rules", "tsea56", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let listed = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        listed.matches("follows the tsea56 rules").count(),
        8,
        "{listed}"
    );
    for e in std::fs::read_dir(&dir).unwrap() {
        let f = e.unwrap().path();
        let (out, json) = contest(&["--maze", f.to_str().unwrap(), "--seed", "3"]);
        assert!(out.status.success(), "{}", f.display());
        assert_clean(&json, &f.display().to_string());
    }
    // The corpus' course-like mazes have one start: refused with a clear error, and the
    // rules say what they break.
    let one = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/mazes/tsea56/tsea56-000.maze");
    let out = labyrint(&["contest", "--maze", one.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no numbered start squares"));
    let out = labyrint(&["maze", "check", "--rules", "tsea56", one.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("rule starts: 0 numbered start squares"));
}

#[test]
fn a_run_past_ten_minutes_is_not_done() {
    // At 50 mm/s a mission on the built-in maze takes some 29 minutes.
    let (out, json) = contest(&["--speed", "50"]);
    assert!(!out.status.success(), "an invalid contest exits non-zero");
    assert_eq!(json["valid"], false);
    for r in json["runs"].as_array().unwrap() {
        assert_eq!(r["within_limit"], false, "{r}");
        assert!(r["mission_time_s"].as_f64().unwrap() <= 600.5, "{r}");
        assert!(r["violations"][0]
            .as_str()
            .unwrap()
            .contains("over the 10-minute limit"));
    }
}

#[test]
fn numbered_start_errors_name_their_place() {
    let dir = temp("starts");
    for (text, says) in [
        (
            "##2##\n#...#\n#.G.#\n##2##\n",
            "bad.maze:4:3: a second start 2 (the first is at 1:3)",
        ),
        (
            "#12##\n#...#\n#.G.#\n",
            "bad.maze:1:2: start 1 has 2 open neighbours",
        ),
        ("##4##\n#...#\n#.G.#\n", "bad.maze:1:3: start number '4'"),
        (
            "#1#3#\n#.#.#\n#G###\n",
            "bad.maze:1:4: the goal cannot be reached from start 3",
        ),
    ] {
        let f = dir.join("bad.maze");
        std::fs::write(&f, text).unwrap();
        let out = labyrint(&["maze", "check", f.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains(says),
            "{err:?} lacks {says:?}"
        );
    }
    // maze check --json lists the starts.
    let out = labyrint(&["maze", "check", "--json", "-"]);
    assert!(!out.status.success(), "empty standard input is no maze");
    let built_in = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("mazes/default.maze");
    let out = labyrint(&["maze", "check", "--json", built_in.to_str().unwrap()]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let starts = json["starts"].as_array().unwrap();
    assert_eq!(starts.len(), 3);
    assert_eq!(starts[0]["number"], 1);
    assert_eq!(starts[0]["heading"], "south");
    assert_eq!(starts[0]["shortest_path"], 24);
}
