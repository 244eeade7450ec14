//! Breadth-first flood fill over the map (SPEC 4.5), with a fixed-size queue.
//!
//! A fill numbers cells by their distance from a source cell, writing the numbers into the
//! map (see [`crate::map`] for the byte layout). It can run to the end ([`Stop::Full`]), stop
//! at the first unexplored cell the wave reaches (the seed's early stop for exploration,
//! [`Stop::FirstUnexplored`]), or stop once a given cell is numbered ([`Stop::Target`]).
//! [`FillMode`] says whether unexplored cells are passable (optimistic) or not (known cells
//! only).
//!
//! Cells the fill did not reach are reset to "not reached" before it starts, so no stale
//! number ever survives a fill.

use crate::cell::Cell;
use crate::cellset::CellSet;
use crate::map::{Knowledge, Map, BLOCKED, DIST_MOD, OPEN_UNREACHED, UNEXPLORED_BIT};

/// Capacity of the flood queue, in cells: 683 (1366 bytes).
///
/// # Why 683 always suffices
///
/// The queue is a ring buffer; a cell is pushed only when it gets its number, which happens
/// once per fill, and a cell is popped before its neighbours are looked at. Count the pushes
/// after `k >= 1` pops. The source has at most 4 neighbours to push; every other popped cell
/// has at most 3, because one of its 4 neighbours is the cell it was reached from, which is
/// numbered already. So at most `1 + 4 + 3(k - 1) = 3k + 2` cells were ever pushed, and the
/// queue holds at most `3k + 2 - k = 2k + 2`. Also, at most all `N = 1024` cells are ever
/// pushed, so the queue holds at most `1024 - k`. Both bounds hold at once, so the queue never
/// holds more than `max over k of min(2k + 2, 1024 - k)`, reached where `2k + 2 = 1024 - k`:
/// at `k = 341`, `min(684, 683) = 683`; at `k = 340`, `min(682, 684) = 682`. Before the first
/// pop it holds 1. Hence 683 entries are enough for every map, whatever its walls.
///
/// A push into a full queue would still be caught and returned as
/// [`FloodError::QueueFull`]; the property tests check that it never happens and that the
/// measured peak ([`Fill::peak_queue`]) stays within the bound.
pub const QUEUE_CAPACITY: usize = 683;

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
    /// The most cells the queue held at once.
    pub peak_queue: u16,
}

/// Why a fill failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FloodError {
    /// The source cell is known to be blocked.
    SourceBlocked(Cell),
    /// The queue was full when a cell had to be pushed (proven impossible; see
    /// [`QUEUE_CAPACITY`]).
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

/// Where a fill records which cells it has reached.
trait Marks {
    /// Whether `cell` is known blocked.
    fn blocked(&self, cell: Cell) -> bool;
    /// Forgets every mark and marks `source` at distance 0.
    fn reset(&mut self, source: Cell);
    /// `None` if `cell` is blocked or already reached, else whether it is unexplored.
    fn fresh(&self, cell: Cell) -> Option<bool>;
    /// Marks `cell` reached at distance `dist_mod` (modulo 126).
    fn mark(&mut self, cell: Cell, dist_mod: u8);
}

/// The seed's way: the numbers go into the map bytes.
struct MapMarks<'a>(&'a mut Map);

impl Marks for MapMarks<'_> {
    fn blocked(&self, cell: Cell) -> bool {
        self.0.raw(cell) == BLOCKED
    }

    fn reset(&mut self, source: Cell) {
        self.0.clear_numbers();
        self.0.write_number(source, 0);
    }

    #[inline]
    fn fresh(&self, cell: Cell) -> Option<bool> {
        let b = self.0.raw(cell);
        // Blocked cells have all seven low bits set; reached cells hold a distance.
        (b & !UNEXPLORED_BIT == OPEN_UNREACHED).then_some(b & UNEXPLORED_BIT != 0)
    }

    #[inline]
    fn mark(&mut self, cell: Cell, dist_mod: u8) {
        self.0.write_number(cell, dist_mod);
    }
}

/// Marks in a separate set; the map is only read.
struct SetMarks<'a> {
    map: &'a Map,
    reached: &'a mut CellSet,
}

impl Marks for SetMarks<'_> {
    fn blocked(&self, cell: Cell) -> bool {
        self.map.raw(cell) == BLOCKED
    }

    fn reset(&mut self, source: Cell) {
        *self.reached = CellSet::new();
        self.reached.insert(source);
    }

    #[inline]
    fn fresh(&self, cell: Cell) -> Option<bool> {
        match self.map.knowledge(cell) {
            Knowledge::Blocked => None,
            _ if self.reached.contains(cell) => None,
            k => Some(k == Knowledge::Unexplored),
        }
    }

    #[inline]
    fn mark(&mut self, cell: Cell, _: u8) {
        self.reached.insert(cell);
    }
}

