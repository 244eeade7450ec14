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

/// Runs `labyrint calibrate ...`.
pub fn run(cmd: CalibrateCommand) -> Result<ExitCode, String> {
    match cmd {
        CalibrateCommand::Ir(args) => ir(args),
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
    // What is written must read back: the same checks as any description.
    let text_out = d.to_toml();
    if let Some(out) = &args.output {
        let name = out.display().to_string();
        labyrint_robot::Description::parse(&text_out, &name).map_err(|e| e.to_string())?;
        std::fs::write(out, &text_out).map_err(|e| format!("{name}: cannot write: {e}"))?;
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
