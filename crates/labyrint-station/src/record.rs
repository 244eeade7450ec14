//! Session recordings: every message both ways, with its time, one JSON object a line.
//!
//! ```text
//! {"labyrint_recording":1,"source":"simulated: built-in maze","started_unix_ms":1765670400000}
//! {"t_ms":0,"from":"robot","msg":{"Status":{"mode":0,"task":0,...}}}
//! {"t_ms":20,"from":"station","msg":{"SetGains":{"k_p":320,"k_d":600}}}
//! ```
//!
//! `t_ms` counts from the start of the session; `from` is `robot` (a [`ToPc`]) or `station`
//! (a [`ToRobot`]). Each line is written and flushed as it happens, so a crash of the station
//! loses at most the line being written.
//!
//! A recording keeps every command and what changed of the telemetry ([`Compactor`]): a map
//! row only when its bytes change, the settings and the link's counts only when they change,
//! the status when anything but its clock changes; the sensors, the controller and the
//! status one frame in ten (5 Hz at the robot's 50 Hz) while the motors run and one in fifty
//! (1 Hz) while they stand; the chip's figures and the heartbeat one in fifty. A whole
//! default mission is some 1.4 MB (28.4 MB with every frame: `tests/replay.rs`). Format 1 (every frame) and format 2 read alike: a reader
//! needs no more than the messages it finds.

use labyrint_proto::{ToPc, ToRobot};
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// The format's version, in the header line: 2, the compact recording. [`Recording::read`]
/// reads [`FORMATS_READ`].
pub const FORMAT: u32 = 2;

/// The formats [`Recording::read`] reads: 1 (every telemetry frame) and 2 (what changed).
pub const FORMATS_READ: [u32; 2] = [1, 2];

/// Which telemetry frames a recording keeps (see the module's docs). Frames are counted per
/// kind, not timed, so that a recording made faster than real time is the same recording.
#[derive(Clone, Debug, Default)]
pub struct Compactor {
    rows: Vec<Option<[u8; 32]>>,
    last: Vec<(std::mem::Discriminant<ToPc>, ToPc, u32)>,
    moving: bool,
}

/// Frames of a decimated kind kept while the motors run: one in this many (5 Hz).
const EVERY_MOVING: u32 = 10;
/// ... and while they stand.
const EVERY_IDLE: u32 = 50;

impl Compactor {
    /// Whether `msg` goes into the recording.
    pub fn keep(&mut self, msg: &ToPc) -> bool {
        if let ToPc::Control {
            duty_left,
            duty_right,
            ..
        } = *msg
        {
            self.moving = duty_left != 0 || duty_right != 0;
        }
        if let ToPc::MapRow { row, bytes } = *msg {
            let r = row as usize;
            if self.rows.len() <= r {
                self.rows.resize(r + 1, None);
            }
            let changed = self.rows[r] != Some(bytes);
            self.rows[r] = Some(bytes);
            return changed;
        }
        let kind = std::mem::discriminant(msg);
        let every = if self.moving {
            EVERY_MOVING
        } else {
            EVERY_IDLE
        };
        let i = match self.last.iter().position(|(k, _, _)| *k == kind) {
            Some(i) => i,
            None => {
                self.last.push((kind, *msg, 0));
                return true;
            }
        };
        let (_, last, skipped) = &mut self.last[i];
        let changed = match (*last, *msg) {
            // The clock alone changes every frame.
            (ToPc::Status { mission_ms: _, .. }, ToPc::Status { .. }) => {
                without_clock(*last) != without_clock(*msg)
            }
            (a, b) => a != b,
        };
        let keep = match msg {
            ToPc::Gains { .. } | ToPc::LinkStats { .. } | ToPc::PhaseTimes { .. } => changed,
            ToPc::Status { .. } => changed || *skipped + 1 >= every,
            ToPc::Sensors { .. } | ToPc::Control { .. } => *skipped + 1 >= every,
            ToPc::Heartbeat { .. } | ToPc::Chip { .. } => *skipped + 1 >= EVERY_IDLE,
            _ => true,
        };
        if keep {
            *last = *msg;
            *skipped = 0;
        } else {
            *skipped += 1;
        }
        keep
    }
}

/// The message with a status's clock set to 0 (the clock alone changes every frame).
fn without_clock(mut m: ToPc) -> ToPc {
    if let ToPc::Status { mission_ms, .. } = &mut m {
        *mission_ms = 0;
    }
    m
}

