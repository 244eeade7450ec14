//! The command line as a user meets it, end to end, one test per kind of complaint: closed
//! pipes, options out of range or out of place, folders and standard input, the text the
//! maze reader takes, what the reports say, and what the station leaves on disk.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_labyrint"))
}

fn labyrint(args: &[&str]) -> Output {
    bin().args(args).output().expect("run labyrint")
}

fn with_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run labyrint");
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn corpus() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mazes");
    assert!(dir.is_dir(), "maze corpus missing at {}", dir.display());
    dir
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("labyrint-usage-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A refused option: exit status 2 (clap's usage error), the message on stderr.
fn refused(args: &[&str], says: &str) {
    let out = labyrint(args);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(says), "{args:?}: {err:?} lacks {says:?}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
}

#[test]
fn a_closed_pipe_ends_a_command_quietly() {
    let tsea = corpus().join("tsea56");
    let files: Vec<PathBuf> = std::fs::read_dir(&tsea)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let mut check = vec!["maze".to_string(), "check".into(), "--json".into()];
    check.extend(files.iter().map(|f| f.display().to_string()));
    let bench = ["bench", "--mazes", tsea.to_str().unwrap(), "--csv"];
    let check: Vec<&str> = check.iter().map(String::as_str).collect();
    for args in [&check[..], &bench[..]] {
        // The reading end closed before the command writes: its first line meets a closed
        // pipe (`| head -0`, the hardest case of `| head -1`).
        let mut child = bin()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = text(&out.stderr);
        assert!(
            out.status.success(),
            "{:?}: {:?} {err}",
            args[0],
            out.status
        );
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe") && !err.contains("backtrace"),
            "{err}"
        );
    }
}

