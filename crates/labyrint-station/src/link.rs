//! Where the station's robot is: simulated in process, or at the other end of a serial port.
//! Either way it is bytes of the link protocol both ways, decoded here.

use crate::robot::SimRobot;
use labyrint_core::control::robot::Mode;
use labyrint_maze::Maze;
use labyrint_proto::{encode, Decoder, Stats, ToPc, ToRobot, MAX_FRAME};
use labyrint_sim::physics::Config;
use std::io::{Read, Write};
use std::sync::mpsc::{channel, Receiver, Sender, TryRecvError};
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::{Duration, Instant};

/// The station's end of a link: telemetry in, commands out, and the decoder's counts.
pub struct Link {
    /// Decoded telemetry, in order.
    pub telemetry: Receiver<ToPc>,
    /// Commands to send.
    pub commands: Sender<ToRobot>,
    /// What the station's decoder has seen (good and dropped frames).
    pub stats: Arc<Mutex<Stats>>,
}

/// Encodes commands one after the other with rising sequence numbers.
#[derive(Default)]
pub struct Encoder {
    seq: u8,
}

impl Encoder {
    /// The frame of `cmd`, appended to `out`.
    pub fn push(&mut self, cmd: &ToRobot, out: &mut Vec<u8>) {
        let mut buf = [0u8; MAX_FRAME];
        let n = encode(cmd, self.seq, &mut buf);
        self.seq = self.seq.wrapping_add(1);
        out.extend_from_slice(&buf[..n]);
    }
}

/// Keeps a loop to a period: waits until the next period starts (or, when late, starts it
/// now, so that a slow step does not make the following ones race).
struct Pacer {
    next: Instant,
}

impl Pacer {
    fn new() -> Pacer {
        Pacer {
            next: Instant::now(),
        }
    }

    fn wait(&mut self, period: Duration) {
        self.next += period;
        let now = Instant::now();
        if self.next > now {
            thread::sleep(self.next - now);
        } else {
            self.next = now;
        }
    }
}

