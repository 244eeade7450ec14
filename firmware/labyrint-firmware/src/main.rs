//! # labyrint-firmware
//!
//! The Labyrint control module on the ATmega1284P (20 MHz, 16 KB SRAM). Everything it decides
//! is `labyrint_core::Robot::step`, called through `labyrint_core::control::hal::control_step`; this file
//! implements the core's `Hardware` trait on the chip's registers and only moves bytes and bits:
//!
//! | what | where |
//! | --- | --- |
//! | tick `T_s` = 20 ms | Timer1 CTC, prescaler 64, `OCR1A` = 6249; its compare-match interrupt counts the periods; between ticks the main loop sleeps (idle mode: timers and USARTs run, any interrupt wakes it) |
//! | motors | Timer0 fast PWM: `OC0A` = PB3 left, `OC0B` = PB4 right (9.8 kHz); direction PB0 left, PB1 right (high = forward) |
//! | sensor module | USART1 (PD2 RXD1), 250 kbaud 8N1, `labyrint_core::link::sensor` sensor frames with CRC-8; the receive interrupt fills a 64-byte ring |
//! | PC link (Bluetooth serial) | USART0 (PD0 RXD0, PD1 TXD0), 250 kbaud 8N1, the ground station's protocol (`labyrint-proto`, through `labyrint_core::link::remote`): commands in (the receive interrupt fills a 64-byte ring, so nothing is lost while a step runs), telemetry out every step through a 256-byte ring sent by the data-register-empty interrupt (the step does not wait for the line) |
//! | buttons | PD4 autonomous start, PD5 package loaded; active low with pull-ups |
//! | status LED | PC0: on while a mission runs |
//! | watchdog | 250 ms, fed only from the main loop; the station's `Reboot` stops the feeding |
//! | EEPROM | the settings block at address 0 (`labyrint_core::control::settings`): read at boot (a blank or damaged one gives the compiled-in robot's defaults, and the station is told which), written a byte a tick (the block in 0.4 s) on "Save to robot" ([`eeprom`]) |
//! | panic | motors off (duties 0), then the watchdog resets the chip |
//!
//! Stack measurement: at reset the free RAM between the end of `.bss` and the stack pointer is
//! painted with `0xAA`; every step checks a slice of it ([`StackWatch`]) and reports how much
//! was never overwritten.
//!
//! Timing, measured so that it cannot wrap: the period count of the Timer1 interrupt and
//! `TCNT1` together give the time since any tick's start ([`Chip::since`]), so a tick that
//! runs over one or many periods is measured as long as it was. Every tick's whole time (from
//! its period's start to the end of all the main loop did in it), the longest, the overruns
//! (ticks that ran into the next period) and the missed periods (no step at all) go out in the
//! next step's `Chip` frame, with the telemetry frames dropped for want of room.
//!
//! Feature `inject-overrun` (tests only): tick 300 busy-waits 500,000 cycles more, so that the
//! checks of the whole tick can be seen to fail (`cargo xtask firmware` builds it as profile
//! `inject`).
#![no_std]
#![no_main]
// The interrupts (avr-device's `interrupt` attribute) and the `sei; sleep` pair (inline
// assembly on AVR); the build already runs with RUSTC_BOOTSTRAP for build-std.
#![feature(abi_avr_interrupt, asm_experimental_arch)]

mod eeprom;
mod ring;
use eeprom::Eeprom;
use ring::Ring;

use avr_device::atmega1284p::Peripherals;
use avr_device::interrupt::{self, Mutex};
use core::cell::Cell;
use labyrint_core::control::hal::{control_step, ChipStats, Hardware, PcLink};
use labyrint_core::control::robot::io::built;
use labyrint_core::control::robot::{MotorCommand, Params, Robot};
use labyrint_core::control::settings;
use labyrint_core::link::remote::RemoteLink;
use labyrint_core::link::sensor::{sensor_frame, SensorReader, SENSOR_SYNC};
use labyrint_core::{Mission, SensorFrame, StopRule, Strategy};

/// Timer1 ticks of one `T_s` (20 MHz / 64 = 312.5 kHz, 20 ms = 6250).
const TICKS_PER_STEP: u16 = 6250;
/// Baud-rate register for 250 kbaud with U2X at 20 MHz: 20e6 / (8 * 250e3) - 1.
const UBRR: u16 = 9;
/// Stack paint.
const PAINT: u8 = 0xAA;
/// Painted bytes checked per tick: the whole painted area (some 11.5 KB) in 90 ticks (1.8 s),
/// at some 7 cycles a byte (the whole scan every tick cost about 110,000).
const STACK_SLICE: usize = 128;

