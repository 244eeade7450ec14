//! Whether a maze follows the course's rules (TSEA56, 2015; `../shared/mazes/README.md`):
//! `labyrint maze check --rules tsea56`.
//!
//! In whole cells the rules read:
//! - **starts**: three numbered start squares (`1`, `2`, `3`), one for each run of the contest;
//! - **size**: the enclosure fits 6 x 6 m, 15 x 15 cells of 40 cm. The enclosure is the
//!   bounding box of the open cells other than the start squares, less any border row or
//!   column that holds nothing but the entrances beside the starts (the gap in the wall a
//!   start square opens onto);
//! - **outside**: every start square lies outside the enclosure, with three walls (the
//!   reader already asks that of a numbered start) and its opening onto an entrance or the
//!   enclosure itself;
//! - **goal**: the goal lies inside the enclosure and is no start square;
//! - **corridors**: corridors are one cell (0.4 m) wide: no 2 x 2 block of open cells.

use crate::maze::{Maze, Pos};
use std::fmt;

/// The rule sets `--rules` knows.
pub const RULE_SETS: [&str; 1] = ["tsea56"];

/// One rule a maze breaks.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Violation {
    /// The rule's name: `starts`, `size`, `outside`, `goal` or `corridors`.
    pub rule: &'static str,
    /// What is wrong.
    pub what: String,
    /// Where, in the maze's cells.
    pub at: Option<Pos>,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "rule {}: {}", self.rule, self.what)
    }
}

/// The enclosure of `m` as (top row, left column, bottom row, right column), inclusive.
pub fn enclosure(m: &Maze) -> Option<(usize, usize, usize, usize)> {
    let is_start = |p: Pos| p == m.start() || m.starts().iter().any(|s| s.pos == p);
    let starts: Vec<Pos> = std::iter::once(m.start())
        .chain(m.starts().iter().map(|s| s.pos))
        .collect();
    let entrance = |p: Pos| {
        starts
            .iter()
            .any(|s| s.row.abs_diff(p.row) + s.col.abs_diff(p.col) == 1)
    };
    let cells: Vec<Pos> = (0..m.rows())
        .flat_map(|r| (0..m.cols()).map(move |c| Pos::new(r, c)))
        .filter(|&p| m.is_open(p) && !is_start(p))
        .collect();
    let (mut top, mut left) = (usize::MAX, usize::MAX);
    let (mut bottom, mut right) = (0, 0);
    for p in &cells {
        top = top.min(p.row);
        left = left.min(p.col);
        bottom = bottom.max(p.row);
        right = right.max(p.col);
    }
    if cells.is_empty() {
        return None;
    }
    // Drop border lines that hold only entrances, until none does.
    loop {
        let line_only_entrances = |f: &dyn Fn(&Pos) -> bool| {
            let on: Vec<&Pos> = cells.iter().filter(|p| f(p)).collect();
            !on.is_empty() && on.iter().all(|p| entrance(**p))
        };
        let inside = |p: &Pos| p.row >= top && p.row <= bottom && p.col >= left && p.col <= right;
        if top < bottom && line_only_entrances(&|p| inside(p) && p.row == top) {
            top += 1;
        } else if top < bottom && line_only_entrances(&|p| inside(p) && p.row == bottom) {
            bottom -= 1;
        } else if left < right && line_only_entrances(&|p| inside(p) && p.col == left) {
            left += 1;
        } else if left < right && line_only_entrances(&|p| inside(p) && p.col == right) {
            right -= 1;
        } else {
            break;
        }
    }
    Some((top, left, bottom, right))
}

/// The rules of `set` that `m` breaks (none: it follows them).
///
/// # Errors
///
/// If `set` is not one of [`RULE_SETS`].
pub fn check(m: &Maze, set: &str) -> Result<Vec<Violation>, String> {
    match set {
        "tsea56" => Ok(tsea56(m)),
        other => Err(format!(
            "unknown rule set {other:?}: the rule sets are {}",
            RULE_SETS.join(", ")
        )),
    }
}

