//! `labyrint robot check|show` and the `--robot FILE` option every physics command takes:
//! the robot description (`labyrint-robot`) a run simulates and controls.

use clap::{Args, Subcommand};
use labyrint_robot::Description;
use labyrint_sim::physics::model::Model;
use labyrint_sim::physics::Config;
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;

/// `--robot FILE`.
#[derive(Args, Clone, Debug, Default)]
pub struct RobotArg {
    /// The robot description (TOML, see robots/); the built-in robot (robots/default.toml)
    /// if left out.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
}

impl RobotArg {
    /// The description asked for.
    ///
    /// # Errors
    ///
    /// The file cannot be read or is refused (with its line and column).
    pub fn load(&self) -> Result<Description, String> {
        match &self.robot {
            None => Ok(Description::builtin().clone()),
            Some(p) => Description::load(p).map_err(|e| e.to_string()),
        }
    }

    /// `cfg` made for the robot asked for: its build in the simulator, its control defaults
    /// in the control module, its name in the reports.
    ///
    /// # Errors
    ///
    /// As [`RobotArg::load`].
    pub fn apply(&self, cfg: &mut Config) -> Result<Description, String> {
        let d = self.load()?;
        cfg.model = Model::of(&d);
        cfg.params = d.params();
        cfg.robot = if d.name == "default" {
            "default"
        } else {
            // One name a process: the reports borrow it for the program's life.
            Box::leak(d.name.clone().into_boxed_str())
        };
        Ok(d)
    }
}

/// `labyrint robot ...`.
#[derive(Subcommand)]
pub enum RobotCommand {
    /// Check a robot description: keys, types, ranges, eq. 4 (v < d / T_s).
    Check {
        /// The description (TOML).
        file: PathBuf,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Print a robot description as the tools read it (the built-in one if no file).
    Show {
        /// The description (TOML).
        file: Option<PathBuf>,
    },
}

#[derive(Serialize)]
struct CheckReport<'a> {
    file: String,
    valid: bool,
    error: Option<String>,
    line: Option<usize>,
    column: Option<usize>,
    name: Option<&'a str>,
    eq4_limit_mm_s: Option<u32>,
    top_speed_mm_s: Option<u32>,
}

/// Runs `labyrint robot ...`.
pub fn run(cmd: RobotCommand) -> Result<ExitCode, String> {
    match cmd {
        RobotCommand::Check { file, json } => {
            let name = file.display().to_string();
            let result = Description::load(&file);
            if json {
                let rep = match &result {
                    Ok(d) => CheckReport {
                        file: name,
                        valid: true,
                        error: None,
                        line: None,
                        column: None,
                        name: Some(&d.name),
                        eq4_limit_mm_s: Some(d.eq4_limit_mm_s()),
                        top_speed_mm_s: Some(d.motors.top_speed_mm_s),
                    },
                    Err(e) => CheckReport {
                        file: name,
                        valid: false,
                        error: Some(e.message.clone()),
                        line: e.at.map(|a| a.0),
                        column: e.at.map(|a| a.1),
                        name: None,
                        eq4_limit_mm_s: None,
                        top_speed_mm_s: None,
                    },
                };
                outln!(
                    "{}",
                    serde_json::to_string(&rep).map_err(|e| e.to_string())?
                );
            } else {
                match &result {
                    Ok(d) => {
                        let s = &d.sensors.side;
                        outln!(
                            "{name}: ok: robot {:?}, {} x {} mm, track {} mm, d = {} mm, top speed {} mm/s (eq. 4: below d / T_s = {} mm/s), K_P {}, K_D {}, speed {} mm/s",
                            d.name,
                            d.body.length_mm,
                            d.body.width_mm,
                            d.body.track_mm,
                            s.spacing_mm,
                            d.motors.top_speed_mm_s,
                            d.eq4_limit_mm_s(),
                            d.control.kp,
                            d.control.kd,
                            d.control.speed_mm_s
                        );
                    }
                    Err(e) => eprintln!("{e}"),
                }
            }
            Ok(if result.is_ok() {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            })
        }
        RobotCommand::Show { file } => {
            let d = RobotArg { robot: file }.load()?;
            out!("{}", d.to_toml());
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// A cruise speed the robot's motors can follow.
///
/// # Errors
///
/// Above the description's top speed, naming both.
/// The run speed (`--run-speed`) a robot's settings may take: from the exploring speed to 9/10
/// of the motors' top speed (the rest for the PD law's corrections), or the exploring speed
/// itself where that is higher.
///
/// # Errors
///
/// Outside that range, naming both ends.
pub fn run_speed_within(d: &Description, speed_mm_s: u32, run_mm_s: u32) -> Result<(), String> {
    let top = (d.motors.top_speed_mm_s * 9 / 10).max(speed_mm_s);
    if (speed_mm_s..=top).contains(&run_mm_s) {
        Ok(())
    } else {
        Err(format!(
            "--run-speed {run_mm_s}: from the exploring speed ({speed_mm_s} mm/s) to {top} mm/s \
             (9/10 of robot {:?}'s motors, {} mm/s at full duty)",
            d.name, d.motors.top_speed_mm_s
        ))
    }
}

/// The exploring speed (`--speed`) within the robot's motors.
///
/// # Errors
///
/// Above the motors' top speed (or under 50 mm/s).
pub fn speed_within(d: &Description, speed_mm_s: u32) -> Result<(), String> {
    // The control module's own rule (the link's `SetSpeed` is held to it too).
    if !d.params().speed_range().contains(&speed_mm_s) {
        Err(format!(
            "--speed {speed_mm_s}: robot {:?} has motors of {} mm/s at full duty",
            d.name, d.motors.top_speed_mm_s
        ))
    } else {
        Ok(())
    }
}
