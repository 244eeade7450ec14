//! A maze of whole cells (SPEC 2): every cell open or blocked, outside blocked.

use labyrint_core::Heading;
use std::collections::VecDeque;

/// The largest open extent a maze may have, in rows and in columns (SPEC 2, 4.4).
pub const MAX_EXTENT: usize = 31;

/// A cell position in maze coordinates: row 0 is the top (north) row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Pos {
    /// Row, from the top.
    pub row: usize,
    /// Column, from the left.
    pub col: usize,
}

impl Pos {
    /// The position at `row`, `col`.
    pub const fn new(row: usize, col: usize) -> Pos {
        Pos { row, col }
    }

    /// The neighbour in direction `heading`, if it has non-negative coordinates.
    pub fn step(self, heading: Heading) -> Option<Pos> {
        let (dr, dc) = heading.delta();
        let row = self.row.checked_add_signed(dr as isize)?;
        let col = self.col.checked_add_signed(dc as isize)?;
        Some(Pos { row, col })
    }
}

/// Where a maze's cells stand in the file it was read from: the line of each row, and the
/// column of cell column `c` as `scale * c + offset` (from 1). No part of what the maze is:
/// two mazes with the same cells are equal whatever comments or blank lines their files had.
#[derive(Clone, Debug, Default)]
pub struct Places {
    /// The file's line (from 1) of each row.
    pub row_lines: Vec<usize>,
    /// File columns per cell column.
    pub col_scale: usize,
    /// The file column of cell column 0.
    pub col_offset: usize,
}

impl PartialEq for Places {
    fn eq(&self, _: &Places) -> bool {
        true
    }
}

impl Eq for Places {}

/// A numbered start square (`1`, `2`, `3` in the text format): a cell with three walls,
/// whose heading points out of its one opening.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Start {
    /// Its number, 1 to 3.
    pub number: u8,
    /// Its cell.
    pub pos: Pos,
    /// Toward its one open neighbour.
    pub heading: Heading,
}

/// A maze: open and blocked cells, a start with an initial heading, and a goal; and perhaps
/// numbered start squares for the three runs of a contest.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Maze {
    rows: usize,
    cols: usize,
    open: Vec<bool>,
    start: Pos,
    heading: Heading,
    goal: Pos,
    starts: Vec<Start>,
    places: Places,
}

impl Maze {
    /// A maze from its cells (row-major, `true` open). Start and goal are made open.
    ///
    /// # Panics
    ///
    /// If `open.len() != rows * cols` or start or goal lie outside the rectangle: these are
    /// programming errors, not bad input (files go through [`crate::parse()`]).
    pub fn from_cells(
        rows: usize,
        cols: usize,
        mut open: Vec<bool>,
        start: Pos,
        heading: Heading,
        goal: Pos,
    ) -> Maze {
        assert_eq!(open.len(), rows * cols, "cell count");
        assert!(start.row < rows && start.col < cols, "start inside");
        assert!(goal.row < rows && goal.col < cols, "goal inside");
        open[start.row * cols + start.col] = true;
        open[goal.row * cols + goal.col] = true;
        Maze {
            rows,
            cols,
            open,
            start,
            heading,
            goal,
            starts: Vec::new(),
            places: Places::default(),
        }
    }

    /// The maze with these numbered start squares (each made open).
    pub fn with_starts(mut self, starts: Vec<Start>) -> Maze {
        for s in &starts {
            if s.pos.row < self.rows && s.pos.col < self.cols {
                self.open[s.pos.row * self.cols + s.pos.col] = true;
            }
        }
        self.starts = starts;
        self
    }

    /// The numbered start squares, in number order (none in most files).
    pub fn starts(&self) -> &[Start] {
        &self.starts
    }

    /// The maze as a robot put on numbered start `number` finds it: that square its start.
    pub fn from_start(&self, number: u8) -> Option<Maze> {
        let s = self.starts.iter().find(|s| s.number == number)?;
        let mut m = self.clone();
        m.start = s.pos;
        m.heading = s.heading;
        Some(m)
    }

    /// The maze with where its cells stand in its file (see [`Places`]).
    pub fn with_places(mut self, places: Places) -> Maze {
        self.places = places;
        self
    }

    /// The line and column (from 1) of cell `p` in the file the maze was read from, if it
    /// was read from one.
    pub fn place(&self, p: Pos) -> Option<(usize, usize)> {
        let line = *self.places.row_lines.get(p.row)?;
        (p.col < self.cols).then(|| (line, self.places.col_scale * p.col + self.places.col_offset))
    }

    /// Rows of the drawn rectangle.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns of the drawn rectangle.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The start cell.
    pub fn start(&self) -> Pos {
        self.start
    }

    /// The robot's initial heading at the start.
    pub fn heading(&self) -> Heading {
        self.heading
    }

