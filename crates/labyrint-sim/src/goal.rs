//! What the robot is told before it starts: nothing (the seed's mode, the goal is seen by
//! standing on it), the goal cell of the maze file (`--goal known`), or the micromouse rules
//! (`--rules micromouse`: the goal is the maze's centre and the maze's bounds follow from its
//! size). The maze file's own `G` stays what the seed's mode uses.
//!
//! The briefing is in maze terms, so that a simulator can judge a route against it, and
//! turns into the core's [`Goal`] and [`Bounds`] in the robot's map frame ([`Frame`]).

use crate::frame::Frame;
use labyrint_core::{Bounds, Goal, Heading, Mission, GOAL_CELLS};
use labyrint_maze::{Maze, Pos};

/// How the robot learns where the goal is: `--goal seen|known`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum GoalMode {
    /// Only by standing on it (the seed's mode).
    #[default]
    Seen,
    /// Told before the start: the maze file's goal cell.
    Known,
}

impl GoalMode {
    /// The names on the command line.
    pub const NAMES: [&'static str; 2] = ["seen", "known"];

    /// The mode with this name.
    pub fn from_name(name: &str) -> Option<GoalMode> {
        match name {
            "seen" => Some(GoalMode::Seen),
            "known" => Some(GoalMode::Known),
            _ => None,
        }
    }

    /// The name on the command line.
    pub const fn name(self) -> &'static str {
        match self {
            GoalMode::Seen => "seen",
            GoalMode::Known => "known",
        }
    }
}

/// Which competition's rules the mission runs under: `--rules seed|micromouse`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Rules {
    /// The seed's (TSEA56): the goal is a marked cell, found by driving onto it.
    #[default]
    Seed,
    /// Micromouse: the goal is the centre's 2 x 2 cells (any counts), known from the start
    /// with the maze's bounds; the start is the south-west corner facing north.
    Micromouse,
}

impl Rules {
    /// The names on the command line.
    pub const NAMES: [&'static str; 2] = ["seed", "micromouse"];

    /// The rules with this name.
    pub fn from_name(name: &str) -> Option<Rules> {
        match name {
            "seed" => Some(Rules::Seed),
            "micromouse" => Some(Rules::Micromouse),
            _ => None,
        }
    }

    /// The name on the command line.
    pub const fn name(self) -> &'static str {
        match self {
            Rules::Seed => "seed",
            Rules::Micromouse => "micromouse",
        }
    }
}

/// What the robot knows of the maze before it starts, in maze terms: nothing (the default,
/// the seed's mode), or the goal's cells (any counts) and perhaps the micromouse bounds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Briefing {
    told: Option<Told>,
}

/// A told goal in maze terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Told {
    cells: [Pos; GOAL_CELLS],
    len: u8,
    /// The micromouse maze's side in micromouse cells, if the bounds are told.
    side: Option<u8>,
}

impl Briefing {
    /// The briefing for `maze` under `rules` with the goal `mode` (`None`: the rules'
    /// default, seen under the seed's, known under the micromouse rules).
    ///
    /// # Errors
    ///
    /// The micromouse rules need a square maze of `2 N - 1` whole cells (`N` = 1 to 16) with
    /// the start in its south-west corner facing north (the micromouse reader's layout);
    /// with them the goal is told, so `--goal seen` does not go with them.
    pub fn new(maze: &Maze, mode: Option<GoalMode>, rules: Rules) -> Result<Briefing, String> {
        match rules {
            Rules::Seed if mode == Some(GoalMode::Known) => Ok(Briefing {
                told: Some(Told {
                    cells: [maze.goal(); GOAL_CELLS],
                    len: 1,
                    side: None,
                }),
            }),
            Rules::Seed => Ok(Briefing::default()),
            Rules::Micromouse if mode == Some(GoalMode::Seen) => Err(
                "--goal seen does not go with --rules micromouse: those rules tell the goal (the centre)"
                    .into(),
            ),
            Rules::Micromouse => {
                let (rows, cols) = (maze.rows(), maze.cols());
                let side = rows.div_ceil(2);
                if rows != cols || rows % 2 == 0 || side > Bounds::MAX_SIDE as usize {
                    return Err(format!(
                        "--rules micromouse needs a square maze of 2N - 1 whole cells (N up to {}); this one is {rows} x {cols}",
                        Bounds::MAX_SIDE
                    ));
                }
                if maze.start() != Pos::new(rows - 1, 0) || maze.heading() != Heading::North {
                    return Err(format!(
                        "--rules micromouse needs the start in the south-west corner (row {}, column 0) facing north; this maze starts at row {}, column {}",
                        rows - 1,
                        maze.start().row,
                        maze.start().col
                    ));
                }
                let mut cells = [maze.goal(); GOAL_CELLS];
                let centre = labyrint_maze::micromouse::centre(side);
                cells[..centre.len()].copy_from_slice(&centre);
                let len = centre.len();
                Ok(Briefing {
                    told: Some(Told {
                        cells,
                        len: len as u8,
                        side: Some(side as u8),
                    }),
                })
            }
        }
    }

