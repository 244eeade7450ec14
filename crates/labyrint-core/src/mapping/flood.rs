//! Breadth-first flood fill over the map (SPEC 4.5), with a fixed-size queue.
//!
//! A fill numbers cells by their distance from a source cell, writing the numbers into the
//! map (see [`crate::mapping::map`] for the byte layout). It can run to the end ([`Stop::Full`]), stop
//! at the first unexplored cell the wave reaches (the seed's early stop for exploration,
//! [`Stop::FirstUnexplored`]), or stop once a given cell is numbered ([`Stop::Target`]).
//! [`FillMode`] says whether unexplored cells are passable (optimistic) or not (known cells
//! only).
//!
//! Cells the fill did not reach are reset to "not reached" before it starts, so no stale
//! number ever survives a fill.
//!
//! On the ATmega1284P, [`Flood::fill`] runs the same fill with its inner loop in AVR assembly
//! (module `avr`, built for the chip only; see its docs); [`Flood::fill_portable`] is the Rust
//! loop that the PC always runs, and the chip's benchmark checks the two against each other.

use crate::mapping::cell::Cell;
use crate::mapping::cellset::CellSet;
use crate::mapping::map::{Map, DIST_MOD, OPEN_UNREACHED, UNEXPLORED_BIT};

#[cfg(target_arch = "avr")]
mod avr;
mod levels;
mod marks;
mod slice;
#[cfg(test)]
mod tests;

use core::task::Poll;
use levels::{overflow, Levels, Ring};
use marks::{MapMarks, Marks, SetMarks};
use slice::{Paused, Sliced};
pub use slice::{ASM_CELLS_PER_POP, UNSLICED};

/// Capacity of the flood queue, in cells: 511 (a ring of 512 slots, one spare, 1024 bytes).
///
/// # What a full queue means
///
/// The queue is a ring buffer; a cell is pushed only when it gets its number, which happens
/// once per fill, and a cell is popped before its neighbours are looked at. Count the pushes
/// after `k >= 1` pops. The source has at most 4 neighbours to push; every other popped cell
/// has at most 3, because one of its 4 neighbours is the cell it was reached from, which is
/// numbered already. So at most `1 + 4 + 3(k - 1) = 3k + 2` cells were ever pushed, and the
/// queue holds at most `3k + 2 - k = 2k + 2`. Also, at most all `N = 1024` cells are ever
/// pushed, so the queue holds at most `1024 - k`. Both bounds hold at once, so the queue never
/// holds more than `max over k of min(2k + 2, 1024 - k)`, reached where `2k + 2 = 1024 - k`:
/// [`PROVEN_CAPACITY`] = 683 entries are enough for every map, whatever its walls.
///
/// That bound counts tree-shaped frontiers that a grid cannot hold for long: an open 32 x 32
/// torus needs 64 entries at most, the widest corpus maze far fewer. So the ring is smaller,
/// to keep the planner within its 1.5 KB, and a fill whose queue does run full does not fail:
/// it goes on level by level with the level's cells in two [`CellSet`]s on the stack (256
/// bytes, only then), with the same distances, marks and callbacks (a cell offered in bit
/// order rather than queue order within its level). The property tests drive that path with
/// queues of a few cells ([`Flood::with_queue_limit`]) against a reference fill.
pub const QUEUE_CAPACITY: usize = 511;

/// A queue that never runs full, whatever the map (see [`QUEUE_CAPACITY`]).
pub const PROVEN_CAPACITY: usize = 683;

/// Which cells a fill may pass through.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FillMode {
    /// Only cells known to be open (unexplored cells are treated as blocked): pessimistic.
    Known,
    /// Open and unexplored cells (unexplored cells are treated as open): optimistic.
    Optimistic,
}

/// When a fill stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stop {
    /// When every reachable cell is numbered.
    Full,
    /// As soon as the wave reaches an unexplored cell (the seed's early stop). The cell is
    /// numbered and returned in [`Fill::found`]; it is a nearest unexplored cell.
    FirstUnexplored,
    /// As soon as this cell is numbered. In [`FillMode::Known`] the target may itself be
    /// unexplored (a frontier cell); it is then numbered but not passed through.
    Target(Cell),
}