/// The TSEA56 (2015) rules `m` breaks (see the module's docs).
pub fn tsea56(m: &Maze) -> Vec<Violation> {
    let mut out = Vec::new();
    let v = |rule, what: String, at| Violation { rule, what, at };
    let n = m.starts().len();
    if n != 3 {
        out.push(v(
            "starts",
            format!("{n} numbered start squares; the contest has three runs from three starts ('1', '2', '3')"),
            None,
        ));
    }
    let Some((top, left, bottom, right)) = enclosure(m) else {
        out.push(v("size", "no open cell besides the starts".into(), None));
        return out;
    };
    let (h, w) = (bottom - top + 1, right - left + 1);
    if h > 15 || w > 15 {
        out.push(v(
            "size",
            format!("the enclosure is {h} x {w} cells; 6 x 6 m holds at most 15 x 15"),
            Some(Pos::new(top, left)),
        ));
    }
    let inside = |p: Pos| p.row >= top && p.row <= bottom && p.col >= left && p.col <= right;
    for s in m.starts() {
        if inside(s.pos) {
            out.push(v(
                "outside",
                format!(
                    "start {} lies inside the enclosure; a start square is outside it",
                    s.number
                ),
                Some(s.pos),
            ));
        }
    }
    let g = m.goal();
    if !inside(g) {
        out.push(v(
            "goal",
            "the goal lies outside the enclosure".into(),
            Some(g),
        ));
    }
    for r in 0..m.rows().saturating_sub(1) {
        for c in 0..m.cols().saturating_sub(1) {
            let block = [(0, 0), (0, 1), (1, 0), (1, 1)]
                .iter()
                .all(|&(dr, dc)| m.is_open(Pos::new(r + dr, c + dc)));
            if block {
                out.push(v(
                    "corridors",
                    "a 2 x 2 block of open cells: corridors are one cell (0.4 m) wide".into(),
                    Some(Pos::new(r, c)),
                ));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const RULED: &str = "\
#######
###1###
##...##
#.#.#.#
3.....2
#.#.#.#
##.G.##
#######
";

    #[test]
    fn a_maze_that_follows_the_rules_breaks_none() {
        let m = crate::parse("ok", RULED).unwrap();
        assert_eq!(enclosure(&m), Some((2, 1, 6, 5)));
        assert_eq!(tsea56(&m), vec![]);
    }

    #[test]
    fn each_rule_is_named_where_it_is_broken() {
        let rules = |text: &str| -> Vec<&'static str> {
            tsea56(&crate::parse("t", text).unwrap())
                .iter()
                .map(|v| v.rule)
                .collect()
        };
        // Two starts only.
        assert_eq!(rules(&RULED.replace('3', "#")), vec!["starts"]);
        // A room: corridors wider than a cell.
        let room = rules(&RULED.replace("#.#.#.#\n3", "#...#.#\n3"));
        assert!(
            room.iter().all(|&r| r == "corridors") && !room.is_empty(),
            "{room:?}"
        );
        // The goal in the gap a start opens onto: outside the enclosure.
        let goal_out = rules(
            &RULED
                .replace("##...##\n#.#", "###G###\n#.#")
                .replace("##.G.##", "##...##"),
        );
        assert!(goal_out.contains(&"goal"), "{goal_out:?}");
        // Too big.
        let wide = format!(
            "###1{}\n#..{}\n#.G{}\n{}\n",
            "#".repeat(14),
            ".".repeat(15),
            "#".repeat(15),
            "#".repeat(18)
        );
        assert!(rules(&wide).contains(&"size"), "{:?}", rules(&wide));
        assert_eq!(
            check(&crate::parse("ok", RULED).unwrap(), "x").unwrap_err(),
            "unknown rule set \"x\": the rule sets are tsea56"
        );
    }
}
