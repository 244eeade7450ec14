//! An IR sensor's table from measurements: pairs of a distance (mm, measured with a rule)
//! and the raw 10-bit ADC reading at it, fitted with the Sharp units' curve `V = k / (d +
//! c)`, the way their data sheets draw it.
//!
//! The fit is linear in the distance: `d = k / V - c` is a straight line in `1 / V`, so
//! least squares over the measured distances gives `k` and `c` at once and weighs every
//! point's error in millimetres, which is what the control module feels. The table is the
//! curve at the sensor module's 33 breakpoints; the residuals are the table's lookup of
//! each measured reading against its distance.

use crate::table::{self, BREAKPOINTS};
use crate::{Curve, Error};

/// One measurement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// The distance, mm.
    pub mm: f64,
    /// The raw ADC reading, 0 to 1023.
    pub adc: u16,
    /// The line of the CSV it came from.
    pub line: usize,
}

/// Fewest points a fit takes.
pub const MIN_POINTS: usize = 5;

/// A reading may rise with the distance by this share of itself (noise) before the data
/// count as not falling, %.
pub const RISE_TOLERANCE_PCT: f64 = 5.0;

/// Reads `distance_mm,adc` rows (a header line, blank lines and `#` comments allowed).
///
/// # Errors
///
/// A row that is not two numbers, a distance not above 0 or beyond 2000 mm, a reading
/// beyond 1023: with its line.
pub fn parse_csv(text: &str, file: &str) -> Result<Vec<Point>, Error> {
    let mut points = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let row = raw.split('#').next().unwrap_or("").trim();
        if row.is_empty() {
            continue;
        }
        let err = |col: usize, message: String| Error {
            file: file.into(),
            at: Some((line, col)),
            message,
        };
        let fields: Vec<&str> = row.split([',', ';', '\t']).map(str::trim).collect();
        if points.is_empty()
            && fields.iter().any(|f| f.parse::<f64>().is_err())
            && i == first_row(text)
        {
            continue; // the header
        }
        if fields.len() != 2 {
            return Err(err(
                1,
                format!("{} fields: a row is `distance_mm,adc`", fields.len()),
            ));
        }
        let mm: f64 = fields[0]
            .parse()
            .map_err(|_| err(1, format!("distance {:?} is not a number", fields[0])))?;
        if !(mm.is_finite() && mm > 0.0 && mm <= 2000.0) {
            return Err(err(
                1,
                format!("distance {mm} mm is out of range (0, 2000]"),
            ));
        }
        let col = raw.find(fields[1]).map_or(1, |c| c + 1);
        let adc: u16 = fields[1].parse().map_err(|_| {
            err(
                col,
                format!("reading {:?} is not a whole number", fields[1]),
            )
        })?;
        if adc > 1023 {
            return Err(err(
                col,
                format!("reading {adc} is beyond the 10-bit ADC's 1023"),
            ));
        }
        points.push(Point { mm, adc, line });
    }
    Ok(points)
}

/// The index of the first line with something on it.
fn first_row(text: &str) -> usize {
    text.lines()
        .position(|l| !l.split('#').next().unwrap_or("").trim().is_empty())
        .unwrap_or(0)
}

/// A fitted sensor.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The curve.
    pub curve: Curve,
    /// Its table, at the breakpoints.
    pub table: [u16; 33],
    /// Points fitted.
    pub points: usize,
    /// RMS of the table's distance against the measured one, mm.
    pub rms_error_mm: f64,
    /// Largest error, % of the measured distance.
    pub max_error_pct: f64,
}

/// Millivolts of ADC reading `adc`.
fn mv(adc: f64) -> f64 {
    adc * 5000.0 / 1023.0
}

/// The table of `curve` up to `max_mm`: the distance at each breakpoint.
pub fn curve_table(curve: Curve, max_mm: u16) -> [u16; 33] {
    let mut t = [0u16; 33];
    for (v, &adc) in t.iter_mut().zip(&BREAKPOINTS) {
        let d = if adc == 0 {
            max_mm as f64
        } else {
            curve.k_mv_mm / mv(adc as f64) - curve.c_mm
        };
        *v = d.round().clamp(0.0, max_mm as f64) as u16;
    }
    // Never rising with the reading, whatever the rounding did.
    for i in 1..33 {
        t[i] = t[i].min(t[i - 1]);
    }
    t
}