extern "C" {
    static mut __bss_end: u8;
}

/// Bytes from the PC, filled by the USART0 receive interrupt, drained by the main loop.
static PC_RX: Ring<64> = Ring::new();
/// Bytes to the PC, filled by the main loop a whole frame at a time, sent by the USART0
/// data-register-empty interrupt: the telemetry (about 130 bytes a step, 5 ms at 250 kbaud)
/// goes out while the next step computes.
static PC_TX: Ring<256> = Ring::new();

/// UCSR0B: receive interrupt, data-register-empty interrupt, receiver, transmitter.
const UCSR0B_IDLE: u8 = 0b1001_1000;
const UCSR0B_SENDING: u8 = 0b1011_1000;

/// Timer1 periods since reset, counted by its compare-match interrupt.
static PERIODS: Mutex<Cell<u32>> = Mutex::new(Cell::new(0));
/// No tick yet: a count the timer reaches only after 2.7 years.
const NO_PERIOD: u32 = u32::MAX;

#[avr_device::interrupt(atmega1284p)]
fn TIMER1_COMPA() {
    interrupt::free(|cs| {
        let p = PERIODS.borrow(cs);
        p.set(p.get().wrapping_add(1));
    });
}

#[avr_device::interrupt(atmega1284p)]
fn USART0_UDRE() {
    // SAFETY: the USART0 registers are written here and, with interrupts off, by `send_pc`.
    let usart = unsafe { &*avr_device::atmega1284p::USART0::ptr() };
    match PC_TX.pop() {
        Some(b) => {
            usart.udr0().write(|w| unsafe { w.bits(b) });
        }
        None => {
            usart.ucsr0b().write(|w| unsafe { w.bits(UCSR0B_IDLE) });
        }
    }
}
/// Bytes from the sensor module, filled by the USART1 receive interrupt: a frame (20 bytes)
/// that comes while a step runs is kept whole.
static SENSOR_RX: Ring<64> = Ring::new();

#[avr_device::interrupt(atmega1284p)]
fn USART0_RX() {
    // SAFETY: reading UDR0 in its own interrupt; nothing else reads it.
    let b = unsafe {
        (*avr_device::atmega1284p::USART0::ptr())
            .udr0()
            .read()
            .bits()
    };
    PC_RX.push(&[b]);
}

#[avr_device::interrupt(atmega1284p)]
fn USART1_RX() {
    // SAFETY: reading UDR1 in its own interrupt; nothing else reads it.
    let b = unsafe {
        (*avr_device::atmega1284p::USART1::ptr())
            .udr1()
            .read()
            .bits()
    };
    SENSOR_RX.push(&[b]);
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // Motors off first, whatever happened.
    // SAFETY: the panic handler owns the chip from here on; nothing else runs.
    let dp = unsafe { Peripherals::steal() };
    dp.TC0.ocr0a().write(|w| unsafe { w.bits(0) });
    dp.TC0.ocr0b().write(|w| unsafe { w.bits(0) });
    loop {}
}

/// Paints the free RAM so that the stack's high-water mark can be measured.
///
/// Never inlined: its own frame then lies below `main`'s, so painting below its locals cannot
/// reach `main`'s. (Inlined, it painted over `main`'s locals, which LLVM is free to set up
/// before the call: the PC link's state came out garbled.)
#[inline(never)]
fn paint_stack() -> usize {
    // A local's address is just below the stack pointer here.
    let marker = 0u8;
    let sp = core::hint::black_box(&marker) as *const u8 as usize;
    let top = sp - 16;
    // SAFETY: the bytes between the end of .bss and just below the current stack pointer are
    // unused at this point; only they are written.
    unsafe {
        let mut p = core::ptr::addr_of_mut!(__bss_end);
        while (p as usize) < top {
            p.write_volatile(PAINT);
            p = p.add(1);
        }
    }
    top
}

/// The stack's low-water mark, found a slice at a time.
///
/// `mark` is the lowest address found overwritten (at first the top of the painted area);
/// each tick checks [`STACK_SLICE`] bytes from `cursor` up, and starts again from the bottom
/// when it reaches the mark or finds a byte overwritten below it. A byte once overwritten
/// stays so, so the mark reaches the deepest the stack has been within 90 ticks.
struct StackWatch {
    bottom: usize,
    mark: usize,
    cursor: usize,
}

