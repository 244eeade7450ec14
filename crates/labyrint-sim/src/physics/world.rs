//! The world: the maze file's cells as 0.4 m blocks, and rays cast through them.
//!
//! Coordinates: `x` east, `y` north, metres; cell `(row, col)` spans `x` in
//! `[0.4 col, 0.4 col + 0.4]`, `y` in `[-0.4 row - 0.4, -0.4 row]`. A blocked cell is a
//! solid block, so a wall panel stands wherever an open cell meets a blocked one.

use labyrint_maze::Maze;

/// Cell side, m.
pub const CELL_M: f64 = 0.4;

/// The maze cell `(row, col)` that holds the point `(x, y)`.
pub(crate) fn cell_at(x: f64, y: f64) -> (isize, isize) {
    (
        (-y / CELL_M).floor() as isize,
        (x / CELL_M).floor() as isize,
    )
}

/// Whether the point `(x, y)` lies in a blocked cell (outside the maze is blocked).
pub(crate) fn blocked(maze: &Maze, x: f64, y: f64) -> bool {
    let (r, c) = cell_at(x, y);
    !maze.is_open_at(r, c)
}

/// Distance from `(x, y)` along direction `a` to the first blocked cell, up to `max` m.
pub fn ray(maze: &Maze, x: f64, y: f64, a: f64, max: f64) -> f64 {
    ray_panel(maze, x, y, a, max).0
}

/// A wall panel: the blocked cell `(row, col)` and its face (0 west, 1 east, 2 north,
/// 3 south: the side the ray came from).
pub(crate) type Panel = (isize, isize, u8);

/// [`ray`], and the panel it hit (`None`: nothing within `max`, or starting in a block).
pub(crate) fn ray_panel(maze: &Maze, x: f64, y: f64, a: f64, max: f64) -> (f64, Option<Panel>) {
    // Grid traversal (Amanatides-Woo) in cell units with rows growing southward.
    let (gx, gy) = (x / CELL_M, -y / CELL_M);
    let (dx, dy) = (a.cos(), -a.sin());
    let (mut col, mut row) = (gx.floor() as isize, gy.floor() as isize);
    if !maze.is_open_at(row, col) {
        return (0.0, None);
    }
    let step_c: isize = if dx > 0.0 { 1 } else { -1 };
    let step_r: isize = if dy > 0.0 { 1 } else { -1 };
    let inv = |d: f64| {
        if d.abs() < 1e-12 {
            f64::INFINITY
        } else {
            1.0 / d.abs()
        }
    };
    let (tdc, tdr) = (inv(dx), inv(dy));
    let mut tc = if dx > 0.0 {
        (col as f64 + 1.0 - gx) * tdc
    } else {
        (gx - col as f64) * tdc
    };
    let mut tr = if dy > 0.0 {
        (row as f64 + 1.0 - gy) * tdr
    } else {
        (gy - row as f64) * tdr
    };
    let max_cells = max / CELL_M;
    loop {
        let (t, face) = if tc < tr {
            col += step_c;
            let t = tc;
            tc += tdc;
            (t, if step_c > 0 { 0 } else { 1 })
        } else {
            row += step_r;
            let t = tr;
            tr += tdr;
            (t, if step_r > 0 { 2 } else { 3 })
        };
        if t > max_cells {
            return (max, None);
        }
        if !maze.is_open_at(row, col) {
            return (t * CELL_M, Some((row, col, face)));
        }
    }
}

/// The world angle of a maze heading (east 0, north pi/2).
pub(crate) fn heading_angle(h: labyrint_core::Heading) -> f64 {
    use labyrint_core::Heading::*;
    match h {
        North => std::f64::consts::FRAC_PI_2,
        East => 0.0,
        South => -std::f64::consts::FRAC_PI_2,
        West => std::f64::consts::PI,
    }
}
