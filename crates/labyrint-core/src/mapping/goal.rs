//! Where the goal is, as the robot knows it: one cell once seen (the seed's mode: the robot
//! learns the goal only by standing on it), or told before the start (known-goal mode): a
//! set of up to [`GOAL_CELLS`] cells any of which counts, as the micromouse 2 x 2 centre is.
//!
//! The proof is the same proof over a set (SPEC 4.5): the optimistic and pessimistic lengths
//! are those from the start to the nearest cell of the set. A told goal cell may still be
//! unexplored, so a known path ends only on a goal cell known open. [`Bounds`] are the other
//! thing a micromouse knows: the size of its square maze and that it starts in the
//! south-west corner facing north.

use crate::mapping::cell::{Cell, Heading};
use crate::mapping::map::{Knowledge, Map};

/// Cells a goal may have: the micromouse centre's four.
pub const GOAL_CELLS: usize = 4;

/// The goal: one to [`GOAL_CELLS`] cells (map terms), and whether the robot was told them
/// before the start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Goal {
    cells: [Cell; GOAL_CELLS],
    len: u8,
    told: bool,
}

impl Goal {
    /// The goal the robot saw where it stood (the seed's mode).
    pub const fn seen(cell: Cell) -> Goal {
        Goal {
            cells: [cell; GOAL_CELLS],
            len: 1,
            told: false,
        }
    }

    /// A goal told before the start: the cells, in map terms (the start is
    /// [`Cell::ORIGIN`] facing map north), of which reaching any one counts. `None` if there
    /// are none or more than [`GOAL_CELLS`]; a cell named twice counts once.
    pub fn told(cells: &[Cell]) -> Option<Goal> {
        if cells.is_empty() || cells.len() > GOAL_CELLS {
            return None;
        }
        let mut g = Goal {
            cells: [cells[0]; GOAL_CELLS],
            len: 0,
            told: true,
        };
        for &c in cells {
            if !g.contains(c) {
                g.cells[g.len as usize] = c;
                g.len += 1;
            }
        }
        Some(g)
    }

    /// The cell `ahead` cells in front of the start and `right` to its right (negative:
    /// behind, left), in map terms: how a goal is told in the robot's own frame.
    pub fn offset(ahead: i16, right: i16) -> Cell {
        let go = |c: Cell, h: Heading, n: i16| {
            if n >= 0 {
                c.steps(h, n as u16)
            } else {
                c.steps(h.reversed(), n.unsigned_abs())
            }
        };
        go(
            go(Cell::ORIGIN, Heading::North, ahead),
            Heading::East,
            right,
        )
    }

    /// The inverse of [`Goal::offset`]: `(ahead, right)` of `cell` from the start, each in
    /// `-16..16` (the map is a 32 x 32 torus).
    pub fn offset_of(cell: Cell) -> (i16, i16) {
        let n = crate::mapping::cell::SIDE as i16;
        let wrap = |d: i16| (d + n / 2).rem_euclid(n) - n / 2;
        (
            wrap(Cell::ORIGIN.row() as i16 - cell.row() as i16),
            wrap(cell.col() as i16 - Cell::ORIGIN.col() as i16),
        )
    }

    /// The goal of the micromouse rules in an `n` x `n` micromouse maze with the start in
    /// its south-west corner facing north: the centre's 2 x 2 cells (`n` even) or its one
    /// cell (`n` odd), in whole cells (a micromouse cell is every second whole cell, see
    /// [`Bounds`]). `None` unless `n` is 1 to [`Bounds::MAX_SIDE`].
    pub fn micromouse_centre(n: u8) -> Option<Goal> {
        Bounds::micromouse(n)?;
        let n = n as i16;
        let sides: &[i16] = if n % 2 == 0 {
            &[n / 2 - 1, n / 2]
        } else {
            &[n / 2]
        };
        let mut cells = [Cell::ORIGIN; GOAL_CELLS];
        let mut len = 0;
        for &a in sides {
            for &r in sides {
                cells[len] = Goal::offset(2 * a, 2 * r);
                len += 1;
            }
        }
        Goal::told(&cells[..len])
    }

    /// The goal's cells.
    pub fn cells(&self) -> &[Cell] {
        &self.cells[..self.len as usize]
    }

    /// Whether the robot was told the goal before the start.
    pub fn is_told(&self) -> bool {
        self.told
    }

    /// Whether `cell` is a goal cell.
    #[inline]
    pub fn contains(&self, cell: Cell) -> bool {
        self.cells().contains(&cell)
    }

    /// The least torus distance from `cell` to a goal cell: a lower bound on every path
    /// from `cell` to the goal.
    #[inline]
    pub fn torus_distance(&self, cell: Cell) -> u16 {
        self.cells()
            .iter()
            .map(|&g| g.torus_distance(cell))
            .min()
            .unwrap_or(u16::MAX)
    }

    /// The one cell of a goal that has only one.
    pub fn single(&self) -> Option<Cell> {
        (self.len == 1).then_some(self.cells[0])
    }
}