impl StackWatch {
    /// After [`paint_stack`]: the painted area from the end of `.bss` up to `top`.
    fn new(top: usize) -> StackWatch {
        let bottom = core::ptr::addr_of!(__bss_end) as usize;
        StackWatch {
            bottom,
            mark: top,
            cursor: bottom,
        }
    }

    /// Checks the next slice; returns the bytes never overwritten (below the mark).
    fn check(&mut self) -> u16 {
        let end = (self.cursor + STACK_SLICE).min(self.mark);
        let mut found = false;
        for p in self.cursor..end {
            // SAFETY: reads only, of RAM between the end of .bss and the mark, which lies
            // below every stack frame but the deepest the stack has reached.
            if unsafe { (p as *const u8).read_volatile() } != PAINT {
                self.mark = p;
                found = true;
                break;
            }
        }
        self.cursor = if found || end >= self.mark {
            self.bottom
        } else {
            end
        };
        (self.mark - self.bottom).min(u16::MAX as usize) as u16
    }
}

#[avr_device::entry]
fn main() -> ! {
    let painted_top = paint_stack();
    let dp = Peripherals::take().unwrap();
    // Why the chip reset (bit 0 power-on, 1 external, 2 brown-out, 3 watchdog, 4 JTAG), for
    // the station; cleared, so that the next reset says its own.
    let reset_cause = dp.CPU.mcusr().read().bits();
    dp.CPU.mcusr().write(|w| unsafe { w.bits(0) });
    // Watchdog: 250 ms (WDE | WDP2: 32K cycles of its 128 kHz oscillator), reset mode.
    avr_device::asm::wdr();
    dp.WDT.wdtcsr().write(|w| unsafe { w.bits(0x18) });
    dp.WDT.wdtcsr().write(|w| unsafe { w.bits(0x08 | 0x04) });
    // Ports: PB0, PB1 direction, PB3, PB4 PWM out; PC0 LED; PD4, PD5 buttons with pull-ups;
    // PD1 TXD0, PD3 TXD1 outputs.
    dp.PORTB.ddrb().write(|w| unsafe { w.bits(0b0001_1011) });
    dp.PORTC.ddrc().write(|w| unsafe { w.bits(0b0000_0001) });
    dp.PORTD.ddrd().write(|w| unsafe { w.bits(0b0000_1010) });
    dp.PORTD.portd().write(|w| unsafe { w.bits(0b0011_0000) });
    // Timer0: fast PWM, non-inverting on OC0A and OC0B, prescaler 8.
    dp.TC0.tccr0a().write(|w| unsafe { w.bits(0b1010_0011) });
    dp.TC0.tccr0b().write(|w| unsafe { w.bits(0b0000_0010) });
    dp.TC0.ocr0a().write(|w| unsafe { w.bits(0) });
    dp.TC0.ocr0b().write(|w| unsafe { w.bits(0) });
    // Timer1: CTC on OCR1A, prescaler 64.
    dp.TC1.tccr1a().write(|w| unsafe { w.bits(0) });
    dp.TC1
        .ocr1a()
        .write(|w| unsafe { w.bits(TICKS_PER_STEP - 1) });
    dp.TC1.tccr1b().write(|w| unsafe { w.bits(0b0000_1011) });
    // OCIE1A: the compare-match interrupt counts the periods.
    dp.TC1.timsk1().write(|w| unsafe { w.bits(0b0000_0010) });
    // Sleep mode idle (SM = 000) with SE: `sleep` stops the CPU, not the timers or USARTs.
    dp.CPU.smcr().write(|w| unsafe { w.bits(0b0000_0001) });
    // USART0 and USART1: 250 kbaud, U2X, 8N1; USART0 both ways, USART1 receives.
    // The compiled-in robot's link rates (`cargo xtask firmware --robot FILE`), else 250 kbaud.
    let (pc_ubrr, sensor_ubrr) = built::BUILT_UBRR.unwrap_or((UBRR, UBRR));
    dp.USART0.ubrr0().write(|w| unsafe { w.bits(pc_ubrr) });
    dp.USART0.ucsr0a().write(|w| unsafe { w.bits(0b0000_0010) });
    dp.USART0.ucsr0c().write(|w| unsafe { w.bits(0b0000_0110) });
    dp.USART0.ucsr0b().write(|w| unsafe { w.bits(UCSR0B_IDLE) });
    dp.USART1.ubrr1().write(|w| unsafe { w.bits(sensor_ubrr) });
    dp.USART1.ucsr1a().write(|w| unsafe { w.bits(0b0000_0010) });
    dp.USART1.ucsr1c().write(|w| unsafe { w.bits(0b0000_0110) });
    // RXCIE1, RXEN1.
    dp.USART1.ucsr1b().write(|w| unsafe { w.bits(0b1001_0000) });

    // The settings saved on the robot, else the compiled-in robot's defaults (and why).
    let defaults = Params::default();
    let (params, source) = settings::decode(&Eeprom::read(&dp.EEPROM), defaults);
    let mut robot = Robot::new(Mission::new(Strategy::Best, StopRule::Proven), params);
    // One map row a step: the whole map every 0.64 s, and no copy of it in RAM.
    let mut link = RemoteLink::new(1);
    link.boot(defaults, source);
    // SAFETY: everything the interrupt touches is set up.
    unsafe { interrupt::enable() };
    let mut chip = Chip {
        dp,
        reader: SensorReader::new(SENSOR_SYNC),
        frame: None,
        tick_start: 0,
        stack: StackWatch::new(painted_top),
        stats: ChipStats {
            reset_cause,
            ..ChipStats::default()
        },
        eeprom: Eeprom::new(),
    };
    // The period count of the last tick; none yet at first.
    let mut last_period = NO_PERIOD;
    #[cfg(feature = "inject-overrun")]
    let mut ticks = 0u32;
    loop {
        if link.reboot_requested() {
            // The station asked for a reset: motors off, the settings written whole, then
            // no more feeding of the watchdog (it resets the chip within 250 ms).
            chip.set_motors(MotorCommand::default(), MotorCommand::default());
            chip.eeprom.finish(&chip.dp.EEPROM);
            loop {}
        }
        avr_device::asm::wdr();
        chip.eeprom.poll(&chip.dp.EEPROM);
        // Asleep until the tick or a command: the sensor link's bytes wait in their ring for
        // the step, and the telemetry's send interrupt does its work without this loop.
        let period = sleep_until(last_period);
        // Commands from the PC are carried out as they come.
        while let Some(b) = PC_RX.pop() {
            link.receive(b, &mut robot);
        }
        if period == last_period {
            continue;
        }
        if last_period != NO_PERIOD {
            let missed = period.wrapping_sub(last_period).wrapping_sub(1);
            let missed = missed.min(u16::MAX as u32) as u16;
            chip.stats.ticks_missed = chip.stats.ticks_missed.saturating_add(missed);
        }
        last_period = period;
        // The tick began at its compare match, when TCNT1 went to 0.
        chip.tick_start = period;
        #[cfg(feature = "inject-overrun")]
        {
            ticks += 1;
            if ticks == 300 {
                avr_device::asm::delay_cycles(500_000);
            }
        }
        if let Some(out) = control_step(&mut robot, &mut link, &mut chip) {
            let running = !matches!(
                out.telemetry.state,
                labyrint_core::State::Idle
                    | labyrint_core::State::Done
                    | labyrint_core::State::Failed
            );
            chip.dp
                .PORTC
                .portc()
                .write(|w| unsafe { w.bits(running as u8) });
        }
        // All this tick did is done: its whole time, for the next step's telemetry.
        let elapsed = chip.since(chip.tick_start);
        let s = &mut chip.stats;
        s.tick_cycles = elapsed.saturating_mul(64);
        s.tick_max_cycles = s.tick_max_cycles.max(s.tick_cycles);
        if elapsed > TICKS_PER_STEP as u32 {
            s.tick_overruns = s.tick_overruns.saturating_add(1);
        }
    }
}

