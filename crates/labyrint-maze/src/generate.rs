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

use crate::maze::{Maze, Pos, Start};
use crate::rng::Rng;
use labyrint_core::{Heading, Turn};

/// The share of a course's inner walls knocked out for loops: 8 % and up to 17 % more (a
/// base and a span: the sum as it always was, so that a seed gives the same maze).
const COURSE_LOOPS: (f64, f64) = (0.08, 0.17);
/// A micromouse maze's: 0 to 10 % (the classic mazes are mostly trees: `micromouse/`'s
/// shortest paths are 4.3 times the corner-to-centre distance on average, these 2.1).
const MICROMOUSE_LOOPS: (f64, f64) = (0.0, 0.10);

/// Generates the course-like maze for `seed`. The same seed always gives the same maze.
pub fn course(seed: u64) -> Maze {
    let mut rng = Rng::new(seed);
    // Enclosure side: odd, 7..=15 cells.
    let h = 2 * rng.range(3, 7) as usize + 1;
    let w = 2 * rng.range(3, 7) as usize + 1;
    let inner = lattice(&mut rng, h, w, true, COURSE_LOOPS);
    let idx = |r: usize, c: usize| r * w + c;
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

/// Generates a micromouse maze for `seed`: `side` x `side` micromouse cells (2 to 16) in
/// whole cells, `2 side - 1` square (micromouse cell `(r, c)` the whole cell `(2r, 2c)`, the
/// posts blocked), a random depth-first maze with 0 to 10 % of its inner walls knocked out
/// for loops, the centre's inner walls open (its 2 x 2 cells one room about the centre post,
/// `side` even), the start in the south-west corner facing north and the goal the centre
/// cell nearest it. For known-goal mode (`--rules micromouse`) on mazes no strategy was
/// tuned on. `None` for a side out of range.
pub fn micromouse(seed: u64, side: usize) -> Option<Maze> {
    if !(2..=16).contains(&side) {
        return None;
    }
    let mut rng = Rng::new(seed ^ 0x4D49_4352_4F4D);
    let n = 2 * side - 1;
    let mut open = lattice(&mut rng, n, n, false, MICROMOUSE_LOOPS);
    let half = side / 2;
    if side % 2 == 0 {
        // The four walls about the centre post.
        let post = 2 * half - 1;
        for (r, c) in [
            (post - 1, post),
            (post + 1, post),
            (post, post - 1),
            (post, post + 1),
        ] {
            open[r * n + c] = true;
        }
    }
    let start = Pos::new(n - 1, 0);
    let probe = Maze::from_cells(n, n, open.clone(), start, Heading::North, start);
    let dist = probe.distances_from(start);
    let goal = crate::micromouse::centre(side)
        .into_iter()
        .min_by_key(|p| (dist[p.row * n + p.col].unwrap_or(u32::MAX), p.row, p.col))?;
    Some(Maze::from_cells(n, n, open, start, Heading::North, goal))
}

/// A depth-first lattice maze on an `h` x `w` enclosure (corridor cells on even coordinates,
/// wall cells between), a share of its inner walls knocked out to make loops, and, if `room`,
/// perhaps one rectangular room cleared. Row-major, `true` open.
fn lattice(rng: &mut Rng, h: usize, w: usize, room: bool, loops: (f64, f64)) -> Vec<bool> {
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
    let loop_share = loops.0 + rng.unit() * loops.1;
    for r in 0..h {
        for c in 0..w {
            let between = (r % 2) != (c % 2);
            if between && !inner[idx(r, c)] && rng.chance(loop_share) {
                inner[idx(r, c)] = true;
            }
        }
    }
    // Sometimes an open room.
    if room && rng.chance(0.5) {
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
    inner
}

/// Generates a contest course for `seed` that follows the rules (`crate::rules::tsea56`): an
/// enclosure of 7 to 15 cells a side with one-cell corridors and loops (no room), the goal
/// inside, and three numbered start squares outside it on three of its four sides, each
/// behind its own entrance with walls on its three other sides. Start 1 is the main start.
pub fn contest(seed: u64) -> Maze {
    let mut rng = Rng::new(seed ^ 0x0063_6f6e_7465_7374);
    let h = 2 * rng.range(3, 7) as usize + 1;
    let w = 2 * rng.range(3, 7) as usize + 1;
    let inner = lattice(&mut rng, h, w, false, COURSE_LOOPS);
    // The picture: the enclosure at (2, 2), its wall ring, and a ring of start places.
    let (rows, cols) = (h + 4, w + 4);
    let mut open = vec![false; rows * cols];
    for r in 0..h {
        for c in 0..w {
            open[(r + 2) * cols + c + 2] = inner[r * w + c];
        }
    }
    let mut sides = Heading::ALL;
    rng.shuffle(&mut sides);
    let mut starts = Vec::new();
    for (i, &side) in sides[..3].iter().enumerate() {
        // The corridor cells of the enclosure's line on that side.
        let edge: Vec<Pos> = match side {
            Heading::North => (0..w).map(|c| Pos::new(2, c + 2)).collect(),
            Heading::South => (0..w).map(|c| Pos::new(h + 1, c + 2)).collect(),
            Heading::West => (0..h).map(|r| Pos::new(r + 2, 2)).collect(),
            Heading::East => (0..h).map(|r| Pos::new(r + 2, w + 1)).collect(),
        };
        let edge: Vec<Pos> = edge
            .into_iter()
            .filter(|p| open[p.row * cols + p.col])
            .collect();
        let cell = edge[rng.below(edge.len() as u64) as usize];
        let Some(gap) = cell.step(side) else { continue };
        let Some(square) = gap.step(side) else {
            continue;
        };
        open[gap.row * cols + gap.col] = true;
        starts.push(Start {
            number: i as u8 + 1,
            pos: square,
            heading: side.reversed(),
        });
    }
    // The goal: a random cell among the third of the enclosure farthest from its nearest
    // start.
    let first = starts[0];
    let probe = Maze::from_cells(
        rows,
        cols,
        open.clone(),
        first.pos,
        first.heading,
        first.pos,
    )
    .with_starts(starts.clone());
    let dists: Vec<Vec<Option<u32>>> = starts.iter().map(|s| probe.distances_from(s.pos)).collect();
    let mut far: Vec<(u32, Pos)> = (2..h + 2)
        .flat_map(|r| (2..w + 2).map(move |c| Pos::new(r, c)))
        .filter_map(|p| {
            dists
                .iter()
                .map(|d| d[p.row * cols + p.col])
                .collect::<Option<Vec<u32>>>()
                .and_then(|d| d.into_iter().min())
                .map(|d| (d, p))
        })
        .collect();
    far.sort();
    let third = far.len() - far.len() / 3;
    let goal = far[third + rng.below((far.len() - third) as u64) as usize].1;
    Maze::from_cells(rows, cols, open, first.pos, first.heading, goal).with_starts(starts)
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
    .with_starts(
        m.starts()
            .iter()
            .map(|s| Start {
                pos: map(s.pos),
                heading: s.heading.turned(Turn::Right),
                ..*s
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn micromouse_mazes_have_the_micromouse_layout() {
        for seed in 0..40 {
            for side in [2, 5, 16] {
                let m = micromouse(seed, side).unwrap();
                let n = 2 * side - 1;
                assert_eq!((m.rows(), m.cols()), (n, n));
                assert_eq!(
                    (m.start(), m.heading()),
                    (Pos::new(n - 1, 0), Heading::North)
                );
                let dist = m.distances_from(m.start());
                for r in 0..n {
                    for c in 0..n {
                        let p = Pos::new(r, c);
                        if r % 2 == 1 && c % 2 == 1 {
                            assert!(!m.is_open(p), "a post at {p:?}");
                        } else if r % 2 == 0 && c % 2 == 0 {
                            assert!(dist[r * n + c].is_some(), "cell {p:?} reachable");
                        }
                    }
                }
                assert!(m.shortest_path().is_some());
                assert_eq!(m.to_text(), micromouse(seed, side).unwrap().to_text());
            }
        }
        let m = micromouse(3, 16).unwrap();
        // The centre room: the four walls about the centre post are open.
        for (r, c) in [(14, 15), (16, 15), (15, 14), (15, 16)] {
            assert!(m.is_open(Pos::new(r, c)), "({r}, {c})");
        }
        assert!([14, 16].contains(&m.goal().row) && [14, 16].contains(&m.goal().col));
        assert!(micromouse(1, 1).is_none() && micromouse(1, 17).is_none());
    }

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
    fn contest_courses_follow_the_rules() {
        for seed in 0..300 {
            let m = contest(seed);
            let back = crate::parse("gen", &m.to_text()).expect("a contest course parses");
            assert_eq!(back, m, "seed {seed}: text round trip");
            assert_eq!(
                crate::rules::tsea56(&m),
                vec![],
                "seed {seed}:\n{}",
                m.to_text()
            );
            for n in 1..=3 {
                let run = m.from_start(n).unwrap();
                assert!(run.shortest_path().unwrap() >= 3, "seed {seed} start {n}");
            }
        }
        assert_eq!(contest(5), contest(5));
        assert_ne!(contest(5), contest(6));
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