/// The flood-fill engine: just its queue, reused by every fill.
pub struct Flood {
    queue: [u16; QUEUE_CAPACITY],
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
            queue: [0; QUEUE_CAPACITY],
        }
    }

    /// Numbers the cells of `map` by breadth-first distance from `source`.
    ///
    /// # Errors
    ///
    /// [`FloodError::SourceBlocked`] if `source` is known blocked; [`FloodError::QueueFull`]
    /// never in practice (see [`QUEUE_CAPACITY`]).
    pub fn fill(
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
            Stop::Target(t) if t == source => Ok(Fill {
                found: Some((source, 0)),
                ..Self::begin(map, source)?
            }),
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
        is_target: impl FnMut(Cell, bool, u16) -> bool,
    ) -> Result<Fill, FloodError> {
        self.run(&mut MapMarks(map), source, mode, is_target)
    }

    /// A breadth-first search like [`Flood::fill_until`] that leaves the map's numbers alone:
    /// it marks the cells it reaches in `reached` instead, so that `is_target` can read the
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
        is_target: impl FnMut(Cell, bool, u16) -> bool,
    ) -> Result<Fill, FloodError> {
        self.run(&mut SetMarks { map, reached }, source, mode, is_target)
    }

    fn run<M: Marks>(
        &mut self,
        marks: &mut M,
        source: Cell,
        mode: FillMode,
        mut is_target: impl FnMut(Cell, bool, u16) -> bool,
    ) -> Result<Fill, FloodError> {
        let mut out = Self::start(marks, source)?;
        let mut head = 0usize;
        let mut len = 1usize;
        self.queue[0] = source.index() as u16;
        let mut level: u16 = 0;
        let mut level_left: u16 = 1;
        let mut next_level: u16 = 0;
        let mut next_mod: u8 = 1;
        while len > 0 {
            let cell = Cell::from_index(self.queue[head]);
            head = if head + 1 == QUEUE_CAPACITY {
                0
            } else {
                head + 1
            };
            len -= 1;
            let i = cell.index() as u16;
            // The four neighbours on the torus, by bit arithmetic (no match in the loop).
            let row = i & 0x3E0;
            let neighbours = [
                i.wrapping_sub(32) & 0x3FF,
                row | ((i + 1) & 0x1F),
                (i + 32) & 0x3FF,
                row | (i.wrapping_sub(1) & 0x1F),
            ];
            for n in neighbours {
                let n = Cell::from_index(n);
                let Some(unexplored) = marks.fresh(n) else {
                    continue;
                };
                let endpoint = is_target(n, unexplored, level + 1);
                if unexplored && mode == FillMode::Known && !endpoint {
                    continue;
                }
                marks.mark(n, next_mod);
                if endpoint {
                    out.reached += next_level + 1;
                    out.max_dist = level + 1;
                    out.found = Some((n, level + 1));
                    return Ok(out);
                }
                if len == QUEUE_CAPACITY {
                    return Err(FloodError::QueueFull);
                }
                let mut tail = head + len;
                if tail >= QUEUE_CAPACITY {
                    tail -= QUEUE_CAPACITY;
                }
                self.queue[tail] = n.index() as u16;
                len += 1;
                next_level += 1;
            }
            out.peak_queue = out.peak_queue.max(len as u16);
            level_left -= 1;
            if level_left == 0 {
                out.reached += next_level;
                if next_level > 0 {
                    out.max_dist = level + 1;
                }
                level += 1;
                level_left = next_level;
                next_level = 0;
                next_mod = if next_mod + 1 == DIST_MOD {
                    0
                } else {
                    next_mod + 1
                };
            }
        }
        Ok(out)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn open_all(map: &mut Map) {
        for i in 0..1024 {
            map.set(Cell::from_index(i), Knowledge::Open);
        }
    }

    #[test]
    fn full_fill_of_open_torus() {
        let mut map = Map::new();
        open_all(&mut map);
        let mut flood = Flood::new();
        let fill = flood
            .fill(&mut map, Cell::new(0, 0), FillMode::Known, Stop::Full)
            .unwrap();
        assert_eq!(fill.reached, 1024);
        assert_eq!(fill.max_dist, 32);
        assert_eq!(map.number(Cell::new(16, 16)), Some(32));
        assert_eq!(map.number(Cell::new(31, 31)), Some(2));
    }

    #[test]
    fn early_stop_reaches_nearest_unexplored() {
        let mut map = Map::new();
        for col in 0..5 {
            map.set(Cell::new(3, col), Knowledge::Open);
        }
        for col in 0..6 {
            map.set(Cell::new(2, col), Knowledge::Blocked);
            map.set(Cell::new(4, col), Knowledge::Blocked);
        }
        map.set(Cell::new(3, 31), Knowledge::Blocked);
        let mut flood = Flood::new();
        let fill = flood
            .fill(
                &mut map,
                Cell::new(3, 0),
                FillMode::Known,
                Stop::FirstUnexplored,
            )
            .unwrap();
        assert_eq!(fill.found, Some((Cell::new(3, 5), 5)));
        assert!(map.is_unexplored(Cell::new(3, 5)));
    }

    #[test]
    fn blocked_source_is_an_error() {
        let mut map = Map::new();
        map.set(Cell::new(1, 1), Knowledge::Blocked);
        let err = Flood::new()
            .fill(&mut map, Cell::new(1, 1), FillMode::Known, Stop::Full)
            .unwrap_err();
        assert_eq!(err, FloodError::SourceBlocked(Cell::new(1, 1)));
    }

    #[test]
    fn target_unexplored_in_known_mode() {
        let mut map = Map::new();
        map.set(Cell::new(0, 0), Knowledge::Open);
        let mut flood = Flood::new();
        let d = flood
            .distance(&mut map, Cell::new(0, 0), Cell::new(0, 1), FillMode::Known)
            .unwrap();
        assert_eq!(d, Some(1));
        let d = flood
            .distance(&mut map, Cell::new(0, 0), Cell::new(0, 2), FillMode::Known)
            .unwrap();
        assert_eq!(d, None);
        let d = flood
            .distance(
                &mut map,
                Cell::new(0, 0),
                Cell::new(5, 5),
                FillMode::Optimistic,
            )
            .unwrap();
        assert_eq!(d, Some(10));
    }
}
