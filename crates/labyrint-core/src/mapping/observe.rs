//! What the robot learns in a cell (the observation model), and the maze-size rule.
//!
//! Standing in a cell, the robot sees:
//! - with its side sensors, whether the cell to its left and the cell to its right are
//!   blocked (the walls are 20 cm from the cell centre);
//! - with its front sensor, whether the cell ahead is blocked. A Sharp GP2Y0A21-class sensor
//!   sees 10 to 80 cm, so mounted at the robot's centre it also sees a wall 60 cm away (the
//!   cell after the next blocked); the map does not take that reading. A dark or shiny panel
//!   reads 20 to 35 % far, enough at 60 cm to take a wall for an opening, and a map built on
//!   such readings proved a path that was not the shortest (docs/reliability.md). Every cell
//!   the map knows was seen near (within 20 cm of a wall), so the proof rests on near
//!   readings only; the cell after the next is seen near one cell later. The far reading is
//!   worth 0.7 % of mission time on `tsea56/` (docs/bench.md);
//! - with its floor sensor, whether it stands on the goal.
//!
//! Nothing else: not the start position in maze coordinates, not the goal's position, not the
//! size of the maze, beyond the rule that a maze's open cells span at most 31 x 31 cells.

use crate::mapping::cell::{Cell, Heading, Turn};
use crate::mapping::map::{Knowledge, Map};

/// How many cells ahead the front sensor's readings are mapped (see the module docs).
pub const FRONT_RANGE_CELLS: u8 = 1;
// `Observation::writes` has room for one cell ahead.
const _: () = assert!(FRONT_RANGE_CELLS == 1);

/// One observation in a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Observation {
    /// The cell to the left is blocked.
    pub left_blocked: bool,
    /// The cell to the right is blocked.
    pub right_blocked: bool,
    /// Open cells seen straight ahead, `0..=FRONT_RANGE_CELLS`.
    pub ahead_open: u8,
    /// A blocked cell was seen right after the `ahead_open` open cells (false when the
    /// corridor goes on beyond the mapped range; a blocked cell beyond it is not mapped).
    pub ahead_blocked: bool,
    /// The floor sensor sees the goal marking.
    pub on_goal: bool,
    /// Sides the robot could not see (both its sensors faulty): (left, right). The map
    /// learns nothing of a blind side.
    pub blind: (bool, bool),
}

impl Observation {
    /// Writes what was seen from `cell` facing `heading` into `map`. Calls `changed` for
    /// every cell whose knowledge changed, with what it was before, what it is now, and
    /// whether the change is a contradiction.
    ///
    /// A reading writes, except where it contradicts what was seen before: one of the two is
    /// wrong and which is not known, so the cell becomes unexplored again (the proof then
    /// counts it unknown and the robot may look again; seen again, it is written).
    pub fn apply(
        &self,
        map: &mut Map,
        cell: Cell,
        heading: Heading,
        mut changed: impl FnMut(Cell, Knowledge, Knowledge, bool),
    ) {
        for (c, k) in self.writes(cell, heading).into_iter().flatten() {
            let before = map.knowledge(c);
            let contradiction = before != Knowledge::Unexplored && before != k;
            let k = if contradiction {
                Knowledge::Unexplored
            } else {
                k
            };
            if map.set(c, k) {
                changed(c, before, k, contradiction);
            }
        }
    }

    /// Whether this observation from `cell` facing `heading` contradicts what `map` knows
    /// (what [`Observation::apply`] would send back to unexplored).
    pub fn contradicts(&self, map: &Map, cell: Cell, heading: Heading) -> bool {
        self.writes(cell, heading)
            .into_iter()
            .flatten()
            .any(|(c, k)| {
                let before = map.knowledge(c);
                before != Knowledge::Unexplored && before != k
            })
    }

    /// The cells this observation writes, and what.
    fn writes(&self, cell: Cell, heading: Heading) -> [Option<(Cell, Knowledge)>; 5] {
        let side = |blocked: bool| {
            if blocked {
                Knowledge::Blocked
            } else {
                Knowledge::Open
            }
        };
        let mut out = [None; 5];
        out[0] = Some((cell, Knowledge::Open));
        if !self.blind.0 {
            out[1] = Some((
                cell.step(heading.turned(Turn::Left)),
                side(self.left_blocked),
            ));
        }
        if !self.blind.1 {
            out[2] = Some((
                cell.step(heading.turned(Turn::Right)),
                side(self.right_blocked),
            ));
        }
        // FRONT_RANGE_CELLS is 1: at most one open cell ahead, or the blocked one.
        let ahead = self.ahead_open.min(FRONT_RANGE_CELLS) as u16;
        if ahead >= 1 {
            out[3] = Some((cell.steps(heading, 1), Knowledge::Open));
        }
        if self.ahead_blocked && ahead < FRONT_RANGE_CELLS as u16 {
            out[4] = Some((cell.steps(heading, ahead + 1), Knowledge::Blocked));
        }
        out
    }
}

/// The maze-size rule: a maze's open cells span at most 31 rows and 31 columns, so once open
/// cells were seen in 31 of the 32 columns (rows) of the torus, the one column (row) left must
/// be blocked, all of it. This removes every "around the back of the torus" path from
/// the optimistic estimate of large mazes at once.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Extent {
    rows: u32,
    cols: u32,
    closed_row: bool,
    closed_col: bool,
}