/// What a fill does with a cell it reaches ([`Flood::fill_with`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Visit {
    /// Number it and go on through it.
    Pass,
    /// Leave it unnumbered and do not go through it (it cannot matter to the caller, nor can
    /// any cell that is reached only through it).
    Prune,
    /// Number it and stop: it is the [`Fill::found`] cell.
    Stop,
}

/// What a fill did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fill {
    /// Cells numbered, the source included.
    pub reached: u16,
    /// The largest distance numbered.
    pub max_dist: u16,
    /// The cell the fill stopped at ([`Stop::FirstUnexplored`], [`Stop::Target`]) and its
    /// true distance from the source.
    pub found: Option<(Cell, u16)>,
    /// The widest level of the fill: the most cells the queue held between two levels (it
    /// may hold more while one level is popped and the next pushed; when it runs full the
    /// fill goes on level by level, see [`QUEUE_CAPACITY`]).
    pub peak_queue: u16,
}

/// Why a fill failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FloodError {
    /// The source cell is known to be blocked.
    SourceBlocked(Cell),
    /// The queue was full when a cell had to be pushed. No fill returns it any more (a full
    /// queue goes on level by level, see [`QUEUE_CAPACITY`]); kept so that callers' matches
    /// need not change.
    QueueFull,
}

impl core::fmt::Display for FloodError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FloodError::SourceBlocked(c) => {
                write!(f, "flood source ({}, {}) is blocked", c.row(), c.col())
            }
            FloodError::QueueFull => write!(f, "flood queue full ({QUEUE_CAPACITY} cells)"),
        }
    }
}

impl core::error::Error for FloodError {}

/// The flood-fill engine: just its queue, reused by every fill.
pub struct Flood {
    /// The ring (`QUEUE_SLOTS` words) and two words the chip's loop counts in.
    queue: [u16; QUEUE_SLOTS + 2],
    /// Slots of the ring in use: `QUEUE_SLOTS`, less only in tests.
    slots: u16,
    fills: u16,
    /// Pops the current slice may still do, and the slice's size (see [`Flood::begin_slice`]).
    budget: u16,
    slice: u16,
    /// The sliced fill that ran out of its slice, if any (see [`Flood::fill_sliced`]).
    paused: Option<Paused>,
}

/// Slots of the ring: one more than it may hold, so that full and empty differ.
const QUEUE_SLOTS: usize = QUEUE_CAPACITY + 1;

/// Cells held by a ring of `slots` from `from` up to (not including) `to`.
#[inline]
fn ring_len(from: usize, to: usize, slots: usize) -> u16 {
    (if to >= from {
        to - from
    } else {
        to + slots - from
    }) as u16
}

/// What [`offer`] did with a neighbour.
enum Offer {
    /// Numbered or blocked already, pruned, or (known cells only) unexplored.
    Nothing,
    /// Numbered now: to be pushed.
    Push,
    /// Numbered now, and the fill stops there.
    Found,
}

/// Offers cell index `n`, reached at `dist` (`next_mod` modulo 126), to a fill: the one
/// neighbour step of both the queue loop and the level loop.
#[inline(always)]
fn offer<M: Marks + ?Sized, V: FnMut(Cell, bool, u16) -> Visit + ?Sized>(
    marks: &mut M,
    n: u16,
    dist: u16,
    next_mod: u8,
    known_only: bool,
    visit: &mut V,
) -> Offer {
    let b = marks.byte(n);
    if b & !UNEXPLORED_BIT != OPEN_UNREACHED {
        return Offer::Nothing;
    }
    let unexplored = b >= UNEXPLORED_BIT;
    let v = visit(Cell::from_index(n), unexplored, dist);
    let endpoint = v == Visit::Stop;
    if endpoint || (v == Visit::Pass && !(unexplored && known_only)) {
        marks.mark(n, b, next_mod);
        if endpoint {
            Offer::Found
        } else {
            Offer::Push
        }
    } else {
        Offer::Nothing
    }
}