#[test]
fn numeric_options_are_checked_against_their_ranges() {
    refused(&["run", "--speed", "0"], "out of range: 50 to 3000");
    refused(&["run", "--speed", "20"], "out of range: 50 to 3000");
    // Above the robot's own motors: refused once its description is read, naming them.
    for cmd in ["run", "contest"] {
        let out = labyrint(&[cmd, "--speed", "601"]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{cmd}: {err}");
        assert!(err.contains("has motors of 600 mm/s"), "{cmd}: {err}");
    }
    refused(&["run", "--speed", "10000000"], "out of range");
    refused(&["run", "--mismatch", "5"], "out of range: 0 to 0.3");
    refused(&["run", "--mismatch=-1"], "out of range: 0 to 0.3");
    refused(&["run", "--noise=-1"], "out of range: 0 to 10");
    refused(&["run", "--kp=-5"], "out of range: 0 to 1200");
    refused(&["tune", "--seeds", "0"], "out of range: 1 to 1000");
    refused(&["faults", "--seeds", "0"], "out of range: 1 to 1000");
    let tiny = corpus().join("handmade/tiny.maze");
    let tiny = tiny.to_str().unwrap();
    refused(
        &["bench", "--physics", "--mazes", tiny, "--seeds", "0"],
        "out of range: 1 to 1000",
    );
    refused(&["tune", "--kp", "80 160"], "not a whole number");
    refused(
        &["station", "--time-scale", "0"],
        "out of range: 0.1 to 100",
    );
    // `--speed` means mm/s, and only that: the station's factor has its own name.
    refused(&["station", "--speed", "4"], "--speed");
    // The ranges and defaults are in --help (the gains and the speed the robot
    // description's).
    let help = text(&labyrint(&["run", "--help"]).stdout);
    for says in [
        "50 to the robot's wheels' speed at full duty (600 for the",
        "300 for the built-in robot",
        "540 for the built-in robot",
        "0 to 1200",
        "320 for the built-in robot",
        "0 to 0.3",
        "--robot <FILE.toml>",
    ] {
        assert!(help.contains(says), "run --help lacks {says:?}");
    }
    let help = text(&labyrint(&["tune", "--help"]).stdout);
    assert!(help.contains("[default: 80,160,320,480]"), "{help}");
}

#[test]
fn options_out_of_place_are_refused_and_repeats_merged() {
    let tsea = corpus().join("tsea56");
    let tsea = tsea.to_str().unwrap();
    for extra in [
        &["--seeds", "2"][..],
        &["--mismatch", "0.1"],
        &["--fault", "bump"],
        &["--placement", "centre"],
    ] {
        let mut args = vec!["bench", "--mazes", tsea];
        args.extend_from_slice(extra);
        let out = labyrint(&args);
        assert!(!out.status.success(), "{extra:?} taken without --physics");
        assert!(text(&out.stderr).contains("add --physics"), "{extra:?}");
    }
    // The station's options for one kind of robot are refused with another.
    refused(
        &["station", "--serial", "/dev/null", "--seed", "3"],
        "--seed",
    );
    refused(
        &["station", "--serial", "/dev/null", "--time-scale", "2"],
        "--time-scale",
    );
    refused(&["station", "--baud", "9600"], "--serial");
    refused(&["station", "--elf", "x.elf"], "--hil");
    let out = labyrint(&["bench", "--mazes", tsea, "--strategies", "best,best"]);
    assert!(out.status.success());
    let table = text(&out.stdout);
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("best")).collect();
    assert_eq!(rows.len(), 1, "{table}");
    let n = std::fs::read_dir(tsea).unwrap().count();
    assert!(rows[0].contains(&format!("{n}/{n}")), "{table}");
    // The physics bench prints CSV when asked.
    let tiny = corpus().join("handmade/tiny.maze");
    let out = labyrint(&[
        "bench",
        "--physics",
        "--mazes",
        tiny.to_str().unwrap(),
        "--csv",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let csv = text(&out.stdout);
    let lines: Vec<&str> = csv.lines().collect();
    assert!(
        lines[0].starts_with("maze,seed,strategy,stop,completed"),
        "{csv}"
    );
    assert_eq!(lines.len(), 2, "{csv}");
    assert!(lines[1].contains(",1,best,proven,true,true,"), "{csv}");
}

#[test]
fn folders_and_standard_input_are_taken_alike() {
    let all = corpus();
    // The whole corpus: subfolders searched, README.md skipped and counted.
    let out = labyrint(&["maze", "check", all.to_str().unwrap()]);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("skipped 1 file not ending in .maze or .txt"),
        "{err}"
    );
    let n = text(&out.stdout).lines().count();
    assert!(n > 300, "{n} mazes found");
    let out = labyrint(&[
        "bench",
        "--mazes",
        all.to_str().unwrap(),
        "--strategies",
        "best",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains(&format!("{n}/{n}")));
    // `-` is standard input.
    let maze = labyrint(&["maze", "gen", "--seed", "5"]).stdout;
    let out = with_stdin(&["maze", "check", "-"], &maze);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).starts_with("<stdin>: ok"));
    let out = with_stdin(&["explore", "--maze", "-", "--json"], &maze);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // `-o FILE.maze` is a file; the last seed still makes a maze.
    let dir = temp("gen");
    let file = dir.join("new.maze");
    let out = labyrint(&["maze", "gen", "--seed", "7", "-o", file.to_str().unwrap()]);
    assert!(
        out.status.success() && file.is_file(),
        "{}",
        text(&out.stderr)
    );
    assert!(labyrint(&["maze", "check", file.to_str().unwrap()])
        .status
        .success());
    let out = labyrint(&["maze", "gen", "--seed", &u64::MAX.to_string()]);
    assert!(out.status.success() && text(&out.stdout).contains("shortest start-goal path"));
    let out = labyrint(&[
        "maze",
        "gen",
        "--seed",
        &u64::MAX.to_string(),
        "--count",
        "2",
    ]);
    assert!(!out.status.success());
    let empty = temp("empty");
    let out = labyrint(&["maze", "check", empty.to_str().unwrap()]);
    assert!(!out.status.success() && text(&out.stderr).contains("no maze files found"));
}

