//! Reading maze files: the text format of SPEC 6, or the micromouse classic format, told
//! apart by content (a micromouse file's first non-comment line starts with a post `o`).
//!
//! Every problem is an [`ParseError`] naming the file, the line and the column (both from 1)
//! and what is wrong; nothing here panics on any input.
//!
//! What editors commonly write is read as meant: a UTF-8 byte order mark, Windows line ends,
//! trailing spaces and tabs, blank lines before the maze (and after it), comment lines
//! (`;` first) and comments after a row (`#>..G#  ; the goal`). A tab inside a row is an
//! error with a hint (a tab is no cell: its width depends on the editor), a blank line inside
//! the maze an error too, and a file with NUL bytes or bytes that are not UTF-8 is "not a
//! text file".

use crate::maze::{Maze, Pos, MAX_EXTENT};
use labyrint_core::Heading;
use std::fmt;
use std::path::Path;

/// What is wrong with a maze file.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A character that means nothing in the format.
    UnknownChar(char),
    /// No start cell.
    NoStart,
    /// A second start cell; the first was at this line and column.
    TwoStarts(usize, usize),
    /// No goal cell.
    NoGoal,
    /// A second goal cell; the first was at this line and column.
    TwoGoals(usize, usize),
    /// A line of another length than the first maze line.
    Ragged {
        /// Length of the first maze line.
        expected: usize,
        /// Length of this line.
        found: usize,
    },
    /// No maze lines at all.
    Empty,
    /// The open cells span more than 31 rows or columns.
    TooLarge {
        /// Rows spanned by open cells.
        rows: usize,
        /// Columns spanned by open cells.
        cols: usize,
    },
    /// The goal cannot be reached from the start.
    GoalUnreachable,
    /// A micromouse file whose posts and walls are not where the format puts them.
    Micromouse(String),
    /// The file could not be read.
    Io(String),
    /// A NUL byte or bytes that are not UTF-8: not a text file at all.
    NotText,
    /// A tab inside a maze row.
    Tab,
    /// A blank line between maze rows.
    BlankLine,
    /// A start number other than 1, 2 and 3.
    StartNumber(char),
    /// A second numbered start of this number; the first was at this line and column.
    TwoNumbered(u8, usize, usize),
    /// A numbered start with this many open neighbours (a start square has one: three walls).
    StartOpenings(u8, usize),
    /// The goal cannot be reached from this numbered start.
    StartUnreachable(u8),
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ErrorKind::UnknownChar(c) => write!(
                f,
                "unknown character {c:?}: use '#' blocked, '.' open, 'G' goal, a start '^' '>' 'v' '<' 'S', or a numbered start '1' '2' '3'"
            ),
            ErrorKind::NoStart => write!(f, "no start cell: mark one with '^', '>', 'v', '<' or 'S'"),
            ErrorKind::TwoStarts(l, c) => {
                write!(f, "a second start cell (the first is at {l}:{c}); keep exactly one")
            }
            ErrorKind::NoGoal => write!(f, "no goal cell: mark one with 'G'"),
            ErrorKind::TwoGoals(l, c) => {
                write!(f, "a second goal cell (the first is at {l}:{c}); keep exactly one")
            }
            ErrorKind::Ragged { expected, found } => write!(
                f,
                "ragged line: {found} characters where the first maze line has {expected}; pad with '#'"
            ),
            ErrorKind::Empty => write!(f, "empty maze: no maze lines (only comments or nothing)"),
            ErrorKind::TooLarge { rows, cols } => write!(
                f,
                "open cells span {rows} x {cols} cells; at most {MAX_EXTENT} x {MAX_EXTENT} fit the robot's map"
            ),
            ErrorKind::GoalUnreachable => write!(f, "the goal cannot be reached from the start"),
            ErrorKind::Micromouse(m) => write!(f, "micromouse format: {m}"),
            ErrorKind::Io(m) => write!(f, "cannot read: {m}"),
            ErrorKind::NotText => write!(
                f,
                "not a text file (a NUL byte or bytes that are not UTF-8): a maze file is text"
            ),
            ErrorKind::Tab => write!(
                f,
                "a tab inside a maze row: write one character per cell ('#' blocked, '.' open); \
                 tabs are not expanded, their width depends on the editor"
            ),
            ErrorKind::StartNumber(c) => write!(
                f,
                "start number {c:?}: the numbered starts are '1', '2' and '3'"
            ),
            ErrorKind::TwoNumbered(n, l, c) => write!(
                f,
                "a second start {n} (the first is at {l}:{c}); number each start once"
            ),
            ErrorKind::StartOpenings(n, k) => write!(
                f,
                "start {n} has {k} open neighbours: a start square has three walls and one \
                 opening, which gives its heading"
            ),
            ErrorKind::StartUnreachable(n) => {
                write!(f, "the goal cannot be reached from start {n}")
            }
            ErrorKind::BlankLine => write!(
                f,
                "a blank line inside the maze: the rows of a maze follow each other"
            ),
        }
    }
}

