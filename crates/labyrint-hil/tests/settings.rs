//! Settings saved on the robot, in simavr: the firmware's EEPROM blank, valid and damaged,
//! and a value saved from the station surviving a reset of the chip (the station's `Reboot`:
//! the firmware stops feeding its watchdog; simavr keeps the EEPROM over the reset, as the
//! chip does).
//!
//! Needs the firmware ELFs (`cargo xtask firmware`): the release one, and the `inject` one,
//! built with feature `inject-corrupt-save` (a saved block lands with a byte damaged).

use labyrint_hil::Session;
use labyrint_maze::{parse_file, Maze};
use labyrint_proto::{encode, Decoder, ToPc, ToRobot, MAX_FRAME};
use labyrint_sim::physics::Config;
use std::path::Path;

mod common;
use common::firmware;

fn maze() -> Maze {
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mazes/tsea56/tsea56-000.maze");
    parse_file(&file).unwrap()
}

/// What the firmware last said of its settings, its gains, and its reset cause.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
struct Seen {
    source: Option<u8>,
    saving: bool,
    k_p: Option<i16>,
    k_d: Option<i16>,
    run_speed: Option<u16>,
    /// Acceleration, braking, turn duty.
    profile: Option<(u16, u16, u8)>,
    reset_cause: Option<u8>,
}

/// A station talking to the chip: commands in, the telemetry read.
struct Station<'a> {
    session: Session<'a>,
    decoder: Decoder<ToPc>,
    seq: u8,
    seen: Seen,
}

impl<'a> Station<'a> {
    fn new(maze: &'a Maze, elf: &Path) -> Station<'a> {
        let cfg = Config {
            time_limit_s: 600.0,
            ..Config::default()
        };
        Station {
            session: Session::new(maze, &cfg, elf).unwrap(),
            decoder: Decoder::new(),
            seq: 0,
            seen: Seen::default(),
        }
    }

    /// `ticks` samples, `cmd` sent with the first; what was seen since.
    fn run(&mut self, cmd: Option<ToRobot>, ticks: u32) -> Seen {
        let mut pc = Vec::new();
        if let Some(c) = cmd {
            let mut buf = [0u8; MAX_FRAME];
            let n = encode(&c, self.seq, &mut buf);
            self.seq = self.seq.wrapping_add(1);
            pc.extend_from_slice(&buf[..n]);
        }
        for t in 0..ticks {
            let mut tele = Vec::new();
            // Heartbeats keep the link alive; the robot stays idle (no buttons).
            let bytes = if t == 0 { pc.clone() } else { Vec::new() };
            self.session.step(&bytes, false, &mut tele);
            for b in tele {
                if let Some(p) = self.decoder.push(b) {
                    match p.msg {
                        ToPc::Settings { source, saving } => {
                            self.seen.source = Some(source);
                            self.seen.saving = saving;
                        }
                        ToPc::Gains {
                            k_p,
                            k_d,
                            run_speed_mm_s,
                            accel_mm_s2,
                            brake_mm_s2,
                            turn_duty,
                            ..
                        } => {
                            self.seen.k_p = Some(k_p);
                            self.seen.k_d = Some(k_d);
                            self.seen.run_speed = Some(run_speed_mm_s);
                            self.seen.profile = Some((accel_mm_s2, brake_mm_s2, turn_duty));
                        }
                        ToPc::Chip { reset_cause, .. } => self.seen.reset_cause = Some(reset_cause),
                        _ => {}
                    }
                }
            }
        }
        self.seen
    }

    /// A reset by the station's word: the chip resets within the watchdog's 250 ms and boots
    /// again (the telemetry starts afresh, its sequence numbers too).
    fn reboot(&mut self) -> Seen {
        self.run(Some(ToRobot::Reboot), 25);
        self.seen = Seen::default();
        self.run(None, 30)
    }
}

/// Watchdog reset, in MCUSR.
const WDRF: u8 = 1 << 3;

#[test]
fn a_blank_eeprom_gives_the_defaults_and_a_save_survives_a_reset() {
    let maze = maze();
    let mut st = Station::new(&maze, &firmware("release"));
    // Blank: the defaults (the built-in robot's gains), and said so.
    let s = st.run(None, 30);
    assert_eq!(s.source, Some(0), "{s:?}");
    assert_eq!((s.k_p, s.k_d), (Some(320), Some(600)), "{s:?}");
    assert_eq!(s.run_speed, Some(540), "{s:?}");
    // Tuned, then saved.
    st.run(Some(ToRobot::SetGains { k_p: 480, k_d: 900 }), 5);
    let s = st.run(Some(ToRobot::SetRunSpeed { mm_s: 500 }), 5);
    assert_eq!(s.run_speed, Some(500), "{s:?}");
    assert_eq!(s.profile, Some((600, 900, 90)), "{s:?}");
    let s = st.run(
        Some(ToRobot::SetProfile {
            accel_mm_s2: 1200,
            brake_mm_s2: 1500,
            turn_duty: 110,
        }),
        // A new profile is reported with the next periodic `Gains` (every 25 ticks).
        30,
    );
    assert_eq!(s.profile, Some((1200, 1500, 110)), "{s:?}");
    // A byte a tick: the 22-byte block in 0.44 s.
    let s = st.run(Some(ToRobot::SaveSettings), 25);
    assert_eq!(s.source, Some(1), "{s:?}");
    assert!(!s.saving, "written within 25 ticks: {s:?}");
    // A reset: the saved gains are loaded (valid EEPROM), and the cause was the watchdog.
    let s = st.reboot();
    assert_eq!(s.reset_cause.map(|c| c & WDRF), Some(WDRF), "{s:?}");
    assert_eq!(s.source, Some(1), "{s:?}");
    assert_eq!((s.k_p, s.k_d), (Some(480), Some(900)), "{s:?}");
    assert_eq!(s.run_speed, Some(500), "{s:?}");
    assert_eq!(s.profile, Some((1200, 1500, 110)), "{s:?}");
    // Restore defaults: at once, and after a reset (the saved block erased).
    let s = st.run(Some(ToRobot::RestoreDefaults), 10);
    assert_eq!((s.source, s.k_p), (Some(3), Some(320)), "{s:?}");
    let s = st.reboot();
    assert_eq!(
        (s.source, s.k_p, s.k_d),
        (Some(0), Some(320), Some(600)),
        "{s:?}"
    );
}

#[test]
fn a_damaged_block_is_refused_at_boot() {
    let maze = maze();
    // This firmware's saves land with their last byte damaged.
    let mut st = Station::new(&maze, &firmware("inject"));
    st.run(Some(ToRobot::SetGains { k_p: 480, k_d: 900 }), 5);
    st.run(Some(ToRobot::SaveSettings), 10);
    let s = st.reboot();
    assert_eq!(s.source, Some(2), "damaged: {s:?}");
    assert_eq!(
        (s.k_p, s.k_d),
        (Some(320), Some(600)),
        "the defaults: {s:?}"
    );
}
