//! The micromouse classic text format, converted to whole cells.
//!
//! A micromouse maze has thin walls between cells. In the classic text format (as in the
//! public micromouseonline/mazefiles collection) posts are `o`, horizontal walls `---`,
//! vertical walls `|`, and `S` and `G` stand in cell centres:
//!
//! ```text
//! o---o---o
//! | G     |
//! o   o---o
//! | S     |
//! o---o---o
//! ```
//!
//! An `R x C` wall maze becomes `(2R - 1) x (2C - 1)` whole cells: micromouse cell `(r, c)`
//! becomes cell `(2r, 2c)`; the place between two neighbouring cells becomes a cell that is
//! blocked if a wall stands there and open if not; every inner post becomes a blocked cell.
//! The outer walls are dropped (outside the maze is blocked anyway). The start is the `S`
//! cell (the south-west corner if the file has none) facing north; the goal is the `G` cell
//! the fewest moves from the start (the first in reading order among equals).

use crate::maze::{Maze, Pos};
use labyrint_core::Heading;

type Error = (usize, usize, String);

/// The whole cells of the micromouse centre in a `side` x `side` maze of this format (the
/// start in the south-west corner facing north): the core's
/// [`labyrint_core::Goal::micromouse_centre`], from the robot's frame into the maze's.
/// Empty unless `side` is 1 to 16.
pub fn centre(side: usize) -> Vec<Pos> {
    let Some(g) = u8::try_from(side)
        .ok()
        .and_then(labyrint_core::Goal::micromouse_centre)
    else {
        return Vec::new();
    };
    let last = 2 * side as i16 - 2;
    g.cells()
        .iter()
        .map(|&c| {
            // Ahead and to the right of the corner, 0 to 30 (`offset_of` answers on the
            // torus, -16 to 15).
            let (ahead, right) = labyrint_core::Goal::offset_of(c);
            Pos::new(
                (last - ahead.rem_euclid(32)) as usize,
                right.rem_euclid(32) as usize,
            )
        })
        .collect()
}

/// Parses the lines (comment lines removed) of a micromouse file. Returns the maze and the
/// line and column of its goal's `G`.
pub(crate) fn parse_lines(lines: &[(usize, &str)]) -> Result<(Maze, (usize, usize)), Error> {
    let first = lines[0].1.trim_end();
    if first.len() < 5 || (first.len() - 1) % 4 != 0 {
        return Err((
            lines[0].0,
            first.len() + 1,
            format!(
                "a post row must be 'o' then '---o' per cell; {} characters found",
                first.len()
            ),
        ));
    }
    let cols = (first.len() - 1) / 4;
    if lines.len() < 3 || lines.len() % 2 == 0 {
        let (l, _) = lines[lines.len() - 1];
        return Err((
            l,
            1,
            format!(
                "{} lines: a maze of R rows has 2R + 1 (post rows and cell rows alternating)",
                lines.len()
            ),
        ));
    }
    let rows = (lines.len() - 1) / 2;
    let width = 4 * cols + 1;
    // Padded rows of chars, so short lines (trailing spaces trimmed) read as open.
    let grid: Vec<Vec<char>> = lines
        .iter()
        .map(|(_, l)| {
            let mut v: Vec<char> = l.trim_end().chars().collect();
            v.resize(width.max(v.len()), ' ');
            v
        })
        .collect();
    for (i, row) in grid.iter().enumerate() {
        let line = lines[i].0;
        if row.len() > width {
            return Err((
                line,
                width + 1,
                format!("line longer than the first post row ({width} characters)"),
            ));
        }
        for (x, &ch) in row.iter().enumerate() {
            let ok = match (i % 2 == 0, x % 4 == 0) {
                (true, true) => ch == 'o',
                (true, false) => ch == '-' || ch == ' ',
                (false, true) => ch == '|' || ch == ' ',
                (false, false) => matches!(ch, ' ' | 'S' | 'G'),
            };
            if !ok {
                return Err((line, x + 1, format!("unexpected {ch:?} here")));
            }
        }
    }
    let (wr, wc) = (2 * rows - 1, 2 * cols - 1);
    let mut open = vec![false; wr * wc];
    let mut start: Option<Pos> = None;
    let mut goals: Vec<(Pos, usize, usize)> = Vec::new();
    for r in 0..rows {
        let cell_row = &grid[2 * r + 1];
        for c in 0..cols {
            let pos = Pos::new(2 * r, 2 * c);
            open[pos.row * wc + pos.col] = true;
            for dx in 1..4 {
                match cell_row[4 * c + dx] {
                    'S' if start.is_some_and(|s| s != pos) => {
                        return Err((
                            lines[2 * r + 1].0,
                            4 * c + dx + 1,
                            "a second start 'S'".into(),
                        ))
                    }
                    'S' => start = Some(pos),
                    'G' if !goals.iter().any(|g| g.0 == pos) => {
                        goals.push((pos, lines[2 * r + 1].0, 4 * c + dx + 1))
                    }
                    _ => {}
                }
            }
            if c + 1 < cols && cell_row[4 * c + 4] == ' ' {
                open[pos.row * wc + pos.col + 1] = true;
            }
            if r + 1 < rows && !grid[2 * r + 2][4 * c + 1..4 * c + 4].contains(&'-') {
                open[(pos.row + 1) * wc + pos.col] = true;
            }
        }
    }
    let start = start.unwrap_or(Pos::new(wr - 1, 0));
    if let Some(&(_, l, c)) = goals.iter().find(|g| g.0 == start) {
        return Err((
            l,
            c,
            "the goal 'G' in the start's cell: they are two cells".into(),
        ));
    }
    let Some(&(first_goal, _, _)) = goals.first() else {
        let (l, _) = lines[lines.len() - 1];
        return Err((l, 1, "no goal cell 'G'".into()));
    };
    let probe = Maze::from_cells(wr, wc, open.clone(), start, Heading::North, first_goal);
    let dist = probe.distances_from(start);
    let &(goal, gl, gc) = goals
        .iter()
        .min_by_key(|(p, _, _)| dist[p.row * wc + p.col].unwrap_or(u32::MAX))
        .unwrap_or(&goals[0]);
    // Whole-cell row r stands on the file's line r + 1 of the maze (a cell row or the post
    // row between two); whole-cell column c at file column 2c + 3 (a cell's middle, or the
    // place of the wall between two).
    let places = crate::maze::Places {
        row_lines: (0..wr).map(|r| lines[r + 1].0).collect(),
        col_scale: 2,
        col_offset: 3,
    };
    Ok((
        Maze::from_cells(wr, wc, open, start, Heading::North, goal).with_places(places),
        (gl, gc),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_centre_in_whole_cells() {
        let mut c = centre(16);
        c.sort();
        let want = [(14, 14), (14, 16), (16, 14), (16, 16)].map(|(r, c)| Pos::new(r, c));
        assert_eq!(c, want);
        assert_eq!(centre(3), vec![Pos::new(2, 2)]);
        assert!(centre(0).is_empty() && centre(17).is_empty());
    }
}