/// Sleeps (idle mode: the timers and USARTs run) until the Timer1 period count is no longer
/// `last` or the PC has sent a byte, and returns the count.
///
/// Every interrupt (the tick's compare match, a byte in, a byte out) wakes the chip; the
/// check is a handful of instructions, as it runs after each of the telemetry's some 140
/// bytes a tick. The count is read with interrupts off and `sei` runs just before `sleep`
/// (the AVR takes no interrupt between the two), so a compare match cannot fall between the
/// read and the sleep and leave the chip asleep through its tick.
#[inline(always)]
fn sleep_until(last: u32) -> u32 {
    loop {
        interrupt::disable();
        // SAFETY: interrupts are off until `enable` or `sei`.
        let period = PERIODS
            .borrow(unsafe { interrupt::CriticalSection::new() })
            .get();
        if period != last || PC_RX.len() != 0 {
            // SAFETY: the read is done.
            unsafe { interrupt::enable() };
            return period;
        }
        // SAFETY: SE is set (idle mode); `sei` then `sleep`, as above.
        unsafe { core::arch::asm!("sei", "sleep") };
    }
}

/// The chip's side of [`Hardware`]: registers, the sensor link's reader, the tick's start,
/// the stack watch and what is measured of the ticks.
struct Chip {
    dp: Peripherals,
    reader: SensorReader,
    frame: Option<SensorFrame>,
    /// The Timer1 period the current tick began with.
    tick_start: u32,
    stack: StackWatch,
    /// The whole-tick figures and the counts; `step_ticks` and `stack_free` filled per step.
    stats: ChipStats,
    /// The settings block being written.
    eeprom: Eeprom,
}

