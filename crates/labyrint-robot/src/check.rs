//! Reading and checking a description: TOML syntax, keys and types by serde (unknown keys
//! refused), then every value against its range and the values against each other (the
//! seed's eq. 4 among them), each error placed at the value's line and column.

use crate::table;
use crate::Description;
use labyrint_core::control::robot::Params;
use labyrint_core::control::sensor::{Geometry, FRONT_MAX_MM, SIDE_MAX_MM, T_S_MS};
use std::fmt;
use std::ops::RangeInclusive;
use toml::de::{DeTable, DeValue};

/// A description refused: where, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// The file (as given).
    pub file: String,
    /// Line and column, 1-based (`None`: the file as a whole).
    pub at: Option<(usize, usize)>,
    /// What is wrong.
    pub message: String,
}

impl Error {
    pub(crate) fn io(file: &str, e: &std::io::Error) -> Error {
        Error {
            file: file.into(),
            at: None,
            message: format!("cannot read: {e}"),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.at {
            Some((l, c)) => write!(f, "{}:{l}:{c}: {}", self.file, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for Error {}

/// Line and column (1-based, columns in characters) of byte `at` of `text`.
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let at = at.min(text.len());
    let before = text.get(..at).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The byte where the value at `path` (keys from the top) begins, if the file has it.
fn value_at(doc: &DeTable<'_>, path: &[&str]) -> Option<usize> {
    let (first, rest) = path.split_first()?;
    let (_, v) = doc.iter().find(|(k, _)| k.get_ref().as_ref() == *first)?;
    if rest.is_empty() {
        return Some(v.span().start);
    }
    match v.get_ref() {
        DeValue::Table(t) => value_at(t, rest),
        _ => None,
    }
}

pub(crate) fn parse(text: &str, file: &str) -> Result<Description, Error> {
    let err = |at: Option<usize>, message: String| Error {
        file: file.into(),
        at: Some(line_col(text, at.unwrap_or(0))),
        message,
    };
    let d: Description = toml::from_str(text).map_err(|e| {
        let msg = e.message().trim().to_string();
        err(e.span().map(|s| s.start), msg)
    })?;
    let Some((path, message)) = problems(&d).into_iter().next() else {
        return Ok(d);
    };
    // Only a refused value needs the document's spans: read again for its place (the text
    // parsed once already, so this parse does not fail).
    let keys: Vec<&str> = path.split('.').collect();
    let at = DeTable::parse(text)
        .ok()
        .and_then(|doc| value_at(doc.get_ref(), &keys));
    Err(err(at, format!("{path}: {message}")))
}

/// `v` against `lo..=hi`: the problem, if out of it.
fn within(
    key: &str,
    v: impl Into<i64>,
    (lo, hi): (i64, i64),
    why: &str,
) -> Option<(String, String)> {
    let v = v.into();
    (!(lo..=hi).contains(&v)).then(|| {
        (
            key.to_string(),
            format!("{v} is out of range {lo}..={hi}{why}"),
        )
    })
}

/// A range's ends as `i64`.
fn ends<T: Copy + Into<i64>>(r: RangeInclusive<T>) -> (i64, i64) {
    ((*r.start()).into(), (*r.end()).into())
}

/// Every problem of `d`: the key, and what is wrong with its value.
pub(crate) fn problems(d: &Description) -> Vec<(String, String)> {
    let (b, m, s, c) = (&d.body, &d.motors, &d.sensors.side, &d.control);
    let (d_lo, d_hi) = ends(Geometry::D_MM);
    let (o_lo, o_hi) = ends(Geometry::SIDE_OFFSET_MM);
    let (v_lo, v_hi) = ends(Params::SPEED_MM_S);
    let mut out: Vec<(String, String)> = [
        within("body.length_mm", b.length_mm, (100, 380), ""),
        within("body.width_mm", b.width_mm, (80, 360), ""),
        within(
            "body.track_mm",
            b.track_mm,
            (40, b.width_mm.into()),
            " (the wheels within the body's width)",
        ),
        within("body.grip_permille", b.grip_permille, (100, 2000), ""),
        within(
            "encoders.um_per_tick",
            d.encoders.um_per_tick,
            ends(Geometry::UM_PER_TICK),
            "",
        ),
        within("motors.top_speed_mm_s", m.top_speed_mm_s, (100, 3000), ""),
        within("motors.time_constant_ms", m.time_constant_ms, (5, 500), ""),
        within("motors.dead_duty", m.dead_duty, (0, 200), ""),
        within(
            "sensors.side.spacing_mm",
            s.spacing_mm,
            (d_lo, d_hi.min(b.length_mm.into())),
            " (and within the body's length)",
        ),
        within(
            "sensors.side.offset_mm",
            s.offset_mm,
            (o_lo, o_hi.min((b.width_mm / 2).into())),
            " (and within half the body's width)",
        ),
        within("control.kp", c.kp, ends(Params::K_P), ""),
        within("control.kd", c.kd, ends(Params::K_D), ""),
        within(
            "control.speed_mm_s",
            c.speed_mm_s,
            (v_lo, v_hi.min(m.top_speed_mm_s.into())),
            " (and at most the motors' top speed)",
        ),
        within(
            "control.run_speed_mm_s",
            d.run_speed_mm_s(),
            (c.speed_mm_s.into(), (m.top_speed_mm_s * 9 / 10).into()),
            " (from the exploring speed to 9/10 of the motors' top speed: the rest for the PD law)",
        ),
        within(
            "control.accel_mm_s2",
            c.accel_mm_s2,
            ends(Params::ACCEL_MM_S2),
            "",
        ),
        within(
            "control.brake_mm_s2",
            c.brake_mm_s2,
            ends(Params::ACCEL_MM_S2),
            "",
        ),
        within("control.junction_mm_s", c.junction_mm_s, (500, 20_000), ""),
        within(
            "control.turn_duty",
            c.turn_duty,
            ends(
                Params {
                    dead_duty: m.dead_duty.min(255) as u8,
                    ..Params::default()
                }
                .turn_duty_range(),
            ),
            " (above the motors' dead band)",
        ),
        within("control.heading_gain", c.heading_gain, (0, 5000), ""),
    ]
    .into_iter()
    .flatten()
    .collect();
    for (key, baud) in [
        ("link.pc_baud", d.link.pc_baud),
        ("link.sensor_baud", d.link.sensor_baud),
    ] {
        if let Some(p) = within(key, baud, (2400, 2_500_000), "") {
            out.push(p);
        } else if let Some(e) = baud_error_permille(baud).filter(|&e| e > 20) {
            out.push((
                key.into(),
                format!(
                    "{baud} baud is {}.{} % off at 20 MHz (UBRR {}): at most 2 %",
                    e / 10,
                    e % 10,
                    ubrr(baud)
                ),
            ));
        }
    }
    // The body turns on the spot in a cell: its half diagonal within half a cell, less a
    // margin of 20 mm for the placement and the walls' thickness.
    let diag = ((b.length_mm as f64).powi(2) + (b.width_mm as f64).powi(2)).sqrt();
    if diag / 2.0 > 180.0 {
        out.push((
            "body.length_mm".into(),
            format!(
                "a {} x {} mm body needs {:.0} mm to turn on the spot: more than a 400 mm cell allows (half diagonal at most 180 mm)",
                b.length_mm,
                b.width_mm,
                diag
            ),
        ));
    }
    // The seed's eq. 4: v < d / T_s, at the top speed.
    let limit = d.eq4_limit_mm_s();
    if m.top_speed_mm_s >= limit {
        out.push((
            "motors.top_speed_mm_s".into(),
            format!(
                "eq. 4 (v < d / T_s) broken: top speed {} mm/s is not below d / T_s = {} mm / {} ms = {} mm/s (sensors.side.spacing_mm)",
                m.top_speed_mm_s, s.spacing_mm, T_S_MS, limit
            ),
        ));
    }
    for (key, ir, max) in [
        ("sensors.side", &s.table, SIDE_MAX_MM),
        ("sensors.front", &d.sensors.front.table, FRONT_MAX_MM),
    ] {
        if let Err(why) = table::check(ir, max) {
            out.push((format!("{key}.table"), why));
        }
    }
    for (key, curve) in [
        ("sensors.side.curve", s.curve),
        ("sensors.front.curve", d.sensors.front.curve),
    ] {
        if let Some(c) = curve {
            if !(c.k_mv_mm.is_finite() && (1_000.0..=10_000_000.0).contains(&c.k_mv_mm)) {
                out.push((
                    key.into(),
                    format!("k_mv_mm {} is out of range 1000..=10000000", c.k_mv_mm),
                ));
            }
            if !(c.c_mm.is_finite() && (-30.0..=300.0).contains(&c.c_mm)) {
                out.push((
                    key.into(),
                    format!("c_mm {} is out of range -30..=300", c.c_mm),
                ));
            }
        }
    }
    out
}

/// The USART's baud-rate register for `baud` at 20 MHz with U2X.
pub fn ubrr(baud: u32) -> u32 {
    let b = baud.max(1) as u64;
    ((20_000_000 + 4 * b) / (8 * b)).saturating_sub(1).min(4095) as u32
}

/// How far off `baud` the USART runs at 20 MHz with U2X, per mille (`None` for 0 baud).
pub fn baud_error_permille(baud: u32) -> Option<u32> {
    if baud == 0 {
        return None;
    }
    let actual = 20_000_000.0 / (8.0 * (ubrr(baud) as f64 + 1.0));
    Some(((actual - baud as f64).abs() / baud as f64 * 1000.0).round() as u32)
}