/// A maze file error at a place in the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// The file (as given).
    pub file: String,
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1.
    pub col: usize,
    /// What is wrong.
    pub kind: ErrorKind,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: {}", self.file, self.line, self.col, self.kind)
    }
}

impl std::error::Error for ParseError {}

/// Reads and parses the maze file at `path`.
///
/// # Errors
///
/// [`ErrorKind::Io`] if it cannot be read (at 1:1), else as [`parse`].
pub fn parse_file(path: &Path) -> Result<Maze, ParseError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| ParseError {
        file: name.clone(),
        line: 1,
        col: 1,
        kind: ErrorKind::Io(e.to_string()),
    })?;
    parse_bytes(&name, &bytes)
}

/// Parses a maze from the bytes of a file (or of standard input); `file` names it in errors.
///
/// # Errors
///
/// [`ErrorKind::NotText`] at the first byte that is not UTF-8, else as [`parse`].
pub fn parse_bytes(file: &str, bytes: &[u8]) -> Result<Maze, ParseError> {
    parse_bytes_with(file, bytes, true)
}

/// As [`parse_bytes`], but a maze whose goal cannot be reached from its start is a maze
/// too (for drawing it: a picture helps most where there is no route).
///
/// # Errors
///
/// As [`parse_bytes`], except [`ErrorKind::GoalUnreachable`].
pub fn parse_bytes_unrouted(file: &str, bytes: &[u8]) -> Result<Maze, ParseError> {
    parse_bytes_with(file, bytes, false)
}

fn parse_bytes_with(file: &str, bytes: &[u8], routed: bool) -> Result<Maze, ParseError> {
    match std::str::from_utf8(bytes) {
        Ok(text) => parse_with(file, text, routed),
        Err(e) => {
            let (line, col) = place(&bytes[..e.valid_up_to()]);
            Err(ParseError {
                file: file.to_string(),
                line,
                col,
                kind: ErrorKind::NotText,
            })
        }
    }
}

