//! The rare path of a fill whose ring runs full: it goes on level by level, the level's
//! cells in two [`CellSet`]s on the stack (256 bytes, only then), with the same distances,
//! marks and callbacks as the queue would give (see [`super::QUEUE_CAPACITY`]).

use super::marks::Marks;
use super::{neighbours, next_residue, offer, Fill, FloodError, Offer, Visit};
use crate::mapping::cell::{Cell, CELLS};
use crate::mapping::cellset::CellSet;

/// Where a fill stands when its queue runs full: the distance of the next level's cells,
/// its residue, and how many of them are known.
pub(super) struct Levels {
    pub(super) dist: u16,
    pub(super) next_mod: u8,
    pub(super) pushed: u16,
}

/// A full ring: its slots, the head (also the tail), and where the level being popped ends.
pub(super) struct Ring<'a> {
    pub(super) q: &'a [u16],
    pub(super) head: usize,
    pub(super) level_end: usize,
}

/// A fill's queue ran full while cell index `i` was looked at: its cells go into two sets and
/// the fill goes on level by level ([`by_levels`]). `i` goes back into its level (its
/// neighbours looked at already are numbered, or pruned and offered again, as the API allows).
/// Marks and callback are trait objects: one copy of this rare path, not one per caller.
#[inline(never)]
pub(super) fn overflow(
    marks: &mut dyn Marks,
    ring: Ring<'_>,
    i: u16,
    mut st: Levels,
    out: Fill,
    known_only: bool,
    visit: &mut dyn FnMut(Cell, bool, u16) -> Visit,
) -> Result<Fill, FloodError> {
    let step = |k: usize| if k + 1 >= ring.q.len() { 0 } else { k + 1 };
    let (mut level, mut next) = (CellSet::new(), CellSet::new());
    level.insert(Cell::from_index(i));
    // The unpopped cells of this level, then (from `level_end` round to the tail, which is
    // the head) the next level's.
    let mut k = ring.head;
    while k != ring.level_end {
        level.insert(Cell::from_index(ring.q[k]));
        k = step(k);
    }
    loop {
        next.insert(Cell::from_index(ring.q[k]));
        st.pushed += 1;
        k = step(k);
        if k == ring.head {
            break;
        }
    }
    by_levels(marks, level, next, st, out, known_only, visit)
}

/// The rest of a fill whose queue ran full, one level at a time: `level` holds the cells
/// still to be looked at from (at distance `st.dist - 1`), `next` those found at `st.dist`.
/// Cells are looked at in index order within a level, so distances, marks and the callback's
/// distances are those of the queue; only the order among equals differs.
fn by_levels(
    marks: &mut dyn Marks,
    mut level: CellSet,
    mut next: CellSet,
    mut st: Levels,
    mut out: Fill,
    known_only: bool,
    visit: &mut dyn FnMut(Cell, bool, u16) -> Visit,
) -> Result<Fill, FloodError> {
    loop {
        for i in 0..CELLS as u16 {
            if !level.contains(Cell::from_index(i)) {
                continue;
            }
            for n in neighbours(i) {
                match offer(marks, n, st.dist, st.next_mod, known_only, visit) {
                    Offer::Nothing => {}
                    Offer::Found => {
                        out.reached += st.pushed + 1;
                        out.max_dist = st.dist;
                        out.found = Some((Cell::from_index(n), st.dist));
                        return Ok(out);
                    }
                    Offer::Push => {
                        next.insert(Cell::from_index(n));
                        st.pushed += 1;
                    }
                }
            }
        }
        if st.pushed == 0 {
            return Ok(out);
        }
        out.reached += st.pushed;
        out.max_dist = st.dist;
        out.peak_queue = out.peak_queue.max(st.pushed);
        st.dist += 1;
        st.next_mod = next_residue(st.next_mod);
        level = next;
        next = CellSet::new();
        st.pushed = 0;
    }
}