impl Extent {
    /// Notes an open cell. Returns a row and/or a column that must now be blocked whole.
    pub fn note_open(&mut self, cell: Cell) -> (Option<u16>, Option<u16>) {
        self.rows |= 1 << cell.row();
        self.cols |= 1 << cell.col();
        let row = (!self.closed_row).then(|| closing(self.rows)).flatten();
        let col = (!self.closed_col).then(|| closing(self.cols)).flatten();
        self.closed_row |= row.is_some();
        self.closed_col |= col.is_some();
        (row, col)
    }
}

/// If open cells were seen in 31 of the 32 columns (rows), the one left, which can hold no
/// open cell: with it, the open cells would span all 32. (With two or more columns left,
/// none of them is forced: each alone could still be open.)
fn closing(mask: u32) -> Option<u16> {
    (mask.count_ones() == 31).then(|| (!mask).trailing_zeros() as u16)
}

/// Applies a closed row or column to the map: every unexplored cell in it becomes blocked.
pub fn close_extent(map: &mut Map, closed: (Option<u16>, Option<u16>)) -> bool {
    let mut any = false;
    for i in 0..32 {
        if let Some(r) = closed.0 {
            let c = Cell::new(r, i);
            if map.is_unexplored(c) {
                any |= map.set(c, Knowledge::Blocked);
            }
        }
        if let Some(col) = closed.1 {
            let c = Cell::new(i, col);
            if map.is_unexplored(c) {
                any |= map.set(c, Knowledge::Blocked);
            }
        }
    }
    any
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn observation_marks_sides_and_the_cell_ahead() {
        let mut map = Map::new();
        let c = Cell::new(10, 10);
        let obs = Observation {
            left_blocked: true,
            right_blocked: false,
            ahead_open: 1,
            ahead_blocked: false,
            on_goal: false,
            blind: (false, false),
        };
        let mut n = 0;
        obs.apply(&mut map, c, Heading::North, |_, _, _, _| n += 1);
        assert_eq!(n, 4);
        assert!(map.is_open(c));
        assert_eq!(map.knowledge(Cell::new(10, 9)), Knowledge::Blocked);
        assert_eq!(map.knowledge(Cell::new(10, 11)), Knowledge::Open);
        assert_eq!(map.knowledge(Cell::new(9, 10)), Knowledge::Open);
        assert_eq!(map.knowledge(Cell::new(8, 10)), Knowledge::Unexplored);
        // More than the mapped range is not taken.
        let far = Observation {
            ahead_open: 5,
            ahead_blocked: true,
            ..obs
        };
        far.apply(&mut map, c, Heading::North, |_, _, _, _| {});
        assert_eq!(map.knowledge(Cell::new(8, 10)), Knowledge::Unexplored);
    }

    #[test]
    fn a_contradiction_unexplores_and_a_blind_side_is_left_alone() {
        let mut map = Map::new();
        let seen = |ahead_open, ahead_blocked| Observation {
            left_blocked: true,
            right_blocked: true,
            ahead_open,
            ahead_blocked,
            on_goal: false,
            blind: (false, false),
        };
        let c = Cell::new(9, 10);
        let mut contra = 0;
        let mut count = |x: bool| contra += x as u32;
        seen(0, true).apply(&mut map, c, Heading::North, |_, _, _, x| count(x));
        assert_eq!(map.knowledge(Cell::new(8, 10)), Knowledge::Blocked);
        // What the robot asks before it hands a reading in: it agrees, or it does not.
        assert!(!seen(0, true).contradicts(&map, c, Heading::North));
        assert!(seen(1, false).contradicts(&map, c, Heading::North));
        let mut blind = seen(0, true);
        blind.left_blocked = false;
        assert!(blind.contradicts(&map, c, Heading::North));
        blind.blind = (true, false);
        assert!(
            !blind.contradicts(&map, c, Heading::North),
            "a blind side says nothing"
        );
        // Seen again otherwise: a contradiction, the cell unexplored again.
        seen(1, false).apply(&mut map, c, Heading::North, |_, _, _, x| count(x));
        assert_eq!(map.knowledge(Cell::new(8, 10)), Knowledge::Unexplored);
        // Seen again, it is written without a contradiction; a blind side is left alone.
        let mut blind = seen(1, false);
        blind.blind = (true, false);
        blind.left_blocked = false;
        blind.apply(&mut map, c, Heading::North, |_, _, _, x| count(x));
        assert_eq!(contra, 1);
        assert_eq!(map.knowledge(Cell::new(8, 10)), Knowledge::Open);
        assert_eq!(
            map.knowledge(Cell::new(9, 9)),
            Knowledge::Blocked,
            "blind: kept"
        );
    }

    #[test]
    fn closing_needs_all_but_one() {
        assert_eq!(closing(!(1 << 7)), Some(7));
        assert_eq!(closing(!(1 << 7) & !(1 << 9)), None);
        assert_eq!(closing(0b1111), None);
        let mut e = Extent::default();
        for col in 0..30 {
            assert_eq!(e.note_open(Cell::new(0, col)), (None, None));
        }
        assert_eq!(e.note_open(Cell::new(0, 30)), (None, Some(31)));
        assert_eq!(e.note_open(Cell::new(1, 30)), (None, None), "only once");
    }
}
