//! The ground station: a web page that shows what the robot knows and does, live, and drives
//! and tunes it (SPEC 1 manual mode, SPEC 4.2 gains found by experiment).
//!
//! - [`robot`]: a simulated robot speaking the link protocol (the physics simulator and the
//!   core's control module, with the firmware's side of the link).
//! - [`link`]: where the robot is: in process, or behind a serial port.
//! - [`hub`]: the station's model of the robot and the messages for the pages.
//! - [`record`]: every session recorded, and read back for replay.
//! - [`server`]: axum, the page, one WebSocket per page.
//! - [`guard`]: who may talk to it: its own `Host`, its own `Origin`, a token beyond the
//!   loopback.
//!
//! [`run`] puts them together for `labyrint station` and `labyrint replay`.

pub mod guard;
pub mod hub;
pub mod link;
pub mod record;
pub mod robot;
pub mod server;

use hub::{Hub, StationMsg};
use labyrint_proto::ToPc;
use link::Link;
use record::{Entry, Recorder, Recording};
use std::path::PathBuf;
use std::sync::mpsc::channel;
use std::time::{Duration, Instant};

/// Told the page's address, the token (if one is required) and where the session is
/// recorded (if it is) once the server listens.
pub type OnListen =
    Box<dyn FnOnce(std::net::SocketAddr, Option<&str>, Option<&std::path::Path>) + Send>;

/// What `labyrint station` and `labyrint replay` were asked for.
pub struct Options {
    /// Where to listen: 127.0.0.1 and a port (0: any free one), or beyond the loopback with
    /// a `token`.
    pub listen: std::net::SocketAddr,
    /// The token every request must show (required beyond the loopback).
    pub token: Option<String>,
    /// Where to record the session (`None`: not recorded; a replay never is). The file, and
    /// its folder if missing, are made only once the address is bound.
    pub record: Option<PathBuf>,
    /// Called with the page's address (and the token's query, if any) once the server
    /// listens.
    pub on_listen: OnListen,
}

/// A link that plays back the telemetry of `recording` at `speed` times its pace; commands
/// go nowhere.
pub fn replay(recording: Recording, speed: f64) -> Link {
    let (cmd_tx, cmd_rx) = channel();
    let (tele_tx, tele_rx) = channel::<ToPc>();
    std::thread::spawn(move || {
        let _keep = cmd_rx;
        let start = Instant::now();
        for e in recording.entries {
            if let Entry::Robot { t_ms, msg } = e {
                let at = Duration::from_secs_f64(t_ms as f64 / 1000.0 / speed.max(0.01));
                if let Some(wait) = at.checked_sub(start.elapsed()) {
                    std::thread::sleep(wait);
                }
                if tele_tx.send(msg).is_err() {
                    return;
                }
            }
        }
        // Keep the link open so the pages keep their last picture.
        loop {
            std::thread::sleep(Duration::from_secs(3600));
        }
    });
    Link {
        telemetry: tele_rx,
        commands: cmd_tx,
        stats: Default::default(),
    }
}

/// Serves the station for `link` until the process ends.
///
/// # Errors
///
/// If the address cannot be bound, the recording cannot be created, a non-loopback address
/// comes without a token, or the server fails.
pub fn run(link: Link, source: StationMsg, opts: Options) -> Result<(), String> {
    // Checked before anything is created.
    guard::Guard::new(opts.listen, opts.token.clone())?;
    let name = match &source {
        StationMsg::Source { name, .. } => name.clone(),
        _ => String::new(),
    };
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the server's runtime: {e}"))?;
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind(opts.listen)
            .await
            .map_err(|e| format!("{}: {e}", opts.listen))?;
        let addr = listener.local_addr().map_err(|e| e.to_string())?;
        let guard = guard::Guard::new(addr, opts.token.clone())?;
        // Only now, with the port bound, is anything made on disk.
        let recorder = match &opts.record {
            Some(p) => {
                if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
                }
                Some(Recorder::create(p, &name)?)
            }
            None => None,
        };
        (opts.on_listen)(addr, guard.token(), opts.record.as_deref());
        server::serve(listener, link, Hub::new(recorder), source, guard)
            .await
            .map_err(|e| format!("server: {e}"))
    })
}