/// The four neighbours of cell index `i` on the torus (north, east, south, west), by bit
/// arithmetic: the row is bits 5 to 9, the column bits 0 to 4.
#[inline(always)]
fn neighbours(i: u16) -> [u16; 4] {
    let row = i & 0x3E0;
    [
        i.wrapping_sub(32) & 0x3FF,
        row | ((i + 1) & 0x1F),
        (i + 32) & 0x3FF,
        row | (i.wrapping_sub(1) & 0x1F),
    ]
}

/// The residue modulo 126 after `r`.
#[inline(always)]
fn next_residue(r: u8) -> u8 {
    if r + 1 == DIST_MOD {
        0
    } else {
        r + 1
    }
}

impl Default for Flood {
    fn default() -> Self {
        Flood::new()
    }
}

impl Flood {
    /// A flood engine with an empty queue.
    pub const fn new() -> Flood {
        Flood {
            queue: [0; QUEUE_SLOTS + 2],
            slots: QUEUE_SLOTS as u16,
            fills: 0,
            budget: UNSLICED,
            slice: UNSLICED,
            paused: None,
        }
    }

    /// A flood engine whose queue holds at most `cells` cells (at least 1, at most
    /// [`QUEUE_CAPACITY`]): for tests of what a fill does when its queue runs full.
    #[doc(hidden)]
    pub const fn with_queue_limit(cells: u16) -> Flood {
        let cells = if cells < 1 {
            1
        } else if cells as usize > QUEUE_CAPACITY {
            QUEUE_CAPACITY as u16
        } else {
            cells
        };
        Flood {
            queue: [0; QUEUE_SLOTS + 2],
            slots: cells + 1,
            fills: 0,
            budget: UNSLICED,
            slice: UNSLICED,
            paused: None,
        }
    }

    /// How many fills this engine has run (wrapping): a caller that left numbers in a map can
    /// tell whether they are still there.
    pub fn fills(&self) -> u16 {
        self.fills
    }

    /// Numbers the cells of `map` by breadth-first distance from `source`.
    ///
    /// # Errors
    ///
    /// [`FloodError::SourceBlocked`] if `source` is known blocked; [`FloodError::QueueFull`]
    /// never in practice (see [`QUEUE_CAPACITY`]).
    ///
    /// It charges the slice (see [`Flood::begin_slice`]) a pop for every
    /// [`ASM_CELLS_PER_POP`] cells it numbered, on every target, so that a mission is sliced
    /// alike on the PC and the chip.
    pub fn fill(
        &mut self,
        map: &mut Map,
        source: Cell,
        mode: FillMode,
        stop: Stop,
    ) -> Result<Fill, FloodError> {
        let budget = self.budget;
        let fill = self.fill_unmetered(map, source, mode, stop);
        self.budget = budget;
        if let Ok(f) = &fill {
            self.charge(f.reached / ASM_CELLS_PER_POP);
        }
        fill
    }

    /// [`Flood::fill`] without its charge.
    fn fill_unmetered(
        &mut self,
        map: &mut Map,
        source: Cell,
        mode: FillMode,
        stop: Stop,
    ) -> Result<Fill, FloodError> {
        #[cfg(target_arch = "avr")]
        {
            let target = match stop {
                Stop::Target(t) if t == source => {
                    return self.fill_portable(map, source, mode, stop)
                }
                Stop::Target(t) => Some(t),
                _ => None,
            };
            if map.raw(source) == crate::mapping::map::BLOCKED {
                return Err(FloodError::SourceBlocked(source));
            }
            self.fills = self.fills.wrapping_add(1);
            self.paused = None;
            let fill = avr::fill(
                &mut self.queue,
                self.slots,
                map,
                source,
                mode == FillMode::Known,
                stop == Stop::FirstUnexplored,
                target,
            );
            match fill {
                // The queue ran full (no corpus map does that): the portable fill goes on
                // level by level.
                Err(FloodError::QueueFull) => self.fill_portable(map, source, mode, stop),
                other => other,
            }
        }
        #[cfg(not(target_arch = "avr"))]
        self.fill_portable(map, source, mode, stop)
    }

