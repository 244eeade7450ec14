//! The ATmega1284P in simavr: a thin layer on `simavr-ffi` that does what the harness needs
//! and no more.
//!
//! - **Sleep is skipped, not waited.** simavr's own sleep callback keeps simulated time in
//!   step with the wall clock (it calls `usleep`); here it is replaced by one that returns at
//!   once, so a sleeping chip jumps straight to its next timer or USART event. The firmware
//!   sleeps between ticks (idle mode), and the harness runs only the cycles the chip really
//!   executes. (`avr-tester` 0.6 panics when the chip sleeps.)
//! - **The PWM pins are watched, not polled**: simavr notifies each change of PB3 and PB4
//!   with the cycle it happened at, so the time a pin was high over a window is exact however
//!   long the chip slept in it ([`Chip::high_cycles_until`]).
//! - **A compare register at MAX**: in fast PWM, non-inverting, `OCR0x = 255` keeps the
//!   pin high all the period (ATmega1284P data sheet, 8-bit Timer/Counter0, Fast PWM Mode:
//!   "Setting the OCR0A equal to MAX will result in a constantly high or low output");
//!   simavr fires that compare at the overflow and clears the pin, so it stays low. The
//!   harness reads the registers ([`Chip::data`]) to take the data sheet's word there (see
//!   the crate's `measure_pwm`).
//! - **USARTs**: bytes in are handed to simavr's receive FIFO while it accepts them (its
//!   XON/XOFF), bytes out collected as the USART sends them.
//!
//! A chip that crashes (an invalid instruction) or sleeps with interrupts off (nothing can
//! wake it) stops: [`Chip::halted`] says which, and running it further does nothing.
//!
//! This is the one module of the workspace with `unsafe` code (the workspace denies it): a C
//! library's calls and callbacks. Every block says why it holds.
#![allow(unsafe_code)]

use simavr_ffi as ffi;
use std::collections::VecDeque;
use std::ffi::{c_void, CString};
use std::os::raw::{c_char, c_int};
use std::path::Path;
use std::ptr::NonNull;

/// An ioctl code of simavr (`AVR_IOCTL_DEF`).
const fn ioctl(a: u8, b: u8, c: u8, d: u8) -> u32 {
    u32::from_be_bytes([a, b, c, d])
}

/// The pins whose high time is integrated: PB3 (OC0A, left PWM) and PB4 (OC0B, right PWM).
const WATCHED: [u8; 2] = [3, 4];

/// A watched pin: its level, the cycle it last changed and the high cycles since the window
/// began.
#[derive(Clone, Copy, Debug, Default)]
struct Watch {
    high: bool,
    since: u64,
    high_cycles: u64,
}

/// What simavr's callbacks write: it lives in a `Box`, so its address does not move.
struct Io {
    avr: *mut ffi::avr_t,
    /// simavr sets its cycle counter to 0 at a reset; the cycles before the last reset.
    base: u64,
    /// Bytes waiting to go into USART0 and USART1.
    rx: [VecDeque<u8>; 2],
    /// Whether any is waiting.
    waiting: bool,
    /// Whether each USART's receive FIFO takes bytes.
    xon: [bool; 2],
    /// Bytes USART0 and USART1 sent.
    tx: [VecDeque<u8>; 2],
    watch: [Watch; 2],
}

/// The parameter a USART callback gets: the `Io` and the USART's number.
struct UartHook {
    io: *mut Io,
    id: usize,
}

/// The parameter a pin callback gets.
struct PinHook {
    io: *mut Io,
    index: usize,
}

/// The ATmega1284P at 20 MHz with a firmware loaded.
pub struct Chip {
    avr: NonNull<ffi::avr_t>,
    io: Box<Io>,
    /// Kept alive as long as simavr may call back with them; boxed, because simavr holds
    /// their addresses and a growing `Vec` moves what it holds.
    #[allow(clippy::vec_box)]
    _uart_hooks: Vec<Box<UartHook>>,
    #[allow(clippy::vec_box)]
    _pin_hooks: Vec<Box<PinHook>>,
    uart_in: [*mut ffi::avr_irq_t; 2],
    halted: Option<Halt>,
}

