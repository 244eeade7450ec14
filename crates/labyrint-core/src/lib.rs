//! # labyrint-core
//!
//! All the control logic of the Labyrint rescue robot, `#![no_std]` and without a heap, so that
//! the very same code runs in the PC tools and on the ATmega1284P (8-bit AVR, 16 KB SRAM).
//!
//! The names follow `SPEC.md` and the 2015 pre-study it restates:
//!
//! | module | what | SPEC |
//! | --- | --- | --- |
//! | [`cell`] | cells of the 32 x 32 torus map, headings, relative turns | 4.4 |
//! | [`map`] | the seed's byte map: 255 blocked, 254 unexplored, distances | 4.4 |
//! | [`flood`] | breadth-first flood fill with a proven fixed-size queue | 4.5 |
//! | [`route`] | routes read back from the flood numbers, ties broken straight | 4.5 |
//! | [`proof`] | optimistic / pessimistic shortest lengths, the "proven" test | 4.5 |
//! | [`cellset`] | a 128-byte set of cells (the cells visited) | |
//! | [`observe`] | what the robot sees in a cell; the 31 x 31 maze-size rule | 3 |
//! | [`time`] | the time model of runs, turns, stops and loading | 1 |
//! | [`explore`] | exploration strategies and stop rules | 4.5 |
//! | [`mission`] | the mission: Task (Explore, Return, PickUp, Deliver), one step per cell | 1, 4.1 |
//! | [`sensor`] | the sensor frame, sensor geometry and the ADC linearisation tables | 3 |
//! | [`pd`] | the PD centring law: `e_x`, `e_theta`, `u_max`, `u` | 4.2 |
//! | [`junction`] | junction detection from the jumps of `dx_v`, `dx_h` | 4.3 |
//! | [`hal`] | the `Hardware` trait (frame, buttons, motors, status) and `control_step`, implemented by the firmware and the simulator | 5 |
//! | [`link`] | the sensor and status links byte for byte: frames, CRC-8, a resynchronising reader | 3 |
//! | [`robot`] | Mode, State, and the one step function: frame in, duties out | 4.1 |
//!
//! All arithmetic is integer; nothing allocates; nothing panics on any input the public API
//! accepts (capacity problems are returned as error values).
//!
//! ## Any start: the map is a torus
//!
//! The robot does not know where in the maze it starts. The map therefore does not have an
//! origin in maze coordinates at all: it is a 32 x 32 *torus*, indexed modulo 32 in both
//! directions, and the robot simply starts at [`cell::Cell::ORIGIN`] facing map north. A maze
//! whose open cells fit in 31 x 31 then always fits, from every start cell and heading:
//! its at most 31 open columns take 31 distinct residues modulo 32, and the one residue left
//! over is shared by the blocked column west of the maze and the blocked column east of it,
//! which agree (both are blocked). The same holds for rows. So every cell the robot can ever
//! observe (an open cell, or a blocked cell next to an open one) has exactly one place in the
//! map, and two open cells are neighbours on the torus exactly when they are neighbours in the
//! maze. No re-centring is ever needed, and no cell is ever out of range.
#![no_std]
// The one exception: the flood fill's inner loop in AVR assembly (`flood::avr`, chip only).
#![deny(unsafe_code)]
#![cfg_attr(target_arch = "avr", feature(asm_experimental_arch))]
#![deny(missing_docs)]

pub mod cell;
pub mod cellset;
pub mod explore;
pub mod flood;
pub mod hal;
pub mod junction;
pub mod link;
pub mod map;
pub mod mission;
pub mod observe;
pub mod pd;
pub mod proof;
pub mod remote;
pub mod robot;
pub mod route;
pub mod sensor;
pub mod time;

pub use cell::{Cell, Heading, Turn};
pub use cellset::CellSet;
pub use explore::{StopRule, Strategy};
pub use flood::{Fill, FillMode, Flood, FloodError, Stop, Visit};
pub use map::{Knowledge, Map};
pub use mission::{Failure, Mission, Motion, Phase, Task};
pub use observe::{Observation, FRONT_RANGE_CELLS};
pub use proof::{Proof, ProofStatus};
pub use robot::{Inputs, Mode, MotorCommand, Output, Params, Robot, State, Telemetry};
pub use route::{Route, RouteError};
pub use sensor::SensorFrame;
pub use time::{Tally, TimeModel};