    /// [`Flood::fill`] by the portable loop, on every target. On the PC `fill` is this; on
    /// the chip `fill` runs an assembly loop with the same results, and the chip's benchmark
    /// checks the two against each other.
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`].
    #[doc(hidden)]
    pub fn fill_portable(
        &mut self,
        map: &mut Map,
        source: Cell,
        mode: FillMode,
        stop: Stop,
    ) -> Result<Fill, FloodError> {
        match stop {
            Stop::Full => self.fill_until(map, source, mode, |_, _, _| false),
            Stop::FirstUnexplored => {
                self.fill_until(map, source, mode, |_, unexplored, _| unexplored)
            }
            Stop::Target(t) if t == source => {
                self.fills = self.fills.wrapping_add(1);
                self.paused = None;
                Ok(Fill {
                    found: Some((source, 0)),
                    ..Self::begin(map, source)?
                })
            }
            Stop::Target(t) => self.fill_until(map, source, mode, |c, _, _| c == t),
        }
    }

    /// Clears the numbers and numbers the source 0.
    fn begin(map: &mut Map, source: Cell) -> Result<Fill, FloodError> {
        let mut marks = MapMarks(map);
        Self::start(&mut marks, source)
    }

    fn start<M: Marks>(marks: &mut M, source: Cell) -> Result<Fill, FloodError> {
        if marks.blocked(source) {
            return Err(FloodError::SourceBlocked(source));
        }
        marks.reset(source);
        Ok(Fill {
            reached: 1,
            max_dist: 0,
            found: None,
            peak_queue: 1,
        })
    }

    /// Numbers cells like [`Flood::fill`] and stops at the first cell for which
    /// `is_target(cell, unexplored, distance)` holds; that cell is in [`Fill::found`]. It is a
    /// nearest such cell: cells are offered in order of distance. In [`FillMode::Known`],
    /// unexplored cells are offered to `is_target` as possible end points but never passed
    /// through. The source itself is not offered.
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`].
    pub fn fill_until(
        &mut self,
        map: &mut Map,
        source: Cell,
        mode: FillMode,
        mut is_target: impl FnMut(Cell, bool, u16) -> bool,
    ) -> Result<Fill, FloodError> {
        self.fill_with(map, source, mode, |c, u, d| {
            if is_target(c, u, d) {
                Visit::Stop
            } else {
                Visit::Pass
            }
        })
    }

    /// Numbers cells like [`Flood::fill_until`], asking `visit(cell, unexplored, distance)`
    /// what to do with each cell it reaches: go on, prune it (an A*-style bound: a cell that
    /// cannot lie on any path the caller wants is left out with everything behind it), or
    /// stop there. A pruned cell may be offered again from another neighbour.
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`].
    pub fn fill_with(
        &mut self,
        map: &mut Map,
        source: Cell,
        mode: FillMode,
        mut visit: impl FnMut(Cell, bool, u16) -> Visit,
    ) -> Result<Fill, FloodError> {
        // One fill loop whatever the visitor and the mode (the firmware's flash).
        let visit: &mut dyn FnMut(Cell, bool, u16) -> Visit = &mut visit;
        let marks = &mut MapMarks(map);
        self.run(marks, source, visit, Sliced::No, mode == FillMode::Known)
            .map(slice::whole)
    }

    /// A breadth-first search like [`Flood::fill_with`] that leaves the map's numbers alone:
    /// it marks the cells it reaches in `reached` instead, so that `visit` can read the
    /// numbers of an earlier fill while this one runs (two distance fields from one byte map
    /// and a 128-byte set).
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`].
    pub fn search(
        &mut self,
        map: &Map,
        reached: &mut CellSet,
        source: Cell,
        mode: FillMode,
        mut visit: impl FnMut(Cell, bool, u16) -> Visit,
    ) -> Result<Fill, FloodError> {
        let visit: &mut dyn FnMut(Cell, bool, u16) -> Visit = &mut visit;
        let marks = &mut SetMarks { map, reached };
        self.run(marks, source, visit, Sliced::No, mode == FillMode::Known)
            .map(slice::whole)
    }

    /// The fill; `known_only` is [`FillMode::Known`] (a run-time flag, one compare a
    /// neighbour beside the visitor's indirect call: a loop per mode cost the firmware 1.8 KB
    /// of flash a copy). With `Sliced::Yes(tag)` it pops at most the slice's budget, then keeps
    /// where it stands and returns `Pending`; the next call with the same tag and source goes
    /// on from there (see [`Flood::fill_sliced`]).
    fn run<M: Marks>(
        &mut self,
        marks: &mut M,
        source: Cell,
        mut visit: impl FnMut(Cell, bool, u16) -> Visit,
        sliced: Sliced,
        known_only: bool,
    ) -> Result<Poll<Fill>, FloodError> {
        let slots = self.slots as usize;
        let resumed = match (sliced, self.paused.take()) {
            (Sliced::Yes(tag), Some(p)) if p.tag == tag && p.source == source.index() as u16 => {
                Some(p)
            }
            _ => None,
        };
        // A ring of `slots` slots, one spare: `head == tail` only when empty. The cells of
        // the level being popped end at `level_end`; the next level's follow. `dist` is the
        // distance of the cells pushed now, `next_mod` its residue modulo 126.
        let (mut out, mut head, mut tail, mut level_end, mut dist, mut next_mod) = match resumed {
            Some(p) => (
                p.out,
                p.head as usize,
                p.tail as usize,
                p.level_end as usize,
                p.dist,
                p.next_mod,
            ),
            None => {
                self.fills = self.fills.wrapping_add(1);
                let out = Self::start(marks, source)?;
                self.queue[0] = source.index() as u16;
                (out, 0usize, 1usize, 1usize, 1u16, 1u8)
            }
        };
        let metered = self.slice != UNSLICED;
        let q = &mut self.queue;
        // The loop ends by returning, or by breaking with the cell being looked at when the
        // ring ran full (one call of the rare path, not one per neighbour).
        let interrupted: u16 = 'fill: loop {
            if metered {
                if self.budget == 0 {
                    if let Sliced::Yes(tag) = sliced {
                        self.paused = Some(Paused {
                            tag,
                            source: source.index() as u16,
                            head: head as u16,
                            tail: tail as u16,
                            level_end: level_end as u16,
                            dist,
                            next_mod,
                            out,
                        });
                        return Ok(Poll::Pending);
                    }
                } else {
                    self.budget -= 1;
                }
            }
            if head == level_end {
                // A level is popped: the queue holds exactly the cells at `dist`.
                let size = ring_len(head, tail, slots);
                if size == 0 {
                    return Ok(Poll::Ready(out));
                }
                out.reached += size;
                out.max_dist = dist;
                out.peak_queue = out.peak_queue.max(size);
                dist += 1;
                level_end = tail;
                next_mod = next_residue(next_mod);
            }
            let i = q[head];
            head = if head + 1 >= slots { 0 } else { head + 1 };
            // The four neighbours, unrolled; each a load and a compare when it is numbered or
            // blocked already.
            macro_rules! neighbour {
                ($fill:lifetime, $n:expr) => {{
                    let n: u16 = $n;
                    match offer(marks, n, dist, next_mod, known_only, &mut visit) {
                        Offer::Nothing => {}
                        Offer::Found => {
                            out.reached += ring_len(level_end, tail, slots) + 1;
                            out.max_dist = dist;
                            out.found = Some((Cell::from_index(n), dist));
                            return Ok(Poll::Ready(out));
                        }
                        Offer::Push => {
                            q[tail] = n;
                            tail = if tail + 1 >= slots { 0 } else { tail + 1 };
                            if tail == head {
                                break $fill i;
                            }
                        }
                    }
                }};
            }
            let [north, east, south, west] = neighbours(i);
            neighbour!('fill, north);
            neighbour!('fill, east);
            neighbour!('fill, south);
            neighbour!('fill, west);
        };
        let at = Ring {
            q: &q[..slots],
            head,
            level_end,
        };
        let state = Levels {
            dist,
            next_mod,
            pushed: 0,
        };
        overflow(marks, at, interrupted, state, out, known_only, &mut visit).map(Poll::Ready)
    }

    /// The length of the shortest path from `from` to `to` in `mode`, or `None` if there is
    /// none. Leaves the numbers of a fill from `from` in the map.
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`].
    pub fn distance(
        &mut self,
        map: &mut Map,
        from: Cell,
        to: Cell,
        mode: FillMode,
    ) -> Result<Option<u16>, FloodError> {
        let fill = self.fill(map, from, mode, Stop::Target(to))?;
        Ok(fill.found.map(|(_, d)| d))
    }
}
