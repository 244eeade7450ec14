//! The fill's inner loop in AVR assembly, for the ATmega1284P only.
//!
//! [`super::Flood::fill`] (the fills without a caller's callback: [`Stop::Full`],
//! [`Stop::FirstUnexplored`], [`Stop::Target`]) runs here on the chip; everything else, and
//! every fill on the PC, runs the portable loop of [`super::Flood::fill_portable`]. Both do
//! the same breadth-first fill in the same order (the ring of the queue, neighbours north,
//! east, south, west) and leave the same map, the same [`Fill`] and the same errors; the
//! benchmark ELF (`cargo xtask avr-bench`) runs both on the chip over hundreds of random maps
//! in every mode and stop and fails if a single byte or field differs.
//!
//! Why assembly: LLVM's AVR back end spent about 130 cycles a cell on the portable loop
//! (index arithmetic, bounds checks, values kept on the stack), far from the 8-bit budget of
//! 100,000 cycles for a whole 32 x 32 fill. Here every value of the loop lives in a register,
//! the queue holds cell *addresses* rather than indices (no address arithmetic on a pop),
//! the torus wraps by one compare per neighbour, and a neighbour that is numbered or blocked
//! costs a load and two compares.
//!
//! Registers (the frame pointer `Y` and `r0`/`r1` are left alone; `r1` reads as zero):
//!
//! | register | holds |
//! | --- | --- |
//! | `r3:r2` | map address |
//! | `r5:r4` | map address + 1024 |
//! | `r7:r6` | ring start |
//! | `r9:r8` | ring end; the two words after it are the counters `reached` and `peak` |
//! | `r11:r10` | head (next pop) |
//! | `r13:r12` | end of the level being popped |
//! | `r15:r14` | scratch |
//! | `r17:r16` | target cell's address (0: none) |
//! | `r19:r18` | address of the popped cell |
//! | `r20` | distance of the cells pushed now, modulo 126 |
//! | `r21` | flags: bit 0 known cells only, bit 1 stop at the first unexplored cell |
//! | `r22` | column of the popped cell |
//! | `r23` | the neighbour's byte; the result on exit (0 done, 1 found, 2 queue full) |
//! | `r25:r24` | distance of the cells pushed now |
//! | `X` | tail (next push) |
//! | `Z` | the neighbour's address; the found cell's address on exit |
#![allow(unsafe_code)]

use super::{Fill, FloodError, QUEUE_SLOTS};
use crate::mapping::cell::Cell;
use crate::mapping::map::Map;

/// A neighbour in `Z`: numbered or blocked, nothing; open and not reached, number it and push
/// it, or stop there when it is the target or (flag) the first unexplored cell. `$target` is
/// whether the fill has a target (its address in `r17:r16`); `$fix` is code placed where no
/// instruction falls into it (the next direction's torus fix-up). Local labels 8, 9, 12, 13,
/// 14, 15, 16 and 19 are this block's own.
///
/// The common cases are straight lines: a numbered or blocked neighbour costs a load and two
/// compares (7 cycles); the rare ones (a wrap of the ring, a full queue) branch out and back.
macro_rules! neighbour {
    ($target:tt, $fix:expr) => {
        concat!(
            "ld r23, Z\n",
            "cpi r23, 0x7E\n",
            "breq 8f\n",
            "cpi r23, 0xFE\n",
            "brne 9f\n",
            // Unexplored and not reached: its byte will be the distance with bit 7.
            "mov r23, r20\n",
            "ori r23, 0x80\n",
            "sbrc r21, 1\n",
            "rjmp 90f\n",
            neighbour!(@unexplored $target),
            // Out of the straight line: the ring's wrap, the full queue, the next fix-up.
            "15:\n",
            "movw r26, r6\n",
            "rjmp 16f\n",
            "19:\n",
            "rjmp 91f\n",
            $fix,
            // Explored and not reached: its byte will be the distance.
            "8:\n",
            neighbour!(@explored $target),
            "13:\n",
            "st Z, r23\n",
            "st X+, r30\n",
            "st X+, r31\n",
            "cp r26, r8\n",
            "cpc r27, r9\n",
            "breq 15b\n",
            "16:\n",
            "cp r26, r10\n",
            "cpc r27, r11\n",
            "breq 19b\n",
            "9:\n",
        )
    };
    (@unexplored plain) => {
        // Known cells only: not passed through.
        concat!("sbrc r21, 0\n", "rjmp 9f\n", "rjmp 13f\n")
    };
    (@unexplored target) => {
        // The target may be unexplored (a frontier cell): then it is the end point.
        concat!(
            "cp r30, r16\n",
            "cpc r31, r17\n",
            "brne 12f\n",
            "rjmp 90f\n",
            "12:\n",
            "sbrc r21, 0\n",
            "rjmp 9f\n",
            "rjmp 13f\n",
        )
    };
    (@explored plain) => {
        "mov r23, r20\n"
    };
    (@explored target) => {
        concat!(
            "mov r23, r20\n",
            "cp r30, r16\n",
            "cpc r31, r17\n",
            "brne 14f\n",
            "rjmp 90f\n",
            "14:\n",
        )
    };
}

