//! Fills spread over control ticks: a slice of work per call, and a fill that runs out of
//! its slice keeps where it stands and goes on at the next call.
//!
//! The chip runs the planner inside its 20 ms control tick, and a single fill over most of
//! the 1024-cell torus costs up to some 450,000 cycles in the portable loop (the relevance
//! search of [`crate::mapping::explore`]): more than a tick. So the mission gives the engine
//! a *slice* of work before each call ([`Flood::begin_slice`], counted in cells popped from
//! the queue), and the fills of a decision that can be large run sliced
//! ([`Flood::fill_sliced`], [`Flood::search_sliced`]): when the slice is spent such a fill
//! saves its loop's state (the ring's indices, the level, the counts: [`Paused`]) and returns
//! `Pending`; called again with the same tag and source it goes on exactly where it stopped,
//! so that the numbers, the order of the callbacks and the result are those of one whole
//! fill. The queue and the marks stay in the engine and the map in between, which is why
//! the caller must not change the map nor run another fill before it goes on: any other
//! fill forgets the paused one, and a sliced fill that finds no matching paused one starts
//! afresh. What the callback keeps between calls is the caller's to keep.
//!
//! Whole fills ([`Flood::fill`] and the rest) charge the slice too, so that a caller can see
//! whether a call has done work yet ([`Flood::fresh_slice`]) and give an expensive whole
//! fill a call of its own. The rare level-by-level path of a full queue is not sliced.

use super::{Fill, FillMode, Flood, FloodError, Visit};
use crate::mapping::cell::Cell;
use crate::mapping::cellset::CellSet;
use crate::mapping::map::Map;
use core::task::Poll;

use super::marks::{MapMarks, SetMarks};

/// A slice without a limit: what a new engine has, so that fills run whole until a caller
/// begins a slice.
pub const UNSLICED: u16 = u16::MAX;

/// Cells of the chip's assembly fill ([`Flood::fill`]) charged as one pop of the portable
/// loop: the assembly loop takes some 90 cycles a cell, the portable loop with a callback
/// 250 to 450.
pub const ASM_CELLS_PER_POP: u16 = 4;

/// Whether a fill may pause, and under which tag (the caller's name for the fill site, so
/// that a paused fill is resumed only by the call it belongs to).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Sliced {
    No,
    Yes(u8),
}

/// Where a sliced fill's loop stood when its slice ran out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Paused {
    pub(super) tag: u8,
    pub(super) source: u16,
    pub(super) head: u16,
    pub(super) tail: u16,
    pub(super) level_end: u16,
    pub(super) dist: u16,
    pub(super) next_mod: u8,
    pub(super) out: Fill,
}

/// The result of a fill that cannot pause.
pub(super) fn whole(p: Poll<Fill>) -> Fill {
    match p {
        Poll::Ready(f) => f,
        // `run` pauses only a sliced fill.
        Poll::Pending => unreachable!("a whole fill paused"),
    }
}

impl Flood {
    /// Begins a slice of `pops` cells popped (at least 1; [`UNSLICED`] for no limit): the
    /// work the next calls may do before a sliced fill pauses.
    pub fn begin_slice(&mut self, pops: u16) {
        let pops = pops.max(1);
        self.budget = pops;
        self.slice = pops;
    }

    /// Runs `f` with no limit on the slice (for a caller that wants a whole result now), then
    /// goes back to the slice as it stood.
    pub fn unsliced<R>(&mut self, f: impl FnOnce(&mut Flood) -> R) -> R {
        let (budget, slice) = (self.budget, self.slice);
        self.budget = UNSLICED;
        self.slice = UNSLICED;
        let r = f(self);
        (self.budget, self.slice) = (budget, slice);
        r
    }

    /// Whether this slice has done no work yet (always, without a limit).
    pub fn fresh_slice(&self) -> bool {
        self.slice == UNSLICED || self.budget == self.slice
    }

    /// Whether a sliced fill is paused.
    pub fn is_paused(&self) -> bool {
        self.paused.is_some()
    }

    /// Forgets a paused fill (the map changed: it would go on with stale numbers).
    pub fn abandon(&mut self) {
        self.paused = None;
    }

    /// Charges `pops` to the slice: work done beside the fills (a route read back down the
    /// numbers, some four steps a pop).
    pub(crate) fn charge(&mut self, pops: u16) {
        if self.slice != UNSLICED {
            self.budget = self.budget.saturating_sub(pops);
        }
    }

    /// [`Flood::fill_with`], sliced: `Pending` when the slice ran out before the fill ended
    /// (the next call with the same `tag` and `source` goes on; see the module docs). The map
    /// holds the numbers so far in between.
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`].
    pub fn fill_sliced(
        &mut self,
        tag: u8,
        map: &mut Map,
        source: Cell,
        mode: FillMode,
        visit: &mut dyn FnMut(Cell, bool, u16) -> Visit,
    ) -> Result<Poll<Fill>, FloodError> {
        let marks = &mut MapMarks(map);
        let known = mode == FillMode::Known;
        self.run(marks, source, visit, Sliced::Yes(tag), known)
    }

    /// [`Flood::search`], sliced like [`Flood::fill_sliced`]; `reached` holds the marks so
    /// far in between.
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`].
    pub fn search_sliced(
        &mut self,
        tag: u8,
        map: &Map,
        reached: &mut CellSet,
        source: Cell,
        mode: FillMode,
        visit: &mut dyn FnMut(Cell, bool, u16) -> Visit,
    ) -> Result<Poll<Fill>, FloodError> {
        let marks = &mut SetMarks { map, reached };
        let known = mode == FillMode::Known;
        self.run(marks, source, visit, Sliced::Yes(tag), known)
    }
}
