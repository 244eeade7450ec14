//! Certainty of the shortest path (SPEC 4.5).
//!
//! The robot knows the shortest start-goal path for certain when the shortest path through
//! known-open cells only (pessimistic: unexplored cells taken as blocked) is as long as the
//! shortest path with unexplored cells taken as open (optimistic). The optimistic length is a
//! lower bound on the true length whatever the unexplored cells turn out to be, and the
//! pessimistic path is a real path; when they are equal, no unexplored cell can shorten it.

use crate::mapping::cell::Cell;
use crate::mapping::flood::{FillMode, Flood, FloodError, Visit};
use crate::mapping::goal::Goal;
use crate::mapping::map::Map;
use core::task::Poll;

/// The tag of the proof's sliced optimistic fill (see [`Flood::fill_sliced`]).
const TAG: u8 = 1;
/// The tag of the pessimistic fill to a told goal, sliced too.
const KNOWN_TAG: u8 = 7;

/// A proof computed over several calls, the chip's control ticks (see
/// [`crate::mapping::flood`]'s slices): the pessimistic length, then the optimistic fill, which
/// may pause and go on. [`Proof::check`] is the same done in one go.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ProofWork {
    /// The pessimistic length, once its fill is done.
    pessimistic: Option<Option<u16>>,
    /// The goal cell the pessimistic path ends on.
    end: Option<Cell>,
    /// The goal's distance in the optimistic fill, once it is numbered.
    reached: Option<u16>,
}