    /// The goal cell (the distressed person).
    pub fn goal(&self) -> Pos {
        self.goal
    }

    /// Whether the cell is open; everything outside the rectangle is blocked.
    pub fn is_open(&self, pos: Pos) -> bool {
        pos.row < self.rows && pos.col < self.cols && self.open[pos.row * self.cols + pos.col]
    }

    /// Whether the cell at signed coordinates is open (negative means outside).
    pub fn is_open_at(&self, row: isize, col: isize) -> bool {
        row >= 0 && col >= 0 && self.is_open(Pos::new(row as usize, col as usize))
    }

    /// The number of open cells.
    pub fn open_cells(&self) -> usize {
        self.open.iter().filter(|&&o| o).count()
    }

    /// Rows and columns spanned by the open cells (their bounding box).
    pub fn extent(&self) -> (usize, usize) {
        let mut rows = (usize::MAX, 0);
        let mut cols = (usize::MAX, 0);
        for r in 0..self.rows {
            for c in 0..self.cols {
                if self.is_open(Pos::new(r, c)) {
                    rows = (rows.0.min(r), rows.1.max(r));
                    cols = (cols.0.min(c), cols.1.max(c));
                }
            }
        }
        (rows.1 + 1 - rows.0, cols.1 + 1 - cols.0)
    }

    /// Plain breadth-first distances (moves) from `from` to every cell, row-major; `None`
    /// where unreachable.
    pub fn distances_from(&self, from: Pos) -> Vec<Option<u32>> {
        let mut dist = vec![None; self.rows * self.cols];
        if !self.is_open(from) {
            return dist;
        }
        dist[from.row * self.cols + from.col] = Some(0);
        let mut queue = VecDeque::from([from]);
        while let Some(p) = queue.pop_front() {
            let d = dist[p.row * self.cols + p.col].unwrap_or(0);
            for h in Heading::ALL {
                if let Some(n) = p.step(h).filter(|&n| self.is_open(n)) {
                    let slot = &mut dist[n.row * self.cols + n.col];
                    if slot.is_none() {
                        *slot = Some(d + 1);
                        queue.push_back(n);
                    }
                }
            }
        }
        dist
    }

    /// The distance between two cells, if connected.
    pub fn distance(&self, from: Pos, to: Pos) -> Option<u32> {
        if !self.is_open(to) {
            return None;
        }
        self.distances_from(from)[to.row * self.cols + to.col]
    }

    /// Moves on the true shortest start-goal path, if the goal is reachable.
    pub fn shortest_path(&self) -> Option<u32> {
        self.distance(self.start, self.goal)
    }

    /// One true shortest start-goal path as cells, start first (empty if unreachable).
    /// Among equal paths it keeps going straight where it can.
    pub fn shortest_route(&self) -> Vec<Pos> {
        let to_goal = self.distances_from(self.goal);
        let at = |p: Pos| to_goal[p.row * self.cols + p.col];
        let Some(mut left) = at(self.start) else {
            return Vec::new();
        };
        let mut route = vec![self.start];
        let (mut p, mut h) = (self.start, self.heading);
        while left > 0 {
            let order = [
                h,
                h.turned(labyrint_core::Turn::Right),
                h.turned(labyrint_core::Turn::Left),
                h.reversed(),
            ];
            let Some((n, nh)) = order.into_iter().find_map(|nh| {
                p.step(nh)
                    .filter(|&n| self.is_open(n) && at(n) == Some(left - 1))
                    .map(|n| (n, nh))
            }) else {
                break;
            };
            route.push(n);
            (p, h, left) = (n, nh, left - 1);
        }
        route
    }

    /// The maze in the text format of SPEC 6 (without comments).
    pub fn to_text(&self) -> String {
        let mut s = String::with_capacity((self.cols + 1) * self.rows);
        for r in 0..self.rows {
            for c in 0..self.cols {
                let p = Pos::new(r, c);
                let numbered = self.starts.iter().find(|s| s.pos == p);
                // A main start that is the first numbered start is written as its number
                // (a file without a start of its own starts on its first numbered one).
                let main_is_first = self
                    .starts
                    .first()
                    .is_some_and(|s| s.pos == self.start && s.heading == self.heading);
                s.push(
                    if let Some(n) = numbered.filter(|_| p != self.start || main_is_first) {
                        (b'0' + n.number) as char
                    } else if p == self.start {
                        heading_char(self.heading)
                    } else if p == self.goal {
                        'G'
                    } else if self.is_open(p) {
                        '.'
                    } else {
                        '#'
                    },
                );
            }
            s.push('\n');
        }
        s
    }
}

/// The start character for an initial heading (SPEC 6).
pub fn heading_char(h: Heading) -> char {
    match h {
        Heading::North => '^',
        Heading::East => '>',
        Heading::South => 'v',
        Heading::West => '<',
    }
}
