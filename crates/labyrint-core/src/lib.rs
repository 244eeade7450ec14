//! # labyrint-core
//!
//! All the control logic of the Labyrint rescue robot, `#![no_std]` and without a heap, so that
//! the very same code runs in the PC tools and on the ATmega1284P (8-bit AVR, 16 KB SRAM).
//!
//! The crate is grouped by the seed's own title, *Reglering och kartering* (control and
//! mapping), with the two byte links beside them. No arrow goes up: `mapping` uses nothing
//! of the others, `control` owns a [`mapping::mission::Mission`], and `link` speaks for the
//! robot of `control` on the wire.
//!
//! | module | what | SPEC |
//! | --- | --- | --- |
//! | [`control`] | *reglering*: the robot's control loop, one step every `T_s` | 3, 4.1-4.3, 5 |
//! | [`control::sensor`] | the sensor frame, sensor geometry and the ADC linearisation tables | 3 |
//! | [`control::pd`] | the PD centring law: `e_x`, `e_theta`, `u_max`, `u` | 4.2 |
//! | [`control::junction`] | junction detection from the jumps of `dx_v`, `dx_h` | 4.3 |
//! | [`control::robot`] | Mode, State, and the one step function: frame in, duties out | 4.1 |
//! | [`control::hal`] | the `Hardware` trait and `control_step`, one tick on the firmware and the simulator | 5 |
//! | [`mapping`] | *kartering*: the map and the planner, one decision per cell | 1, 2, 4.4, 4.5 |
//! | [`mapping::cell`] | cells of the 32 x 32 torus map, headings, relative turns | 4.4 |
//! | [`mapping::map`] | the seed's byte map: 255 blocked, 254 unexplored, distances | 4.4 |
//! | [`mapping::cellset`] | a 128-byte set of cells (the cells visited) | |
//! | [`mapping::flood`] | breadth-first flood fill in a 511-cell ring | 4.5 |
//! | [`mapping::route`] | routes read back from the flood numbers, ties broken straight | 4.5 |
//! | [`mapping::proof`] | optimistic / pessimistic shortest lengths, the "proven" test | 4.5 |
//! | [`mapping::observe`] | what the robot sees in a cell; the 31 x 31 maze-size rule | 2, 3 |
//! | [`mapping::time`] | the time model of runs, turns, stops and loading | 1 |
//! | [`mapping::known`] | what the robot knows: map, pose, cells visited, goal, the proof | 4.4, 4.5 |
//! | [`mapping::explore`] | exploration strategies and stop rules | 4.5 |
//! | [`mapping::mission`] | the mission: Task (Explore, Return, PickUp, Deliver), one step per cell | 1, 4.1 |
//! | [`link`] | the two byte links | 3, 5 |
//! | [`link::sensor`] | the sensor module's frames: sync, CRC-8, a resynchronising reader | 3 |
//! | [`link::remote`] | the robot's side of the ground-station protocol (`labyrint-proto`) | 5 |
//!
//! All arithmetic is integer; nothing allocates; nothing panics on any input the public API
//! accepts (capacity problems are returned as error values).
//!
//! ## Any start: the map is a torus
//!
//! The robot does not know where in the maze it starts. The map therefore does not have an
//! origin in maze coordinates at all: it is a 32 x 32 *torus*, indexed modulo 32 in both
//! directions, and the robot simply starts at [`Cell::ORIGIN`] facing map north. A maze
//! whose open cells fit in 31 x 31 then always fits, from every start cell and heading:
//! its at most 31 open columns take 31 distinct residues modulo 32, and the one residue left
//! over is shared by the blocked column west of the maze and the blocked column east of it,
//! which agree (both are blocked). The same holds for rows. So every cell the robot can ever
//! observe (an open cell, or a blocked cell next to an open one) has exactly one place in the
//! map, and two open cells are neighbours on the torus exactly when they are neighbours in the
//! maze. No re-centring is ever needed, and no cell is ever out of range.
#![no_std]
// The one exception: the flood fill's inner loop in AVR assembly (`mapping::flood::avr`, chip only).
#![deny(unsafe_code)]
#![cfg_attr(target_arch = "avr", feature(asm_experimental_arch))]
#![deny(missing_docs)]

pub mod control;
pub mod link;
pub mod mapping;

pub use control::robot::{Inputs, Mode, MotorCommand, Output, Params, Robot, State, Telemetry};
pub use control::sensor::SensorFrame;
pub use mapping::cell::{Cell, Heading, Turn};
pub use mapping::cellset::CellSet;
pub use mapping::explore::{BestParams, StopRule, Strategy};
pub use mapping::failure::Failure;
pub use mapping::flood::{Fill, FillMode, Flood, FloodError, Stop, Visit};
pub use mapping::goal::{Bounds, Goal, GOAL_CELLS};
pub use mapping::map::{Knowledge, Map};
pub use mapping::mission::{Mission, Motion, Phase, Task};
pub use mapping::observe::{Observation, FRONT_RANGE_CELLS};
pub use mapping::proof::{Proof, ProofStatus};
pub use mapping::route::{Route, RouteError};
pub use mapping::time::{Tally, TimeModel};
