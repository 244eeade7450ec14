//! Robot descriptions on the command line: `robot check`, `--robot FILE` on a run, and
//! `calibrate ir` from a CSV of measurements into a description the tools take.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn labyrint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_labyrint"))
        .args(args)
        .output()
        .expect("run labyrint")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("labyrint-robot-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn robot_check_takes_the_robots_and_places_what_it_refuses() {
    for r in ["default", "narrow", "large"] {
        let f = robots().join(format!("{r}.toml"));
        let out = labyrint(&["robot", "check", f.to_str().unwrap()]);
        assert!(out.status.success(), "{r}: {}", text(&out.stderr));
        assert!(
            text(&out.stdout).contains(&format!("robot \"{r}\"")),
            "{}",
            text(&out.stdout)
        );
    }
    let dir = temp("check");
    // `robot show` prints a description the tools read back.
    let out = labyrint(&["robot", "show"]);
    assert!(out.status.success());
    let shown = dir.join("shown.toml");
    std::fs::write(&shown, &out.stdout).unwrap();
    let out = labyrint(&["robot", "check", shown.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("robot \"default\""));
    let default = std::fs::read_to_string(robots().join("default.toml")).unwrap();
    let bad = dir.join("bad.toml");
    // An unknown key, at its line.
    std::fs::write(
        &bad,
        default.replacen("track_mm = 170", "track_mm = 170\ntrak_mm = 1", 1),
    )
    .unwrap();
    let line = default
        .lines()
        .position(|l| l.starts_with("track_mm"))
        .unwrap()
        + 2;
    let out = labyrint(&["robot", "check", bad.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains(&format!("bad.toml:{line}:1:")) && err.contains("trak_mm"),
        "{err}"
    );
    // Eq. 4 broken, as JSON.
    std::fs::write(
        &bad,
        default
            .replacen("spacing_mm = 120", "spacing_mm = 40", 1)
            .replacen("top_speed_mm_s = 600", "top_speed_mm_s = 2400", 1),
    )
    .unwrap();
    let out = labyrint(&["robot", "check", "--json", bad.to_str().unwrap()]);
    assert!(!out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["valid"], false);
    assert!(v["error"].as_str().unwrap().contains("eq. 4"), "{v}");
    assert!(
        v["line"].as_u64().is_some() && v["column"].as_u64().is_some(),
        "{v}"
    );
}

#[test]
fn a_run_names_its_robot_and_follows_it() {
    let f = robots().join("narrow.toml");
    let out = labyrint(&["run", "--robot", f.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["robot"], "narrow");
    // The robot's own cruise speed (250 mm/s), not the built-in robot's.
    assert_eq!(v["speed_mm_s"], 250);
    assert_eq!(v["completed"], true);
    assert_eq!(v["contacts"], 0);
    // Faster than its motors: refused, naming both.
    let out = labyrint(&["run", "--robot", f.to_str().unwrap(), "--speed", "500"]);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("400 mm/s"),
        "{}",
        text(&out.stderr)
    );
    // A robot with faster motors may be set faster than the built-in robot's 600 mm/s.
    let large = robots().join("large.toml");
    let out = labyrint(&[
        "run",
        "--robot",
        large.to_str().unwrap(),
        "--speed",
        "700",
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["speed_mm_s"], 700);
    // The simulated body follows the file too: the default with a shorter body and a
    // narrower track (nothing the control module uses) drives another mission.
    let dir = temp("body");
    let default = std::fs::read_to_string(robots().join("default.toml")).unwrap();
    let body = dir.join("body.toml");
    std::fs::write(
        &body,
        default
            .replacen("length_mm = 250", "length_mm = 230", 1)
            .replacen("track_mm = 170", "track_mm = 150", 1),
    )
    .unwrap();
    let time = |args: &[&str]| {
        let out = labyrint(args);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["mission_time_s"].as_f64().unwrap()
    };
    assert_ne!(
        time(&["run", "--robot", body.to_str().unwrap(), "--json"]),
        time(&["run", "--json"]),
        "the body and track of the file were not simulated"
    );
    // The text report names it too.
    let out = labyrint(&["run", "--robot", f.to_str().unwrap()]);
    assert!(
        text(&out.stdout).contains("robot narrow,"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn calibrate_ir_fits_measurements_into_a_description() {
    let dir = temp("calibrate");
    // Readings of a unit with V = 95,000 / (d + 6) mV, rounded to the ADC's counts, with a
    // deterministic wobble of +-1 %.
    let mut csv = String::from("# measured with a rule\ndistance_mm,adc\n");
    for (i, d) in (40..=300).step_by(10).enumerate() {
        let wobble = [1.0, 1.01, 0.99, 1.005, 0.995][i % 5];
        let adc = (95_000.0 / (d as f64 + 6.0) * wobble * 1023.0 / 5000.0).round();
        csv.push_str(&format!("{d},{adc}\n"));
    }
    let csv_path = dir.join("side.csv");
    std::fs::write(&csv_path, &csv).unwrap();
    let out_toml = dir.join("mine.toml");
    let svg = dir.join("fit.svg");
    let out = labyrint(&[
        "calibrate",
        "ir",
        "--csv",
        csv_path.to_str().unwrap(),
        "--sensor",
        "side",
        "-o",
        out_toml.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["points"], 27);
    // The curve comes back (k = 95,257, c = 6.4 measured); the residuals are mostly the
    // 33-point table's straight lines between breakpoints 64 ADC counts apart near 300 mm
    // (4.97 mm RMS, 4.78 % at worst measured).
    let k = v["k_mv_mm"].as_f64().unwrap();
    assert!((k - 95_000.0).abs() < 95_000.0 * 0.01, "{v}");
    assert!((v["c_mm"].as_f64().unwrap() - 6.0).abs() < 1.0, "{v}");
    assert!(v["rms_error_mm"].as_f64().unwrap() < 6.0, "{v}");
    assert!(v["max_error_pct"].as_f64().unwrap() < 6.0, "{v}");
    let table = v["table"].as_array().unwrap();
    assert_eq!(table.len(), 33);
    assert_eq!(table[1], serde_json::json!([32, 300]));
    assert!(text(&std::fs::read(&svg).unwrap()).starts_with("<svg"));
    // The description written is one the tools take, with the table in it.
    let out = labyrint(&["robot", "check", out_toml.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let written = std::fs::read_to_string(&out_toml).unwrap();
    let row = table[20].as_array().unwrap();
    assert!(
        written.contains(&format!("[{}, {}]", row[0], row[1])),
        "{written}"
    );
    // A bad row is refused with its line.
    std::fs::write(&csv_path, "distance_mm,adc\n100,400\n120,four\n").unwrap();
    let out = labyrint(&[
        "calibrate",
        "ir",
        "--csv",
        csv_path.to_str().unwrap(),
        "--sensor",
        "side",
    ]);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("side.csv:3:5:"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn calibrate_moves_reads_a_station_recording() {
    let dir = temp("moves");
    // A recording as the station writes it: a robot of 410 um a tick and a 160 mm track
    // pushed 600 mm, left standing, turned once on the spot; the sensors at 5 Hz.
    let (um, track) = (410.0f64, 160.0f64);
    let mut lines = vec![r#"{"labyrint_recording":2,"source":"serial /dev/rfcomm0 at 250000 baud","started_unix_ms":0}"#.to_string()];
    let (mut l, mut r, mut t) = (1000.0f64, 64000.0f64, 0u64);
    let mut emit = |dl: f64, dr: f64, rate: i32, n: u32, lines: &mut Vec<String>| {
        for _ in 0..n {
            lines.push(format!(
                r#"{{"t_ms":{t},"from":"robot","msg":{{"Sensors":{{"side_mm":[100,100,100,100],"front_mm":800,"gyro_mrad_s":{rate},"enc_left":{},"enc_right":{},"on_goal":false}}}}}}"#,
                (l.floor() as i64).rem_euclid(65536),
                (r.floor() as i64).rem_euclid(65536)
            ));
            l += dl;
            r += dr;
            t += 200;
        }
    };
    emit(0.0, 0.0, 0, 10, &mut lines);
    let per = 600_000.0 / um / 30.0;
    emit(per, per, 0, 30, &mut lines);
    emit(0.0, 0.0, 0, 10, &mut lines);
    let roll = std::f64::consts::PI * track * 1000.0 / um / 20.0;
    emit(roll, -roll, -1571, 20, &mut lines);
    emit(0.0, 0.0, 0, 10, &mut lines);
    lines.push(r#"{"t_ms":20000,"from":"station","msg":"Heartbeat"}"#.into());
    let rec = dir.join("session.jsonl");
    std::fs::write(&rec, lines.join("\n") + "\n").unwrap();
    let out_toml = dir.join("mine.toml");
    let out = labyrint(&[
        "calibrate",
        "moves",
        "--recording",
        rec.to_str().unwrap(),
        "--push-mm",
        "600",
        "-o",
        out_toml.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["written_um_per_tick"], 410, "{v}");
    assert_eq!(v["written_track_mm"], 160, "{v}");
    let g = v["gyro_scale"].as_f64().unwrap();
    assert!((g - 1.0).abs() < 0.02, "{v}");
    let out = labyrint(&["robot", "check", out_toml.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // A push out of range is refused when the command line is read.
    let out = labyrint(&[
        "calibrate",
        "moves",
        "--recording",
        rec.to_str().unwrap(),
        "--push-mm",
        "20",
    ]);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("out of range"),
        "{}",
        text(&out.stderr)
    );
}
