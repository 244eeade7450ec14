use super::*;
use labyrint_core::control::sensor::{FRONT_TABLE, SIDE_TABLE};

fn default_with(from: &str, to: &str) -> String {
    assert!(DEFAULT_TOML.contains(from), "{from}");
    DEFAULT_TOML.replacen(from, to, 1)
}

fn refused(text: &str) -> Error {
    match Description::parse(text, "r.toml") {
        Ok(_) => panic!("accepted"),
        Err(e) => e,
    }
}

/// The line (1-based) of `text` holding `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn the_builtin_robot_is_the_core_default() {
    let d = Description::builtin();
    assert_eq!(d.name, "default");
    assert_eq!(d.params(), Params::default());
    assert_eq!(d.side_table(), SIDE_TABLE);
    assert_eq!(d.front_table(), FRONT_TABLE);
    assert_eq!(d.eq4_limit_mm_s(), 6000);
}

#[test]
fn every_robot_in_the_folder_is_valid_and_differs() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots");
    let mut names = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let d = Description::load(&p).unwrap_or_else(|e| panic!("{e}"));
            names.push(d.name);
        }
    }
    names.sort();
    assert!(names.len() >= 3, "{names:?}");
    names.dedup();
    assert!(names.len() >= 3, "two robots share a name");
}

#[test]
fn an_unknown_key_is_refused_at_its_place() {
    let text = default_with("track_mm = 170", "track_mm = 170\nwheel_mm = 60");
    let e = refused(&text);
    assert_eq!(e.at.map(|a| a.0), Some(line_of(&text, "wheel_mm")), "{e}");
    assert!(e.message.contains("wheel_mm"), "{e}");
    assert!(e.to_string().starts_with("r.toml:"), "{e}");
}

#[test]
fn a_wrong_type_is_refused_at_its_place() {
    let text = default_with("track_mm = 170", "track_mm = \"wide\"");
    let e = refused(&text);
    assert_eq!(e.at, Some((line_of(&text, "\"wide\""), 12)), "{e}");
}

#[test]
fn a_value_out_of_range_is_refused_at_its_place() {
    let text = default_with("um_per_tick = 524", "um_per_tick = 9");
    let e = refused(&text);
    assert_eq!(e.at, Some((line_of(&text, "um_per_tick = 9"), 15)), "{e}");
    assert!(
        e.message
            .contains("encoders.um_per_tick: 9 is out of range 50..=5000"),
        "{e}"
    );
    let e = refused(&default_with("kp = 320", "kp = 5000"));
    assert!(e.message.starts_with("control.kp"), "{e}");
    let e = refused(&default_with("speed_mm_s = 300", "speed_mm_s = 650"));
    assert!(e.message.contains("top speed"), "{e}");
    let e = refused(&default_with("pc_baud = 250000", "pc_baud = 921600"));
    assert!(e.message.contains("% off at 20 MHz"), "{e}");
}

#[test]
fn eq4_broken_is_refused_with_the_values() {
    // d = 40 mm: d / T_s = 2 m/s, below a 2.5 m/s top speed.
    let text = default_with("spacing_mm = 120", "spacing_mm = 40").replacen(
        "top_speed_mm_s = 600",
        "top_speed_mm_s = 2500",
        1,
    );
    let e = refused(&text);
    assert_eq!(
        e.at.map(|a| a.0),
        Some(line_of(&text, "top_speed_mm_s")),
        "{e}"
    );
    assert!(e.message.contains("eq. 4"), "{e}");
    assert!(
        e.message.contains("2500 mm/s") && e.message.contains("40 mm / 20 ms = 2000 mm/s"),
        "{e}"
    );
    // At 1.9 m/s it holds.
    let ok = default_with("spacing_mm = 120", "spacing_mm = 40").replacen(
        "top_speed_mm_s = 600",
        "top_speed_mm_s = 1900",
        1,
    );
    Description::parse(&ok, "r.toml").unwrap();
}