/// Why a chip stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Halt {
    /// simavr's `cpu_Crashed`: an invalid instruction or a jump outside the flash.
    Crashed,
    /// simavr's `cpu_Done`: the chip slept with interrupts off, so nothing can wake it.
    AsleepForever,
    /// Any other state simavr left the run loop in (its number).
    Other(i32),
}

impl std::fmt::Display for Halt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Halt::Crashed => write!(f, "the chip crashed (an invalid instruction)"),
            Halt::AsleepForever => write!(f, "the chip went to sleep with interrupts off"),
            Halt::Other(s) => write!(f, "simavr stopped the chip (state {s})"),
        }
    }
}

extern "C" {
    fn free(p: *mut c_void);
}

/// Instead of simavr's sleep, which waits on the wall clock: nothing.
unsafe extern "C" fn skip_sleep(_: *mut ffi::avr_t, _: ffi::avr_cycle_count_t) {}

/// simavr's messages (tracing, "sleeping with interrupts off") are not printed; what they
/// report comes back as [`Halt`].
unsafe extern "C" fn quiet(
    _: *mut ffi::avr_t,
    _: c_int,
    _: *const c_char,
    _: *mut ffi::__va_list_tag,
) {
}

unsafe extern "C" fn on_tx(_: *mut ffi::avr_irq_t, value: u32, param: *mut c_void) {
    // SAFETY: `param` is a `UartHook` the chip keeps alive, pointing at its `Io`.
    let hook = unsafe { &*(param as *const UartHook) };
    unsafe { (*hook.io).tx[hook.id].push_back(value as u8) };
}

unsafe extern "C" fn on_xon(_: *mut ffi::avr_irq_t, _: u32, param: *mut c_void) {
    // SAFETY: as in `on_tx`.
    let hook = unsafe { &*(param as *const UartHook) };
    unsafe { (*hook.io).xon[hook.id] = true };
}

unsafe extern "C" fn on_xoff(_: *mut ffi::avr_irq_t, _: u32, param: *mut c_void) {
    // SAFETY: as in `on_tx`.
    let hook = unsafe { &*(param as *const UartHook) };
    unsafe { (*hook.io).xon[hook.id] = false };
}

unsafe extern "C" fn on_pin(_: *mut ffi::avr_irq_t, value: u32, param: *mut c_void) {
    // SAFETY: `param` is a `PinHook` the chip keeps alive; `io.avr` is the live chip.
    let hook = unsafe { &*(param as *const PinHook) };
    let io = unsafe { &mut *hook.io };
    let now = io.base + unsafe { (*io.avr).cycle };
    let w = &mut io.watch[hook.index];
    // The level is bit 0; a timer's compare output adds the flag AVR_IOPORT_OUTPUT.
    let high = value & 1 != 0;
    if high != w.high {
        if w.high {
            w.high_cycles += now - w.since;
        }
        w.high = high;
        w.since = now;
    }
}

impl Chip {
    /// The CPU clock, Hz.
    pub const HZ: u32 = 20_000_000;

