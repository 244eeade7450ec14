//! A seeded generator of course-like mazes, after the 2015 TSEA56 contest rules.
//!
//! The rules (`mazes/README.md`): the maze fits in 6 x 6 m, so the enclosure holds at most
//! 15 x 15 cells of 40 cm; corridors are one cell wide with square corners; there are loops
//! and sometimes an open room; the goal is a marked cell inside; the start is a cell outside
//! the enclosure, behind its one entrance, with walls on its three other sides.
//!
//! How: a random depth-first lattice maze on the odd-sized enclosure (corridor cells on even
//! coordinates, wall cells between), a share of its inner walls knocked out to make loops,
//! perhaps one rectangular room cleared, the goal put far from the entrance, the entrance cut
//! in the south wall with the start cell below it, and finally the whole picture turned by a
//! random quarter turn so that the entrance may face any side.

use crate::maze::{Maze, Pos};
use crate::rng::Rng;
use labyrint_core::{Heading, Turn};

/// Generates the course-like maze for `seed`. The same seed always gives the same maze.
pub fn course(seed: u64) -> Maze {
    let mut rng = Rng::new(seed);
    // Enclosure side: odd, 7..=15 cells.
    let h = 2 * rng.range(3, 7) as usize + 1;
    let w = 2 * rng.range(3, 7) as usize + 1;
    let mut inner = vec![false; h * w];
    let idx = |r: usize, c: usize| r * w + c;
    // Depth-first lattice maze on the even coordinates.
    let mut stack = vec![(0usize, 2 * rng.below(w as u64 / 2 + 1) as usize)];
    inner[idx(stack[0].0, stack[0].1)] = true;
    while let Some(&(r, c)) = stack.last() {
        let mut dirs = Heading::ALL;
        rng.shuffle(&mut dirs);
        let next = dirs.into_iter().find_map(|d| {
            let (dr, dc) = d.delta();
            let nr = r as isize + 2 * dr as isize;
            let nc = c as isize + 2 * dc as isize;
            (nr >= 0 && nc >= 0 && (nr as usize) < h && (nc as usize) < w)
                .then_some((nr as usize, nc as usize))
                .filter(|&(nr, nc)| !inner[idx(nr, nc)])
        });
        match next {
            Some((nr, nc)) => {
                inner[idx((r + nr) / 2, (c + nc) / 2)] = true;
                inner[idx(nr, nc)] = true;
                stack.push((nr, nc));
            }
            None => {
                stack.pop();
            }
        }
    }
    // Loops: knock out some walls between two corridor cells.
    let loop_share = 0.08 + rng.unit() * 0.17;
    for r in 0..h {
        for c in 0..w {
            let between = (r % 2) != (c % 2);
            if between && !inner[idx(r, c)] && rng.chance(loop_share) {
                inner[idx(r, c)] = true;
            }
        }
    }
    // Sometimes an open room.
    if rng.chance(0.5) {
        let rh = rng.range(2, 4) as usize;
        let rw = rng.range(2, 4) as usize;
        let r0 = rng.below((h - rh) as u64 + 1) as usize;
        let c0 = rng.below((w - rw) as u64 + 1) as usize;
        for r in r0..r0 + rh {
            for c in c0..c0 + rw {
                inner[idx(r, c)] = true;
            }
        }
    }
    // Entrance in the south wall, at a corridor column of the bottom row.
    let bottom: Vec<usize> = (0..w).filter(|&c| inner[idx(h - 1, c)]).collect();
    let entrance = bottom[rng.below(bottom.len() as u64) as usize];
    // Whole picture: wall ring, enclosure, start row, a blocked row under the start.
    let (rows, cols) = (h + 4, w + 2);
    let mut open = vec![false; rows * cols];
    for r in 0..h {
        for c in 0..w {
            open[(r + 1) * cols + c + 1] = inner[idx(r, c)];
        }
    }
    open[(h + 1) * cols + entrance + 1] = true;
    let start = Pos::new(h + 2, entrance + 1);
    let probe = Maze::from_cells(rows, cols, open.clone(), start, Heading::North, start);
    // Goal: a random cell among the farthest third of the enclosure.
    let dist = probe.distances_from(start);
    let mut far: Vec<(u32, Pos)> = (1..=h)
        .flat_map(|r| (1..=w).map(move |c| Pos::new(r, c)))
        .filter_map(|p| dist[p.row * cols + p.col].map(|d| (d, p)))
        .collect();
    far.sort();
    let third = far.len() - far.len() / 3;
    let goal = far[third + rng.below((far.len() - third) as u64) as usize].1;
    let maze = Maze::from_cells(rows, cols, open, start, Heading::North, goal);
    let turn = match rng.below(4) {
        0 => Turn::Straight,
        1 => Turn::Right,
        2 => Turn::Around,
        _ => Turn::Left,
    };
    rotate(&maze, turn)
}

/// The maze turned clockwise by `turn` (the start heading turns with it).
pub fn rotate(maze: &Maze, turn: Turn) -> Maze {
    let mut m = maze.clone();
    for _ in 0..turn.quarter_turns_clockwise() {
        m = rotate_right(&m);
    }
    m
}

fn rotate_right(m: &Maze) -> Maze {
    let (rows, cols) = (m.rows(), m.cols());
    // (r, c) -> (c, rows - 1 - r)
    let map = |p: Pos| Pos::new(p.col, rows - 1 - p.row);
    let mut open = vec![false; rows * cols];
    for r in 0..rows {
        for c in 0..cols {
            let q = map(Pos::new(r, c));
            open[q.row * rows + q.col] = m.is_open(Pos::new(r, c));
        }
    }
    Maze::from_cells(
        cols,
        rows,
        open,
        map(m.start()),
        m.heading().turned(Turn::Right),
        map(m.goal()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generated_mazes_follow_the_course_rules() {
        for seed in 0..200 {
            let m = course(seed);
            let text = m.to_text();
            let back = crate::parse("gen", &text).expect("generated maze parses");
            assert_eq!(back, m, "seed {seed}: text round trip");
            let (er, ec) = m.extent();
            assert!(
                er <= 17 && ec <= 17,
                "enclosure at most 15 + start: {er} x {ec}"
            );
            // The start has exactly one open neighbour: the entrance ahead of it.
            let s = m.start();
            let open: Vec<Heading> = Heading::ALL
                .into_iter()
                .filter(|&h| s.step(h).is_some_and(|p| m.is_open(p)))
                .collect();
            assert_eq!(
                open,
                vec![m.heading()],
                "seed {seed}: start behind the entrance"
            );
            assert!(m.shortest_path().unwrap() >= 2);
        }
        assert_eq!(course(5), course(5));
        assert_ne!(course(5), course(6));
    }

    #[test]
    fn some_generated_mazes_have_loops() {
        let with_loops = (0..50)
            .filter(|&s| {
                let m = course(s);
                // A tree has open_cells - 1 adjacencies; more means a loop.
                let mut edges = 0;
                for r in 0..m.rows() {
                    for c in 0..m.cols() {
                        let p = Pos::new(r, c);
                        if m.is_open(p) {
                            edges += [Heading::East, Heading::South]
                                .into_iter()
                                .filter(|&h| p.step(h).is_some_and(|q| m.is_open(q)))
                                .count();
                        }
                    }
                }
                edges >= m.open_cells()
            })
            .count();
        assert!(with_loops > 40, "{with_loops} of 50 have loops");
    }
}
