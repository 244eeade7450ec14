//! Cells of the 32 x 32 torus map, compass headings and relative turns.
//!
//! A [`Cell`] is an index `0..1024` into the map; stepping off one edge comes back on the
//! opposite edge (see the crate docs for why that makes every start position work).

/// Cells per side of the map (SPEC 4.4: a 32 x 32 matrix).
pub const SIDE: u16 = 32;
/// Cells in the map.
pub const CELLS: usize = (SIDE * SIDE) as usize;

/// A cell of the torus map: row-major index `row * 32 + col`, both taken modulo 32.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell(u16);

impl Cell {
    /// Where the robot starts: the middle of the map (any cell would do on a torus; the middle
    /// keeps printed maps readable).
    pub const ORIGIN: Cell = Cell::new(16, 16);

    /// The cell at `row`, `col`, both wrapped modulo 32.
    #[inline]
    pub const fn new(row: u16, col: u16) -> Cell {
        Cell(((row % SIDE) * SIDE) + (col % SIDE))
    }

    /// The cell with this map index, wrapped modulo 1024.
    #[inline]
    pub const fn from_index(index: u16) -> Cell {
        Cell(index % (CELLS as u16))
    }

    /// The map index `0..1024`.
    #[inline]
    pub const fn index(self) -> usize {
        self.0 as usize
    }

    /// Row `0..32` (row 0 is map north).
    #[inline]
    pub const fn row(self) -> u16 {
        self.0 / SIDE
    }

    /// Column `0..32` (column 0 is map west).
    #[inline]
    pub const fn col(self) -> u16 {
        self.0 % SIDE
    }

    /// The neighbouring cell in direction `heading`, wrapping around the torus.
    #[inline]
    pub const fn step(self, heading: Heading) -> Cell {
        let i = self.0;
        Cell(match heading {
            Heading::North => i.wrapping_sub(SIDE) & 0x3FF,
            Heading::South => (i + SIDE) & 0x3FF,
            Heading::East => (i & 0x3E0) | ((i + 1) & 0x1F),
            Heading::West => (i & 0x3E0) | (i.wrapping_sub(1) & 0x1F),
        })
    }

    /// The cell `n` steps away in direction `heading`.
    pub const fn steps(self, heading: Heading, n: u16) -> Cell {
        let (dr, dc) = heading.delta();
        let n = (n % SIDE) as i16;
        Cell::new(
            (self.row() as i16 + dr * n).rem_euclid(SIDE as i16) as u16,
            (self.col() as i16 + dc * n).rem_euclid(SIDE as i16) as u16,
        )
    }

    /// Steps between `self` and `other` on the open torus (no walls): a lower bound on every
    /// path between them, whatever the map holds.
    #[inline]
    pub fn torus_distance(self, other: Cell) -> u16 {
        // In 8-bit arithmetic (the chip's pruned fills call this once a cell): the difference
        // modulo 32, folded to the shorter way round.
        let wrap = |a: u8, b: u8| {
            let d = a.wrapping_sub(b) & (SIDE as u8 - 1);
            if d > SIDE as u8 / 2 {
                SIDE as u8 - d
            } else {
                d
            }
        };
        let (a, b) = (self.0.to_le_bytes(), other.0.to_le_bytes());
        // Index = row * 32 + col: the column is the low 5 bits, the row the next 5.
        let row = |x: [u8; 2]| (x[0] >> 5) | (x[1] << 3);
        (wrap(row(a), row(b)) + wrap(a[0], b[0])) as u16
    }

    /// The heading that leads from `self` to the neighbour `other`, if they are neighbours.
    pub fn heading_to(self, other: Cell) -> Option<Heading> {
        Heading::ALL.into_iter().find(|&h| self.step(h) == other)
    }
}

/// A compass heading in map terms. Map north is the robot's initial heading.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Heading {
    /// Towards row - 1.
    North = 0,
    /// Towards col + 1.
    East = 1,
    /// Towards row + 1.
    South = 2,
    /// Towards col - 1.
    West = 3,
}

