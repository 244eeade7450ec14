//! # labyrint-firmware
//!
//! The Labyrint control module on the ATmega1284P (20 MHz, 16 KB SRAM). Everything it decides
//! is `labyrint_core::Robot::step`, called through `labyrint_core::control::hal::control_step`; this file
//! implements the core's `Hardware` trait on the chip's registers and only moves bytes and bits:
//!
//! | what | where |
//! | --- | --- |
//! | tick `T_s` = 20 ms | Timer1 CTC, prescaler 64, `OCR1A` = 6249; the main loop polls `OCF1A` (busy-wait, no sleep) |
//! | motors | Timer0 fast PWM: `OC0A` = PB3 left, `OC0B` = PB4 right (9.8 kHz); direction PB0 left, PB1 right (high = forward) |
//! | sensor module | USART1 (PD2 RXD1), 250 kbaud 8N1, `labyrint_core::link::sensor` sensor frames with CRC-8; the receive interrupt fills a 64-byte ring |
//! | PC link (Bluetooth serial) | USART0 (PD0 RXD0, PD1 TXD0), 250 kbaud 8N1, the ground station's protocol (`labyrint-proto`, through `labyrint_core::link::remote`): commands in (the receive interrupt fills a 64-byte ring, so nothing is lost while a step runs), telemetry out every step through a 256-byte ring sent by the data-register-empty interrupt (the step does not wait for the line) |
//! | buttons | PD4 autonomous start, PD5 package loaded; active low with pull-ups |
//! | status LED | PC0: on while a mission runs |
//! | watchdog | 250 ms, fed only from the main loop |
//! | panic | motors off (duties 0), then the watchdog resets the chip |
//!
//! Stack measurement: at reset the free RAM between the end of `.bss` and the stack pointer is
//! painted with `0xAA`; every step reports how much of it was never overwritten.
#![no_std]
#![no_main]
// The USART0 receive interrupt (avr-device's `interrupt` attribute); the build already runs
// with RUSTC_BOOTSTRAP for build-std.
#![feature(abi_avr_interrupt)]

use avr_device::atmega1284p::Peripherals;
use avr_device::interrupt::{self, Mutex};
use core::cell::RefCell;
use labyrint_core::control::hal::{control_step, Hardware, PcLink};
use labyrint_core::control::robot::{MotorCommand, Params, Robot};
use labyrint_core::link::remote::RemoteLink;
use labyrint_core::link::sensor::{sensor_frame, SensorReader, SENSOR_SYNC};
use labyrint_core::{Mission, SensorFrame, StopRule, Strategy};

/// Timer1 ticks of one `T_s` (20 MHz / 64 = 312.5 kHz, 20 ms = 6250).
const TICKS_PER_STEP: u16 = 6250;
/// Baud-rate register for 250 kbaud with U2X at 20 MHz: 20e6 / (8 * 250e3) - 1.
const UBRR: u16 = 9;
/// Stack paint.
const PAINT: u8 = 0xAA;

extern "C" {
    static mut __bss_end: u8;
}

/// A byte ring between an interrupt and the main loop (`N` at most 256).
struct Ring<const N: usize> {
    buf: [u8; N],
    head: usize,
    len: usize,
}

impl<const N: usize> Ring<N> {
    const fn new() -> Ring<N> {
        Ring {
            buf: [0; N],
            head: 0,
            len: 0,
        }
    }

    /// Keeps `b`; a byte that finds the ring full is dropped (the protocol's CRC and
    /// sequence numbers notice).
    fn push(&mut self, b: u8) {
        if self.len < N {
            self.buf[(self.head + self.len) % N] = b;
            self.len += 1;
        }
    }

    fn pop(&mut self) -> Option<u8> {
        if self.len == 0 {
            return None;
        }
        let b = self.buf[self.head];
        self.head = (self.head + 1) % N;
        self.len -= 1;
        Some(b)
    }
}

/// Bytes from the PC, filled by the USART0 receive interrupt, drained by the main loop.
static PC_RX: Mutex<RefCell<Ring<64>>> = Mutex::new(RefCell::new(Ring::new()));
/// Bytes to the PC, filled by the main loop a whole frame at a time, sent by the USART0
/// data-register-empty interrupt: the telemetry (about 130 bytes a step, 5 ms at 250 kbaud)
/// goes out while the next step computes.
static PC_TX: Mutex<RefCell<Ring<256>>> = Mutex::new(RefCell::new(Ring::new()));

/// UCSR0B: receive interrupt, data-register-empty interrupt, receiver, transmitter.
const UCSR0B_IDLE: u8 = 0b1001_1000;
const UCSR0B_SENDING: u8 = 0b1011_1000;