#[test]
fn a_table_that_rises_is_refused() {
    let text = default_with("[64, 300],\n    [96, 230],", "[64, 300],\n    [96, 310],");
    let e = refused(&text);
    assert!(e.message.contains("sensors.side.table"), "{e}");
    let e = refused(&default_with("    [1024, 17],\n", ""));
    assert!(e.message.contains("32 pairs"), "{e}");
}

#[test]
fn a_syntax_error_is_placed() {
    let e = refused("name = \"x\"\n[body\n");
    assert_eq!(e.at.map(|a| a.0), Some(2), "{e}");
}

#[test]
fn the_toml_it_writes_reads_back() {
    let d = Description::builtin();
    let back = Description::parse(&d.to_toml(), "w.toml").unwrap();
    assert_eq!(&back, d);
}

/// A small generator (the crate has no dependency on one).
struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.unit().max(1e-12), self.unit());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[test]
fn calibration_recovers_a_known_curve_within_3_percent() {
    // Another sensor than the default's: k = 92,000 mV mm, c = 7 mm.
    let truth = Curve {
        k_mv_mm: 92_000.0,
        c_mm: 7.0,
    };
    let mut rng = Lcg(7);
    let mut csv = String::from("distance_mm,adc\n");
    for i in 0..60 {
        let d = 40.0 + 260.0 * i as f64 / 59.0;
        let mv = truth.k_mv_mm / (d + truth.c_mm) * (1.0 + 0.012 * rng.gauss()) + 4.0 * rng.gauss();
        let adc = (mv * 1023.0 / 5000.0).round().clamp(0.0, 1023.0);
        csv.push_str(&format!("{d:.1},{adc}\n"));
    }
    let points = calibrate::parse_csv(&csv, "m.csv").unwrap();
    let fit = calibrate::fit(&points, 300, "m.csv").unwrap();
    let want = calibrate::curve_table(truth, 300);
    for d in 40..=300u32 {
        let adc = (truth.k_mv_mm / (d as f64 + truth.c_mm) * 1023.0 / 5000.0).round() as u16;
        let got = table::lookup(&fit.table, adc) as f64;
        let exact = table::lookup(&want, adc) as f64;
        assert!(
            (got - exact).abs() <= 0.03 * d as f64 + 1.0,
            "{d} mm: fitted {got}, true curve {exact} ({:?})",
            fit.curve
        );
    }
    assert_eq!(fit.points, 60);
    assert!(
        fit.rms_error_mm < 8.0 && fit.max_error_pct < 15.0,
        "{fit:?}"
    );
}

#[test]
fn bad_csvs_are_refused_with_their_line() {
    let e = calibrate::parse_csv("distance_mm,adc\n100,400\n150,x\n", "m.csv").unwrap_err();
    assert_eq!(e.at, Some((3, 5)), "{e}");
    let e = calibrate::parse_csv("100,400\n150\n", "m.csv").unwrap_err();
    assert_eq!(e.at.map(|a| a.0), Some(2), "{e}");
    let e = calibrate::parse_csv("100,4000\n", "m.csv").unwrap_err();
    assert!(e.message.contains("1023"), "{e}");
    let e = calibrate::parse_csv("0,400\n", "m.csv").unwrap_err();
    assert!(e.message.contains("out of range"), "{e}");
    let few = calibrate::parse_csv("100,400\n150,300\n", "m.csv").unwrap();
    let e = calibrate::fit(&few, 300, "m.csv").unwrap_err();
    assert!(e.message.contains("at least 5"), "{e}");
    // The near fold: the reading rises from 20 to 40 mm.
    let fold = "20,300\n40,500\n60,380\n100,220\n150,150\n200,110\n";
    let p = calibrate::parse_csv(fold, "m.csv").unwrap();
    let e = calibrate::fit(&p, 300, "m.csv").unwrap_err();
    assert_eq!(e.at, Some((2, 1)), "{e}");
    assert!(e.message.contains("not falling"), "{e}");
}