impl Heading {
    /// All four headings, clockwise from north.
    pub const ALL: [Heading; 4] = [Heading::North, Heading::East, Heading::South, Heading::West];

    /// The heading with this code (`code % 4`, clockwise from north).
    #[inline]
    pub const fn from_code(code: u8) -> Heading {
        match code & 3 {
            0 => Heading::North,
            1 => Heading::East,
            2 => Heading::South,
            _ => Heading::West,
        }
    }

    /// The code `0..4` of this heading.
    #[inline]
    pub const fn code(self) -> u8 {
        self as u8
    }

    /// The heading after turning by `turn`.
    #[inline]
    pub const fn turned(self, turn: Turn) -> Heading {
        Heading::from_code(self.code() + turn.quarter_turns_clockwise())
    }

    /// The opposite heading.
    #[inline]
    pub const fn reversed(self) -> Heading {
        self.turned(Turn::Around)
    }

    /// The turn that leads from heading `self` to heading `to`.
    #[inline]
    pub const fn turn_to(self, to: Heading) -> Turn {
        match (to.code().wrapping_sub(self.code())) & 3 {
            0 => Turn::Straight,
            1 => Turn::Right,
            2 => Turn::Around,
            _ => Turn::Left,
        }
    }

    /// `(d_row, d_col)` of one step.
    #[inline]
    pub const fn delta(self) -> (i16, i16) {
        match self {
            Heading::North => (-1, 0),
            Heading::East => (0, 1),
            Heading::South => (1, 0),
            Heading::West => (0, -1),
        }
    }
}

/// A turn relative to the robot's heading.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Turn {
    /// No turn.
    Straight,
    /// 90 degrees clockwise.
    Right,
    /// 180 degrees.
    Around,
    /// 90 degrees counter-clockwise.
    Left,
}

impl Turn {
    /// Quarter turns clockwise: 0, 1, 2 or 3.
    #[inline]
    pub const fn quarter_turns_clockwise(self) -> u8 {
        match self {
            Turn::Straight => 0,
            Turn::Right => 1,
            Turn::Around => 2,
            Turn::Left => 3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torus_distance_is_the_shorter_way_round_for_every_pair() {
        let wrap = |a: u16, b: u16| a.abs_diff(b).min(SIDE - a.abs_diff(b));
        for i in 0..1024 {
            for j in 0..1024 {
                let (a, b) = (Cell::from_index(i), Cell::from_index(j));
                let want = wrap(a.row(), b.row()) + wrap(a.col(), b.col());
                assert_eq!(a.torus_distance(b), want, "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn steps_wrap_around_the_torus() {
        let c = Cell::new(0, 0);
        assert_eq!(c.step(Heading::North), Cell::new(31, 0));
        assert_eq!(c.step(Heading::West), Cell::new(0, 31));
        assert_eq!(Cell::new(31, 31).step(Heading::South), Cell::new(0, 31));
        assert_eq!(Cell::new(31, 31).step(Heading::East), Cell::new(31, 0));
        assert_eq!(Cell::new(5, 7).steps(Heading::North, 7), Cell::new(30, 7));
    }

    #[test]
    fn step_and_back_is_identity_everywhere() {
        for i in 0..CELLS as u16 {
            let c = Cell::from_index(i);
            for h in Heading::ALL {
                assert_eq!(c.step(h).step(h.reversed()), c);
                assert_eq!(c.heading_to(c.step(h)), Some(h));
            }
        }
    }

    #[test]
    fn turns_compose() {
        for h in Heading::ALL {
            for t in [Turn::Straight, Turn::Right, Turn::Around, Turn::Left] {
                assert_eq!(h.turn_to(h.turned(t)), t);
            }
        }
        assert_eq!(Heading::North.turned(Turn::Left), Heading::West);
        assert_eq!(Heading::West.turned(Turn::Right), Heading::North);
    }
}