impl ProofWork {
    /// Goes on with the proof of the map (unchanged since the first call): `Pending` while
    /// the slice runs out first. A call that finds the slice used already leaves the
    /// pessimistic fill of a seen goal (a whole fill, the chip's fast loop) to the next; to a
    /// told goal that fill is sliced, ending on the nearest goal cell known open. Once
    /// `Ready`, the work is reset.
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`].
    pub fn poll(
        &mut self,
        flood: &mut Flood,
        map: &mut Map,
        start: Cell,
        goal: &Goal,
    ) -> Result<Poll<Proof>, FloodError> {
        let pessimistic = match self.pessimistic {
            Some(p) => p,
            None if goal.contains(start) => {
                self.end = Some(start);
                self.pessimistic = Some(Some(0));
                Some(0)
            }
            None => match goal.single().filter(|_| !goal.is_told()) {
                Some(_) if !flood.fresh_slice() => return Ok(Poll::Pending),
                Some(g) => {
                    let p = flood.distance(map, start, g, FillMode::Known)?;
                    self.end = p.map(|_| g);
                    self.pessimistic = Some(p);
                    p
                }
                None => {
                    let fill = flood.fill_sliced(
                        KNOWN_TAG,
                        map,
                        start,
                        FillMode::Known,
                        &mut |c, u, _| {
                            if !u && goal.contains(c) {
                                Visit::Stop
                            } else {
                                Visit::Pass
                            }
                        },
                    )?;
                    let Poll::Ready(fill) = fill else {
                        return Ok(Poll::Pending);
                    };
                    self.end = fill.found.map(|(c, _)| c);
                    let p = fill.found.map(|(_, d)| d);
                    self.pessimistic = Some(p);
                    p
                }
            },
        };
        let bound = pessimistic.unwrap_or(u16::MAX);
        let reached = &mut self.reached;
        let fill = flood.fill_sliced(TAG, map, start, FillMode::Optimistic, &mut |c, _, d| {
            if d + goal.torus_distance(c) >= bound {
                Visit::Prune
            } else {
                if goal.contains(c) {
                    reached.get_or_insert(d);
                }
                Visit::Pass
            }
        })?;
        if fill.is_pending() {
            return Ok(Poll::Pending);
        }
        let optimistic = if goal.contains(start) {
            Some(0)
        } else {
            self.reached.or(pessimistic)
        };
        let end = self.end;
        *self = ProofWork::default();
        Ok(Poll::Ready(Proof {
            optimistic,
            pessimistic,
            end,
        }))
    }
}

/// The two bounds on the start-goal distance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Proof {
    /// Shortest length with unexplored cells open: a lower bound on the true length.
    pub optimistic: Option<u16>,
    /// Shortest length through known-open cells: the length of a path the robot can drive.
    pub pessimistic: Option<u16>,
    /// The goal cell that path ends on (of a told goal's cells, the nearest known open).
    pub end: Option<Cell>,
}

/// Where the proof stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ProofStatus {
    /// The known path is a shortest path of the maze, whatever the unexplored cells hold.
    Proven(u16),
    /// A known path exists, but unexplored cells might still give one shorter by `gap`.
    Unproven {
        /// Length of the best known path.
        known: u16,
        /// How much shorter an undiscovered path could be.
        gap: u16,
    },
    /// No path through known cells yet.
    NoKnownPath,
    /// No path even through unexplored cells: the goal cannot be reached.
    Unreachable,
}

impl Proof {
    /// Computes both bounds with two fills: the pessimistic length first, then one optimistic
    /// fill from `start`, pruned A*-style to the cells that could lie on a start-goal path
    /// shorter than the pessimistic one (`d_start + torus distance to the goal < known`). If
    /// the goal is not among them, no path is shorter: the optimistic length is the known one.
    /// The map keeps that fill's numbers: the start distances of every such cell.
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`], e.g. if `start` is blocked.
    pub fn check(
        flood: &mut Flood,
        map: &mut Map,
        start: Cell,
        goal: Cell,
    ) -> Result<Proof, FloodError> {
        Proof::check_goal(flood, map, start, &Goal::seen(goal))
    }

    /// [`Proof::check`] to a [`Goal`]: the lengths to its nearest cell (to a told goal's,
    /// the nearest known open for the pessimistic one).
    ///
    /// # Errors
    ///
    /// As [`Proof::check`].
    pub fn check_goal(
        flood: &mut Flood,
        map: &mut Map,
        start: Cell,
        goal: &Goal,
    ) -> Result<Proof, FloodError> {
        let mut work = ProofWork::default();
        flood.unsliced(|flood| loop {
            if let Poll::Ready(p) = work.poll(flood, map, start, goal)? {
                return Ok(p);
            }
        })
    }

    /// Whether the known path is certainly a shortest one (SPEC 4.5).
    pub fn proven(&self) -> bool {
        matches!(self.status(), ProofStatus::Proven(_))
    }

    /// The status of the proof.
    pub fn status(&self) -> ProofStatus {
        match (self.optimistic, self.pessimistic) {
            (None, _) => ProofStatus::Unreachable,
            (Some(_), None) => ProofStatus::NoKnownPath,
            (Some(o), Some(p)) if o >= p => ProofStatus::Proven(p),
            (Some(o), Some(p)) => ProofStatus::Unproven {
                known: p,
                gap: p - o,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::map::Knowledge;

    #[test]
    fn corridor_is_proven_once_walled() {
        let mut map = Map::new();
        let mut flood = Flood::new();
        for col in 0..4 {
            map.set(Cell::new(5, col), Knowledge::Open);
        }
        let (s, g) = (Cell::new(5, 0), Cell::new(5, 3));
        let p = Proof::check(&mut flood, &mut map, s, g).unwrap();
        assert_eq!(p.status(), ProofStatus::Proven(3));
        // A detour: the goal known only around a corner, a straight gap unexplored.
        map.set(Cell::new(5, 1), Knowledge::Unexplored);
        for (r, c) in [(4, 0), (4, 1), (4, 2), (4, 3)] {
            map.set(Cell::new(r, c), Knowledge::Open);
        }
        let p = Proof::check(&mut flood, &mut map, s, g).unwrap();
        assert_eq!(p.status(), ProofStatus::Unproven { known: 5, gap: 2 });
        // Once the gap is seen blocked, the detour of 5 can no longer be beaten.
        map.set(Cell::new(5, 1), Knowledge::Blocked);
        let p = Proof::check(&mut flood, &mut map, s, g).unwrap();
        assert_eq!(p.status(), ProofStatus::Proven(5));
        assert!(p.proven());
    }
}
