//! *Reglering*: the robot's control loop (SPEC 3, 4.1-4.3, 5), one step every `T_s`.
//!
//! A sensor frame comes in ([`sensor`]); the PD law centres the robot in corridors ([`pd`]);
//! the junction detector sees wall edges ([`junction`]); the hierarchical state machine
//! ([`robot`]) drives from cell to cell and turns, asking its [`crate::Mission`] what to do at
//! each cell; [`hal`] is the whole tick on real or simulated hardware. This module uses the
//! mapping half (the mission the robot owns) and never the links: the PC link comes in
//! through [`hal::PcLink`].
//!
//! | module | holds | SPEC |
//! | --- | --- | --- |
//! | [`sensor`] | `SensorFrame`, `Geometry` (the robot's `d`, side offset, encoder scale), `T_S_MS`, the ADC-to-mm tables | 3 |
//! | [`checks`] | `SensorChecks`: IR readings checked for outliers (a change passes once confirmed), dead and stuck side sensors found and replaced, the goal confirmed | 3 |
//! | [`pd`] | `pd(v, side, gains, geometry)`: `e_x`, `e_theta`, `u_max`, `u`; `apply(v, u)` | 4.2 |
//! | [`junction`] | `JunctionDetector`: eqs. 2 and 3 against a threshold | 4.3 |
//! | [`robot`] | `Robot::step(&Inputs) -> Output`: Mode, State, driving, turns, tasks, cell tracking | 4.1 |
//! | [`hal`] | `Hardware`, `PcLink` and `control_step`: one tick | 5 |
//! | [`settings`] | the settings kept over a power cycle: the EEPROM block (magic, version, CRC-16), what a blank or damaged one gives | 5 |

pub mod checks;
pub mod hal;
pub mod junction;
pub mod pd;
pub mod robot;
pub mod sensor;
pub mod settings;
