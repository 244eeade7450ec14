//! Why a mission failed: every way the planner can end without delivering has a name.

use crate::mapping::cell::Cell;
use crate::mapping::flood::FloodError;
use crate::mapping::route::RouteError;

/// Contradictions the mission lives with (each sends its cell back to unexplored, see
/// [`crate::mapping::observe::Observation::apply`]); one more and it fails with [`Failure::Inconsistent`]: so many
/// mean the robot is lost, not that a sensor glitched.
pub const MAX_CONTRADICTIONS: u16 = 8;

/// Contradictions past which the mission makes no claim when its stop rule is met: it fails
/// with [`Failure::Inconsistent`] instead. A glitching sensor gives one or two a run (each
/// cell is looked at again); more mean the pose was wrong for a while, and a map written
/// then may hold a wrong wall that was never seen again.
pub const CLAIM_CONTRADICTIONS: u16 = 4;

/// Why a mission failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Failure {
    /// A wall follower came back to the same cell with the same heading: it is going round
    /// in circles and will never find (or prove) more.
    Loop {
        /// Where the loop closed.
        cell: Cell,
        /// Moves driven until it was detected.
        moves: u32,
        /// Whether the goal had been found.
        goal_found: bool,
    },
    /// Everything reachable was explored and no goal was seen.
    GoalNotFound,
    /// Everything reachable was explored and the path still cannot be proven shortest.
    Unprovable,
    /// A target cell could not be reached through known cells.
    NoRoute(Cell),
    /// A flood fill failed.
    Flood(FloodError),
    /// A route could not be read back.
    Route(RouteError),
    /// Observations contradicted the map more often than a glitching sensor explains, or
    /// after the claim the known map had no route home or to the goal: the robot's pose or
    /// its map is wrong, so no route can be claimed the shortest.
    Inconsistent {
        /// Observations that contradicted what was known.
        contradictions: u16,
    },
    /// The robot stalled (motors driven, wheels still) and backing off and trying again did
    /// not get it to the next cell.
    Stalled {
        /// Where the mission believed the robot was (the cell it was driving to or turning
        /// in).
        cell: Cell,
        /// Tries made.
        tries: u8,
    },
}

impl Failure {
    /// The map cell the failure names, if it names one (the text says `map cell (row, col)`):
    /// a simulator that knows the maze puts it into the maze file's own places.
    pub const fn cell(&self) -> Option<Cell> {
        match self {
            Failure::Loop { cell, .. } | Failure::Stalled { cell, .. } | Failure::NoRoute(cell) => {
                Some(*cell)
            }
            _ => None,
        }
    }
}

impl core::fmt::Display for Failure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Failure::Loop {
                cell,
                moves,
                goal_found,
            } => write!(
                f,
                "wall follower went round in a loop (back at map cell ({}, {}) with the same heading after {moves} moves) {}",
                cell.row(),
                cell.col(),
                if *goal_found {
                    "without proving the shortest path"
                } else {
                    "without finding the goal"
                }
            ),
            Failure::GoalNotFound => write!(f, "explored everything reachable: no goal found"),
            Failure::Unprovable => write!(f, "explored everything reachable: shortest path not proven"),
            Failure::NoRoute(c) => write!(f, "no known route to map cell ({}, {})", c.row(), c.col()),
            Failure::Flood(e) => write!(f, "{e}"),
            Failure::Route(e) => write!(f, "{e}"),
            Failure::Inconsistent { contradictions } => {
                let n = *contradictions;
                let times = Times(n);
                if n > CLAIM_CONTRADICTIONS {
                    write!(
                        f,
                        "the map contradicted itself {times}{}: the robot is lost, no route can be claimed the shortest",
                        if n > MAX_CONTRADICTIONS { "" } else { " by the time the stop rule was met" }
                    )
                } else {
                    write!(
                        f,
                        "after the claim the known map had no route home or to the goal (it had contradicted itself {times}): the robot is lost, the claim is taken back"
                    )
                }
            }
            Failure::Stalled { cell, tries } => write!(
                f,
                "stalled near map cell ({}, {}): motors driven, wheels still, {tries} tries of backing off failed",
                cell.row(),
                cell.col()
            ),
        }
    }
}

impl core::error::Error for Failure {}

/// "once", "twice", "N times".
struct Times(u16);

impl core::fmt::Display for Times {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.0 {
            1 => write!(f, "once"),
            2 => write!(f, "twice"),
            n => write!(f, "{n} times"),
        }
    }
}

impl From<FloodError> for Failure {
    fn from(e: FloodError) -> Self {
        Failure::Flood(e)
    }
}

impl From<RouteError> for Failure {
    fn from(e: RouteError) -> Self {
        Failure::Route(e)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::ToString;

    #[test]
    fn an_inconsistent_map_says_which_way_it_was() {
        let text = |n| Failure::Inconsistent { contradictions: n }.to_string();
        assert!(
            text(1).starts_with("after the claim the known map had no route home"),
            "{}",
            text(1)
        );
        assert!(text(1).contains("contradicted itself once"));
        assert!(text(5).contains("itself 5 times by the time the stop rule was met"));
        assert!(text(9).starts_with("the map contradicted itself 9 times: the robot is lost"));
    }
}
