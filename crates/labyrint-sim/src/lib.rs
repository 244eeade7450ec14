//! # labyrint-sim
//!
//! Simulators that drive the core's [`labyrint_core::Mission`] through a maze file:
//!
//! - [`cell`]: a point robot moving cell by cell, seeing exactly what the observation model
//!   of [`labyrint_core::mapping::observe`] says, timed by [`labyrint_core::TimeModel`]. Fast enough to
//!   compare exploration strategies over the whole corpus in seconds.
//! - [`physics`]: the robot as a body in the maze: motors, IR sensors by ray casting, gyro,
//!   encoders, floor sensor, collisions, driven by the core's control module
//!   ([`labyrint_core::Robot`]) every `T_s`, with ground truth for scoring.
//! - [`goal`]: what the robot is told before it starts (`--goal known`, `--rules
//!   micromouse`), in maze terms, and its route judged against it.
//! - [`frame`]: the robot's map frame (torus cells, its start heading as map north) against
//!   the maze's frame (rows and columns of the file).
#![deny(missing_docs)]

pub mod cell;
pub mod frame;
pub mod goal;
pub mod physics;
pub mod proof;
