//! # labyrint-hil
//!
//! Hardware in the loop: the Labyrint firmware ELF runs in simavr at 20 MHz, coupled to the
//! physics simulator's [`World`]:
//!
//! - every `T_s` of simulated chip time, the world's sensor frame goes into USART1 (the sensor
//!   module's link) and the buttons are set on PD4 (start) and PD5 (package loaded), active
//!   low;
//! - the motor duties are **measured from the PWM pins** PB3 (left) and PB4 (right) over one
//!   PWM period at the end of each sample, the directions read from PB0 and PB1; they drive the
//!   simulated motors;
//! - the firmware's telemetry on USART0 (the ground station's protocol, `labyrint-proto`)
//!   gives its state and phase, and, in the `Chip` frame that ends every step, the cycles the
//!   step took (Timer1 ticks x 64), the whole previous tick, the overruns, missed ticks and
//!   dropped frames the chip counted, the stack never touched and the junction edges; the
//!   frames' sequence numbers show any frame lost on the way ([`HilRun::status_frames_gaps`]);
//!   commands can go the other way ([`Session::step`]), so the ground station can drive the
//!   firmware.
//!
//! The chip is [`Chip`], a thin layer on `simavr-ffi` ([`chip`]): where the firmware sleeps
//! between ticks, simavr jumps to the next timer or USART event, as the sleeping chip does,
//! so only the cycles the chip executes cost time.

pub mod chip;
pub use chip::{Chip, Halt};
use labyrint_core::control::robot::{MotorCommand, State};
use labyrint_core::link::remote::brief_message;
use labyrint_core::Phase;
use labyrint_maze::Maze;
use labyrint_proto::{encode, Decoder, ToPc, MAX_FRAME};
use labyrint_sim::physics::{Config, PhysicsRun, Report, World};
use std::path::Path;

/// SRAM of the ATmega1284P, bytes.
pub const SRAM_BYTES: u32 = 16 * 1024;
/// Cycles of one PWM period (Timer0 fast PWM, prescaler 8).
const PWM_PERIOD_CYCLES: u64 = 256 * 8;
/// Timer0's control register A and compare registers, data-space addresses (ATmega1284P).
const TCCR0A: u16 = 0x44;
const OCR0A: u16 = 0x47;
const OCR0B: u16 = 0x48;
/// Cycles of one sample `T_s` (20 ms).
const SAMPLE_CYCLES: u64 = Chip::HZ as u64 / 50;
/// Cycles the chip runs before the world's first sample (10 ms of start-up).
const START_CYCLES: u64 = Chip::HZ as u64 / 100;

/// The result of a hardware-in-the-loop run.
#[derive(Clone, Debug)]
pub struct HilRun {
    /// The physics side of the run, as `labyrint run` reports it.
    pub physics: PhysicsRun,
    /// The longest control step the firmware reported, CPU cycles.
    pub cycles_per_step_max: u64,
    /// The mean control step, CPU cycles.
    pub cycles_per_step_mean: f64,
    /// The least stack the firmware ever had left, bytes.
    pub stack_free_min: u16,
    /// Control steps reported (their `Chip` frames).
    pub status_frames: u64,
    /// Telemetry frames dropped as malformed.
    pub status_dropped: u16,
    /// Telemetry frames missing between good ones, by their sequence numbers.
    pub status_frames_gaps: u32,
    /// The longest whole tick the chip measured, CPU cycles: from the tick's start to the end
    /// of all its main loop did (commands, frame, step, motors, telemetry, stack check).
    pub tick_max_cycles: u64,
    /// Ticks whose work ran into the next tick's period, as the chip counted them.
    pub tick_overruns: u32,
    /// Timer periods with no step at all, as the chip counted them.
    pub ticks_missed: u32,
    /// Telemetry frames the chip dropped for want of room in its send ring.
    pub frames_dropped: u32,
    /// The chip's reset cause (MCUSR at boot).
    pub reset_cause: u8,
    /// Sensor-link frames that failed their CRC on the chip.
    pub sensor_corrupt: u32,
    /// Ticks that came without a sensor-link frame on the chip.
    pub sensor_lost: u32,
    /// Sensor-link bytes the session corrupted on the way ([`Session::corrupt_link`]).
    pub bytes_corrupted: u64,
    /// Cycles the chip ran, sleeping or not: the simulated chip time at 20 MHz.
    pub chip_cycles: u64,
}