/// The first line.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Header {
    /// [`FORMAT`].
    pub labyrint_recording: u32,
    /// What the station was connected to.
    pub source: String,
    /// When the session started, ms since 1970.
    pub started_unix_ms: u64,
}

/// One message.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "from", rename_all = "lowercase")]
pub enum Entry {
    /// Telemetry.
    Robot {
        /// ms since the session started.
        t_ms: u64,
        /// The message.
        msg: ToPc,
    },
    /// A command.
    Station {
        /// ms since the session started.
        t_ms: u64,
        /// The message.
        msg: ToRobot,
    },
}

impl Entry {
    /// Its time, ms since the session started.
    pub fn t_ms(&self) -> u64 {
        match self {
            Entry::Robot { t_ms, .. } | Entry::Station { t_ms, .. } => *t_ms,
        }
    }
}

/// Writes a recording as the session goes.
pub struct Recorder {
    file: File,
    path: PathBuf,
    started: Instant,
    compactor: Compactor,
}

impl Recorder {
    /// Creates `path` and writes the header.
    ///
    /// # Errors
    ///
    /// If the file cannot be created or written.
    pub fn create(path: &Path, source: &str) -> Result<Recorder, String> {
        let mut file = File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let header = Header {
            labyrint_recording: FORMAT,
            source: source.into(),
            started_unix_ms: SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.as_millis() as u64),
        };
        let line = serde_json::to_string(&header).map_err(|e| e.to_string())?;
        writeln!(file, "{line}").map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Recorder {
            file,
            path: path.into(),
            started: Instant::now(),
            compactor: Compactor::default(),
        })
    }

    /// Where it writes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// ms since the session started.
    pub fn now_ms(&self) -> u64 {
        self.started.elapsed().as_millis() as u64
    }

    /// Appends one entry, written through to the file, if the [`Compactor`] keeps it.
    ///
    /// # Errors
    ///
    /// If the file cannot be written.
    pub fn write(&mut self, entry: &Entry) -> Result<(), String> {
        if let Entry::Robot { msg, .. } = entry {
            if !self.compactor.keep(msg) {
                return Ok(());
            }
        }
        let line = serde_json::to_string(entry).map_err(|e| e.to_string())?;
        writeln!(self.file, "{line}").map_err(|e| format!("{}: {e}", self.path.display()))
    }
}

/// A recording read back.
#[derive(Clone, Debug)]
pub struct Recording {
    /// Its header.
    pub header: Header,
    /// Its messages, in order.
    pub entries: Vec<Entry>,
}

impl Recording {
    /// Reads `path`.
    ///
    /// # Errors
    ///
    /// `FILE:LINE:COLUMN: what` for the first line that is not an entry, or if the file cannot
    /// be read. A recording cut short by a crash (its last line incomplete) is read up to
    /// that line, which is reported as an error only if it is not the last.
    pub fn read(path: &Path) -> Result<Recording, String> {
        let f = File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut lines = BufReader::new(f).lines().enumerate().peekable();
        let at = |n: usize, e: &serde_json::Error| {
            format!("{}:{}:{}: {e}", path.display(), n + 1, e.column())
        };
        let header: Header = match lines.next() {
            Some((n, line)) => {
                let line = line.map_err(|e| format!("{}:{}: {e}", path.display(), n + 1))?;
                serde_json::from_str(&line).map_err(|e| {
                    format!(
                        "{}:{}:{}: not a station recording (its first line is no recording \
                         header: {e})",
                        path.display(),
                        n + 1,
                        e.column()
                    )
                })?
            }
            None => return Err(format!("{}:1:1: empty file, no header", path.display())),
        };
        if !FORMATS_READ.contains(&header.labyrint_recording) {
            return Err(format!(
                "{}:1:1: recording format {}, this station reads {:?}",
                path.display(),
                header.labyrint_recording,
                FORMATS_READ
            ));
        }
        let mut entries = Vec::new();
        while let Some((n, line)) = lines.next() {
            let line = line.map_err(|e| format!("{}:{}: {e}", path.display(), n + 1))?;
            if line.trim().is_empty() {
                continue;
            }
            match serde_json::from_str::<Entry>(&line) {
                Ok(e) => entries.push(e),
                // The last line of a crashed session may be cut: keep what came before.
                Err(e) if e.is_eof() && lines.peek().is_none() => break,
                Err(e) => return Err(at(n, &e)),
            }
        }
        Ok(Recording { header, entries })
    }
}
