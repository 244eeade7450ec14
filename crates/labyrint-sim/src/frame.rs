//! The robot's map frame against the maze's frame.
//!
//! The robot starts at [`Cell::ORIGIN`] and calls its initial heading map north. A maze
//! position is put into map terms by its displacement from the start, turned so that the
//! start heading points north. Used only by simulators and pictures: the robot itself never
//! knows the maze frame.

use crate::proof::Seen;
use labyrint_core::{Cell, Failure, Heading, Knowledge, Map};
use labyrint_maze::{Maze, Pos};

/// The maze-to-map transform of one mission.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frame {
    start: Pos,
    heading: Heading,
}

impl Frame {
    /// The frame of a robot put on `maze`'s start with its start heading.
    pub fn of(maze: &Maze) -> Frame {
        Frame {
            start: maze.start(),
            heading: maze.heading(),
        }
    }

    /// The map heading of a maze heading.
    pub fn heading_to_map(&self, h: Heading) -> Heading {
        Heading::from_code(h.code().wrapping_sub(self.heading.code()))
    }

    /// The map cell of a maze position.
    pub fn to_map(&self, p: Pos) -> Cell {
        let north = (self.start.row as i64 - p.row as i64) as i16;
        let east = (p.col as i64 - self.start.col as i64) as i16;
        let go = |c: Cell, h: Heading, n: i16| {
            if n >= 0 {
                c.steps(h, n as u16)
            } else {
                c.steps(h.reversed(), (-n) as u16)
            }
        };
        let c = go(Cell::ORIGIN, self.heading_to_map(Heading::North), north);
        go(c, self.heading_to_map(Heading::East), east)
    }
}

impl Frame {
    /// The maze position of a map cell, if it lies on `maze`.
    pub fn to_maze(&self, c: Cell, maze: &Maze) -> Option<Pos> {
        (0..maze.rows())
            .flat_map(|row| (0..maze.cols()).map(move |col| Pos::new(row, col)))
            .find(|&p| self.to_map(p) == c)
    }

    /// What `map` knows of each of `maze`'s cells (row-major).
    pub fn seen(&self, maze: &Maze, map: &Map) -> Vec<Seen> {
        (0..maze.rows())
            .flat_map(|r| (0..maze.cols()).map(move |c| Pos::new(r, c)))
            .map(|p| match map.knowledge(self.to_map(p)) {
                Knowledge::Open => Seen::Open,
                Knowledge::Blocked => Seen::Blocked,
                _ => Seen::Unexplored,
            })
            .collect()
    }

    /// The text of a failure with the map cell it names put in the maze file's own place
    /// (`line:column`), which is what a user can find in the file; the robot's own map
    /// coordinates mean nothing to anyone but the robot.
    pub fn failure_text(&self, f: &Failure, maze: &Maze) -> String {
        let text = f.to_string();
        let Some(cell) = f.cell() else {
            return text;
        };
        let map = format!("map cell ({}, {})", cell.row(), cell.col());
        match self.to_maze(cell, maze) {
            Some(p) => {
                let here = match maze.place(p) {
                    Some((line, col)) => format!("the maze file's {line}:{col}"),
                    None => format!("maze row {}, column {} (from 0)", p.row, p.col),
                };
                text.replace(&map, &here)
            }
            None => text.replace(&map, &format!("{map}, off the maze")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_is_origin_and_heading_is_north() {
        let m = labyrint_maze::parse("t", "#####\n#..G#\n#.<.#\n#####\n").unwrap();
        let f = Frame::of(&m);
        assert_eq!(f.to_map(m.start()), Cell::ORIGIN);
        assert_eq!(f.heading_to_map(Heading::West), Heading::North);
        // One cell west of the start (straight ahead) is one cell map north.
        assert_eq!(f.to_map(Pos::new(2, 1)), Cell::ORIGIN.step(Heading::North));
        // One cell north in the maze is to the robot's right: map east.
        assert_eq!(f.to_map(Pos::new(1, 2)), Cell::ORIGIN.step(Heading::East));
        assert_eq!(
            f.to_maze(f.to_map(Pos::new(1, 3)), &m),
            Some(Pos::new(1, 3))
        );
    }

    #[test]
    fn failures_name_the_maze_files_place() {
        let m = labyrint_maze::parse("t", "; c\n#####\n#..G#\n#.<.#\n#####\n").unwrap();
        let f = Frame::of(&m);
        let stalled = Failure::Stalled {
            cell: f.to_map(Pos::new(1, 1)),
            tries: 3,
        };
        let text = f.failure_text(&stalled, &m);
        assert!(
            text.starts_with("stalled near the maze file's 3:2: "),
            "{text}"
        );
        assert_eq!(
            f.failure_text(&Failure::GoalNotFound, &m),
            Failure::GoalNotFound.to_string()
        );
    }
}
