//! What the robot learns in a cell (the observation model), and the maze-size rule.
//!
//! Standing in a cell, the robot sees:
//! - with its side sensors, whether the cell to its left and the cell to its right are
//!   blocked (the walls are 20 cm from the cell centre);
//! - with its front sensor, down the corridor ahead up to [`FRONT_RANGE_CELLS`] cells: a
//!   Sharp GP2Y0A21-class sensor sees 10 to 80 cm, and mounted at the robot's centre it
//!   sees a wall 20 cm away (the next cell blocked) or 60 cm away (the cell after blocked),
//!   but not one 100 cm away;
//! - with its floor sensor, whether it stands on the goal.
//!
//! Nothing else: not the start position in maze coordinates, not the goal's position, not the
//! size of the maze, beyond the rule that a maze's open cells span at most 31 x 31 cells.

use crate::mapping::cell::{Cell, Heading, Turn};
use crate::mapping::cellset::CellSet;
use crate::mapping::map::{Knowledge, Map};

/// How many cells ahead the front sensor sees.
pub const FRONT_RANGE_CELLS: u8 = 2;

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
    /// corridor goes on beyond the sensor's range).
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
    /// whether both came from near readings (so that the change is a contradiction).
    ///
    /// Near readings (the cell itself, its sides, the cell ahead and a wall right ahead) are
    /// strong. The front sensor's reading of the second cell ahead, or of a wall beyond the
    /// first, is weak (a dark panel there reads 20 % far, enough to take a wall for an
    /// opening): it only fills cells nothing strong was seen of, and `weak` holds the cells
    /// known only that way. A strong reading writes, except where it contradicts strong
    /// knowledge: one of the two is wrong and which is not known, so the cell becomes
    /// unexplored again (the proof then counts it unknown and the robot may look again).
    pub fn apply(
        &self,
        map: &mut Map,
        weak: &mut CellSet,
        cell: Cell,
        heading: Heading,
        mut changed: impl FnMut(Cell, Knowledge, Knowledge, bool),
    ) {
        let mut set = |c: Cell, k: Knowledge, strong: bool| {
            let before = map.knowledge(c);
            let was_weak = weak.contains(c);
            if strong {
                weak.remove(c);
            } else if before != Knowledge::Unexplored && !was_weak {
                return;
            } else {
                weak.insert(c);
            }
            let contradiction =
                strong && before != Knowledge::Unexplored && !was_weak && before != k;
            // A near reading against near knowledge: one of them is wrong, and which is not
            // known, so the cell is unexplored again (to be looked at again).
            let k = if contradiction {
                Knowledge::Unexplored
            } else {
                k
            };
            if map.set(c, k) {
                changed(c, before, k, contradiction);
            }
        };
        set(cell, Knowledge::Open, true);
        let side = |blocked: bool| {
            if blocked {
                Knowledge::Blocked
            } else {
                Knowledge::Open
            }
        };
        if !self.blind.0 {
            set(
                cell.step(heading.turned(Turn::Left)),
                side(self.left_blocked),
                true,
            );
        }
        if !self.blind.1 {
            set(
                cell.step(heading.turned(Turn::Right)),
                side(self.right_blocked),
                true,
            );
        }
        let ahead = self.ahead_open.min(FRONT_RANGE_CELLS) as u16;
        for n in 1..=ahead {
            set(cell.steps(heading, n), Knowledge::Open, n == 1);
        }
        if self.ahead_blocked {
            set(
                cell.steps(heading, ahead + 1),
                Knowledge::Blocked,
                ahead == 0,
            );
        }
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
    fn observation_marks_sides_and_corridor() {
        let mut map = Map::new();
        let c = Cell::new(10, 10);
        let obs = Observation {
            left_blocked: true,
            right_blocked: false,
            ahead_open: 1,
            ahead_blocked: true,
            on_goal: false,
            blind: (false, false),
        };
        let mut n = 0;
        obs.apply(
            &mut map,
            &mut CellSet::new(),
            c,
            Heading::North,
            |_, _, _, _| n += 1,
        );
        assert_eq!(n, 5);
        assert!(map.is_open(c));
        assert_eq!(map.knowledge(Cell::new(10, 9)), Knowledge::Blocked);
        assert_eq!(map.knowledge(Cell::new(10, 11)), Knowledge::Open);
        assert_eq!(map.knowledge(Cell::new(9, 10)), Knowledge::Open);
        assert_eq!(map.knowledge(Cell::new(8, 10)), Knowledge::Blocked);
        assert_eq!(map.knowledge(Cell::new(7, 10)), Knowledge::Unexplored);
    }

    #[test]
    fn far_readings_fill_only_the_unknown_and_near_contradictions_unexplore() {
        let mut map = Map::new();
        let mut weak = CellSet::new();
        let c = Cell::new(10, 10);
        let seen = |ahead_open, ahead_blocked| Observation {
            left_blocked: true,
            right_blocked: true,
            ahead_open,
            ahead_blocked,
            on_goal: false,
            blind: (false, false),
        };
        // From (10, 10) facing north: (9, 10) near, (8, 10) far.
        let mut contra = 0;
        seen(2, false).apply(&mut map, &mut weak, c, Heading::North, |_, _, _, x| {
            contra += x as u32
        });
        assert!(weak.contains(Cell::new(8, 10)) && !weak.contains(Cell::new(9, 10)));
        // Seen near from (9, 10): blocked after all. A weak opening gives way, no
        // contradiction.
        let c2 = Cell::new(9, 10);
        seen(0, true).apply(&mut map, &mut weak, c2, Heading::North, |_, _, _, x| {
            contra += x as u32
        });
        assert_eq!(map.knowledge(Cell::new(8, 10)), Knowledge::Blocked);
        assert_eq!(contra, 0);
        // A far reading never overwrites near knowledge.
        seen(2, false).apply(&mut map, &mut weak, c, Heading::North, |_, _, _, _| {});
        assert_eq!(map.knowledge(Cell::new(8, 10)), Knowledge::Blocked);
        // A near reading against near knowledge: a contradiction, the cell unexplored again.
        seen(1, false).apply(&mut map, &mut weak, c2, Heading::North, |_, _, _, x| {
            contra += x as u32
        });
        assert_eq!(contra, 1);
        assert_eq!(map.knowledge(Cell::new(8, 10)), Knowledge::Unexplored);
        // Seen again, it is written without a contradiction; a blind side is left alone.
        let mut blind = seen(1, false);
        blind.blind = (true, false);
        blind.left_blocked = false;
        blind.apply(&mut map, &mut weak, c2, Heading::North, |_, _, _, x| {
            contra += x as u32
        });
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
