//! `labyrint explore` and `labyrint bench` end to end.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn labyrint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_labyrint"))
        .args(args)
        .output()
        .expect("run labyrint")
}

fn corpus(sub: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/mazes")
        .join(sub);
    assert!(dir.exists(), "maze corpus missing at {}", dir.display());
    dir
}

const KEYS: [&str; 15] = [
    "maze",
    "strategy",
    "stop",
    "completed",
    "failure",
    "mission_time_s",
    "explore_time_s",
    "cells_visited",
    "moves",
    "turns",
    "open_cells",
    "route_cells",
    "true_shortest_cells",
    "on_shortest",
    "lower_bound_time_s",
];

#[test]
fn explore_json_has_every_field() {
    let maze = corpus("handmade/two-routes.maze");
    let out = labyrint(&[
        "explore",
        "--maze",
        maze.to_str().unwrap(),
        "--strategy",
        "best",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in KEYS {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["maze"], maze.to_str().unwrap());
    assert_eq!(v["completed"], true);
    assert_eq!(v["failure"], serde_json::Value::Null);
    assert_eq!(v["on_shortest"], true);
    assert_eq!(v["route_cells"], 8);
    assert_eq!(v["true_shortest_cells"], 8);
    assert!(v["mission_time_s"].as_f64().unwrap() > v["lower_bound_time_s"].as_f64().unwrap());
    assert!(v["mission_time_s"].as_f64().unwrap() > v["route_bound_time_s"].as_f64().unwrap());
}

#[test]
fn explore_reports_a_wall_follower_failure_and_draws_svg() {
    let maze = corpus("handmade/island-goal.maze");
    let svg = std::env::temp_dir().join(format!("labyrint-explore-{}.svg", std::process::id()));
    let out = labyrint(&[
        "explore",
        "--maze",
        maze.to_str().unwrap(),
        "--strategy",
        "wall-left",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("FAILED: wall follower went round in a loop"),
        "{text}"
    );
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<polyline"));
    std::fs::remove_file(&svg).ok();
    let bad = labyrint(&["explore", "--strategy", "spiral"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown strategy \"spiral\""));
}

#[test]
fn bench_prints_a_table_and_one_json_object_per_run() {
    let dir = corpus("handmade");
    let out = labyrint(&[
        "bench",
        "--mazes",
        dir.to_str().unwrap(),
        "--stop",
        "proven,explored",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    for s in ["wall-left", "wall-right", "nearest", "full", "best"] {
        assert_eq!(
            table.lines().filter(|l| l.starts_with(s)).count(),
            2,
            "{table}"
        );
    }
    assert!(table.contains("50 runs in"));
    let out = labyrint(&[
        "bench",
        "--mazes",
        dir.to_str().unwrap(),
        "--strategies",
        "nearest,best",
        "--json",
    ]);
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 10);
    assert!(lines
        .iter()
        .all(|v| v["on_shortest"] == true && v["stop"] == "proven"));
    let out = labyrint(&[
        "bench",
        "--mazes",
        dir.to_str().unwrap(),
        "--strategies",
        "best",
        "--csv",
    ]);
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 6);
    let missing = labyrint(&["bench", "--mazes", "/nonexistent/dir.maze"]);
    assert!(
        String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/dir.maze:1:1: cannot read")
    );
}

#[test]
fn micromouse_rules_tell_the_goal_and_are_refused_where_they_do_not_fit() {
    let micro = corpus("micromouse/13ye.maze");
    let micro = micro.to_str().unwrap();
    let json = |out: &Output| -> serde_json::Value {
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let told = json(&labyrint(&[
        "explore",
        "--maze",
        micro,
        "--rules",
        "micromouse",
        "--json",
    ]));
    let seen = json(&labyrint(&["explore", "--maze", micro, "--json"]));
    assert_eq!(
        (told["goal"].as_str(), told["rules"].as_str()),
        (Some("known"), Some("micromouse"))
    );
    assert_eq!(
        (seen["goal"].as_str(), seen["rules"].as_str()),
        (Some("seen"), Some("seed"))
    );
    assert_eq!(told["on_shortest"], true);
    assert!(
        told["search_return_moves"].as_u64() < seen["search_return_moves"].as_u64(),
        "told {told} seen {seen}"
    );
    // The rules need a square micromouse layout; the error names the file.
    let course = corpus("handmade/two-routes.maze");
    let out = labyrint(&[
        "explore",
        "--maze",
        course.to_str().unwrap(),
        "--rules",
        "micromouse",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("two-routes.maze") && err.contains("square"),
        "{err}"
    );
    let out = labyrint(&[
        "explore",
        "--maze",
        micro,
        "--rules",
        "micromouse",
        "--goal",
        "seen",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--goal seen"));
    let out = labyrint(&["explore", "--maze", micro, "--goal", "where"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown goal mode"));
    // The peer beside ours, told: its figure joined by the file's name (13ye: 290 steps in
    // the CSV), and the ratio of our moves, halved, to it.
    let peer = corpus("../peers/kerikun11-search.csv");
    let out = labyrint(&[
        "bench",
        "--mazes",
        micro,
        "--strategies",
        "best",
        "--rules",
        "micromouse",
        "--peer",
        peer.to_str().unwrap(),
        "--json",
    ]);
    let row = json(&out);
    assert_eq!(row["rules"], "micromouse");
    assert_eq!(row["peer_steps"], 290);
    let ours = row["search_return_moves"].as_f64().unwrap() / 2.0;
    let ratio = row["ratio"].as_f64().unwrap();
    assert!((ratio - ours / 290.0).abs() < 0.001, "{row}");
}
