//! *Kartering*: the map and the planner (SPEC 1, 2, 4.4, 4.5), one decision per cell.
//!
//! What the robot saw in a cell ([`observe`]) goes into the seed's byte map ([`map`], over
//! the cells of a torus, [`cell`]); flood fills number it ([`flood`]), routes are read back
//! from the numbers ([`route`]), and the proof says when the known path is certainly the
//! shortest ([`proof`]). [`known`] is what the robot knows at a moment (map, pose, visited
//! cells, goal, the proof); the strategies ([`explore`]) read it and choose where to go;
//! the [`mission`] owns both and runs the tasks. Nothing here knows sensors, motors or time
//! steps: the same code runs at cell level in microseconds, under the control loop in the
//! physics simulator, and on the chip.
//!
//! | module | holds | SPEC |
//! | --- | --- | --- |
//! | [`cell`] | `Cell` (index into the 32 x 32 torus), `Heading`, `Turn` | 4.4 |
//! | [`map`] | `Map`: 255 blocked, 254 unexplored, distances modulo 126 | 4.4 |
//! | [`cellset`] | `CellSet`: 1024 bits | |
//! | [`flood`] | `Flood`: breadth-first fills, a 511-cell ring, the AVR inner loop | 4.5 |
//! | [`route`] | `Route<N>` and `walk`: steps down the flood numbers | 4.5 |
//! | [`goal`] | `Goal`: the goal cell seen, or a told set of cells; micromouse `Bounds` | 4.5 |
//! | [`proof`] | `Proof`: optimistic and pessimistic start-goal lengths | 4.5 |
//! | [`observe`] | `Observation` written into the map; the 31 x 31 maze-size rule | 2, 3 |
//! | [`time`] | `TimeModel` (runs, turns, stops, loading) and `Tally` | 1 |
//! | [`failure`] | `Failure`: why a mission ended without delivering | 1 |
//! | [`known`] | `Known`: map, flood engine, pose, visited, goal, the cached proof | 4.4, 4.5 |
//! | [`explore`] | `Strategy`, `StopRule`, `Explorer`: the strategies' decisions | 4.5 |
//! | [`mission`] | `Mission::step(&Observation) -> Motion`: Task, Phase, Motion | 1, 4.1 |

pub mod cell;
pub mod cellset;
pub mod explore;
pub mod failure;
pub mod flood;
pub mod goal;
pub mod known;
pub mod map;
pub mod mission;
pub mod observe;
pub mod proof;
pub mod route;
pub mod time;
