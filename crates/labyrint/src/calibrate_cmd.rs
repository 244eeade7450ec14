//! `labyrint calibrate ir`: an IR sensor's table fitted to measured `distance_mm,adc` pairs
//! (`labyrint_robot::calibrate`), written into a robot description.

use crate::robot_cmd::RobotArg;
use clap::{Args, Subcommand};
use labyrint_core::control::sensor::{FRONT_MAX_MM, SIDE_MAX_MM};
use labyrint_robot::calibrate::{self, Fit};
use labyrint_robot::{table, Curve};
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;

/// `labyrint calibrate ...`.
#[derive(Subcommand)]
pub enum CalibrateCommand {
    /// Fit an IR sensor's table to measured pairs (distance in mm, raw ADC reading).
    Ir(IrArgs),
    /// The encoder scale and the wheel track from a station recording of two moves by hand:
    /// a straight push of a known length, a still half second, one full turn on the spot.
    Moves(MovesArgs),
}

/// Options of `labyrint calibrate moves`.
#[derive(Args)]
pub struct MovesArgs {
    /// The station recording (labyrint-recordings/*.jsonl).
    #[arg(long, value_name = "FILE.jsonl")]
    recording: PathBuf,
    /// How far the robot was pushed, mm (measured with a rule), 100 to 5000.
    #[arg(long, value_name = "MM", value_parser = push_mm)]
    push_mm: f64,
    #[command(flatten)]
    robot: RobotArg,
    /// Write the description with the measured encoder scale and track here.
    #[arg(short = 'o', long = "output", value_name = "OUT.toml")]
    output: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// `--push-mm`: 100 to 5000 mm.
fn push_mm(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number"))?;
    if (100.0..=5000.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} is out of range: 100 to 5000"))
    }
}

#[derive(Serialize)]
struct MovesReport {
    recording: String,
    samples: usize,
    um_per_tick: f64,
    track_mm: f64,
    gyro_scale: f64,
    push_ticks: (i64, i64),
    turn_ticks: (i64, i64),
    written_um_per_tick: u32,
    written_track_mm: u32,
    output: Option<String>,
}

