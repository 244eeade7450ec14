//! `labyrint station` and `labyrint replay`: the ground station in the browser.

use crate::common::{load, BriefArgs};
use crate::options;
use crate::robot_cmd::RobotArg;
use clap::Args;
use labyrint_sim::physics::Config;
use labyrint_station::guard::Guard;
use labyrint_station::hub::StationMsg;
use labyrint_station::record::Recording;
use labyrint_station::{link, Options};
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{SystemTime, UNIX_EPOCH};

/// `labyrint station`.
#[derive(Args)]
pub struct StationArgs {
    /// Port on 127.0.0.1 for the page (0: any free one).
    #[arg(long, default_value_t = 8018)]
    port: u16,
    /// Serve beyond 127.0.0.1: an address (`0.0.0.0`, `192.168.1.5`) or address and port.
    /// Every request then needs the random token printed at start (in the URL once, then a
    /// cookie).
    #[arg(long, value_name = "ADDR")]
    listen: Option<String>,
    /// The simulated robot's maze file (`-`: standard input; default: the built-in maze).
    #[arg(long, conflicts_with = "serial")]
    maze: Option<PathBuf>,
    /// Talk to a real robot on this serial port (e.g. /dev/rfcomm0) instead of simulating one.
    #[arg(long, conflicts_with = "hil")]
    serial: Option<String>,
    /// The robot is the firmware in simavr (hardware in the loop; build with --features hil).
    #[arg(long)]
    hil: bool,
    /// The firmware ELF for --hil.
    #[arg(
        long,
        requires = "hil",
        default_value = "firmware/target/avr-none/release/labyrint-firmware.elf"
    )]
    elf: PathBuf,
    /// Baud rate of --serial, 300 to 4000000.
    #[arg(long, requires = "serial", default_value_t = 115_200, value_parser = clap::value_parser!(u32).range(300..=4_000_000))]
    baud: u32,
    /// Simulated time per real time (the simulated robot only), 0.1 to 100.
    #[arg(long, conflicts_with_all = ["serial", "hil"], default_value_t = 1.0, value_parser = options::time_scale)]
    time_scale: f64,
    /// Random seed of the simulation (not with --serial).
    #[arg(long, conflicts_with = "serial", default_value_t = 1)]
    seed: u64,
    /// Where to record the session (default: `labyrint-recordings/labyrint-session-UNIXTIME.jsonl`
    /// here, the folder made once the port is bound).
    #[arg(long)]
    record: Option<PathBuf>,
    /// The simulated robot (not with --serial; with --hil, the firmware must be built from the same description).
    #[command(flatten)]
    robot: RobotArg,
    /// What the robot is told before it starts: the simulated one in its mission, the
    /// firmware (--hil) over the link before the start (not with --serial: the maze is not
    /// known there).
    #[command(flatten)]
    brief: BriefArgs,
}

/// The folder, in the current directory, that sessions are recorded into by default.
pub const RECORDINGS: &str = "labyrint-recordings";

/// `labyrint replay`.
#[derive(Args)]
pub struct ReplayArgs {
    /// A recording made by `labyrint station`.
    file: PathBuf,
    /// Port on 127.0.0.1 for the page.
    #[arg(long, default_value_t = 8018)]
    port: u16,
    /// Serve beyond 127.0.0.1 (as for `station --listen`), with a token.
    #[arg(long, value_name = "ADDR")]
    listen: Option<String>,
    /// Playback time per recorded time (2: twice as fast), 0.1 to 100.
    #[arg(long, default_value_t = 1.0, value_parser = options::time_scale)]
    time_scale: f64,
}

fn announce(addr: SocketAddr, token: Option<&str>, record: Option<&std::path::Path>) {
    if let Some(r) = record {
        outln!("recording to {}", r.display());
    }
    match token {
        Some(t) => {
            outln!("ground station: http://{addr}/?token={t}  (open this URL once; Ctrl-C to stop)")
        }
        None => outln!("ground station: http://{addr}/  (Ctrl-C to stop)"),
    }
}

/// Where to listen and the token that needs: 127.0.0.1:`port` without one, `--listen ADDR`
/// (an address, or an address and port) with a fresh random token unless it is a loopback
/// address.
fn listen_on(listen: Option<&str>, port: u16) -> Result<(SocketAddr, Option<String>), String> {
    let Some(a) = listen else {
        return Ok((SocketAddr::from(([127, 0, 0, 1], port)), None));
    };
    let addr = a
        .parse::<SocketAddr>()
        .or_else(|_| a.parse::<IpAddr>().map(|ip| SocketAddr::new(ip, port)))
        .map_err(|_| {
            format!(
                "--listen {a:?}: not an IP address or address:port (e.g. 0.0.0.0 or 0.0.0.0:8018)"
            )
        })?;
    let token = if addr.ip().is_loopback() {
        None
    } else {
        Some(Guard::random_token()?)
    };
    Ok((addr, token))
}