/// The bounds of a micromouse maze, told before the start: `side` x `side` micromouse
/// cells, the start in the south-west corner facing north. In whole cells (the format of
/// `labyrint-maze`'s micromouse reader) that is `2 side - 1` square, micromouse cell
/// `(a, r)` (`a` ahead, `r` to the right of the start) the whole cell `(2a, 2r)`, the places
/// between two of them cells that are open or a wall, and the posts, where both are odd,
/// always blocked. The robot knows from the start that everything outside is blocked, and
/// every post.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Bounds {
    side: u8,
}

impl Bounds {
    /// The largest side the 32 x 32 map holds (31 whole cells).
    pub const MAX_SIDE: u8 = 16;

    /// The bounds of an `side` x `side` micromouse maze; `None` unless 1 to
    /// [`Bounds::MAX_SIDE`].
    pub const fn micromouse(side: u8) -> Option<Bounds> {
        if side >= 1 && side <= Bounds::MAX_SIDE {
            Some(Bounds { side })
        } else {
            None
        }
    }

    /// The side, in micromouse cells.
    pub const fn side(&self) -> u8 {
        self.side
    }

    /// Whether `cell` (map terms) is known blocked by the bounds: outside the maze, or a post.
    pub fn blocks(&self, cell: Cell) -> bool {
        // Ahead and to the right of the start, on the torus (32 a side: a mask, no division).
        let mask = crate::mapping::cell::SIDE - 1;
        let ahead = Cell::ORIGIN.row().wrapping_sub(cell.row()) & mask;
        let right = cell.col().wrapping_sub(Cell::ORIGIN.col()) & mask;
        let span = 2 * self.side as u16 - 1;
        ahead >= span || right >= span || (ahead & right & 1 == 1)
    }

    /// Writes what the bounds say into `map`: every cell they block, blocked. Out of line:
    /// it runs once a mission.
    #[inline(never)]
    pub fn apply(&self, map: &mut Map) {
        for i in 0..crate::mapping::cell::CELLS as u16 {
            let c = Cell::from_index(i);
            if self.blocks(c) {
                map.set(c, Knowledge::Blocked);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_told_goal_counts_each_cell_once_and_holds_at_most_four() {
        let a = Goal::offset(2, 0);
        let g = Goal::told(&[a, a, Goal::offset(0, 2)]).unwrap();
        assert_eq!(g.cells().len(), 2);
        assert!(g.is_told() && g.contains(a) && g.single().is_none());
        assert!(Goal::told(&[]).is_none());
        assert!(Goal::told(&[a; 5]).is_none());
        assert_eq!(Goal::seen(a).single(), Some(a));
    }

    #[test]
    fn offsets_are_in_the_robots_frame() {
        assert_eq!(Goal::offset(0, 0), Cell::ORIGIN);
        assert_eq!(Goal::offset(3, 0), Cell::ORIGIN.steps(Heading::North, 3));
        assert_eq!(Goal::offset(0, -2), Cell::ORIGIN.steps(Heading::West, 2));
        assert_eq!(Goal::offset(1, 1).torus_distance(Cell::ORIGIN), 2);
        for (a, r) in [(0, 0), (3, -2), (-16, 15), (15, -16), (30 - 32, 30 - 32)] {
            assert_eq!(Goal::offset_of(Goal::offset(a, r)), (a, r));
        }
    }

    #[test]
    fn the_micromouse_centre_is_the_middle_two_by_two() {
        let g = Goal::micromouse_centre(16).unwrap();
        let want = [(14, 14), (14, 16), (16, 14), (16, 16)].map(|(a, r)| Goal::offset(a, r));
        assert_eq!(g.cells().len(), 4);
        assert!(want.iter().all(|&c| g.contains(c)));
        assert_eq!(g.torus_distance(Cell::ORIGIN), 28);
        assert_eq!(
            Goal::micromouse_centre(5).unwrap().cells(),
            &[Goal::offset(4, 4)]
        );
        assert!(Goal::micromouse_centre(0).is_none() && Goal::micromouse_centre(17).is_none());
    }

    #[test]
    fn bounds_block_the_outside_and_the_posts_only() {
        let b = Bounds::micromouse(16).unwrap();
        assert!(!b.blocks(Cell::ORIGIN));
        assert!(!b.blocks(Goal::offset(30, 30)));
        assert!(!b.blocks(Goal::offset(1, 0)) && !b.blocks(Goal::offset(0, 1)));
        assert!(b.blocks(Goal::offset(1, 1)), "a post");
        assert!(b.blocks(Goal::offset(-1, 0)) && b.blocks(Goal::offset(0, -1)));
        let mut map = Map::new();
        b.apply(&mut map);
        let blocked = (0..1024)
            .filter(|&i| map.knowledge(Cell::from_index(i)) == Knowledge::Blocked)
            .count();
        // 1024 less the 31 x 31 maze, plus its 15 x 15 posts.
        assert_eq!(blocked, 1024 - 31 * 31 + 15 * 15);
        let small = Bounds::micromouse(4).unwrap();
        assert!(small.blocks(Goal::offset(7, 0)) && !small.blocks(Goal::offset(6, 6)));
    }
}