/// The line and column (from 1) just after `before`.
fn place(before: &[u8]) -> (usize, usize) {
    let text = String::from_utf8_lossy(before);
    let line = text.matches('\n').count() + 1;
    let col = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Parses a maze from `text`; `file` names it in errors.
///
/// # Errors
///
/// A [`ParseError`] for the first problem found.
pub fn parse(file: &str, text: &str) -> Result<Maze, ParseError> {
    parse_with(file, text, true)
}

fn parse_with(file: &str, text: &str, routed: bool) -> Result<Maze, ParseError> {
    let err = |line: usize, col: usize, kind: ErrorKind| ParseError {
        file: file.to_string(),
        line,
        col,
        kind,
    };
    if let Some(at) = text.find('\0') {
        let (line, col) = place(&text.as_bytes()[..at]);
        return Err(err(line, col, ErrorKind::NotText));
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| !l.starts_with(';'))
        // A comment after a row, and trailing spaces and tabs, are no part of it.
        .map(|(i, l)| (i, l.split(';').next().unwrap_or(l).trim_end()))
        .collect();
    // Blank lines before and after the maze are not maze lines.
    let begin = lines.iter().position(|(_, l)| !l.is_empty());
    let end = lines
        .iter()
        .rposition(|(_, l)| !l.is_empty())
        .map_or(0, |i| i + 1);
    let lines = &lines[begin.unwrap_or(end)..end];
    if let Some(&(line, _)) = lines.iter().find(|(_, l)| l.is_empty()) {
        return Err(err(line, 1, ErrorKind::BlankLine));
    }
    if let Some(&(line, l)) = lines.iter().find(|(_, l)| l.contains('\t')) {
        let col = l.chars().position(|c| c == '\t').unwrap_or(0) + 1;
        return Err(err(line, col, ErrorKind::Tab));
    }
    let Some(&(first_line, first)) = lines.first() else {
        return Err(err(text.lines().count().max(1), 1, ErrorKind::Empty));
    };
    let (maze, goal_at, start_places) = if first.starts_with('o') {
        let (m, g) = crate::micromouse::parse_lines(lines)
            .map_err(|(l, c, m)| err(l, c, ErrorKind::Micromouse(m)))?;
        (m, g, Vec::new())
    } else {
        parse_cells(lines).map_err(|(l, c, k)| err(l, c, k))?
    };
    let (rows, cols) = maze.extent();
    if rows > MAX_EXTENT || cols > MAX_EXTENT {
        return Err(err(first_line, 1, ErrorKind::TooLarge { rows, cols }));
    }
    if routed && maze.shortest_path().is_none() {
        return Err(err(goal_at.0, goal_at.1, ErrorKind::GoalUnreachable));
    }
    if routed {
        for (n, l, c) in start_places {
            if maze.from_start(n).and_then(|m| m.shortest_path()).is_none() {
                return Err(err(l, c, ErrorKind::StartUnreachable(n)));
            }
        }
    }
    Ok(maze)
}

type LineError = (usize, usize, ErrorKind);

/// The text format of SPEC 6. Returns the maze and the line and column of its goal.
/// The places (number, line, column) of a maze's numbered starts.
type StartPlaces = Vec<(u8, usize, usize)>;

fn parse_cells(lines: &[(usize, &str)]) -> Result<(Maze, (usize, usize), StartPlaces), LineError> {
    let width = lines[0].1.chars().count();
    let mut open = Vec::with_capacity(width * lines.len());
    let mut start: Option<(Pos, Heading, usize, usize)> = None;
    let mut goal: Option<(Pos, usize, usize)> = None;
    let mut numbered: Vec<(u8, Pos, usize, usize)> = Vec::new();
    for (row, &(line, text)) in lines.iter().enumerate() {
        let found = text.chars().count();
        if found != width {
            return Err((
                line,
                found.min(width) + 1,
                ErrorKind::Ragged {
                    expected: width,
                    found,
                },
            ));
        }
        for (col, ch) in text.chars().enumerate() {
            let at = (line, col + 1);
            let pos = Pos::new(row, col);
            let heading = match ch {
                '#' => {
                    open.push(false);
                    continue;
                }
                '.' => {
                    open.push(true);
                    continue;
                }
                'G' => {
                    if let Some((_, l, c)) = goal {
                        return Err((at.0, at.1, ErrorKind::TwoGoals(l, c)));
                    }
                    goal = Some((pos, at.0, at.1));
                    open.push(true);
                    continue;
                }
                '1'..='3' => {
                    let n = ch as u8 - b'0';
                    if let Some(&(_, _, l, c)) = numbered.iter().find(|s| s.0 == n) {
                        return Err((at.0, at.1, ErrorKind::TwoNumbered(n, l, c)));
                    }
                    numbered.push((n, pos, at.0, at.1));
                    open.push(true);
                    continue;
                }
                '0' | '4'..='9' => return Err((at.0, at.1, ErrorKind::StartNumber(ch))),
                '^' | 'S' => Heading::North,
                '>' => Heading::East,
                'v' => Heading::South,
                '<' => Heading::West,
                other => return Err((at.0, at.1, ErrorKind::UnknownChar(other))),
            };
            if let Some((_, _, l, c)) = start {
                return Err((at.0, at.1, ErrorKind::TwoStarts(l, c)));
            }
            start = Some((pos, heading, at.0, at.1));
            open.push(true);
        }
    }
    // A numbered start's heading: out of its one opening.
    numbered.sort_by_key(|s| s.0);
    let rows = lines.len();
    let is_open = |p: Pos| open[p.row * width + p.col];
    let mut starts = Vec::with_capacity(numbered.len());
    for &(n, pos, l, c) in &numbered {
        let ways: Vec<Heading> = Heading::ALL
            .into_iter()
            .filter(|&h| {
                pos.step(h)
                    .is_some_and(|q| q.row < rows && q.col < width && is_open(q))
            })
            .collect();
        if ways.len() != 1 {
            return Err((l, c, ErrorKind::StartOpenings(n, ways.len())));
        }
        starts.push(crate::maze::Start {
            number: n,
            pos,
            heading: ways[0],
        });
    }
    let last = lines[lines.len() - 1].0;
    // Without a start of its own the maze starts on its first numbered start.
    let (start, heading) = match (start, starts.first()) {
        (Some((p, h, _, _)), _) => (p, h),
        (None, Some(s)) => (s.pos, s.heading),
        (None, None) => return Err((last, 1, ErrorKind::NoStart)),
    };
    let (goal, gl, gc) = goal.ok_or((last, 1, ErrorKind::NoGoal))?;
    let maze = Maze::from_cells(rows, width, open, start, heading, goal)
        .with_starts(starts)
        .with_places(crate::maze::Places {
            row_lines: lines.iter().map(|&(l, _)| l).collect(),
            col_scale: 1,
            col_offset: 1,
        });
    let places = numbered.iter().map(|&(n, _, l, c)| (n, l, c)).collect();
    Ok((maze, (gl, gc), places))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kind(text: &str) -> (usize, usize, ErrorKind) {
        let e = parse("bad.maze", text).unwrap_err();
        assert!(e
            .to_string()
            .starts_with(&format!("bad.maze:{}:{}: ", e.line, e.col)));
        (e.line, e.col, e.kind)
    }

    #[test]
    fn good_file_parses() {
        let m = parse("ok", "; a comment\n#####\n#>.G#\n#####\n\n").unwrap();
        assert_eq!((m.rows(), m.cols(), m.open_cells()), (3, 5, 3));
        assert_eq!(m.shortest_path(), Some(2));
        assert_eq!(m.heading(), Heading::East);
    }

    #[test]
    fn each_problem_names_its_place() {
        assert_eq!(kind("#####\n#>xG#\n"), (2, 3, ErrorKind::UnknownChar('x')));
        assert_eq!(kind("; c\n#####\n#..G#\n"), (3, 1, ErrorKind::NoStart));
        assert_eq!(kind("#>.<G\n"), (1, 4, ErrorKind::TwoStarts(1, 2)));
        assert_eq!(kind("#>..#\n"), (1, 1, ErrorKind::NoGoal));
        assert_eq!(kind("#>GG#\n"), (1, 4, ErrorKind::TwoGoals(1, 3)));
        assert_eq!(
            kind("#####\n#>G#\n"),
            (
                2,
                5,
                ErrorKind::Ragged {
                    expected: 5,
                    found: 4
                }
            )
        );
        assert_eq!(kind(""), (1, 1, ErrorKind::Empty));
        assert_eq!(kind("; only\n; comments\n"), (2, 1, ErrorKind::Empty));
        assert_eq!(kind("#>#G#\n"), (1, 4, ErrorKind::GoalUnreachable));
        let wide = format!(">{}G\n", ".".repeat(30));
        assert_eq!(
            kind(&wide),
            (1, 1, ErrorKind::TooLarge { rows: 1, cols: 32 })
        );
        let fits = format!(">{}G\n", ".".repeat(29));
        assert!(parse("fits", &fits).is_ok());
    }

    #[test]
    fn what_editors_write_is_read_as_meant() {
        let plain = parse("ok", "#####\n#>.G#\n#####\n").unwrap();
        for text in [
            "\u{feff}#####\n#>.G#\n#####\n",     // a byte order mark
            "#####  \n#>.G#\t\n#####\n",         // trailing spaces and a tab
            "\n  \n#####\n#>.G#\n#####\n",       // blank lines before the maze
            "#####\n#>.G# ; the goal\n#####;\n", // comments after rows
            "#####\r\n#>.G#\r\n#####\r\n\r\n",   // Windows line ends
        ] {
            assert_eq!(parse("ok", text).as_ref(), Ok(&plain), "{text:?}");
        }
        // Columns count from what the editor shows: the mark is invisible.
        assert_eq!(
            kind("\u{feff}#>x.G#\n"),
            (1, 3, ErrorKind::UnknownChar('x'))
        );
        // Places stay those of the file, blank and comment lines counted.
        assert_eq!(
            kind("\n; c\n#####\n#>x.G\n"),
            (4, 3, ErrorKind::UnknownChar('x'))
        );
    }

    #[test]
    fn numbered_starts_take_their_heading_from_their_opening() {
        let text = "##1##\n#...#\n3.G.#\n#...#\n###2#\n";
        let m = parse("t", text).unwrap();
        let got: Vec<(u8, Pos, Heading)> = m
            .starts()
            .iter()
            .map(|s| (s.number, s.pos, s.heading))
            .collect();
        assert_eq!(
            got,
            vec![
                (1, Pos::new(0, 2), Heading::South),
                (2, Pos::new(4, 3), Heading::North),
                (3, Pos::new(2, 0), Heading::East),
            ]
        );
        // No start of its own: it starts on start 1; each start is a maze of its own.
        assert_eq!((m.start(), m.heading()), (Pos::new(0, 2), Heading::South));
        let two = m.from_start(2).unwrap();
        assert_eq!(
            (two.start(), two.heading()),
            (Pos::new(4, 3), Heading::North)
        );
        assert_eq!(two.shortest_path(), Some(3));
        assert!(m.from_start(4).is_none());
        // Written back as read.
        assert_eq!(m.to_text(), text);
        assert_eq!(parse("again", &m.to_text()).unwrap(), m);
        // Only a 2: the maze starts on it, and is written back so (found by fuzzing).
        let m = parse("t", "2G\n").unwrap();
        assert_eq!(parse("again", &m.to_text()).unwrap(), m);
        // A main start beside numbered ones stays the main start.
        let m = parse("t", "##1##\n#>..#\n#.G.#\n#####\n").unwrap();
        assert_eq!((m.start(), m.heading()), (Pos::new(1, 1), Heading::East));
        assert_eq!(m.starts().len(), 1);
    }

    #[test]
    fn numbered_start_errors_name_their_place() {
        assert_eq!(
            kind("##2##\n#...#\n#.G.#\n##2##\n"),
            (4, 3, ErrorKind::TwoNumbered(2, 1, 3))
        );
        assert_eq!(
            kind("#12##\n#...#\n#.G.#\n"),
            (1, 2, ErrorKind::StartOpenings(1, 2))
        );
        assert_eq!(
            kind("##4##\n#...#\n#.G.#\n"),
            (1, 3, ErrorKind::StartNumber('4'))
        );
        assert_eq!(
            kind("##0##\n#...#\n#.G.#\n"),
            (1, 3, ErrorKind::StartNumber('0'))
        );
        assert_eq!(
            kind("#1###\n#####\n#.G.#\n"),
            (1, 2, ErrorKind::StartOpenings(1, 0))
        );
        assert_eq!(
            kind("#1#3#\n#.#.#\n#G###\n"),
            (1, 4, ErrorKind::StartUnreachable(3))
        );
    }

    #[test]
    fn a_micromouse_start_and_goal_in_one_cell_is_an_error() {
        // Found by fuzzing: the maze had its start on its goal and wrote no `G` back.
        let (line, col, k) = kind("o   o\n SG\no   o\n");
        assert_eq!((line, col), (2, 3));
        assert!(matches!(k, ErrorKind::Micromouse(m) if m.contains("the start's cell")));
    }

    #[test]
    fn cells_know_their_place_in_the_file() {
        let m = parse("t", "; c\n\n#####\n#>.G#  ; goal\n#####\n").unwrap();
        assert_eq!(m.place(m.start()), Some((4, 2)));
        assert_eq!(m.place(m.goal()), Some((4, 4)));
        assert_eq!(m.place(Pos::new(3, 0)), None);
        let mm = "o---o---o\n| G     |\no   o---o\n| S     |\no---o---o\n";
        let m = parse("mm", &format!("; a micromouse maze\n{mm}")).unwrap();
        // S in the middle of micromouse cell (1, 0): line 5, column 3; G at 3:3.
        assert_eq!(m.place(m.start()), Some((5, 3)));
        assert_eq!(m.place(m.goal()), Some((3, 3)));
        // Between the two cells of the lower row: the wall's place, column 5.
        assert_eq!(m.place(Pos::new(2, 1)), Some((5, 5)));
    }

    #[test]
    fn tabs_blank_rows_and_binary_are_named() {
        assert_eq!(kind("#####\n#>\t.G\n"), (2, 3, ErrorKind::Tab));
        assert_eq!(kind("#####\n\n#>.G#\n"), (2, 1, ErrorKind::BlankLine));
        assert_eq!(kind("#####\n#>\0G#\n"), (2, 3, ErrorKind::NotText));
        let dir = std::env::temp_dir().join(format!("labyrint-parse-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bin = dir.join("garbage.maze");
        std::fs::write(&bin, b"#####\n#>\xff\xfe.G\n").unwrap();
        let e = parse_file(&bin).unwrap_err();
        assert_eq!((e.line, e.col, e.kind), (2, 3, ErrorKind::NotText));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn io_error_names_the_file() {
        let e = parse_file(Path::new("/nonexistent/x.maze")).unwrap_err();
        assert_eq!((e.line, e.col), (1, 1));
        assert!(matches!(e.kind, ErrorKind::Io(_)));
    }
}