impl Chip {
    /// Timer1 ticks (x 64 cycles) since the start of `period`: whole periods and `TCNT1`,
    /// read together, so that it never wraps (a u32 of ticks lasts 3.8 hours).
    fn since(&self, period: u32) -> u32 {
        interrupt::free(|cs| {
            let tc1 = &self.dp.TC1;
            let mut count = tc1.tcnt1().read().bits();
            let mut p = PERIODS.borrow(cs).get();
            if tc1.tifr1().read().bits() & 0b10 != 0 {
                // A compare match the interrupt has not counted yet: TCNT1 has gone round.
                count = tc1.tcnt1().read().bits();
                p = p.wrapping_add(1);
            }
            p.wrapping_sub(period)
                .saturating_mul(TICKS_PER_STEP as u32)
                .saturating_add(count as u32)
        })
    }

    /// Takes every byte the USART1 interrupt kept into the frame reader.
    fn drain_sensor_link(&mut self) {
        while let Some(b) = SENSOR_RX.pop() {
            match self.reader.push(b) {
                Some(Ok(p)) => self.frame = Some(sensor_frame(&p)),
                Some(Err(_)) => {
                    self.stats.sensor_corrupt = self.stats.sensor_corrupt.saturating_add(1)
                }
                None => {}
            }
        }
    }
}

impl Hardware for Chip {
    fn sensor_frame(&mut self) -> Option<SensorFrame> {
        self.drain_sensor_link();
        let f = self.frame.take();
        if f.is_none() {
            self.stats.sensor_lost = self.stats.sensor_lost.saturating_add(1);
        }
        f
    }

    fn buttons(&mut self) -> (bool, bool) {
        let pins = self.dp.PORTD.pind().read().bits();
        (pins & (1 << 4) == 0, pins & (1 << 5) == 0)
    }

    /// Duties to the compare registers, directions to PB0 and PB1.
    fn set_motors(&mut self, left: MotorCommand, right: MotorCommand) {
        self.dp.TC0.ocr0a().write(|w| unsafe { w.bits(left.duty) });
        self.dp.TC0.ocr0b().write(|w| unsafe { w.bits(right.duty) });
        let dir = left.forward as u8 | (right.forward as u8) << 1;
        let keep = self.dp.PORTB.portb().read().bits() & !0b11;
        self.dp
            .PORTB
            .portb()
            .write(|w| unsafe { w.bits(keep | dir) });
    }

    /// One frame to the PC, into the transmit ring whole, or not at all when the ring has
    /// no room for it (the PC sees the gap in the sequence numbers); the interrupt sends it.
    fn send_pc(&mut self, bytes: &[u8]) {
        // The bytes first, then the interrupt on: an interrupt that found the ring empty
        // and turned itself off did so before the bytes came, and is turned on again here.
        let sent = PC_TX.push(bytes);
        if sent {
            self.dp
                .USART0
                .ucsr0b()
                .write(|w| unsafe { w.bits(UCSR0B_SENDING) });
        }
        if !sent {
            self.stats.frames_dropped = self.stats.frames_dropped.saturating_add(1);
        }
    }

    /// Into the EEPROM, a byte a tick ([`Eeprom::poll`]).
    fn store_settings(&mut self, block: &[u8; settings::LEN]) {
        #[cfg(feature = "inject-corrupt-save")]
        let block = &{
            // Tests only: the block lands damaged, as after a write cut short.
            let mut b = *block;
            b[settings::LEN - 1] ^= 0x5A;
            b
        };
        self.eeprom.start(block);
    }

    fn chip_stats(&mut self) -> ChipStats {
        self.stats.saving = self.eeprom.busy();
        self.stats.step_ticks = self.since(self.tick_start).min(u16::MAX as u32) as u16;
        self.stats.stack_free = self.stack.check();
        self.stats
    }
}
