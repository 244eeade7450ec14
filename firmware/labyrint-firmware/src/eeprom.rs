//! The settings block (`labyrint_core::control::settings`) in the chip's EEPROM, at address
//! 0: read whole at boot, written a byte a tick from the main loop (a byte takes 3.3 ms to
//! write, so the whole block at once would hold a step up by 66 ms; a byte a tick, it takes
//! 0.4 s). A byte that already holds its value is not written again (the EEPROM wears with
//! writes).

use avr_device::atmega1284p::EEPROM;
use avr_device::interrupt;
use labyrint_core::control::settings::LEN;

/// EECR bits.
const EERE: u8 = 1 << 0;
const EEPE: u8 = 1 << 1;
const EEMPE: u8 = 1 << 2;

/// A block being written.
pub struct Eeprom {
    block: [u8; LEN],
    /// The next byte to write; `LEN`: nothing to write.
    next: usize,
}

impl Eeprom {
    /// Nothing to write.
    pub const fn new() -> Eeprom {
        Eeprom {
            block: [0; LEN],
            next: LEN,
        }
    }

    /// Byte `addr`, once a write in progress is done.
    fn read_byte(ee: &EEPROM, addr: u16) -> u8 {
        while ee.eecr().read().bits() & EEPE != 0 {}
        ee.eear().write(|w| unsafe { w.bits(addr) });
        ee.eecr().write(|w| unsafe { w.bits(EERE) });
        ee.eedr().read().bits()
    }

    /// The block as the EEPROM holds it.
    #[inline(never)] // once, at boot
    pub fn read(ee: &EEPROM) -> [u8; LEN] {
        let mut b = [0u8; LEN];
        for (i, v) in b.iter_mut().enumerate() {
            *v = Self::read_byte(ee, i as u16);
        }
        b
    }

    /// Starts writing `block` (a write in progress is replaced: the newest block wins).
    pub fn start(&mut self, block: &[u8; LEN]) {
        self.block = *block;
        self.next = 0;
    }

    /// Whether bytes are still to be written.
    pub fn busy(&self) -> bool {
        self.next < LEN
    }

    /// Writes the next byte if the EEPROM is ready for it; called once a loop (each tick, and each command from the PC).
    pub fn poll(&mut self, ee: &EEPROM) {
        if self.next >= LEN || ee.eecr().read().bits() & EEPE != 0 {
            return;
        }
        let addr = self.next as u16;
        let v = self.block[self.next];
        self.next += 1;
        if Self::read_byte(ee, addr) == v {
            return;
        }
        // EEPE within four cycles of EEMPE: nothing may come between.
        interrupt::free(|_| {
            ee.eear().write(|w| unsafe { w.bits(addr) });
            ee.eedr().write(|w| unsafe { w.bits(v) });
            ee.eecr().write(|w| unsafe { w.bits(EEMPE) });
            ee.eecr().write(|w| unsafe { w.bits(EEMPE | EEPE) });
        });
    }

    /// Writes what is left, waiting for each byte (before a reset).
    pub fn finish(&mut self, ee: &EEPROM) {
        while self.busy() {
            avr_device::asm::wdr();
            self.poll(ee);
        }
    }
}