/// Fits `points` for a sensor that reads up to `max_mm`; `file` names the CSV in errors.
///
/// # Errors
///
/// Fewer than [`MIN_POINTS`] points (or fewer than two distances), a reading of 0, or
/// readings that rise with the distance (the near fold of a Sharp curve, or rows mixed up):
/// with the line that breaks it.
pub fn fit(points: &[Point], max_mm: u16, file: &str) -> Result<Fit, Error> {
    let at = |line: usize, message: String| Error {
        file: file.into(),
        at: (line > 0).then_some((line, 1)),
        message,
    };
    if points.len() < MIN_POINTS {
        return Err(at(
            0,
            format!("{} points: a fit takes at least {MIN_POINTS}", points.len()),
        ));
    }
    if let Some(p) = points.iter().find(|p| p.adc == 0) {
        return Err(at(p.line, "a reading of 0: no echo, nothing to fit".into()));
    }
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.mm.total_cmp(&b.mm));
    for w in sorted.windows(2) {
        let (near, far) = (w[0], w[1]);
        if far.mm > near.mm && far.adc as f64 > near.adc as f64 * (1.0 + RISE_TOLERANCE_PCT / 100.0)
        {
            return Err(at(
                far.line,
                format!(
                    "not falling: {} at {} mm after {} at {} mm (line {}); a Sharp unit reads less the farther the wall, except nearer than its range, where it folds back",
                    far.adc, far.mm, near.adc, near.mm, near.line
                ),
            ));
        }
    }
    if sorted.first().map(|p| p.mm) == sorted.last().map(|p| p.mm) {
        return Err(at(0, "every point at one distance: nothing to fit".into()));
    }
    // Least squares of d = k x - c, x = 1 / V.
    let n = points.len() as f64;
    let xs: Vec<f64> = points.iter().map(|p| 1.0 / mv(p.adc as f64)).collect();
    let (sx, sy) = (
        xs.iter().sum::<f64>(),
        points.iter().map(|p| p.mm).sum::<f64>(),
    );
    let sxx: f64 = xs.iter().map(|x| x * x).sum();
    let sxy: f64 = xs.iter().zip(points).map(|(x, p)| x * p.mm).sum();
    let den = n * sxx - sx * sx;
    if den.abs() < f64::EPSILON * sxx.max(1.0) {
        return Err(at(0, "the readings do not vary: nothing to fit".into()));
    }
    let k = (n * sxy - sx * sy) / den;
    let c = -(sy - k * sx) / n;
    let curve = Curve {
        k_mv_mm: (k * 10.0).round() / 10.0,
        c_mm: (c * 100.0).round() / 100.0,
    };
    let table = curve_table(curve, max_mm);
    let (mut sq, mut worst) = (0.0, 0.0f64);
    for p in points {
        let got = table::lookup(&table, p.adc) as f64;
        sq += (got - p.mm).powi(2);
        worst = worst.max((got - p.mm).abs() / p.mm * 100.0);
    }
    Ok(Fit {
        curve,
        table,
        points: points.len(),
        rms_error_mm: (sq / n).sqrt(),
        max_error_pct: worst,
    })
}

/// The points and the fitted curve as an SVG picture: distance across, reading up.
pub fn svg(points: &[Point], fit: &Fit, max_mm: u16) -> String {
    let (w, h, m) = (640.0, 400.0, 50.0);
    let x = |mm: f64| m + mm / max_mm as f64 * (w - 2.0 * m);
    let y = |adc: f64| h - m - adc / 1023.0 * (h - 2.0 * m);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    s.push_str(&format!(
        "<path d=\"M{m} {m} V{} H{}\" stroke=\"black\" fill=\"none\"/>\n",
        h - m,
        w - m
    ));
    for mm in (0..=max_mm as u32).step_by(if max_mm > 400 { 100 } else { 50 }) {
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{mm}</text>\n",
            x(mm as f64),
            h - m + 16.0
        ));
    }
    for adc in [0u32, 256, 512, 768, 1023] {
        s.push_str(&format!(
            "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{adc}</text>\n",
            m - 6.0,
            y(adc as f64) + 4.0
        ));
    }
    s.push_str(&format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">distance, mm</text>\n<text x=\"14\" y=\"{}\" transform=\"rotate(-90 14 {})\" text-anchor=\"middle\">ADC reading</text>\n",
        w / 2.0,
        h - 12.0,
        h / 2.0,
        h / 2.0
    ));
    let mut d = String::new();
    for (i, &adc) in BREAKPOINTS.iter().enumerate().skip(1) {
        let mm = fit.table[i] as f64;
        d.push_str(&format!(
            "{}{:.1} {:.1} ",
            if d.is_empty() { "M" } else { "L" },
            x(mm),
            y(adc.min(1023) as f64)
        ));
    }
    s.push_str(&format!(
        "<path d=\"{d}\" stroke=\"#c03030\" stroke-width=\"2\" fill=\"none\"/>\n"
    ));
    for p in points {
        s.push_str(&format!(
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"#2060c0\"/>\n",
            x(p.mm.min(max_mm as f64)),
            y(p.adc as f64)
        ));
    }
    s.push_str(&format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">V = {:.0} / (d + {:.2}) mV; {} points, RMS {:.1} mm, worst {:.1} %</text>\n</svg>\n",
        w - m,
        m - 12.0,
        fit.curve.k_mv_mm,
        fit.curve.c_mm,
        fit.points,
        fit.rms_error_mm,
        fit.max_error_pct
    ));
    s
}

/// One sample of a recording for [`moves`]: time, both encoders (wrapping counters) and the
/// gyro's rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// ms since the recording started.
    pub t_ms: u64,
    /// Left encoder, ticks.
    pub enc_left: u16,
    /// Right encoder, ticks.
    pub enc_right: u16,
    /// Yaw rate, mrad/s.
    pub gyro_mrad_s: i16,
}