    /// A fresh ATmega1284P at 20 MHz with `elf` in its flash (and EEPROM, if the ELF has a
    /// section for it).
    ///
    /// # Errors
    ///
    /// If the file does not exist or simavr cannot read it as an AVR ELF.
    pub fn load(elf: &Path) -> Result<Chip, String> {
        if !elf.is_file() {
            return Err(format!(
                "{}: no firmware ELF; build it with `cargo xtask firmware`",
                elf.display()
            ));
        }
        let path = CString::new(elf.as_os_str().as_encoded_bytes())
            .map_err(|_| format!("{}: a path with a NUL byte", elf.display()))?;
        // SAFETY: simavr's C API, called as its own run_avr does: the firmware record is
        // zeroed before `elf_read_firmware`, the chip made by name and initialised before the
        // firmware is loaded, and every pointer checked before use.
        unsafe {
            ffi::avr_global_logger_set(Some(quiet));
            let mut fw: Box<ffi::elf_firmware_t> = Box::new(std::mem::zeroed());
            if ffi::elf_read_firmware(path.as_ptr(), &mut *fw) != 0 {
                return Err(format!("{}: simavr cannot read this ELF", elf.display()));
            }
            let name = CString::new("atmega1284p").expect("no NUL");
            let avr = NonNull::new(ffi::avr_make_mcu_by_name(name.as_ptr()))
                .ok_or("simavr has no ATmega1284P")?;
            if ffi::avr_init(avr.as_ptr()) != 0 {
                free(avr.as_ptr() as *mut c_void);
                return Err("simavr could not initialise the ATmega1284P".into());
            }
            (*avr.as_ptr()).frequency = Self::HZ;
            ffi::avr_load_firmware(avr.as_ptr(), &mut *fw);
            (*avr.as_ptr()).sleep = Some(skip_sleep);
            let mut chip = Chip {
                avr,
                io: Box::new(Io {
                    avr: avr.as_ptr(),
                    base: 0,
                    rx: Default::default(),
                    waiting: false,
                    xon: [true; 2],
                    tx: Default::default(),
                    watch: Default::default(),
                }),
                _uart_hooks: Vec::new(),
                _pin_hooks: Vec::new(),
                uart_in: [std::ptr::null_mut(); 2],
                halted: None,
            };
            chip.hook_uarts()?;
            chip.hook_pins()?;
            Ok(chip)
        }
    }

    /// Detaches both USARTs from simavr's standard output and hooks their bytes.
    ///
    /// # Safety
    ///
    /// `self.avr` is an initialised chip.
    unsafe fn hook_uarts(&mut self) -> Result<(), String> {
        let avr = self.avr.as_ptr();
        let io: *mut Io = &mut *self.io;
        for (id, name) in [b'0', b'1'].into_iter().enumerate() {
            let mut flags: u32 = 0;
            // SAFETY: UART_GET/SET_FLAGS take a u32.
            unsafe {
                if ffi::avr_ioctl(
                    avr,
                    ioctl(b'u', b'a', b'g', name),
                    &mut flags as *mut u32 as _,
                ) != 0
                {
                    return Err(format!("simavr has no USART{}", name as char));
                }
                flags &= !ffi::AVR_UART_FLAG_STDIO;
                ffi::avr_ioctl(
                    avr,
                    ioctl(b'u', b'a', b's', name),
                    &mut flags as *mut u32 as _,
                );
            }
            let irq = |n: u32| {
                // SAFETY: the USART exists (its flags were read).
                let p =
                    unsafe { ffi::avr_io_getirq(avr, ioctl(b'u', b'a', b'r', name), n as c_int) };
                NonNull::new(p).ok_or(format!("USART{} has no IRQ {n}", name as char))
            };
            let mut hook = Box::new(UartHook { io, id });
            let param = &mut *hook as *mut UartHook as *mut c_void;
            for (n, f) in [
                (ffi::UART_IRQ_OUTPUT, on_tx as unsafe extern "C" fn(_, _, _)),
                (ffi::UART_IRQ_OUT_XON, on_xon),
                (ffi::UART_IRQ_OUT_XOFF, on_xoff),
            ] {
                // SAFETY: the hook outlives the chip's IRQs (both dropped with the chip,
                // the chip's first).
                unsafe { ffi::avr_irq_register_notify(irq(n)?.as_ptr(), Some(f), param) };
            }
            self.uart_in[id] = irq(ffi::UART_IRQ_INPUT)?.as_ptr();
            self._uart_hooks.push(hook);
        }
        Ok(())
    }