#[test]
fn two_moves_by_hand_give_the_encoder_scale_and_the_track() {
    // A robot of 300 um a tick and a 150 mm track: pushed 500 mm, left standing, turned once
    // to the left at 2 rad/s; samples at 5 Hz, as a compact recording keeps them.
    let (um, track) = (300.0, 150.0);
    let mut s = Vec::new();
    let (mut l, mut r, mut t) = (0.0f64, 0.0f64, 0u64);
    let mut push = |s: &mut Vec<calibrate::Sample>, dl: f64, dr: f64, rate: f64, n: u32| {
        for _ in 0..n {
            s.push(calibrate::Sample {
                t_ms: t,
                enc_left: (l.floor() as i64).rem_euclid(65536) as u16,
                enc_right: (r.floor() as i64).rem_euclid(65536) as u16,
                gyro_mrad_s: (rate * 1000.0) as i16,
            });
            l += dl;
            r += dr;
            t += 200;
        }
    };
    push(&mut s, 0.0, 0.0, 0.0, 10);
    // 500 mm in 25 samples.
    let per = 500_000.0 / um / 25.0;
    push(&mut s, per, per, 0.0, 25);
    push(&mut s, 0.0, 0.0, 0.0, 10);
    // One turn: each wheel rolls pi * track; at 2 rad/s it takes pi s, 15.7 samples.
    let roll = std::f64::consts::PI * track * 1000.0 / um;
    let n = (std::f64::consts::PI / 0.2).round() as u32;
    push(
        &mut s,
        -roll / n as f64,
        roll / n as f64,
        std::f64::consts::TAU / (n as f64 * 0.2),
        n,
    );
    push(&mut s, 0.0, 0.0, 0.0, 10);
    let m = calibrate::moves(&s, 500.0).unwrap();
    assert!((m.um_per_tick - um).abs() < um * 0.01, "{m:?}");
    assert!((m.track_mm - track).abs() < track * 0.02, "{m:?}");
    assert!((m.gyro_scale - 1.0).abs() < 0.05, "{m:?}");
    // No turn: refused, saying so.
    let e = calibrate::moves(&s[..45], 500.0).unwrap_err();
    assert!(e.contains("no turn"), "{e}");
    // A quarter of a turn is not a full one.
    let e = calibrate::moves(&s[..50], 500.0).unwrap_err();
    assert!(e.contains("full 360"), "{e}");
    let e = calibrate::moves(&s[..5], 500.0).unwrap_err();
    assert!(e.contains("no straight push"), "{e}");
}

#[test]
fn a_binary_file_is_not_a_description() {
    let p = std::env::temp_dir().join(format!("labyrint-robot-bin-{}.toml", std::process::id()));
    std::fs::write(&p, [0u8, 159, 146, 150]).unwrap();
    let e = Description::load(&p).unwrap_err();
    assert!(e.message.contains("not a text file"), "{e}");
    let _ = std::fs::remove_file(&p);
}

#[test]
fn the_grip_and_the_run_speed_are_held_to_their_ranges() {
    // Left out: the defaults (700, the exploring speed).
    let text = default_with("grip_permille = 700\n", "").replacen("run_speed_mm_s = 540\n", "", 1);
    let d = Description::parse(&text, "r.toml").unwrap();
    assert_eq!(d.body.grip_permille, DEFAULT_GRIP_PERMILLE);
    assert_eq!(d.run_speed_mm_s(), d.control.speed_mm_s);
    let e = refused(&default_with("grip_permille = 700", "grip_permille = 50"));
    assert!(
        e.message
            .contains("body.grip_permille: 50 is out of range 100..=2000"),
        "{e}"
    );
    let with_run =
        |v: u32| default_with("run_speed_mm_s = 540\n", &format!("run_speed_mm_s = {v}\n"));
    let d = Description::parse(&with_run(540), "r.toml").unwrap();
    assert_eq!(d.params().run_speed_mm_s, 540);
    for bad in [541, 299] {
        let e = refused(&with_run(bad));
        assert!(
            e.message.contains(&format!(
                "control.run_speed_mm_s: {bad} is out of range 300..=540"
            )),
            "{e}"
        );
    }
    // Written and read back with it.
    let back = Description::parse(&d.to_toml(), "w.toml").unwrap();
    assert_eq!(back, d);
}