/// A link whose robot is the step `make` builds in a thread of its own (a simulated chip
/// cannot move between threads): each call gets the bytes of the commands queued since the
/// last one, appends the robot's telemetry bytes, and says how long to wait until the next.
/// Ends when the station hangs up, or at once if `make` gives nothing.
fn threaded<S>(make: impl FnOnce() -> Option<S> + Send + 'static) -> Link
where
    S: FnMut(&[u8], &mut Vec<u8>) -> Duration,
{
    let (cmd_tx, cmd_rx) = channel::<ToRobot>();
    let (tele_tx, tele_rx) = channel();
    let stats = Arc::new(Mutex::new(Stats::default()));
    let shared = stats.clone();
    thread::spawn(move || {
        let Some(mut step) = make() else {
            return;
        };
        let mut decoder = Decoder::<ToPc>::new();
        let mut enc = Encoder::default();
        let mut pacer = Pacer::new();
        loop {
            let mut rx = Vec::new();
            loop {
                match cmd_rx.try_recv() {
                    Ok(c) => enc.push(&c, &mut rx),
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => return,
                }
            }
            let mut tx = Vec::new();
            let period = step(&rx, &mut tx);
            for b in tx {
                if let Some(p) = decoder.push(b) {
                    // The counts first: whoever got the message may read them.
                    if let Ok(mut s) = shared.lock() {
                        *s = decoder.stats();
                    }
                    if tele_tx.send(p.msg).is_err() {
                        return;
                    }
                }
            }
            if let Ok(mut s) = shared.lock() {
                *s = decoder.stats();
            }
            pacer.wait(period);
        }
    });
    Link {
        telemetry: tele_rx,
        commands: cmd_tx,
        stats,
    }
}

/// One control period of real time.
fn real_time() -> Duration {
    Duration::from_millis(labyrint_core::control::sensor::T_S_MS as u64)
}

/// A simulated robot on `maze`, run in a thread at `speed` times real time (in real time
/// while in Manual mode: a person drives, and the link watchdog counts real time).
pub fn simulated(maze: Maze, cfg: Config, speed: f64) -> Link {
    let fast = Duration::from_secs_f64(0.020 / speed.max(0.01));
    threaded(move || {
        // The robot borrows the maze for as long as the thread runs.
        let maze: &'static Maze = Box::leak(Box::new(maze));
        let mut sim = SimRobot::new(maze, &cfg);
        Some(move |rx: &[u8], tx: &mut Vec<u8>| {
            sim.tick(rx, tx);
            if sim.robot().mode() == Mode::Manual {
                real_time()
            } else {
                fast
            }
        })
    })
}

/// A robot at the other end of the serial port `path` (a Bluetooth serial module, say
/// `/dev/rfcomm0`, or one end of a pseudo-terminal pair).
///
/// # Errors
///
/// If the port cannot be opened.
pub fn serial(path: &str, baud: u32) -> Result<Link, String> {
    let port = serialport::new(path, baud)
        .timeout(Duration::from_millis(20))
        .open()
        .map_err(|e| format!("{path}: {e}"))?;
    let mut writer = port
        .try_clone()
        .map_err(|e| format!("{path}: cannot share the port: {e}"))?;
    let mut reader = port;
    let (cmd_tx, cmd_rx) = channel::<ToRobot>();
    let (tele_tx, tele_rx) = channel();
    let stats = Arc::new(Mutex::new(Stats::default()));
    let shared = stats.clone();
    thread::spawn(move || {
        let mut decoder = Decoder::<ToPc>::new();
        let mut buf = [0u8; 256];
        loop {
            match reader.read(&mut buf) {
                Ok(n) => {
                    for &b in &buf[..n] {
                        if let Some(p) = decoder.push(b) {
                            // The counts first: whoever got the message may read them.
                            if let Ok(mut s) = shared.lock() {
                                *s = decoder.stats();
                            }
                            if tele_tx.send(p.msg).is_err() {
                                return;
                            }
                        }
                    }
                    if let Ok(mut s) = shared.lock() {
                        *s = decoder.stats();
                    }
                }
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {}
                Err(_) => return,
            }
        }
    });
    thread::spawn(move || {
        let mut enc = Encoder::default();
        while let Ok(cmd) = cmd_rx.recv() {
            let mut out = Vec::new();
            enc.push(&cmd, &mut out);
            if writer.write_all(&out).is_err() {
                return;
            }
        }
    });
    Ok(Link {
        telemetry: tele_rx,
        commands: cmd_tx,
        stats,
    })
}

/// Runs a simulated robot behind a serial port (the robot's end of the line), at real time
/// times `speed`, until the port fails.
pub fn serve_simulated(
    maze: &Maze,
    cfg: &Config,
    speed: f64,
    mut port: Box<dyn serialport::SerialPort>,
) {
    let mut sim = SimRobot::new(maze, cfg);
    let period = Duration::from_secs_f64(0.020 / speed.max(0.01));
    let mut pacer = Pacer::new();
    let mut buf = [0u8; 512];
    loop {
        let waiting = port.bytes_to_read().unwrap_or(0) as usize;
        let n = if waiting > 0 {
            match port.read(&mut buf[..waiting.min(512)]) {
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => 0,
                Err(_) => return,
            }
        } else {
            0
        };
        let mut tx = Vec::new();
        sim.tick(&buf[..n], &mut tx);
        if port.write_all(&tx).is_err() {
            return;
        }
        pacer.wait(period);
    }
}

/// The firmware `elf` in simavr as the robot (hardware in the loop), on `maze`: the station's
/// commands go into its USART0, its USART0 telemetry comes back; run at real time at most.
///
/// # Errors
///
/// If the ELF does not exist.
#[cfg(feature = "hil")]
pub fn firmware(maze: Maze, cfg: Config, elf: std::path::PathBuf) -> Result<Link, String> {
    let cfg = Config {
        time_limit_s: f64::INFINITY,
        ..cfg
    };
    if !elf.is_file() {
        return Err(format!(
            "{}: no firmware ELF; build it with `cargo xtask firmware`",
            elf.display()
        ));
    }
    Ok(threaded(move || {
        let maze: &'static Maze = Box::leak(Box::new(maze));
        let mut session = labyrint_hil::Session::new(maze, &cfg, &elf).ok()?;
        Some(move |rx: &[u8], tx: &mut Vec<u8>| {
            session.step(rx, false, tx);
            real_time()
        })
    }))
}