/// The encoder scale and the track from two moves by hand, the way mazerunner-core's users
/// calibrate: a straight push of a known length, then one full turn on the spot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moves {
    /// Wheel travel per tick, um: the push's length over the wheels' mean count.
    pub um_per_tick: f64,
    /// Distance between the wheels, mm: on a turn on the spot each wheel rolls `pi * track`.
    pub track_mm: f64,
    /// The gyro's turn over the full turn, against 2 pi (1.0: the gyro reads true). Taken
    /// over the recording's samples, so only as good as their rate (5 Hz in a compact
    /// recording while moving: a few per cent).
    pub gyro_scale: f64,
    /// The push: ticks of the left and right wheel.
    pub push_ticks: (i64, i64),
    /// The turn: ticks of the left and right wheel.
    pub turn_ticks: (i64, i64),
}

/// A still spell this long ends a move, ms.
pub const STILL_MS: u64 = 500;

/// Finds the two moves in `samples` (the first straight move and the first turn on the spot
/// after it, each ended by the wheels standing [`STILL_MS`]) and measures them; the push was
/// `push_mm` long.
///
/// # Errors
///
/// No straight move, or no turn after it (naming what was found), a push too short to
/// measure (under 100 ticks), or a turn the gyro puts outside 0.8 to 1.25 of a full one.
pub fn moves(samples: &[Sample], push_mm: f64) -> Result<Moves, String> {
    // Moves: runs of samples whose encoders change, ended by a still spell.
    let mut moves: Vec<(usize, usize)> = Vec::new();
    let mut start: Option<usize> = None;
    let mut last_move_t = 0u64;
    for i in 1..samples.len() {
        let (a, b) = (samples[i - 1], samples[i]);
        let moved = a.enc_left != b.enc_left || a.enc_right != b.enc_right;
        if moved {
            if start.is_none() {
                start = Some(i - 1);
            }
            last_move_t = b.t_ms;
        } else if let Some(s) = start {
            if b.t_ms.saturating_sub(last_move_t) >= STILL_MS {
                moves.push((s, i));
                start = None;
            }
        }
    }
    if let Some(s) = start {
        moves.push((s, samples.len() - 1));
    }
    let ticks = |(s, e): (usize, usize)| {
        let (mut l, mut r) = (0i64, 0i64);
        for w in samples[s..=e].windows(2) {
            l += w[1].enc_left.wrapping_sub(w[0].enc_left) as i16 as i64;
            r += w[1].enc_right.wrapping_sub(w[0].enc_right) as i16 as i64;
        }
        (l, r)
    };
    let kinds: Vec<((usize, usize), (i64, i64))> = moves.iter().map(|&m| (m, ticks(m))).collect();
    let straight = |(l, r): (i64, i64)| (l - r).abs() * 5 < l.abs() + r.abs();
    let turn = |(l, r): (i64, i64)| (l + r).abs() * 5 < l.abs() + r.abs();
    let Some(p) = kinds.iter().position(|&(_, t)| straight(t)) else {
        return Err(format!(
            "no straight push found among {} moves (wheel ticks {:?}): push the robot straight, let it stand half a second, then turn it once on the spot",
            kinds.len(),
            kinds.iter().map(|k| k.1).collect::<Vec<_>>()
        ));
    };
    let Some(q) = kinds
        .iter()
        .skip(p + 1)
        .position(|&(_, t)| turn(t))
        .map(|q| q + p + 1)
    else {
        return Err("no turn on the spot after the push (the wheels turning opposite ways)".into());
    };
    let push = kinds[p].1;
    let mean_push = (push.0.abs() + push.1.abs()) as f64 / 2.0;
    if mean_push < 100.0 {
        return Err(format!(
            "the push is {mean_push} ticks: too short to measure (push farther)"
        ));
    }
    let um = push_mm * 1000.0 / mean_push;
    let (turn_ticks, (s, e)) = (kinds[q].1, kinds[q].0);
    let roll_mm = (turn_ticks.0.abs() + turn_ticks.1.abs()) as f64 / 2.0 * um / 1000.0;
    let track = roll_mm / std::f64::consts::PI;
    // The gyro over the turn: each sample's rate held until the next.
    let mut yaw = 0.0;
    for w in samples[s..=e].windows(2) {
        yaw += w[0].gyro_mrad_s as f64 / 1000.0 * (w[1].t_ms - w[0].t_ms) as f64 / 1000.0;
    }
    let gyro_scale = yaw.abs() / std::f64::consts::TAU;
    // A turn the gyro puts far from a full one was not one (or the gyro is far off).
    if !(0.8..=1.25).contains(&gyro_scale) {
        return Err(format!(
            "the turn measured {:.0} degrees by the gyro: turn the robot once, a full 360 degrees",
            yaw.abs().to_degrees()
        ));
    }
    Ok(Moves {
        um_per_tick: um,
        track_mm: track,
        gyro_scale,
        push_ticks: push,
        turn_ticks,
    })
}
