//! Where a fill records the cells it has reached: in the map's own bytes (the seed's way,
//! [`MapMarks`]), or in a separate [`CellSet`] while the map is only read ([`SetMarks`], so
//! that the map keeps the numbers of an earlier fill).

use crate::mapping::cell::{Cell, CELLS};
use crate::mapping::cellset::CellSet;
use crate::mapping::map::{Map, BLOCKED, OPEN_UNREACHED, UNEXPLORED_BIT};

/// Where a fill records which cells it has reached.
pub(super) trait Marks {
    /// Whether `cell` is known blocked.
    fn blocked(&self, cell: Cell) -> bool;
    /// Forgets every mark and marks `source` at distance 0.
    fn reset(&mut self, source: Cell);
    /// The byte of cell index `i` as a map with this fill's marks would hold it: its low seven
    /// bits are [`OPEN_UNREACHED`] exactly when the cell is passable and not reached yet, and
    /// then bit 7 says whether it is unexplored.
    fn byte(&self, i: u16) -> u8;
    /// Marks cell index `i`, whose [`Marks::byte`] was `byte`, reached at distance `dist_mod`
    /// (modulo 126).
    fn mark(&mut self, i: u16, byte: u8, dist_mod: u8);
}

/// The seed's way: the numbers go into the map bytes.
pub(super) struct MapMarks<'a>(pub(super) &'a mut Map);

impl Marks for MapMarks<'_> {
    fn blocked(&self, cell: Cell) -> bool {
        self.0.raw(cell) == BLOCKED
    }

    fn reset(&mut self, source: Cell) {
        self.0.clear_numbers();
        self.0.write_number(source, 0);
    }

    #[inline(always)]
    fn byte(&self, i: u16) -> u8 {
        // Blocked cells have all seven low bits set; reached cells hold a distance.
        self.0.bytes()[i as usize & (CELLS - 1)]
    }

    #[inline(always)]
    fn mark(&mut self, i: u16, byte: u8, dist_mod: u8) {
        self.0.write_byte(i, (byte & UNEXPLORED_BIT) | dist_mod);
    }
}

/// Marks in a separate set; the map is only read.
pub(super) struct SetMarks<'a> {
    pub(super) map: &'a Map,
    pub(super) reached: &'a mut CellSet,
}

impl Marks for SetMarks<'_> {
    fn blocked(&self, cell: Cell) -> bool {
        self.map.raw(cell) == BLOCKED
    }

    fn reset(&mut self, source: Cell) {
        *self.reached = CellSet::new();
        self.reached.insert(source);
    }

    #[inline(always)]
    fn byte(&self, i: u16) -> u8 {
        let cell = Cell::from_index(i);
        match self.map.raw(cell) {
            BLOCKED => BLOCKED,
            _ if self.reached.contains(cell) => 0,
            b => (b & UNEXPLORED_BIT) | OPEN_UNREACHED,
        }
    }

    #[inline(always)]
    fn mark(&mut self, i: u16, _: u8, _: u8) {
        self.reached.insert(Cell::from_index(i));
    }
}
