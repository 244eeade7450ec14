//! # labyrint-maze
//!
//! Maze files on the PC side (std) of Labyrint:
//!
//! - [`Maze`]: a maze of whole cells (SPEC 2), with its start, initial heading and goal;
//! - [`mod@parse`]: the maze text format of SPEC 6 and the micromouse classic text format, told
//!   apart by content, with errors that name file, line and column ([`ParseError`]);
//! - [`micromouse`]: the micromouse wall format converted to whole cells;
//! - [`generate`]: a seeded generator of course-like mazes (the 2015 TSEA56 rules);
//! - [`render`]: the maze in the terminal and as SVG, with routes and flood numbers;
//! - [`Rng`]: the small deterministic random generator everything seeded here uses.
//!
//! The reference breadth-first search here ([`Maze::distances_from`]) is deliberately plain
//! and independent of the core's flood fill, so each can check the other.
#![deny(missing_docs)]

pub mod generate;
pub mod maze;
pub mod micromouse;
pub mod parse;
pub mod render;
pub mod rng;
pub mod rules;

pub use maze::{Maze, Places, Pos, Start, MAX_EXTENT};
pub use parse::{parse, parse_bytes, parse_bytes_unrouted, parse_file, ErrorKind, ParseError};
pub use rng::Rng;