    /// Hooks the changes of the watched PWM pins.
    ///
    /// # Safety
    ///
    /// `self.avr` is an initialised chip.
    unsafe fn hook_pins(&mut self) -> Result<(), String> {
        let io: *mut Io = &mut *self.io;
        for (index, &bit) in WATCHED.iter().enumerate() {
            let irq = self.pin_irq('B', bit)?;
            let mut hook = Box::new(PinHook { io, index });
            let param = &mut *hook as *mut PinHook as *mut c_void;
            // SAFETY: as for the USARTs.
            unsafe { ffi::avr_irq_register_notify(irq, Some(on_pin), param) };
            self._pin_hooks.push(hook);
        }
        Ok(())
    }

    fn pin_irq(&self, port: char, bit: u8) -> Result<*mut ffi::avr_irq_t, String> {
        // SAFETY: a lookup; a port or pin the chip lacks gives NULL.
        let p = unsafe {
            ffi::avr_io_getirq(
                self.avr.as_ptr(),
                ioctl(b'i', b'o', b'g', port as u8),
                bit as c_int,
            )
        };
        if p.is_null() {
            Err(format!("the chip has no pin P{port}{bit}"))
        } else {
            Ok(p)
        }
    }

    /// One instruction, or, while the chip sleeps, the jump to its next event; the cycles it
    /// took (0 once the chip has halted).
    pub fn run(&mut self) -> u64 {
        if self.halted.is_some() {
            return 0;
        }
        let before = self.cycles();
        self.step();
        self.cycles().saturating_sub(before).max(1)
    }

    /// Runs until at least `cycles` more have passed (to the end of the instruction or sleep
    /// that crosses the mark), or the chip halts.
    pub fn run_for(&mut self, cycles: u64) {
        self.run_until(self.cycles() + cycles);
    }

    /// Runs until the chip's clock reaches `cycle` (to the end of the instruction or sleep
    /// that crosses it), or the chip halts. A sleep may cross the mark by up to the time to
    /// the next event (the PWM's 1,024 cycles); marks on a fixed schedule keep that from
    /// adding up.
    pub fn run_until(&mut self, cycle: u64) {
        while self.halted.is_none() && self.cycles() < cycle {
            self.step();
        }
    }

    /// One `avr_run`: the bytes waiting handed over first, a reset or a halt noted after.
    #[inline(always)]
    fn step(&mut self) {
        if self.io.waiting {
            self.feed();
        }
        let avr = self.avr.as_ptr();
        // SAFETY: the chip is initialised and loaded; the callbacks it may call during the
        // instruction touch only `self.io`, which nothing borrows across this call.
        let (before, state, after) = unsafe {
            let before = (*avr).cycle;
            let state = ffi::avr_run(avr);
            (before, state, (*avr).cycle)
        };
        if after < before {
            // A reset (the watchdog's) in this instruction: simavr's count began again.
            self.io.base += before;
        }
        match state as u32 {
            ffi::cpu_Running | ffi::cpu_Sleeping => {}
            ffi::cpu_Crashed => self.halted = Some(Halt::Crashed),
            ffi::cpu_Done => self.halted = Some(Halt::AsleepForever),
            _ => self.halted = Some(Halt::Other(state)),
        }
    }

    /// Hands waiting bytes to the USARTs while their FIFOs take them.
    fn feed(&mut self) {
        for id in 0..2 {
            while self.io.xon[id] {
                let Some(b) = self.io.rx[id].pop_front() else {
                    break;
                };
                // SAFETY: the USART's input IRQ; simavr may call `on_xoff` from inside,
                // which writes `self.io.xon` (no borrow of it is held here).
                unsafe { ffi::avr_raise_irq(self.uart_in[id], b as u32) };
            }
        }
        self.io.waiting = self.io.rx.iter().any(|q| !q.is_empty());
    }

    /// Cycles since the chip was made, asleep or awake: its time at 20 MHz.
    pub fn cycles(&self) -> u64 {
        // SAFETY: a read of the live chip's counter.
        self.io.base + unsafe { (*self.avr.as_ptr()).cycle }
    }

    /// Why the chip stopped, if it has.
    pub fn halted(&self) -> Option<Halt> {
        self.halted
    }