/// Runs `labyrint station`.
pub fn station(args: StationArgs) -> Result<ExitCode, String> {
    let (listen, token) = listen_on(args.listen.as_deref(), args.port)?;
    if args.serial.is_some() && args.robot.robot.is_some() {
        return Err(
            "--robot describes a simulated robot: a real one on --serial is the one \
                    its firmware was built for (cargo xtask firmware --robot FILE)"
                .into(),
        );
    }
    if args.serial.is_some() && args.brief.given() {
        return Err(
            "--goal and --rules take the goal from the maze file, which a robot on --serial \
             does not have: give them with the simulated robot or --hil"
                .into(),
        );
    }
    let (name, told_goal, link) = match &args.serial {
        Some(path) => (
            format!("serial {path} at {} baud", args.baud),
            Vec::new(),
            link::serial(path, args.baud)?,
        ),
        None if args.hil => {
            let (name, maze) = load(args.maze.as_deref())?;
            let mut cfg = Config {
                seed: args.seed,
                brief: args.brief.briefing(&name, &maze)?,
                ..Config::default()
            };
            let robot = args.robot.apply(&mut cfg)?;
            (
                format!(
                    "firmware {} in simavr, robot {}, on {name}{}",
                    args.elf.display(),
                    robot.summary(),
                    told_name(&cfg)
                ),
                told_cells(&cfg, &maze),
                firmware_link(maze, cfg, args.elf.clone())?,
            )
        }
        None => {
            let (name, maze) = load(args.maze.as_deref())?;
            let mut cfg = Config {
                seed: args.seed,
                brief: args.brief.briefing(&name, &maze)?,
                ..Config::default()
            };
            let robot = args.robot.apply(&mut cfg)?;
            (
                format!(
                    "simulated robot {} on {name}{}",
                    robot.summary(),
                    told_name(&cfg)
                ),
                told_cells(&cfg, &maze),
                link::simulated(maze, cfg, args.time_scale),
            )
        }
    };
    let record = args.record.unwrap_or_else(|| {
        let t = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        PathBuf::from(RECORDINGS).join(format!("labyrint-session-{t}.jsonl"))
    });
    labyrint_station::run(
        link,
        StationMsg::Source {
            name,
            replay: false,
            told_goal,
        },
        Options {
            listen,
            token,
            record: Some(record),
            on_listen: Box::new(announce),
        },
    )?;
    Ok(ExitCode::SUCCESS)
}

/// `, goal told (RULES rules)` where the robot is told its goal, else nothing.
fn told_name(cfg: &Config) -> String {
    if cfg.brief.told() {
        format!(", goal told ({} rules)", cfg.brief.rules_name())
    } else {
        String::new()
    }
}

/// The map cells of the goal the robot is told (none if it is to see it).
fn told_cells(cfg: &Config, maze: &labyrint_maze::Maze) -> Vec<u16> {
    cfg.brief.told_goal(maze).map_or(Vec::new(), |(g, _)| {
        g.cells().iter().map(|c| c.index() as u16).collect()
    })
}

#[cfg(feature = "hil")]
fn firmware_link(
    maze: labyrint_maze::Maze,
    cfg: Config,
    elf: PathBuf,
) -> Result<labyrint_station::link::Link, String> {
    link::firmware(maze, cfg, elf)
}

#[cfg(not(feature = "hil"))]
fn firmware_link(
    _: labyrint_maze::Maze,
    _: Config,
    _: PathBuf,
) -> Result<labyrint_station::link::Link, String> {
    Err(
        "--hil needs the simulator of the chip: build with `cargo run --release --features hil \
         -- station --hil` (needs libclang-dev, libelf-dev, libzstd-dev, zlib1g-dev, pkg-config)"
            .into(),
    )
}

/// Runs `labyrint replay`.
pub fn replay(args: ReplayArgs) -> Result<ExitCode, String> {
    let (listen, token) = listen_on(args.listen.as_deref(), args.port)?;
    let rec = Recording::read(&args.file)?;
    let name = format!("replay of {} ({})", args.file.display(), rec.header.source);
    labyrint_station::run(
        labyrint_station::replay(rec, args.time_scale),
        StationMsg::Source {
            name,
            replay: true,
            told_goal: Vec::new(),
        },
        Options {
            listen,
            token,
            record: None,
            on_listen: Box::new(announce),
        },
    )?;
    Ok(ExitCode::SUCCESS)
}