/// Clears one map byte at `Z` and steps on: blocked stays 255, anything else keeps bit 7 and
/// becomes "not reached" (126, or 254 unexplored). `$l` is a local label of its own.
macro_rules! clear {
    ($l:literal) => {
        concat!(
            "ld r23, Z\n",
            "cpi r23, 0xFF\n",
            "breq ",
            $l,
            "f\n",
            "ori r23, 0x7F\n",
            "andi r23, 0xFE\n",
            $l,
            ":\n",
            "st Z+, r23\n",
        )
    };
}

/// One kernel: [`fill`] without a target (`plain`) or with one (`target`, whose address is
/// compared with every cell numbered). Returns the result code, the found cell's address and
/// the distance register.
macro_rules! kernel {
    ($name:ident, $target:tt) => {
        #[inline(never)]
        fn $name(
            queue: &mut [u16; QUEUE_SLOTS + 2],
            map: &mut Map,
            slots: u16,
            source_addr: u16,
            target_addr: u16,
            flags: u8,
        ) -> (u8, u16, u16) {
            let base = map.bytes_mut().as_mut_ptr() as usize as u16;
            let ring = queue.as_mut_ptr() as usize as u16;
            let ring_end = ring + 2 * slots;
            let code: u8;
            let found: u16;
            let dist: u16;
            // SAFETY: the block reads and writes only the map's 1024 bytes (every neighbour
            // address is the popped cell's plus or minus 1 or 32, wrapped back into the map;
            // `source_addr` is in it) and the `QUEUE_SLOTS + 2` words of `queue` (head and
            // tail wrap at the ring's end; the two counters follow it), both borrowed mutably
            // for the call. It uses no stack, leaves `r1` zero and the frame pointer alone, and
            // declares every register it changes.
            unsafe {
                core::arch::asm!(
                    // Clear the numbers: 256 rounds of 4 bytes.
                    "movw r30, r2",
                    "ldi r22, 0",
                    "1:",
                    clear!("2"),
                    clear!("3"),
                    clear!("4"),
                    clear!("5"),
                    "dec r22",
                    "brne 1b",
                    // Number the source 0 and queue it.
                    "ld r23, X",
                    "andi r23, 0x80",
                    "st X, r23",
                    "movw r30, r6",
                    "st Z+, r26",
                    "st Z+, r27",
                    "movw r10, r6",
                    "movw r12, r30",
                    "movw r26, r30",
                    "ldi r20, 1",
                    "ldi r24, 1",
                    "ldi r25, 0",
                    "movw r30, r8",
                    "ldi r23, 1",
                    "st Z, r23",
                    "std Z+1, r1",
                    "std Z+2, r23",
                    "std Z+3, r1",
                    "rjmp 10f",
                    // A level popped: the next one is the queue (out of the loop's straight line).
                    "50:",
                    "movw r14, r26",
                    "sub r14, r10",
                    "sbc r15, r11",
                    "brcc 3f",
                    "add r14, r8",
                    "adc r15, r9",
                    "sub r14, r6",
                    "sbc r15, r7",
                    "3:",
                    "lsr r15",
                    "ror r14",
                    "cp r14, r1",
                    "cpc r15, r1",
                    "brne 4f",
                    "rjmp 92f",
                    "4:",
                    "movw r30, r8",
                    "ld r22, Z",
                    "ldd r23, Z+1",
                    "add r22, r14",
                    "adc r23, r15",
                    "st Z, r22",
                    "std Z+1, r23",
                    "ldd r22, Z+2",
                    "ldd r23, Z+3",
                    "cp r22, r14",
                    "cpc r23, r15",
                    "brcc 5f",
                    "std Z+2, r14",
                    "std Z+3, r15",
                    "5:",
                    "adiw r24, 1",
                    "movw r12, r26",
                    "inc r20",
                    "cpi r20, 126",
                    "brne 11f",
                    "ldi r20, 0",
                    "rjmp 11f",
                    // The head's wrap; the north neighbour's wrap (first row to last).
                    "52:",
                    "movw r30, r6",
                    "rjmp 6f",
                    "51:",
                    "subi r31, 0xFC",
                    "rjmp 41f",
                    // The loop.
                    "10:",
                    "cp r10, r12",
                    "cpc r11, r13",
                    "breq 50b",
                    // Pop a cell; its column.
                    "11:",
                    "movw r30, r10",
                    "ld r18, Z+",
                    "ld r19, Z+",
                    "cp r30, r8",
                    "cpc r31, r9",
                    "breq 52b",
                    "6:",
                    "movw r10, r30",
                    "mov r22, r18",
                    "sub r22, r2",
                    "andi r22, 0x1F",
                    // North: 32 back.
                    "movw r30, r18",
                    "sbiw r30, 32",
                    "cp r30, r2",
                    "cpc r31, r3",
                    "brcs 51b",
                    "41:",
                    neighbour!($target, concat!("53:\n", "sbiw r30, 32\n", "rjmp 42f\n")),
                    // East: 1 on (the last column wraps to the first).
                    "movw r30, r18",
                    "adiw r30, 1",
                    "cpi r22, 31",
                    "breq 53b",
                    "42:",
                    neighbour!($target, concat!("54:\n", "subi r31, 4\n", "rjmp 43f\n")),
                    // South: 32 on (the last row wraps to the first).
                    "movw r30, r18",
                    "adiw r30, 32",
                    "cp r30, r4",
                    "cpc r31, r5",
                    "brcc 54b",
                    "43:",
                    neighbour!($target, concat!("55:\n", "adiw r30, 32\n", "rjmp 44f\n")),
                    // West: 1 back (the first column wraps to the last).
                    "movw r30, r18",
                    "sbiw r30, 1",
                    "cpi r22, 0",
                    "breq 55b",
                    "44:",
                    neighbour!($target, ""),
                    "rjmp 10b",
                    // Found: number it; reached += the next level so far and it.
                    "90:",
                    "st Z, r23",
                    "movw r14, r26",
                    "sub r14, r12",
                    "sbc r15, r13",
                    "brcc 17f",
                    "add r14, r8",
                    "adc r15, r9",
                    "sub r14, r6",
                    "sbc r15, r7",
                    "17:",
                    "lsr r15",
                    "ror r14",
                    "movw r18, r30",
                    "movw r30, r8",
                    "ld r22, Z",
                    "ldd r23, Z+1",
                    "add r22, r14",
                    "adc r23, r15",
                    "subi r22, 0xFF",
                    "sbci r23, 0xFF",
                    "st Z, r22",
                    "std Z+1, r23",
                    "movw r30, r18",
                    "ldi r23, 1",
                    "rjmp 99f",
                    "91:",
                    "ldi r23, 2",
                    "rjmp 99f",
                    "92:",
                    "ldi r23, 0",
                    "99:",
                    in("r3r2") base,
                    in("r5r4") base + 1024,
                    in("r7r6") ring,
                    in("r9r8") ring_end,
                    out("r11r10") _,
                    out("r13r12") _,
                    out("r15r14") _,
                    in("r17r16") target_addr,
                    out("r19r18") _,
                    out("r20") _,
                    in("r21") flags,
                    out("r22") _,
                    out("r23") code,
                    out("r25r24") dist,
                    inout("X") source_addr => _,
                    out("Z") found,
                    options(nostack),
                );
            }

            (code, found, dist)
        }
    };
}

