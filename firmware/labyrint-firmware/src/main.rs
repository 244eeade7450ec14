//! # labyrint-firmware
//!
//! The Labyrint control module on the ATmega1284P (20 MHz, 16 KB SRAM). Everything it decides
//! is `labyrint_core::Robot::step`; this file only moves bytes and bits:
//!
//! | what | where |
//! | --- | --- |
//! | tick `T_s` = 20 ms | Timer1 CTC, prescaler 64, `OCR1A` = 6249; the main loop polls `OCF1A` (busy-wait, no sleep) |
//! | motors | Timer0 fast PWM: `OC0A` = PB3 left, `OC0B` = PB4 right (9.8 kHz); direction PB0 left, PB1 right (high = forward) |
//! | sensor module | USART1 (PD2 RXD1), 250 kbaud 8N1, `labyrint_core::link` sensor frames with CRC-8 |
//! | PC link (Bluetooth serial) | USART0 (PD1 TXD0), 250 kbaud, a status frame every step |
//! | buttons | PD4 autonomous start, PD5 package loaded; active low with pull-ups |
//! | status LED | PC0: on while a mission runs |
//! | watchdog | 250 ms, fed only from the main loop |
//! | panic | motors off (duties 0), then the watchdog resets the chip |
//!
//! Stack measurement: at reset the free RAM between the end of `.bss` and the stack pointer is
//! painted with `0xAA`; every step reports how much of it was never overwritten.
#![no_std]
#![no_main]

use avr_device::atmega1284p::Peripherals;
use labyrint_core::link::{sensor_frame, SensorReader, Status, SENSOR_SYNC};
use labyrint_core::robot::{Inputs, MotorCommand, Params, Robot};
use labyrint_core::{Mission, Phase, StopRule, Strategy};

/// Timer1 ticks of one `T_s` (20 MHz / 64 = 312.5 kHz, 20 ms = 6250).
const TICKS_PER_STEP: u16 = 6250;
/// Baud-rate register for 250 kbaud with U2X at 20 MHz: 20e6 / (8 * 250e3) - 1.
const UBRR: u16 = 9;
/// Stack paint.
const PAINT: u8 = 0xAA;

extern "C" {
    static mut __bss_end: u8;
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
fn paint_stack() {
    // A local's address is just below the stack pointer here.
    let marker = 0u8;
    let sp = core::hint::black_box(&marker) as *const u8 as usize;
    // SAFETY: the bytes between the end of .bss and just below the current stack pointer are
    // unused at this point; only they are written.
    unsafe {
        let mut p = core::ptr::addr_of_mut!(__bss_end);
        while (p as usize) < sp - 16 {
            p.write_volatile(PAINT);
            p = p.add(1);
        }
    }
}

/// Bytes of painted RAM still untouched above `.bss`.
fn stack_free() -> u16 {
    let mut n = 0u16;
    // SAFETY: reads only, of RAM above .bss that was painted at start.
    unsafe {
        let mut p = core::ptr::addr_of!(__bss_end);
        while p.read_volatile() == PAINT && n < 16000 {
            n += 1;
            p = p.add(1);
        }
    }
    n
}

#[avr_device::entry]
fn main() -> ! {
    paint_stack();
    let dp = Peripherals::take().unwrap();
    // Watchdog: 250 ms (WDP2 | WDP0), reset mode.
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
    // USART0 and USART1: 250 kbaud, U2X, 8N1; USART0 transmits, USART1 receives.
    dp.USART0.ubrr0().write(|w| unsafe { w.bits(UBRR) });
    dp.USART0.ucsr0a().write(|w| unsafe { w.bits(0b0000_0010) });
    dp.USART0.ucsr0c().write(|w| unsafe { w.bits(0b0000_0110) });
    dp.USART0.ucsr0b().write(|w| unsafe { w.bits(0b0000_1000) });
    dp.USART1.ubrr1().write(|w| unsafe { w.bits(UBRR) });
    dp.USART1.ucsr1a().write(|w| unsafe { w.bits(0b0000_0010) });
    dp.USART1.ucsr1c().write(|w| unsafe { w.bits(0b0000_0110) });
    dp.USART1.ucsr1b().write(|w| unsafe { w.bits(0b0001_0000) });

    let mut robot = Robot::new(
        Mission::new(Strategy::Best, StopRule::Proven),
        Params::default(),
    );
    let mut reader = SensorReader::new(SENSOR_SYNC);
    let mut frame = None;
    loop {
        avr_device::asm::wdr();
        // Drain the sensor link.
        while dp.USART1.ucsr1a().read().bits() & 0x80 != 0 {
            let b = dp.USART1.udr1().read().bits();
            if let Some(Ok(p)) = reader.push(b) {
                frame = Some(sensor_frame(&p));
            }
        }
        // The tick. Between polls, wait 1500 cycles: a byte takes 800 cycles at 250 kbaud and
        // the USART holds two plus the one being shifted in (2400 cycles), so nothing is lost,
        // and the register polls (slow in simavr) stay few.
        if dp.TC1.tifr1().read().bits() & 0b10 == 0 {
            avr_device::asm::delay_cycles(1500);
            continue;
        }
        dp.TC1.tifr1().write(|w| unsafe { w.bits(0b10) });
        let Some(f) = frame.take() else {
            continue;
        };
        let t0 = dp.TC1.tcnt1().read().bits();
        let pins = dp.PORTD.pind().read().bits();
        let out = robot.step(&Inputs {
            frame: f,
            start: pins & (1 << 4) == 0,
            loaded: pins & (1 << 5) == 0,
        });
        set_motors(&dp, out.left, out.right);
        let t1 = dp.TC1.tcnt1().read().bits();
        let busy = if t1 >= t0 {
            t1 - t0
        } else {
            t1 + TICKS_PER_STEP - t0
        };
        let tele = out.telemetry;
        let running = !matches!(
            tele.state,
            labyrint_core::State::Idle | labyrint_core::State::Done | labyrint_core::State::Failed
        );
        dp.PORTC.portc().write(|w| unsafe { w.bits(running as u8) });
        let phase = Phase::ALL
            .iter()
            .position(|&p| p == robot.mission().phase())
            .unwrap_or(0) as u8;
        let status = Status {
            left: (out.left.duty, out.left.forward),
            right: (out.right.duty, out.right.forward),
            junction: tele.junction,
            state: tele.state as u8,
            task: tele.task as u8,
            phase,
            cell: tele.cell.index() as u16,
            step_ticks: busy,
            stack_free: stack_free(),
        };
        for b in status.to_bytes() {
            while dp.USART0.ucsr0a().read().bits() & 0x20 == 0 {}
            dp.USART0.udr0().write(|w| unsafe { w.bits(b) });
        }
    }
}

/// Duties to the compare registers, directions to PB0 and PB1.
fn set_motors(dp: &Peripherals, left: MotorCommand, right: MotorCommand) {
    dp.TC0.ocr0a().write(|w| unsafe { w.bits(left.duty) });
    dp.TC0.ocr0b().write(|w| unsafe { w.bits(right.duty) });
    let dir = left.forward as u8 | (right.forward as u8) << 1;
    let keep = dp.PORTB.portb().read().bits() & !0b11;
    dp.PORTB.portb().write(|w| unsafe { w.bits(keep | dir) });
}
