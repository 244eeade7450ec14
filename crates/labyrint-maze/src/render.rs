//! Pictures of a maze: text for the terminal and SVG, with the shortest route, optionally the
//! flood-fill numbers (as in the seed's figure 3), what a robot knew and where it drove.

use crate::maze::{heading_char, Maze, Pos};
use std::collections::HashSet;
use std::fmt::Write;

/// The maze as text: `#` blocked, `.` open, `*` on the route, the start as its heading
/// character, `G` the goal. With `numbers`, every open cell shows its number (4 characters a
/// cell, route cells marked `*`).
pub fn text(maze: &Maze, route: &[Pos], numbers: Option<&[Option<u32>]>) -> String {
    let on_route: HashSet<Pos> = route.iter().copied().collect();
    let mut s = String::new();
    for r in 0..maze.rows() {
        for c in 0..maze.cols() {
            let p = Pos::new(r, c);
            let numbered = maze
                .starts()
                .iter()
                .find(|s| s.pos == p && p != maze.start());
            let mark = if p == maze.start() {
                heading_char(maze.heading())
            } else if let Some(s) = numbered {
                (b'0' + s.number) as char
            } else if p == maze.goal() {
                'G'
            } else if on_route.contains(&p) {
                '*'
            } else if maze.is_open(p) {
                '.'
            } else {
                '#'
            };
            match numbers {
                None => s.push(mark),
                Some(_) if !maze.is_open(p) => s.push_str("####"),
                Some(nums) => {
                    let n = nums[r * maze.cols() + c];
                    let num = n.map_or("?".to_string(), |n| n.to_string());
                    let tag = if mark == '.' { ' ' } else { mark };
                    let _ = write!(s, "{num:>3}{tag}");
                }
            }
        }
        s.push('\n');
    }
    s
}

/// An SVG picture of a maze, built up in layers.
pub struct Svg<'a> {
    maze: &'a Maze,
    body: String,
}

/// Pixels per cell.
const CELL: f64 = 24.0;

impl<'a> Svg<'a> {
    /// The maze: blocked cells dark, open cells light, start and goal marked.
    pub fn new(maze: &'a Maze) -> Svg<'a> {
        let mut body = String::new();
        for r in 0..maze.rows() {
            for c in 0..maze.cols() {
                let fill = if maze.is_open(Pos::new(r, c)) {
                    "#f4f1ea"
                } else {
                    "#3b3b45"
                };
                let _ = writeln!(
                    body,
                    r#"<rect x="{}" y="{}" width="{CELL}" height="{CELL}" fill="{fill}"/>"#,
                    c as f64 * CELL,
                    r as f64 * CELL
                );
            }
        }
        Svg { maze, body }
    }

    /// Greys out the cells for which `known(pos)` is false (what the robot never saw).
    pub fn fog(mut self, known: impl Fn(Pos) -> bool) -> Self {
        for r in 0..self.maze.rows() {
            for c in 0..self.maze.cols() {
                if !known(Pos::new(r, c)) {
                    let _ = writeln!(
                        self.body,
                        r##"<rect x="{}" y="{}" width="{CELL}" height="{CELL}" fill="#9aa0a6" fill-opacity="0.75"/>"##,
                        c as f64 * CELL,
                        r as f64 * CELL
                    );
                }
            }
        }
        self
    }

    /// Writes a number in each open cell that has one.
    pub fn numbers(mut self, numbers: &[Option<u32>]) -> Self {
        for r in 0..self.maze.rows() {
            for c in 0..self.maze.cols() {
                if let Some(n) = numbers[r * self.maze.cols() + c] {
                    let _ = writeln!(
                        self.body,
                        r##"<text x="{}" y="{}" font-size="9" text-anchor="middle" fill="#555" font-family="monospace">{n}</text>"##,
                        (c as f64 + 0.5) * CELL,
                        (r as f64 + 0.62) * CELL
                    );
                }
            }
        }
        self
    }

    /// A route through cell centres.
    pub fn route(mut self, route: &[Pos], color: &str, width: f64) -> Self {
        let pts: Vec<(f64, f64)> = route
            .iter()
            .map(|p| (p.col as f64 + 0.5, p.row as f64 + 0.5))
            .collect();
        self.polyline(&pts, color, width);
        self
    }

    /// A route through cell centres, dashed (a route that may not exist: the optimistic one).
    pub fn dashed(mut self, route: &[Pos], color: &str, width: f64) -> Self {
        if route.len() < 2 {
            return self;
        }
        let mut pts = String::new();
        for p in route {
            let _ = write!(
                pts,
                "{:.1},{:.1} ",
                (p.col as f64 + 0.5) * CELL,
                (p.row as f64 + 0.5) * CELL
            );
        }
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="{width}" stroke-dasharray="{:.1} {:.1}" stroke-linejoin="round" stroke-opacity="0.9"/>"#,
            pts.trim_end(),
            CELL / 4.0,
            CELL / 6.0
        );
        self
    }