kernel!(kernel_plain, plain);
kernel!(kernel_target, target);

/// The fill of [`super::Flood::fill`] on the chip: clears the numbers, numbers `source` 0
/// and floods from it, with a ring of `slots` slots. `source` must not be blocked (the
/// caller checks it). [`FloodError::QueueFull`] when the ring ran full: the caller then runs
/// the portable fill, which goes on level by level.
pub(super) fn fill(
    queue: &mut [u16; QUEUE_SLOTS + 2],
    slots: u16,
    map: &mut Map,
    source: Cell,
    known_only: bool,
    stop_unexplored: bool,
    target: Option<Cell>,
) -> Result<Fill, FloodError> {
    let base = map.bytes_mut().as_mut_ptr() as usize as u16;
    let flags = known_only as u8 | (stop_unexplored as u8) << 1;
    let source_addr = base + source.index() as u16;
    let (code, found, dist) = match target {
        None => kernel_plain(queue, map, slots, source_addr, 0, flags),
        Some(t) => kernel_target(
            queue,
            map,
            slots,
            source_addr,
            base + t.index() as u16,
            flags,
        ),
    };
    // The two counters follow the ring's `slots` slots (`slots <= QUEUE_SLOTS`).
    let reached = queue[slots as usize];
    let peak_queue = queue[slots as usize + 1];
    match code {
        0 => Ok(Fill {
            reached,
            max_dist: dist - 1,
            found: None,
            peak_queue,
        }),
        1 => Ok(Fill {
            reached,
            max_dist: dist,
            found: Some((Cell::from_index(found.wrapping_sub(base)), dist)),
            peak_queue,
        }),
        _ => Err(FloodError::QueueFull),
    }
}