impl HilRun {
    /// Peak stack: the SRAM minus static data (`data_bss`, from `avr-size`) minus the stack
    /// never touched.
    pub fn stack_peak_bytes(&self, data_bss: u32) -> u32 {
        SRAM_BYTES.saturating_sub(data_bss + self.stack_free_min as u32)
    }
}

/// The firmware in simavr and the robot's body in the physics world, one sample at a time.
pub struct Session<'a> {
    avr: Chip,
    world: World<'a>,
    decoder: Decoder<ToPc>,
    state: State,
    phase: Phase,
    junction: (bool, bool),
    max: u64,
    sum: u64,
    n: u64,
    stack_free_min: u16,
    tick_max: u64,
    overruns: u32,
    missed: u32,
    dropped: u32,
    reset_cause: u8,
    sensor_corrupt: u32,
    sensor_lost: u32,
    /// Share of sensor-link bytes replaced by a random one, and the stream it draws from.
    corrupt: Option<(f64, labyrint_maze::Rng)>,
    bytes_corrupted: u64,
    /// Samples run.
    samples: u64,
    /// Bytes for USART0 before the first sample's: the briefing's frame, if it tells the
    /// robot anything (as a ground station would send it before the start).
    brief: Vec<u8>,
    /// The duties and directions measured at the end of the last sample.
    cmds: (MotorCommand, MotorCommand),
}

