//! `labyrint maze ...` end to end: the whole corpus checks, against an independent BFS (the
//! core's flood fill on the torus map), and every kind of bad file is rejected with its place.

use labyrint_core::{Cell, FillMode, Flood, Knowledge, Map};
use labyrint_maze::{parse_file, Pos};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn labyrint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_labyrint"))
        .args(args)
        .output()
        .expect("run labyrint")
}

fn corpus() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mazes");
    assert!(dir.is_dir(), "maze corpus missing at {}", dir.display());
    dir
}

/// Shortest start-goal path by the core's flood fill: the maze copied onto the torus map.
fn flood_shortest(file: &Path) -> u32 {
    let m = parse_file(file).unwrap();
    let mut map = Map::new();
    let at = |p: Pos| Cell::new(p.row as u16 + 1, p.col as u16 + 1);
    for r in 0..m.rows() {
        for c in 0..m.cols() {
            let p = Pos::new(r, c);
            let k = if m.is_open(p) {
                Knowledge::Open
            } else {
                Knowledge::Blocked
            };
            map.set(at(p), k);
        }
    }
    Flood::new()
        .distance(&mut map, at(m.start()), at(m.goal()), FillMode::Known)
        .unwrap()
        .expect("goal reachable") as u32
}

#[test]
fn check_json_over_the_whole_corpus_matches_flood_fill() {
    let mut files: Vec<String> = Vec::new();
    for sub in std::fs::read_dir(corpus()).unwrap() {
        let sub = sub.unwrap().path();
        if sub.is_dir() {
            for f in std::fs::read_dir(&sub).unwrap() {
                files.push(f.unwrap().path().display().to_string());
            }
        }
    }
    files.sort();
    assert_eq!(files.len(), 395);
    let args: Vec<&str> = ["maze", "check", "--json"]
        .into_iter()
        .chain(files.iter().map(String::as_str))
        .collect();
    let out = labyrint(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), files.len());
    for (line, file) in lines.iter().zip(&files) {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(v["file"], file.as_str());
        for key in ["rows", "cols", "open_cells", "shortest_path"] {
            assert!(v[key].is_u64(), "{key} in {line}");
        }
        let expected = flood_shortest(Path::new(file));
        assert_eq!(v["shortest_path"].as_u64(), Some(expected as u64), "{file}");
    }
}

#[test]
fn bad_files_are_rejected_with_their_place() {
    let dir = std::env::temp_dir().join(format!("labyrint-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            "unknown.maze",
            "#####\n#>xG#\n#####\n",
            "2:3: unknown character 'x'",
        ),
        (
            "nostart.maze",
            "#####\n#..G#\n#####\n",
            "3:1: no start cell",
        ),
        (
            "twostarts.maze",
            "#####\n#>^G#\n#####\n",
            "2:3: a second start cell",
        ),
        ("nogoal.maze", "#####\n#>..#\n#####\n", "3:1: no goal cell"),
        (
            "twogoals.maze",
            "#####\n#>GG#\n#####\n",
            "2:4: a second goal cell",
        ),
        ("ragged.maze", "#####\n#>.G\n#####\n", "2:5: ragged line"),
        ("empty.maze", "", "1:1: empty maze"),
        (
            "toolarge.maze",
            &format!(">{}G\n", ".".repeat(31)),
            "1:1: open cells span 1 x 33",
        ),
        (
            "unreachable.maze",
            "#####\n#>#G#\n#####\n",
            "2:4: the goal cannot be reached",
        ),
        (
            "micromouse.maze",
            "o---o---o\n| S x G |\no---o---o\n",
            "2:5: micromouse format",
        ),
    ];
    for (name, text, want) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out = labyrint(&["maze", "check", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{name} accepted");
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        let expected = format!("{}:{want}", path.display());
        assert!(
            stderr.contains(&expected),
            "{name}: want {expected:?}, got {stderr}"
        );
    }
    // One bad file among good ones: the good ones still report, the exit status is 1.
    let good = corpus().join("handmade/tiny.maze");
    let bad = dir.join("unknown.maze");
    let out = labyrint(&[
        "maze",
        "check",
        "--json",
        good.to_str().unwrap(),
        bad.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 1);
    let missing = labyrint(&["maze", "check", "/nonexistent/none.maze"]);
    assert!(String::from_utf8_lossy(&missing.stderr)
        .contains("/nonexistent/none.maze:1:1: cannot read"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn show_render_and_gen_work() {
    let out = labyrint(&["maze", "show"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("built-in:default.maze") && text.contains('*') && text.contains('G'));
    let out = labyrint(&["maze", "show", "--flood"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("  0"));
    let dir = std::env::temp_dir().join(format!("labyrint-gen-{}", std::process::id()));
    let svg = dir.join("m.svg");
    std::fs::create_dir_all(&dir).unwrap();
    let out = labyrint(&["maze", "render", "-o", svg.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    let out = labyrint(&[
        "maze",
        "gen",
        "--seed",
        "7",
        "--count",
        "3",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    for s in 7..10 {
        let f = dir.join(format!("course-{s}.maze"));
        let check = labyrint(&["maze", "check", f.to_str().unwrap()]);
        assert!(
            check.status.success(),
            "{}",
            String::from_utf8_lossy(&check.stderr)
        );
    }
    let a = labyrint(&["maze", "gen", "--seed", "7"]).stdout;
    assert_eq!(
        a,
        std::fs::read(dir.join("course-7.maze")).unwrap(),
        "same seed, same maze"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn gen_micromouse_writes_mazes_the_micromouse_rules_take() {
    let out = labyrint(&["maze", "gen", "--micromouse", "4", "--seed", "3"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("labyrint maze gen --micromouse 4 --seed 3"));
    let m = labyrint_maze::parse("gen", &text).unwrap();
    assert_eq!((m.rows(), m.cols(), m.start()), (7, 7, Pos::new(6, 0)));
    let b = labyrint_sim::goal::Briefing::new(&m, None, labyrint_sim::goal::Rules::Micromouse);
    assert!(b.is_ok_and(|b| b.side() == Some(4)));
    for bad in [["--micromouse", "17"], ["--micromouse", "1"]] {
        let out = labyrint(&["maze", "gen", "--seed", "1", bad[0], bad[1]]);
        assert!(!out.status.success());
    }
    let out = labyrint(&[
        "maze",
        "gen",
        "--seed",
        "1",
        "--micromouse",
        "4",
        "--course",
    ]);
    assert!(!out.status.success());
}