fn moves(args: MovesArgs) -> Result<ExitCode, String> {
    use labyrint_proto::ToPc;
    use labyrint_station::record::{Entry, Recording};
    let file = args.recording.display().to_string();
    let rec = Recording::read(&args.recording)?;
    let samples: Vec<calibrate::Sample> = rec
        .entries
        .iter()
        .filter_map(|e| match e {
            Entry::Robot {
                t_ms,
                msg:
                    ToPc::Sensors {
                        enc_left,
                        enc_right,
                        gyro_mrad_s,
                        ..
                    },
            } => Some(calibrate::Sample {
                t_ms: *t_ms,
                enc_left: *enc_left,
                enc_right: *enc_right,
                gyro_mrad_s: *gyro_mrad_s,
            }),
            _ => None,
        })
        .collect();
    let m = calibrate::moves(&samples, args.push_mm).map_err(|e| format!("{file}: {e}"))?;
    let mut d = args.robot.load()?;
    d.encoders.um_per_tick = m.um_per_tick.round() as u32;
    d.body.track_mm = m.track_mm.round() as u32;
    if let Some(out) = &args.output {
        write_description(&d, out)?;
    }
    if args.json {
        let rep = MovesReport {
            recording: file,
            samples: samples.len(),
            um_per_tick: (m.um_per_tick * 10.0).round() / 10.0,
            track_mm: (m.track_mm * 10.0).round() / 10.0,
            gyro_scale: (m.gyro_scale * 1000.0).round() / 1000.0,
            push_ticks: m.push_ticks,
            turn_ticks: m.turn_ticks,
            written_um_per_tick: d.encoders.um_per_tick,
            written_track_mm: d.body.track_mm,
            output: args.output.as_ref().map(|p| p.display().to_string()),
        };
        outln!(
            "{}",
            serde_json::to_string(&rep).map_err(|e| e.to_string())?
        );
    } else {
        outln!("{file}: {} sensor samples", samples.len());
        outln!(
            "  push of {} mm: {} and {} ticks: {:.1} um a tick",
            args.push_mm,
            m.push_ticks.0,
            m.push_ticks.1,
            m.um_per_tick
        );
        outln!(
            "  turn: {} and {} ticks: track {:.1} mm; the gyro read {:.1} % of a full turn",
            m.turn_ticks.0,
            m.turn_ticks.1,
            m.track_mm,
            m.gyro_scale * 100.0
        );
        match &args.output {
            Some(p) => outln!("  written into {} (robot {:?})", p.display(), d.name),
            None => outln!("  (not written: give -o OUT.toml)"),
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Options of `labyrint calibrate ir`.
#[derive(Args)]
pub struct IrArgs {
    /// The measurements: `distance_mm,adc` rows (a header, blank lines and # comments allowed).
    #[arg(long, value_name = "FILE.csv")]
    csv: PathBuf,
    /// Which sensor the readings are of: side (all four side units) or front.
    #[arg(long, value_parser = ["side", "front"])]
    sensor: String,
    #[command(flatten)]
    robot: RobotArg,
    /// Write the description with the fitted table (and curve) here.
    #[arg(short = 'o', long = "output", value_name = "OUT.toml")]
    output: Option<PathBuf>,
    /// Draw the points and the fit into this SVG file.
    #[arg(long, value_name = "FIT.svg")]
    svg: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct Report<'a> {
    csv: String,
    sensor: &'a str,
    points: usize,
    rms_error_mm: f64,
    max_error_pct: f64,
    k_mv_mm: f64,
    c_mm: f64,
    /// The written table, `[adc, mm]` pairs.
    table: Vec<[u32; 2]>,
    output: Option<String>,
}

/// Writes `d` to `out`, once it reads back through the same checks as any description.
fn write_description(d: &labyrint_robot::Description, out: &std::path::Path) -> Result<(), String> {
    let name = out.display().to_string();
    let text = d.to_toml();
    labyrint_robot::Description::parse(&text, &name).map_err(|e| e.to_string())?;
    std::fs::write(out, &text).map_err(|e| format!("{name}: cannot write: {e}"))
}

/// Runs `labyrint calibrate ...`.
pub fn run(cmd: CalibrateCommand) -> Result<ExitCode, String> {
    match cmd {
        CalibrateCommand::Ir(args) => ir(args),
        CalibrateCommand::Moves(args) => moves(args),
    }
}

fn ir(args: IrArgs) -> Result<ExitCode, String> {
    let file = args.csv.display().to_string();
    let text =
        std::fs::read_to_string(&args.csv).map_err(|e| format!("{file}: cannot read: {e}"))?;
    let side = args.sensor == "side";
    let max = if side { SIDE_MAX_MM } else { FRONT_MAX_MM };
    let points = calibrate::parse_csv(&text, &file).map_err(|e| e.to_string())?;
    let fit: Fit = calibrate::fit(&points, max, &file).map_err(|e| e.to_string())?;
    let mut d = args.robot.load()?;
    let pairs = table::pairs(&fit.table);
    let curve = Some(Curve {
        k_mv_mm: fit.curve.k_mv_mm,
        c_mm: fit.curve.c_mm,
    });
    if side {
        d.sensors.side.table = pairs.clone();
        d.sensors.side.curve = curve;
    } else {
        d.sensors.front.table = pairs.clone();
        d.sensors.front.curve = curve;
    }
    if let Some(out) = &args.output {
        write_description(&d, out)?;
    }
    let picture = args.svg.as_ref().map(|p| {
        std::fs::write(p, calibrate::svg(&points, &fit, max))
            .map_err(|e| format!("{}: cannot write: {e}", p.display()))
    });
    if args.json {
        let rep = Report {
            csv: file,
            sensor: if side { "side" } else { "front" },
            points: fit.points,
            rms_error_mm: (fit.rms_error_mm * 100.0).round() / 100.0,
            max_error_pct: (fit.max_error_pct * 100.0).round() / 100.0,
            k_mv_mm: fit.curve.k_mv_mm,
            c_mm: fit.curve.c_mm,
            table: pairs,
            output: args.output.as_ref().map(|p| p.display().to_string()),
        };
        outln!(
            "{}",
            serde_json::to_string(&rep).map_err(|e| e.to_string())?
        );
    } else {
        outln!(
            "{file}: {} sensor, {} points: V = {:.1} / (d + {:.2}) mV",
            args.sensor,
            fit.points,
            fit.curve.k_mv_mm,
            fit.curve.c_mm
        );
        outln!(
            "  residuals of the table: RMS {:.2} mm, worst {:.2} % of the distance",
            fit.rms_error_mm,
            fit.max_error_pct
        );
        match &args.output {
            Some(p) => outln!("  written into {} (robot {:?})", p.display(), d.name),
            None => outln!("  (not written: give -o OUT.toml)"),
        }
    }
    if let Some(Err(e)) = picture {
        return Err(e);
    }
    Ok(ExitCode::SUCCESS)
}
