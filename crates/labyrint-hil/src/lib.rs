//! # labyrint-hil
//!
//! Hardware in the loop: the Labyrint firmware ELF runs in simavr (through `avr-tester`) at
//! 20 MHz, coupled to the physics simulator's [`World`]:
//!
//! - every `T_s` of simulated chip time, the world's sensor frame goes into USART1 (the sensor
//!   module's link) and the buttons are set on PD4 (start) and PD5 (package loaded), active
//!   low;
//! - the motor duties are **measured from the PWM pins** PB3 (left) and PB4 (right) over one
//!   PWM period at the end of each sample, the directions read from PB0 and PB1; they drive the
//!   simulated motors;
//! - the firmware's status frames on USART0 give its state, task, phase, the cycles its last
//!   control step took (Timer1 ticks x 64) and the stack it never touched.

use avr_tester::AvrTester;
use labyrint_core::link::{status, Status, StatusReader, STATUS_SYNC};
use labyrint_core::robot::{MotorCommand, State};
use labyrint_core::Phase;
use labyrint_maze::Maze;
use labyrint_sim::physics::{Config, PhysicsRun, Report, World};
use std::path::Path;

/// SRAM of the ATmega1284P, bytes.
pub const SRAM_BYTES: u32 = 16 * 1024;
/// Cycles of one PWM period (Timer0 fast PWM, prescaler 8).
const PWM_PERIOD_CYCLES: u64 = 256 * 8;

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
    /// Status frames received.
    pub status_frames: u64,
    /// Status frames dropped for a bad CRC.
    pub status_dropped: u16,
}

impl HilRun {
    /// Peak stack: the SRAM minus static data (`data_bss`, from `avr-size`) minus the stack
    /// never touched.
    pub fn stack_peak_bytes(&self, data_bss: u32) -> u32 {
        SRAM_BYTES.saturating_sub(data_bss + self.stack_free_min as u32)
    }
}

/// Runs a whole mission: the firmware `elf` in simavr, the robot's body in the physics
/// simulator.
///
/// # Errors
///
/// If the ELF does not exist.
pub fn run(maze: &Maze, cfg: &Config, elf: &Path) -> Result<HilRun, String> {
    if !elf.is_file() {
        return Err(format!(
            "{}: no firmware ELF; build it with `cargo xtask firmware`",
            elf.display()
        ));
    }
    let mut avr = AvrTester::atmega1284p().with_clock_of_20_mhz().load(elf);
    let mut world = World::new(maze, cfg);
    let mut reader = StatusReader::new(STATUS_SYNC);
    let mut last: Option<Status> = None;
    let (mut max, mut sum, mut n) = (0u64, 0u64, 0u64);
    let mut stack_free_min = u16::MAX;
    // Let the firmware start up.
    avr.run_for_ms(1);
    loop {
        let inputs = world.inputs();
        avr.pins().pd4().set(!inputs.start);
        avr.pins().pd5().set(!inputs.loaded);
        avr.uart1().write(inputs.frame.to_bytes());
        // The sample period, less the PWM period measured at its end.
        avr.run_for_us(20_000 - PWM_PERIOD_CYCLES / 20);
        let cmds = measure_pwm(&mut avr);
        for b in avr.uart0().read::<Vec<u8>>() {
            if let Some(Ok(p)) = reader.push(b) {
                let s = status(&p);
                let cycles = s.step_ticks as u64 * 64;
                max = max.max(cycles);
                sum += cycles;
                n += 1;
                stack_free_min = stack_free_min.min(s.stack_free);
                last = Some(s);
            }
        }
        let s = last.unwrap_or_default();
        let over = world.report(Report {
            state: State::from_code(s.state).unwrap_or(State::Idle),
            phase: Phase::ALL
                .get(s.phase as usize)
                .copied()
                .unwrap_or(Phase::Explore),
            junction: s.junction,
        });
        if over {
            break;
        }
        world.advance(cmds);
    }
    let physics = world.finish(None, |_| false);
    Ok(HilRun {
        physics,
        cycles_per_step_max: max,
        cycles_per_step_mean: if n > 0 { sum as f64 / n as f64 } else { 0.0 },
        stack_free_min,
        status_frames: n,
        status_dropped: reader.dropped,
    })
}

/// Duties from the time PB3 and PB4 are high over one PWM period, directions from PB0, PB1.
fn measure_pwm(avr: &mut AvrTester) -> (MotorCommand, MotorCommand) {
    let (mut high_l, mut high_r, mut total) = (0u64, 0u64, 0u64);
    while total < PWM_PERIOD_CYCLES {
        let (l, r) = (avr.pins().pb3().is_high(), avr.pins().pb4().is_high());
        let c = avr.run().as_cycles();
        high_l += c * l as u64;
        high_r += c * r as u64;
        total += c;
    }
    let duty = |high: u64| ((high * 256 + total / 2) / total).min(255) as u8;
    let (dl, dr) = (avr.pins().pb0().is_high(), avr.pins().pb1().is_high());
    (
        MotorCommand {
            duty: duty(high_l),
            forward: dl,
        },
        MotorCommand {
            duty: duty(high_r),
            forward: dr,
        },
    )
}

/// Cycle counts of the chip benchmarks (`firmware/labyrint-firmware/src/bin/avr-bench.rs`):
/// for each benchmark id, the cycles of each measured pulse.
#[derive(Clone, Debug, Default)]
pub struct BenchCycles {
    /// `(id, cycles of each pulse)`, in the order the benchmarks ran.
    pub runs: Vec<(u8, Vec<u64>)>,
}

impl BenchCycles {
    /// The pulses of benchmark `id`.
    pub fn of(&self, id: u8) -> &[u64] {
        self.runs
            .iter()
            .find(|(i, _)| *i == id)
            .map_or(&[], |(_, v)| v.as_slice())
    }
}

/// Runs the benchmark ELF in simavr and counts the cycles of every PA0 pulse.
///
/// # Errors
///
/// If the ELF is missing or the benchmarks do not finish within `max_cycles`.
pub fn bench(elf: &Path, max_cycles: u64) -> Result<BenchCycles, String> {
    if !elf.is_file() {
        return Err(format!(
            "{}: no benchmark ELF; build it with `cargo xtask firmware`",
            elf.display()
        ));
    }
    let mut avr = AvrTester::atmega1284p().with_clock_of_20_mhz().load(elf);
    let mut out = BenchCycles::default();
    let (mut high, mut start, mut now) = (false, 0u64, 0u64);
    let id_pins = |avr: &mut AvrTester| {
        let mut p = avr.pins();
        p.pa1().is_high() as u8
            | (p.pa2().is_high() as u8) << 1
            | (p.pa3().is_high() as u8) << 2
            | (p.pa4().is_high() as u8) << 3
    };
    while now < max_cycles {
        let step = avr.run().as_cycles();
        now += step;
        let pin = avr.pins().pa0().is_high();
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
        } else if let Some((_, v)) = out.runs.iter_mut().find(|(i, _)| *i == id) {
            v.push(now - start);
        } else {
            out.runs.push((id, vec![now - start]));
        }
    }
    Err(format!(
        "benchmarks did not finish within {max_cycles} cycles"
    ))
}
