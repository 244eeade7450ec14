//! A set of map cells as a 128-byte bitset (one bit per cell of the 32 x 32 torus).

use crate::mapping::cell::{Cell, CELLS};

/// A set of cells: 1024 bits.
#[derive(Clone, PartialEq, Eq)]
pub struct CellSet {
    bits: [u8; CELLS / 8],
}

impl Default for CellSet {
    fn default() -> Self {
        CellSet::new()
    }
}

impl core::fmt::Debug for CellSet {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "CellSet({} cells)", self.len())
    }
}

/// The bit of cell index `i` in its byte. A match, not `1 << (i & 7)`: the AVR has no barrel
/// shifter, and a variable shift is a loop there.
#[inline]
fn bit(i: usize) -> u8 {
    match i & 7 {
        0 => 0x01,
        1 => 0x02,
        2 => 0x04,
        3 => 0x08,
        4 => 0x10,
        5 => 0x20,
        6 => 0x40,
        _ => 0x80,
    }
}

impl CellSet {
    /// The empty set.
    pub const fn new() -> CellSet {
        CellSet {
            bits: [0; CELLS / 8],
        }
    }

    /// Whether `cell` is in the set.
    #[inline]
    pub fn contains(&self, cell: Cell) -> bool {
        let i = cell.index();
        self.bits[i >> 3] & bit(i) != 0
    }

    /// Adds `cell`; returns whether it was new.
    #[inline]
    pub fn insert(&mut self, cell: Cell) -> bool {
        let i = cell.index();
        let new = !self.contains(cell);
        self.bits[i >> 3] |= bit(i);
        new
    }

    /// Takes `cell` out; returns whether it was in.
    #[inline]
    pub fn remove(&mut self, cell: Cell) -> bool {
        let i = cell.index();
        let was = self.contains(cell);
        self.bits[i >> 3] &= !bit(i);
        was
    }

    /// How many cells are in the set.
    pub fn len(&self) -> u16 {
        self.bits.iter().map(|b| b.count_ones() as u16).sum()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.bits.iter().all(|&b| b == 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insert_and_contains() {
        let mut s = CellSet::new();
        assert!(s.is_empty());
        assert!(s.insert(Cell::new(31, 31)));
        assert!(!s.insert(Cell::new(31, 31)));
        assert!(s.contains(Cell::new(31, 31)) && !s.contains(Cell::new(31, 30)));
        assert_eq!(s.len(), 1);
    }
}