    /// Whether pin `bit` of `port` ('A' to 'D') is driven high (its PORT bit, which the
    /// timers' compare outputs also set).
    pub fn pin(&mut self, port: char, bit: u8) -> bool {
        // SAFETY: IOPORT_GETSTATE fills an `avr_ioport_state_t`.
        let mut state: ffi::avr_ioport_state_t = unsafe { std::mem::zeroed() };
        let r = unsafe {
            ffi::avr_ioctl(
                self.avr.as_ptr(),
                ioctl(b'i', b'o', b's', port as u8),
                &mut state as *mut _ as *mut c_void,
            )
        };
        r == 0 && state.port() & (1 << bit) != 0
    }

    /// The byte at `addr` of the chip's data space (registers, I/O, SRAM), or 0 past
    /// `RAMEND`.
    pub fn data(&self, addr: u16) -> u8 {
        // SAFETY: `data` is the live chip's data space, `ramend + 1` bytes long.
        unsafe {
            let avr = &*self.avr.as_ptr();
            if addr > avr.ramend {
                0
            } else {
                *avr.data.add(addr as usize)
            }
        }
    }

    /// Drives pin `bit` of `port` from outside (a button, a wire).
    ///
    /// # Panics
    ///
    /// If the chip has no such pin (a harness error, not the firmware's).
    pub fn set_pin(&mut self, port: char, bit: u8, high: bool) {
        let irq = self.pin_irq(port, bit).unwrap_or_else(|e| panic!("{e}"));
        // SAFETY: a pin IRQ, raised with 0 or 1.
        unsafe { ffi::avr_raise_irq(irq, high as u32) };
    }

    /// Bytes into USART `id` (0 or 1), taken in at the line's pace as the chip reads.
    pub fn uart_write(&mut self, id: usize, bytes: &[u8]) {
        self.io.rx[id].extend(bytes);
        self.io.waiting |= !bytes.is_empty();
    }

    /// Every byte USART `id` (0 or 1) has sent since the last call.
    pub fn uart_read(&mut self, id: usize) -> Vec<u8> {
        self.io.tx[id].drain(..).collect()
    }

    /// Starts a new window for [`Chip::high_cycles_until`] now.
    pub fn window_start(&mut self) {
        let now = self.cycles();
        for w in &mut self.io.watch {
            w.high_cycles = 0;
            w.since = now;
        }
    }

    /// The cycles PB3 and PB4 were high from [`Chip::window_start`] to `t` (at most now).
    ///
    /// Between the last change and now each pin held its level, so what lies past `t` is
    /// taken off: a run that stops at the first event after `t` still gives the window up
    /// to `t`.
    pub fn high_cycles_until(&self, t: u64) -> [u64; 2] {
        let now = self.cycles();
        self.io.watch.map(|w| {
            let high = w.high_cycles + if w.high { now - w.since } else { 0 };
            let past = if w.high {
                now.saturating_sub(t.max(w.since))
            } else {
                0
            };
            high - past
        })
    }
}

impl Drop for Chip {
    fn drop(&mut self) {
        // SAFETY: the chip is not used after this; `avr_terminate` frees its memories and
        // I/O modules (and their IRQs, the last users of the hooks), then the chip itself.
        unsafe {
            ffi::avr_terminate(self.avr.as_ptr());
            free(self.avr.as_ptr() as *mut c_void);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_elf_is_an_error() {
        let e = Chip::load(Path::new("/nonexistent/x.elf"))
            .err()
            .expect("refused");
        assert!(e.contains("no firmware ELF"), "{e}");
    }

    #[test]
    fn a_file_that_is_no_elf_is_an_error() {
        let p = std::env::temp_dir().join(format!("labyrint-hil-not-elf-{}", std::process::id()));
        std::fs::write(&p, b"not an ELF").unwrap();
        let e = Chip::load(&p).err().expect("refused");
        std::fs::remove_file(&p).ok();
        assert!(e.contains("cannot read"), "{e}");
    }
}