#[test]
fn the_maze_reader_takes_what_editors_write() {
    let dir = temp("text");
    let ok = dir.join("edited.maze");
    std::fs::write(
        &ok,
        "\u{feff}\n; made by hand\n#####   \n#>.G#\t; the goal\r\n#####\n\n",
    )
    .unwrap();
    let out = labyrint(&["maze", "check", ok.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let tab = dir.join("tab.maze");
    std::fs::write(&tab, "#####\n#>\t.G#\n#####\n").unwrap();
    let err = text(&labyrint(&["maze", "check", tab.to_str().unwrap()]).stderr);
    assert!(
        err.contains("tab.maze:2:3: a tab inside a maze row"),
        "{err}"
    );
    let bin = dir.join("image.maze");
    std::fs::write(&bin, [0x89, b'P', b'N', b'G', 0, 0xff, 0xfe]).unwrap();
    let err = text(&labyrint(&["maze", "check", bin.to_str().unwrap()]).stderr);
    assert!(err.contains("image.maze:1:1: not a text file"), "{err}");
}

#[test]
fn reports_say_what_happened() {
    // A mission that fails (no damping: it stalls): no route line, the place in file terms.
    let out = labyrint(&["run", "--kd", "0"]);
    let report = text(&out.stdout);
    assert!(!out.status.success());
    assert!(!report.contains("delivered route 0 cells"), "{report}");
    assert!(report.contains("nothing delivered"), "{report}");
    assert!(
        report.contains("K_P 320, K_D 0, speed 300 mm/s"),
        "{report}"
    );
    assert!(!report.contains("map cell"), "{report}");
    assert!(report.contains("the maze file's "), "{report}");
    // JSON: phases in mission order, numbers rounded, the settings and both contact names.
    let out = labyrint(&["run", "--json", "--svg", "/nonexistent/dir/x.svg"]);
    assert!(
        !out.status.success(),
        "a picture that cannot be written is an error"
    );
    assert!(text(&out.stderr).contains("the picture was not written"));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("the result kept");
    let raw = text(&out.stdout);
    let order: Vec<usize> = ["explore", "return", "pickup", "deliver", "return_home"]
        .iter()
        .map(|p| raw.find(&format!("\"{p}\":")).unwrap())
        .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{raw}");
    for key in [
        "k_p",
        "k_d",
        "speed_mm_s",
        "noise",
        "mismatch",
        "contacts",
        "collisions",
    ] {
        assert!(json.get(key).is_some(), "{key} missing: {raw}");
    }
    assert_eq!(json["over_course_limit"], false);
    let t = json["mission_time_s"].as_f64().unwrap();
    assert_eq!((t * 1000.0).round() / 1000.0, t, "rounded to the ms");
    assert!(!raw.contains("00000"), "raw floats: {raw}");
    // A mission over the course's ten minutes says so.
    let big = corpus().join("micromouse");
    let big = std::fs::read_dir(&big)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let out = labyrint(&[
        "explore",
        "--maze",
        big.to_str().unwrap(),
        "--strategy",
        "full",
        "--json",
    ]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(json["mission_time_s"].as_f64().unwrap() > 600.0);
    assert_eq!(json["over_course_limit"], true);
    // A maze with no route is drawn, with the reason.
    let out = with_stdin(&["maze", "show", "-"], b"#####\n#>#G#\n#####\n");
    let shown = text(&out.stdout);
    assert!(shown.contains("#>#G#"), "{shown}");
    assert!(
        shown.contains("no route: the goal at 2:4 cannot be reached from the start at 2:2"),
        "{shown}"
    );
}

#[test]
fn a_maze_file_is_no_recording() {
    let maze = Path::new(env!("CARGO_MANIFEST_DIR")).join("mazes/default.maze");
    let out = labyrint(&["replay", maze.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("default.maze:1:1: not a station recording"));
}

#[test]
fn a_taken_port_leaves_nothing_behind() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let dir = temp("station");
    let out = bin()
        .args(["station", "--port", &port])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        !text(&out.stdout).contains("recording to"),
        "{}",
        text(&out.stdout)
    );
    assert!(text(&out.stderr).contains(&port), "{}", text(&out.stderr));
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn the_peer_is_printed_beside_ours() {
    let mm = corpus().join("micromouse");
    let peer = corpus().join("../peers/kerikun11-search.csv");
    assert!(peer.is_file(), "peer figures missing at {}", peer.display());
    let out = labyrint(&[
        "bench",
        "--mazes",
        mm.to_str().unwrap(),
        "--strategies",
        "best",
        "--peer",
        peer.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let runs: Vec<serde_json::Value> = text(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(runs.len(), 260);
    for r in &runs {
        let ours = r["search_return_moves"].as_f64().unwrap();
        let theirs = r["peer_steps"]
            .as_f64()
            .expect("every maze has a peer figure");
        let ratio = r["ratio"].as_f64().unwrap();
        assert!((ratio - ours / 2.0 / theirs).abs() < 0.001, "{r}");
        // Our exploring and return, as the peers' README counts it.
        let moves = r["moves"].as_f64().unwrap() - 2.0 * r["route_cells"].as_f64().unwrap();
        assert_eq!(ours, moves, "{r}");
    }
    let out = labyrint(&[
        "bench",
        "--mazes",
        mm.to_str().unwrap(),
        "--peer",
        peer.to_str().unwrap(),
    ]);
    let table = text(&out.stdout);
    assert!(
        table.contains("search+ret /2") && table.contains("321.6"),
        "{table}"
    );
    // A bad CSV is refused with its line.
    let dir = temp("peer");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "maze,total_steps\n13ye,many\n").unwrap();
    let out = labyrint(&[
        "bench",
        "--mazes",
        mm.to_str().unwrap(),
        "--peer",
        bad.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("bad.csv:2: total_steps \"many\" is not a whole number"));
    refused(
        &[
            "bench",
            "--physics",
            "--mazes",
            mm.to_str().unwrap(),
            "--peer",
            bad.to_str().unwrap(),
        ],
        "--physics",
    );
}

#[test]
fn the_run_speed_is_checked_and_shown() {
    // Above 9/10 of the motors, and below the exploring speed: refused, naming the range.
    for bad in ["541", "299"] {
        let out = labyrint(&["run", "--run-speed", bad]);
        assert!(!out.status.success(), "--run-speed {bad}");
        let err = text(&out.stderr);
        assert!(
            err.contains(&format!(
                "--run-speed {bad}: from the exploring speed (300 mm/s) to 540 mm/s"
            )),
            "{err}"
        );
    }
    // The default is the robot's (540 mm/s for the built-in one), at least --speed; both
    // in the report.
    let out = labyrint(&["run", "--speed", "350", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["speed_mm_s"], 350);
    assert_eq!(json["run_speed_mm_s"], 540);
    let out = labyrint(&["run", "--speed", "560", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["speed_mm_s"], 560);
    assert_eq!(json["run_speed_mm_s"], 560);
    let out = labyrint(&["run", "--run-speed", "450"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("speed 300 mm/s, run 450 mm/s"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn acceleration_braking_and_turn_duty_are_checked_and_shown() {
    for (flag, bad, says) in [
        ("--accel", "99", "99 is out of range: 100 to 5000"),
        ("--brake", "5001", "5001 is out of range: 100 to 5000"),
        ("--turn-duty", "29", "--turn-duty 29: from 30"),
        ("--turn-duty", "256", "256 is out of range"),
        (
            "--turns",
            "round",
            "invalid value 'round' for '--turns <TURNS>'",
        ),
    ] {
        for cmd in ["run", "contest", "faults"] {
            let out = labyrint(&[cmd, flag, bad]);
            assert!(!out.status.success(), "{cmd} {flag} {bad}");
            let err = text(&out.stderr);
            assert!(err.contains(says), "{cmd} {flag} {bad}: {err}");
        }
    }
    let out = labyrint(&[
        "run",
        "--accel",
        "1200",
        "--brake",
        "1500",
        "--turn-duty",
        "120",
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (
            &json["accel_mm_s2"],
            &json["brake_mm_s2"],
            &json["turn_duty"]
        ),
        (
            &serde_json::json!(1200),
            &serde_json::json!(1500),
            &serde_json::json!(120)
        )
    );
    // A faster profile is a faster mission than the defaults (the same maze and seed).
    let defaults = labyrint(&["run", "--json"]);
    let defaults: serde_json::Value = serde_json::from_slice(&defaults.stdout).unwrap();
    assert!(
        json["mission_time_s"].as_f64() < defaults["mission_time_s"].as_f64(),
        "{} against {}",
        json["mission_time_s"],
        defaults["mission_time_s"]
    );
    // Arcs on the known routes (the built-in robot's): shown, and a shorter delivery than
    // with turns on the spot, on the same route.
    let spot = labyrint(&["run", "--turns", "spot", "--json"]);
    assert!(spot.status.success(), "{}", text(&spot.stderr));
    let spot: serde_json::Value = serde_json::from_slice(&spot.stdout).unwrap();
    assert_eq!(defaults["turns"], "arc");
    assert_eq!(spot["turns"], "spot");
    assert_eq!(defaults["route_cells"], spot["route_cells"]);
    assert!(
        defaults["phases"]["deliver"].as_f64() < spot["phases"]["deliver"].as_f64(),
        "{} against {}",
        defaults["phases"],
        spot["phases"]
    );
}