#[avr_device::interrupt(atmega1284p)]
fn USART0_UDRE() {
    // SAFETY: the USART0 registers are written here and, with interrupts off, by `send_pc`.
    let usart = unsafe { &*avr_device::atmega1284p::USART0::ptr() };
    match interrupt::free(|cs| PC_TX.borrow(cs).borrow_mut().pop()) {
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
static SENSOR_RX: Mutex<RefCell<Ring<64>>> = Mutex::new(RefCell::new(Ring::new()));

#[avr_device::interrupt(atmega1284p)]
fn USART0_RX() {
    // SAFETY: reading UDR0 in its own interrupt; nothing else reads it.
    let b = unsafe {
        (*avr_device::atmega1284p::USART0::ptr())
            .udr0()
            .read()
            .bits()
    };
    interrupt::free(|cs| PC_RX.borrow(cs).borrow_mut().push(b));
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
    interrupt::free(|cs| SENSOR_RX.borrow(cs).borrow_mut().push(b));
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
    // USART0 and USART1: 250 kbaud, U2X, 8N1; USART0 both ways, USART1 receives.
    dp.USART0.ubrr0().write(|w| unsafe { w.bits(UBRR) });
    dp.USART0.ucsr0a().write(|w| unsafe { w.bits(0b0000_0010) });
    dp.USART0.ucsr0c().write(|w| unsafe { w.bits(0b0000_0110) });
    dp.USART0.ucsr0b().write(|w| unsafe { w.bits(UCSR0B_IDLE) });
    dp.USART1.ubrr1().write(|w| unsafe { w.bits(UBRR) });
    dp.USART1.ucsr1a().write(|w| unsafe { w.bits(0b0000_0010) });
    dp.USART1.ucsr1c().write(|w| unsafe { w.bits(0b0000_0110) });
    // RXCIE1, RXEN1.
    dp.USART1.ucsr1b().write(|w| unsafe { w.bits(0b1001_0000) });

    let mut robot = Robot::new(
        Mission::new(Strategy::Best, StopRule::Proven),
        Params::default(),
    );
    // One map row a step: the whole map every 0.64 s, and no copy of it in RAM.
    let mut link = RemoteLink::new(1);
    // SAFETY: everything the interrupt touches is set up.
    unsafe { interrupt::enable() };
    let mut chip = Chip {
        dp,
        reader: SensorReader::new(SENSOR_SYNC),
        frame: None,
        tick_start: 0,
    };
    loop {
        avr_device::asm::wdr();
        chip.drain_sensor_link();
        // Commands from the PC are carried out as they come.
        while let Some(b) = interrupt::free(|cs| PC_RX.borrow(cs).borrow_mut().pop()) {
            link.receive(b, &mut robot);
        }
        // The tick. Between polls, wait 1500 cycles: a byte takes 800 cycles at 250 kbaud and
        // the USART holds two plus the one being shifted in (2400 cycles), so nothing is lost,
        // and the register polls (slow in simavr) stay few.
        if chip.dp.TC1.tifr1().read().bits() & 0b10 == 0 {
            avr_device::asm::delay_cycles(1500);
            continue;
        }
        chip.dp.TC1.tifr1().write(|w| unsafe { w.bits(0b10) });
        chip.tick_start = chip.dp.TC1.tcnt1().read().bits();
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
    }
}

/// The chip's side of [`Hardware`]: registers, the sensor link's reader, the tick's start.
struct Chip {
    dp: Peripherals,
    reader: SensorReader,
    frame: Option<SensorFrame>,
    tick_start: u16,
}

impl Chip {
    /// Takes every byte the USART1 interrupt kept into the frame reader.
    fn drain_sensor_link(&mut self) {
        while let Some(b) = interrupt::free(|cs| SENSOR_RX.borrow(cs).borrow_mut().pop()) {
            if let Some(Ok(p)) = self.reader.push(b) {
                self.frame = Some(sensor_frame(&p));
            }
        }
    }
}

impl Hardware for Chip {
    fn sensor_frame(&mut self) -> Option<SensorFrame> {
        self.drain_sensor_link();
        self.frame.take()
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
        interrupt::free(|cs| {
            let mut tx = PC_TX.borrow(cs).borrow_mut();
            if tx.len + bytes.len() <= tx.buf.len() {
                for &b in bytes {
                    tx.push(b);
                }
                self.dp
                    .USART0
                    .ucsr0b()
                    .write(|w| unsafe { w.bits(UCSR0B_SENDING) });
            }
        });
    }

    fn step_ticks(&mut self) -> u16 {
        let now = self.dp.TC1.tcnt1().read().bits();
        if now >= self.tick_start {
            now - self.tick_start
        } else {
            now + TICKS_PER_STEP - self.tick_start
        }
    }

    fn stack_free(&mut self) -> u16 {
        stack_free()
    }
}
