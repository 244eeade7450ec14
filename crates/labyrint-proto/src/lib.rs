//! The link between the robot and the PC (the ground station), over a wireless serial line.
//!
//! `no_std`, no heap: the same code runs on the ATmega1284P, in the simulator and in the
//! station. Two message sets, [`ToPc`] (telemetry) and [`ToRobot`] (commands), travel in
//! frames:
//!
//! ```text
//! COBS( version | seq | kind | body ... | crc16_hi | crc16_lo ) 0x00
//! ```
//!
//! - **COBS** ([`cobs`]) removes every zero byte from the frame, so `0x00` only ever ends one:
//!   a receiver that lost bytes or joined mid-stream resynchronises at the next zero.
//! - **version** is [`VERSION`]; a frame of another version is dropped, not misread.
//! - **seq** counts frames per direction (wrapping); the [`Decoder`] counts the gaps.
//! - **kind** says which message; **body** is its fields, little-endian, fixed length per kind.
//! - **CRC-16/CCITT-FALSE** ([`crc16`]) over everything before it.
//!
//! The [`Decoder`] takes bytes one at a time, never panics on any input, and counts every
//! malformed frame it drops, by reason ([`Stats`]); nothing in a dropped frame is acted on.

#![no_std]
#![forbid(unsafe_code)]

pub mod cobs;
pub mod crc;
pub mod msg;
pub mod wire;

pub use crc::crc16;
pub use msg::{Drive, ToPc, ToRobot, NO_CELL};
pub use wire::{encode, Decoder, FrameError, Packet, Stats, Wire, MAX_FRAME, MAX_PAYLOAD, VERSION};