    /// Whether the robot is told the goal (else it must see it).
    pub fn told(&self) -> bool {
        self.told.is_some()
    }

    /// `known` or `seen`, as the reports name it.
    pub fn goal_name(&self) -> &'static str {
        if self.told() {
            GoalMode::Known.name()
        } else {
            GoalMode::Seen.name()
        }
    }

    /// The rules, as the reports name them.
    pub fn rules_name(&self) -> &'static str {
        match self.side() {
            Some(_) => Rules::Micromouse.name(),
            None => Rules::Seed.name(),
        }
    }

    /// The micromouse maze's side, if its bounds are told.
    pub fn side(&self) -> Option<u8> {
        self.told.and_then(|t| t.side)
    }

    /// The goal's cells on `maze`: those told, else the maze's goal.
    pub fn goal(&self, maze: &Maze) -> Vec<Pos> {
        match self.told {
            Some(t) => t.cells[..t.len as usize].to_vec(),
            None => vec![maze.goal()],
        }
    }

    /// What the briefing tells the robot, in its map frame: the goal and the bounds
    /// (`None` if the goal is to be seen).
    pub fn told_goal(&self, maze: &Maze) -> Option<(Goal, Option<Bounds>)> {
        let t = self.told?;
        let frame = Frame::of(maze);
        let cells: Vec<_> = t.cells[..t.len as usize]
            .iter()
            .map(|&p| frame.to_map(p))
            .collect();
        Some((Goal::told(&cells)?, t.side.and_then(Bounds::micromouse)))
    }

    /// `mission` told what the briefing says (nothing, if the goal is to be seen).
    pub fn brief(&self, maze: &Maze, mission: Mission) -> Mission {
        match self.told_goal(maze) {
            Some((g, bounds)) => mission.with_goal(g, bounds),
            None => mission,
        }
    }

    /// The true shortest start-goal length on `maze`: to the nearest goal cell.
    pub fn shortest(&self, maze: &Maze) -> Option<u32> {
        self.goal(maze)
            .into_iter()
            .filter_map(|g| maze.distance(maze.start(), g))
            .min()
    }

    /// Whether `cell` is one of the goal's on `maze`.
    pub fn is_goal(&self, maze: &Maze, cell: Pos) -> bool {
        self.goal(maze).contains(&cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn maze(text: &str) -> Maze {
        labyrint_maze::parse("test", text).unwrap()
    }

    #[test]
    fn the_micromouse_centre_and_its_checks() {
        // A 3 x 3 micromouse maze, open, in whole cells: 5 x 5.
        let m = maze("G....\n.#.#.\n.....\n.#.#.\nS....\n");
        let b = Briefing::new(&m, None, Rules::Micromouse).unwrap();
        assert_eq!(b.goal(&m), vec![Pos::new(2, 2)]);
        assert_eq!((b.told(), b.side()), (true, Some(3)));
        assert_eq!(b.shortest(&m), Some(4));
        assert!(Briefing::new(&m, Some(GoalMode::Seen), Rules::Micromouse).is_err());
        let wide = maze("G.....\n......\nS.....\n");
        let e = Briefing::new(&wide, None, Rules::Micromouse).unwrap_err();
        assert!(e.contains("3 x 6"), "{e}");
        let seed = Briefing::new(&m, Some(GoalMode::Known), Rules::Seed).unwrap();
        assert_eq!((seed.goal(&m), seed.told()), (vec![Pos::new(0, 0)], true));
        assert!(!Briefing::new(&m, None, Rules::Seed).unwrap().told());
    }
}