impl<'a> Session<'a> {
    /// Loads `elf` and lets it start up.
    ///
    /// # Errors
    ///
    /// If the ELF does not exist.
    pub fn new(maze: &'a Maze, cfg: &Config, elf: &Path) -> Result<Session<'a>, String> {
        let mut avr = Chip::load(elf)?;
        // Start-up: the stack is painted (about 3 ms) before the USARTs are on.
        avr.run_for(START_CYCLES);
        let mut brief = Vec::new();
        if let Some((goal, bounds)) = cfg.brief.told_goal(maze) {
            let mut buf = [0u8; MAX_FRAME];
            let n = encode(&brief_message(&goal, bounds), 0, &mut buf);
            brief.extend_from_slice(&buf[..n]);
        }
        Ok(Session {
            avr,
            world: World::new(maze, cfg),
            decoder: Decoder::new(),
            state: State::Idle,
            phase: Phase::Explore,
            junction: (false, false),
            max: 0,
            sum: 0,
            n: 0,
            stack_free_min: u16::MAX,
            tick_max: 0,
            overruns: 0,
            missed: 0,
            dropped: 0,
            reset_cause: 0,
            sensor_corrupt: 0,
            sensor_lost: 0,
            corrupt: None,
            bytes_corrupted: 0,
            samples: 0,
            brief,
            cmds: Default::default(),
        })
    }

    /// From now on, each sensor-link byte is replaced by a random byte with probability
    /// `share` (seeded: the same seed, the same bytes hit).
    pub fn corrupt_link(&mut self, share: f64, seed: u64) {
        self.corrupt = Some((share, labyrint_maze::Rng::new(seed ^ 0xC0DE_BAD5)));
    }

    /// One sample `T_s`: `pc` into USART0 (commands from the ground station), the world's
    /// sensor frame into USART1, the buttons on their pins (the world's hand presses them
    /// when `world_buttons`, else they stay released and only the PC's commands start the
    /// mission); 20 ms of chip time; the duties measured and the world advanced. The bytes
    /// the firmware sent on USART0 are appended to `telemetry`. Returns whether the world's
    /// run is over.
    pub fn step(&mut self, pc: &[u8], world_buttons: bool, telemetry: &mut Vec<u8>) -> bool {
        let inputs = self.world.inputs();
        let avr = &mut self.avr;
        avr.set_pin('D', 4, !(world_buttons && inputs.start));
        avr.set_pin('D', 5, !(world_buttons && inputs.loaded));
        if !self.brief.is_empty() {
            avr.uart_write(0, &std::mem::take(&mut self.brief));
        }
        avr.uart_write(0, pc);
        let mut bytes = inputs.frame.to_bytes();
        if let Some((share, rng)) = &mut self.corrupt {
            for b in &mut bytes {
                if rng.chance(*share) {
                    *b = rng.below(256) as u8;
                    self.bytes_corrupted += 1;
                }
            }
        }
        avr.uart_write(1, &bytes);
        // The sample period, less the PWM period measured at its end; sample `k` ends at
        // chip time `START + (k + 1) T_s`, so what a sleep runs past the end of the PWM
        // period comes off the next sample and chip time keeps step with the world's.
        self.samples += 1;
        let end = START_CYCLES + self.samples * SAMPLE_CYCLES;
        avr.run_until(end - PWM_PERIOD_CYCLES);
        let cmds = measure_pwm(avr);
        self.cmds = cmds;
        let out = avr.uart_read(0);
        for &b in &out {
            if let Some(p) = self.decoder.push(b) {
                match p.msg {
                    ToPc::Status { state, phase, .. } => {
                        self.state = State::from_code(state).unwrap_or(State::Idle);
                        self.phase = Phase::ALL
                            .get(phase as usize)
                            .copied()
                            .unwrap_or(Phase::Explore);
                    }
                    ToPc::Chip {
                        step_ticks,
                        stack_free,
                        junction_left,
                        junction_right,
                        tick_cycles,
                        tick_max_cycles,
                        tick_overruns,
                        ticks_missed,
                        frames_dropped,
                        reset_cause,
                        sensor_corrupt,
                        sensor_lost,
                    } => {
                        let cycles = step_ticks as u64 * 64;
                        self.max = self.max.max(cycles);
                        self.sum += cycles;
                        self.n += 1;
                        self.stack_free_min = self.stack_free_min.min(stack_free);
                        self.junction = (junction_left, junction_right);
                        // The chip's own maximum, and the ticks as they come (a frame lost
                        // would not lose a long tick).
                        self.tick_max = self
                            .tick_max
                            .max(tick_max_cycles as u64)
                            .max(tick_cycles as u64);
                        // Counts since reset: the latest is the total.
                        self.overruns = self.overruns.max(tick_overruns as u32);
                        self.missed = self.missed.max(ticks_missed as u32);
                        self.dropped = self.dropped.max(frames_dropped as u32);
                        self.reset_cause = reset_cause;
                        self.sensor_corrupt = self.sensor_corrupt.max(sensor_corrupt as u32);
                        self.sensor_lost = self.sensor_lost.max(sensor_lost as u32);
                    }
                    _ => {}
                }
            }
        }
        telemetry.extend_from_slice(&out);
        let over = self.world.report(Report {
            state: self.state,
            phase: self.phase,
            junction: std::mem::take(&mut self.junction),
        }) || self.avr.halted().is_some();
        if !over {
            self.world.advance(cmds);
        }
        over
    }

    /// The motor commands measured on the pins at the end of the last sample (left,
    /// right).
    pub fn commands(&self) -> (MotorCommand, MotorCommand) {
        self.cmds
    }

    /// The run so far, as a whole mission's result.
    pub fn finish(self) -> HilRun {
        HilRun {
            physics: self
                .world
                .finish(self.avr.halted().map(|h| h.to_string()), |_| false),
            cycles_per_step_max: self.max,
            cycles_per_step_mean: if self.n > 0 {
                self.sum as f64 / self.n as f64
            } else {
                0.0
            },
            stack_free_min: self.stack_free_min,
            status_frames: self.n,
            status_dropped: self.decoder.stats().dropped().min(u16::MAX as u32) as u16,
            status_frames_gaps: self.decoder.stats().seq_gaps,
            tick_max_cycles: self.tick_max,
            tick_overruns: self.overruns,
            ticks_missed: self.missed,
            frames_dropped: self.dropped,
            reset_cause: self.reset_cause,
            sensor_corrupt: self.sensor_corrupt,
            sensor_lost: self.sensor_lost,
            bytes_corrupted: self.bytes_corrupted,
            chip_cycles: self.avr.cycles(),
        }
    }
}

/// Runs a whole mission: the firmware `elf` in simavr, the robot's body in the physics
/// simulator, the buttons pressed by the world's hand.
///
/// # Errors
///
/// If the ELF does not exist.
pub fn run(maze: &Maze, cfg: &Config, elf: &Path) -> Result<HilRun, String> {
    let mut s = Session::new(maze, cfg, elf)?;
    let mut sink = Vec::new();
    while !s.step(&[], true, &mut sink) {
        sink.clear();
    }
    Ok(s.finish())
}

/// Duties from the time PB3 and PB4 are high over the PWM period from now, directions from
/// PB0, PB1.
fn measure_pwm(avr: &mut Chip) -> (MotorCommand, MotorCommand) {
    avr.window_start();
    let start = avr.cycles();
    avr.run_for(PWM_PERIOD_CYCLES);
    let [high_l, high_r] = avr.high_cycles_until(start + PWM_PERIOD_CYCLES);
    let duty =
        |high: u64| ((high * 256 + PWM_PERIOD_CYCLES / 2) / PWM_PERIOD_CYCLES).min(255) as u8;
    // A compare register at MAX in fast PWM, non-inverting (COM0x = 10, WGM0 = 11): the data
    // sheet keeps the pin high all the period, where simavr clears it at the overflow (see
    // `chip`). Without this a full duty read as 0: at a run speed of 540 mm/s the PD law's
    // correction took a wheel to 255 and the chip's robot spun into the wall.
    let tccr0a = avr.data(TCCR0A);
    let fast_pwm = tccr0a & 0b11 == 0b11;
    let at_max = |ocr: u16, com_shift: u8| {
        fast_pwm && (tccr0a >> com_shift) & 0b11 == 0b10 && avr.data(ocr) == 255
    };
    let (max_l, max_r) = (at_max(OCR0A, 6), at_max(OCR0B, 4));
    let (dl, dr) = (avr.pin('B', 0), avr.pin('B', 1));
    (
        MotorCommand {
            duty: if max_l { 255 } else { duty(high_l) },
            forward: dl,
        },
        MotorCommand {
            duty: if max_r { 255 } else { duty(high_r) },
            forward: dr,
        },
    )
}

/// The static RAM of an ELF, `.data + .bss`, as `avr-size -A` measures it.
///
/// # Errors
///
/// If `avr-size` is missing or fails, or prints no readable `.data` or `.bss` size.
pub fn static_ram(elf: &std::path::Path) -> Result<u32, String> {
    let out = std::process::Command::new("avr-size")
        .arg("-A")
        .arg(elf)
        .output()
        .map_err(|e| format!("cannot run avr-size ({e}): install binutils-avr"))?;
    if !out.status.success() {
        return Err(format!(
            "avr-size -A {} failed: {}",
            elf.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let size = |name: &str| -> Result<u32, String> {
        text.lines()
            .find_map(|l| {
                let mut f = l.split_whitespace();
                (f.next() == Some(name)).then(|| f.next()?.parse().ok())?
            })
            .ok_or_else(|| format!("avr-size printed no size of {name} for {}", elf.display()))
    };
    Ok(size(".data")? + size(".bss")?)
}

/// Cycle counts of the chip benchmarks (`firmware/labyrint-firmware/src/bin/avr-bench.rs`):
/// for each benchmark id, the cycles of each measured pulse.
#[derive(Clone, Debug, Default)]
pub struct BenchCycles {
    /// Every pulse in the order it came: `(id, cycles)`.
    pub pulses: Vec<(u8, u64)>,
}

impl BenchCycles {
    /// The cycles of each pulse of benchmark `id`, in order.
    pub fn of(&self, id: u8) -> Vec<u64> {
        self.pulses
            .iter()
            .filter(|(i, _)| *i == id)
            .map(|&(_, c)| c)
            .collect()
    }
}

/// Runs the benchmark ELF in simavr and counts the cycles of every PA0 pulse.
///
/// # Errors
///
/// If the ELF is missing or the benchmarks do not finish within `max_cycles`.
pub fn bench(elf: &Path, max_cycles: u64) -> Result<BenchCycles, String> {
    let mut avr = Chip::load(elf)?;
    let mut out = BenchCycles::default();
    let (mut high, mut start, mut now) = (false, 0u64, 0u64);
    let id_pins =
        |avr: &mut Chip| (1..=4).fold(0u8, |id, bit| id | (avr.pin('A', bit) as u8) << (bit - 1));
    while now < max_cycles {
        let step = avr.run();
        if step == 0 {
            return Err(format!(
                "the benchmark chip halted ({:?}) after {now} cycles",
                avr.halted()
            ));
        }
        now += step;
        let pin = avr.pin('A', 0);
        if pin == high {
            // The last benchmark done: the number 15 stands on the id pins.
            if !high && now % 1024 < step && id_pins(&mut avr) == 15 {
                return Ok(out);
            }
            continue;
        }
        high = pin;
        let id = id_pins(&mut avr);
        if high {
            start = now;
        } else {
            out.pulses.push((id, now - start));
        }
    }
    Err(format!(
        "benchmarks did not finish within {max_cycles} cycles"
    ))
}