    /// Cells outlined in `color`, each with its label (e.g. an unexplored cell and its
    /// optimistic detour).
    pub fn labels(mut self, cells: &[(Pos, String)], color: &str) -> Self {
        for (p, text) in cells {
            let text = text.replace('&', "&amp;").replace('<', "&lt;");
            let _ = writeln!(
                self.body,
                r##"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="{color}" stroke-width="1.5"/><text x="{}" y="{}" font-size="9" text-anchor="middle" fill="{color}" font-family="monospace" font-weight="bold">{text}</text>"##,
                p.col as f64 * CELL + 1.5,
                p.row as f64 * CELL + 1.5,
                CELL - 3.0,
                CELL - 3.0,
                (p.col as f64 + 0.5) * CELL,
                (p.row as f64 + 0.62) * CELL
            );
        }
        self
    }

    /// A path in cell units (x east, y south, cell centres at `n + 0.5`).
    pub fn trail(mut self, points: &[(f64, f64)], color: &str, width: f64) -> Self {
        self.polyline(points, color, width);
        self
    }

    fn polyline(&mut self, points: &[(f64, f64)], color: &str, width: f64) {
        if points.len() < 2 {
            return;
        }
        let mut pts = String::new();
        for (x, y) in points {
            let _ = write!(pts, "{:.1},{:.1} ", x * CELL, y * CELL);
        }
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="{width}" stroke-linejoin="round" stroke-linecap="round" stroke-opacity="0.85"/>"#,
            pts.trim_end()
        );
    }

    /// The finished SVG document, with start and goal drawn on top.
    pub fn finish(self, title: &str) -> String {
        let (w, h) = (
            self.maze.cols() as f64 * CELL,
            self.maze.rows() as f64 * CELL,
        );
        let g = self.maze.goal();
        let s = self.maze.start();
        let (dr, dc) = self.maze.heading().delta();
        let (cx, cy) = ((s.col as f64 + 0.5) * CELL, (s.row as f64 + 0.5) * CELL);
        let (fx, fy) = (dc as f64, dr as f64);
        let tip = (cx + fx * 9.0, cy + fy * 9.0);
        let l = (cx - fx * 6.0 + fy * 7.0, cy - fy * 6.0 - fx * 7.0);
        let r = (cx - fx * 6.0 - fy * 7.0, cy - fy * 6.0 + fx * 7.0);
        let title = title.replace('&', "&amp;").replace('<', "&lt;");
        let mut starts = String::new();
        for st in self.maze.starts().iter().filter(|st| st.pos != s) {
            let _ = writeln!(
                starts,
                r##"<text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle" fill="#0969da" font-family="sans-serif" font-weight="bold">{}</text>"##,
                (st.pos.col as f64 + 0.5) * CELL,
                (st.pos.row as f64 + 0.72) * CELL,
                st.number
            );
        }
        format!(
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">
<title>{title}</title>
{}{starts}<rect x="{}" y="{}" width="{}" height="{}" fill="#111" stroke="#e2b100" stroke-width="2"/>
<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="#1a7f37"/>
</svg>
"##,
            self.body,
            g.col as f64 * CELL + 4.0,
            g.row as f64 * CELL + 4.0,
            CELL - 8.0,
            CELL - 8.0,
            tip.0,
            tip.1,
            l.0,
            l.1,
            r.0,
            r.1
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_shows_route_and_numbers() {
        let m = crate::parse("t", "#####\n#>..#\n##.G#\n#####\n").unwrap();
        let route = m.shortest_route();
        assert_eq!(text(&m, &route, None), "#####\n#>**#\n##.G#\n#####\n");
        let nums = m.distances_from(m.start());
        let t = text(&m, &route, Some(&nums));
        assert!(t.contains("  0>  1*  2*"), "{t}");
        let svg = Svg::new(&m).route(&route, "#d00", 3.0).finish("t");
        assert!(svg.starts_with("<svg") && svg.contains("<polyline"));
    }
}
