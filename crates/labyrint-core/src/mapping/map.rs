//! The robot's map: the seed's 32 x 32 matrix of bytes (SPEC 4.4).
//!
//! One byte per cell holds both what the robot knows of the cell and the number the last flood
//! fill wrote into it, as in the seed:
//!
//! | byte | meaning |
//! | --- | --- |
//! | `255` | not passable: a wall was seen ([`BLOCKED`]) |
//! | `254` | not explored, the initial value ([`UNEXPLORED`]) |
//! | `0..=125` | explored and open; distance from the last fill's source, modulo 126 |
//! | `126` | explored and open, not reached by the last fill ([`OPEN_UNREACHED`]) |
//! | `128..=253` | not explored, reached by the last *optimistic* fill; distance is `byte - 128`, modulo 126 |
//!
//! The seed keeps distances `0..=253` in explored cells only. Two things made us refine it
//! without spending a byte more: a 31 x 31 maze has paths far longer than 253 cells, and the
//! proof of the shortest path (SPEC 4.5) floods *through* unexplored cells, which must stay
//! marked unexplored. So bit 7 says "not explored" (255 and 254 keep their seed meaning), and
//! the low seven bits hold the distance modulo 126, with 126 meaning "not reached". Modulo 126
//! loses nothing for navigation: on this bipartite grid two neighbouring cells reached by the
//! same breadth-first fill differ by exactly one in distance, so "the neighbour with the next
//! lower number" is unambiguous. Every fill first resets all numbers, so a value left over
//! from an earlier fill can never be mistaken for a fresh one (the seed's warning about stale
//! values).

use crate::mapping::cell::{Cell, CELLS};

/// Byte of a cell where a wall was seen.
pub const BLOCKED: u8 = 255;
/// Byte of a cell not explored (and not reached by the last fill): the initial value.
pub const UNEXPLORED: u8 = 254;
/// Byte of an explored open cell that the last fill did not reach.
pub const OPEN_UNREACHED: u8 = 126;
/// Distances are stored modulo this.
pub const DIST_MOD: u8 = 126;
/// Bit 7: the cell is not explored (or blocked, when all bits are set).
pub(crate) const UNEXPLORED_BIT: u8 = 0x80;

/// What the robot knows of a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Knowledge {
    /// Seen and passable.
    Open,
    /// Seen and not passable.
    Blocked,
    /// Not seen yet.
    Unexplored,
}

/// The robot's map of the maze: 1024 bytes, nothing else.
#[derive(Clone, PartialEq, Eq)]
pub struct Map {
    bytes: [u8; CELLS],
}

impl Default for Map {
    fn default() -> Self {
        Map::new()
    }
}

impl core::fmt::Debug for Map {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        for row in 0..32 {
            for col in 0..32 {
                let c = match self.knowledge(Cell::new(row, col)) {
                    Knowledge::Open => '.',
                    Knowledge::Blocked => '#',
                    Knowledge::Unexplored => '?',
                };
                core::fmt::Write::write_char(f, c)?;
            }
            core::fmt::Write::write_char(f, '\n')?;
        }
        Ok(())
    }
}

impl Map {
    /// A map with every cell unexplored.
    pub const fn new() -> Map {
        Map {
            bytes: [UNEXPLORED; CELLS],
        }
    }

    /// A map from its 1024 bytes (as [`Map::bytes`] gave them).
    pub const fn from_bytes(bytes: [u8; CELLS]) -> Map {
        Map { bytes }
    }

    /// The 1024 bytes, row-major, to write (the chip's flood loop).
    #[cfg_attr(not(target_arch = "avr"), allow(dead_code))]
    pub(crate) fn bytes_mut(&mut self) -> &mut [u8; CELLS] {
        &mut self.bytes
    }

    /// The 1024 bytes, row-major.
    pub fn bytes(&self) -> &[u8; CELLS] {
        &self.bytes
    }

    /// The seed's byte for `cell` (see the module docs).
    #[inline]
    pub fn raw(&self, cell: Cell) -> u8 {
        // The mask proves the index in range: no bounds check in the flood's inner loop.
        self.bytes[cell.index() & (CELLS - 1)]
    }

