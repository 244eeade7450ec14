//! Byte rings between an interrupt and the main loop, without a critical section.
//!
//! One side only writes (`push`), the other only reads (`pop`): the writer alone moves
//! `head`, the reader alone moves `tail`, and each is one byte, loaded and stored in one
//! instruction (volatile, so each access happens where the code says), so neither side
//! ever turns interrupts off and an interrupt costs a few dozen cycles. The indices run free
//! over 0..=255 and `N` divides 256, so the slot is the index masked and the fill
//! `head - tail` (wrapping); a byte is written before `head` moves past it and read before
//! `tail` does (compiler fences: the AVR has one core and does not reorder).
//! (`AtomicU8` would do the same with interrupts turned off around every load and store.)
//!
//! The rings they replaced (`Mutex<RefCell<..>>`, a critical section per byte) cost the
//! telemetry's send interrupt some 72 instructions a byte, a ninth of the chip's work.

use core::cell::UnsafeCell;
use core::sync::atomic::{compiler_fence, Ordering};

/// A ring of `N` bytes, `N` a power of two up to 256 (it holds [`Ring::CAPACITY`]).
pub struct Ring<const N: usize> {
    buf: UnsafeCell<[u8; N]>,
    head: UnsafeCell<u8>,
    tail: UnsafeCell<u8>,
}

// SAFETY: one writer and one reader (documented at each static), the slots they touch kept
// apart by `head` and `tail` as the module says; a byte's load or store is one instruction.
unsafe impl<const N: usize> Sync for Ring<N> {}

impl<const N: usize> Ring<N> {
    /// The bytes it holds at most: `N`, or 255 for the 256-byte ring (its fill is a byte).
    pub const CAPACITY: usize = if N < 256 { N } else { 255 };
    const MASK: u8 = (N - 1) as u8;

    /// An empty ring.
    pub const fn new() -> Ring<N> {
        assert!(N.is_power_of_two() && N <= 256);
        Ring {
            buf: UnsafeCell::new([0; N]),
            head: UnsafeCell::new(0),
            tail: UnsafeCell::new(0),
        }
    }

    fn load(index: &UnsafeCell<u8>) -> u8 {
        // SAFETY: a byte, read in one instruction; the other side may store it at any time.
        unsafe { index.get().read_volatile() }
    }

    fn store(index: &UnsafeCell<u8>, v: u8) {
        // SAFETY: only this index's own side stores it (see the module).
        unsafe { index.get().write_volatile(v) }
    }

    /// Bytes in the ring now.
    pub fn len(&self) -> usize {
        Self::load(&self.head).wrapping_sub(Self::load(&self.tail)) as usize
    }

    /// The writer's side: keeps `bytes` whole, or none of them when there is no room for all
    /// (returns whether it kept them).
    pub fn push(&self, bytes: &[u8]) -> bool {
        let head = Self::load(&self.head);
        let used = head.wrapping_sub(Self::load(&self.tail)) as usize;
        if used + bytes.len() > Self::CAPACITY {
            return false;
        }
        let mut h = head;
        for &b in bytes {
            // SAFETY: slot `h` lies between head and tail + N: the reader does not touch it
            // until `head` is stored past it below.
            unsafe { (*self.buf.get())[(h & Self::MASK) as usize] = b };
            h = h.wrapping_add(1);
        }
        compiler_fence(Ordering::Release);
        Self::store(&self.head, h);
        true
    }

    /// The reader's side: the oldest byte, if any.
    pub fn pop(&self) -> Option<u8> {
        let tail = Self::load(&self.tail);
        if Self::load(&self.head) == tail {
            return None;
        }
        compiler_fence(Ordering::Acquire);
        // SAFETY: slot `tail` was written before `head` moved past it; the writer does not
        // touch it again until `tail` is stored past it below.
        let b = unsafe { (*self.buf.get())[(tail & Self::MASK) as usize] };
        compiler_fence(Ordering::Release);
        Self::store(&self.tail, tail.wrapping_add(1));
        Some(b)
    }
}
