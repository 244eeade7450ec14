//! The proof, drawn: what the robot knew at the moment it stopped exploring, and why that
//! was enough (SPEC 4.5).
//!
//! The robot may stop when the shortest start-goal path through cells it knows are open
//! (unexplored cells taken as blocked) is as long as the shortest path with unexplored cells
//! taken as open. [`ProofPicture`] computes both on the maze's cells from the robot's
//! knowledge at that moment, and for every unexplored cell its optimistic detour: the
//! length of the shortest start-goal path through it were every unexplored cell open. A cell
//! whose detour is no shorter than the known route cannot shorten it, whatever it holds;
//! the proof is that every unexplored cell is such a cell.
//!
//! Cells outside the maze's rectangle are blocked here, where the robot's torus map may
//! still think them open: a detour here is never shorter than the robot's own bound, so a
//! proof the robot made holds in the picture too.

use labyrint_maze::{Maze, Pos};
use std::collections::VecDeque;

/// What the robot knew of a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Seen {
    /// Known open.
    Open,
    /// Known blocked.
    Blocked,
    /// Not known.
    Unexplored,
}

/// The proof at the moment exploration stopped.
#[derive(Clone, Debug, Default)]
pub struct ProofPicture {
    /// What the robot knew of each maze cell (row-major).
    pub seen: Vec<Seen>,
    /// A shortest start-goal route through known-open cells (empty if there is none).
    pub route: Vec<Pos>,
    /// A shortest start-goal route with the unexplored cells taken as open.
    pub optimistic: Vec<Pos>,
    /// For each maze cell (row-major): its optimistic detour, for unexplored cells an
    /// optimistic path reaches.
    pub detours: Vec<Option<u32>>,
}

impl ProofPicture {
    /// The proof for `maze` from the knowledge `seen` (row-major, the maze's cells).
    pub fn new(maze: &Maze, seen: Vec<Seen>) -> ProofPicture {
        let known = |p: Pos| seen[p.row * maze.cols() + p.col] == Seen::Open;
        let optimistic = |p: Pos| seen[p.row * maze.cols() + p.col] != Seen::Blocked;
        let (s, g) = (maze.start(), maze.goal());
        let route = path(maze, s, g, &known);
        let from_start = distances(maze, s, &optimistic);
        let from_goal = distances(maze, g, &optimistic);
        let detours = (0..maze.rows() * maze.cols())
            .map(|i| {
                (seen[i] == Seen::Unexplored)
                    .then(|| Some(from_start[i]? + from_goal[i]?))
                    .flatten()
            })
            .collect();
        let optimistic = path(maze, s, g, &optimistic);
        ProofPicture {
            seen,
            route,
            optimistic,
            detours,
        }
    }

    /// Moves of the known route, if there is one.
    pub fn known_len(&self) -> Option<u32> {
        (!self.route.is_empty()).then(|| self.route.len() as u32 - 1)
    }

    /// Moves of the optimistic route, if there is one.
    pub fn optimistic_len(&self) -> Option<u32> {
        (!self.optimistic.is_empty()).then(|| self.optimistic.len() as u32 - 1)
    }

    /// Whether it is a proof: a known route, and no unexplored cell's detour shorter.
    pub fn proven(&self) -> bool {
        self.known_len().is_some_and(|k| {
            self.optimistic_len() == Some(k) && self.detours.iter().flatten().all(|&d| d >= k)
        })
    }
}

/// Breadth-first distances from `from` through the cells `pass` lets through.
fn distances(maze: &Maze, from: Pos, pass: &dyn Fn(Pos) -> bool) -> Vec<Option<u32>> {
    let cols = maze.cols();
    let mut d = vec![None; maze.rows() * cols];
    if !pass(from) {
        return d;
    }
    d[from.row * cols + from.col] = Some(0);
    let mut q = VecDeque::from([from]);
    while let Some(p) = q.pop_front() {
        let here = d[p.row * cols + p.col].unwrap_or(0);
        for h in labyrint_core::Heading::ALL {
            let Some(n) = p.step(h).filter(|n| n.row < maze.rows() && n.col < cols) else {
                continue;
            };
            if d[n.row * cols + n.col].is_none() && pass(n) {
                d[n.row * cols + n.col] = Some(here + 1);
                q.push_back(n);
            }
        }
    }
    d
}

/// A shortest path from `a` to `b` through the cells `pass` lets through (empty if none).
fn path(maze: &Maze, a: Pos, b: Pos, pass: &dyn Fn(Pos) -> bool) -> Vec<Pos> {
    let cols = maze.cols();
    let to_b = distances(maze, b, pass);
    let Some(mut left) = to_b[a.row * cols + a.col] else {
        return Vec::new();
    };
    let mut out = vec![a];
    let mut p = a;
    while left > 0 {
        let next = labyrint_core::Heading::ALL.into_iter().find_map(|h| {
            p.step(h)
                .filter(|n| n.row < maze.rows() && n.col < cols)
                .filter(|n| to_b[n.row * cols + n.col] == Some(left - 1))
        });
        let Some(n) = next else { break };
        out.push(n);
        p = n;
        left -= 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unexplored_cell_off_the_route_proves_nothing_shorter() {
        // Start bottom left, goal top left; an unexplored cell on the far right.
        let m = labyrint_maze::parse("t", "#####\n#G..#\n#.#.#\n#^..#\n#####\n").unwrap();
        let mut seen: Vec<Seen> = (0..m.rows() * m.cols())
            .map(|i| {
                if m.is_open(Pos::new(i / m.cols(), i % m.cols())) {
                    Seen::Open
                } else {
                    Seen::Blocked
                }
            })
            .collect();
        seen[2 * m.cols() + 3] = Seen::Unexplored;
        let p = ProofPicture::new(&m, seen.clone());
        assert_eq!(p.known_len(), Some(2));
        assert_eq!(p.optimistic_len(), Some(2));
        assert_eq!(p.detours[2 * m.cols() + 3], Some(6));
        assert!(p.proven());
        // Unexplored on the route's only way: no known route, no proof.
        seen[2 * m.cols() + 1] = Seen::Unexplored;
        let p = ProofPicture::new(&m, seen);
        assert_eq!(p.known_len(), None);
        assert_eq!(p.optimistic_len(), Some(2));
        assert!(!p.proven());
    }
}