    /// What is known of `cell`.
    #[inline]
    pub fn knowledge(&self, cell: Cell) -> Knowledge {
        match self.bytes[cell.index()] {
            BLOCKED => Knowledge::Blocked,
            b if b & UNEXPLORED_BIT != 0 => Knowledge::Unexplored,
            _ => Knowledge::Open,
        }
    }

    /// Whether `cell` is known to be open.
    #[inline]
    pub fn is_open(&self, cell: Cell) -> bool {
        self.knowledge(cell) == Knowledge::Open
    }

    /// Whether `cell` is not explored yet.
    #[inline]
    pub fn is_unexplored(&self, cell: Cell) -> bool {
        self.knowledge(cell) == Knowledge::Unexplored
    }

    /// Records what was seen of `cell`. Returns whether the knowledge changed.
    ///
    /// A later observation overrides an earlier one (the sensors are the authority); setting a
    /// cell `Unexplored` forgets it. Distance numbers of the cell are dropped.
    pub fn set(&mut self, cell: Cell, knowledge: Knowledge) -> bool {
        let before = self.knowledge(cell);
        self.bytes[cell.index()] = match knowledge {
            Knowledge::Open => OPEN_UNREACHED,
            Knowledge::Blocked => BLOCKED,
            Knowledge::Unexplored => UNEXPLORED,
        };
        before != knowledge
    }

    /// The distance (modulo 126) that the last fill wrote into `cell`, if it reached it.
    #[inline]
    pub fn number(&self, cell: Cell) -> Option<u8> {
        let b = self.bytes[cell.index()];
        let low = b & !UNEXPLORED_BIT;
        (b != BLOCKED && low < DIST_MOD).then_some(low)
    }

    /// Forgets every distance number, keeping the knowledge.
    pub fn clear_numbers(&mut self) {
        for b in self.bytes.iter_mut() {
            if *b != BLOCKED {
                *b = (*b & UNEXPLORED_BIT) | OPEN_UNREACHED;
            }
        }
    }

    /// Writes distance `dist` (taken modulo 126) into `cell`, keeping its knowledge.
    #[inline]
    pub(crate) fn write_number(&mut self, cell: Cell, dist_mod: u8) {
        let b = &mut self.bytes[cell.index() & (CELLS - 1)];
        *b = (*b & UNEXPLORED_BIT) | dist_mod;
    }

    /// Writes the raw byte of cell index `i` (wrapped modulo 1024).
    #[inline(always)]
    pub(crate) fn write_byte(&mut self, i: u16, byte: u8) {
        self.bytes[i as usize & (CELLS - 1)] = byte;
    }

    /// How many cells are known open, known blocked and unexplored.
    pub fn counts(&self) -> (u16, u16, u16) {
        let (mut open, mut blocked, mut unexplored) = (0, 0, 0);
        for i in 0..CELLS as u16 {
            match self.knowledge(Cell::from_index(i)) {
                Knowledge::Open => open += 1,
                Knowledge::Blocked => blocked += 1,
                Knowledge::Unexplored => unexplored += 1,
            }
        }
        (open, blocked, unexplored)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_map_is_all_unexplored_254() {
        let m = Map::new();
        assert_eq!(m.raw(Cell::new(3, 4)), 254);
        assert_eq!(m.counts(), (0, 0, 1024));
        assert_eq!(m.number(Cell::new(3, 4)), None);
    }

    #[test]
    fn knowledge_survives_numbers() {
        let mut m = Map::new();
        let c = Cell::new(1, 1);
        assert!(m.set(c, Knowledge::Open));
        assert!(!m.set(c, Knowledge::Open));
        m.write_number(c, 125);
        assert_eq!(m.number(c), Some(125));
        assert!(m.is_open(c));
        let u = Cell::new(1, 2);
        m.write_number(u, 0);
        assert!(m.is_unexplored(u));
        assert_eq!(m.number(u), Some(0));
        m.clear_numbers();
        assert_eq!(m.number(c), None);
        assert_eq!(m.raw(u), UNEXPLORED);
        m.set(c, Knowledge::Blocked);
        assert_eq!(m.raw(c), BLOCKED);
        assert_eq!(m.number(c), None);
    }
}
