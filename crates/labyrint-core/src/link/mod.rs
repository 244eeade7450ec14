//! The two byte links (SPEC 3, 5): the sensor module's frames coming in on one serial line,
//! and the PC link (the ground station) on the other.
//!
//! Both sit above [`crate::control`]: they turn bytes into what the control module takes (a
//! [`crate::SensorFrame`], commands for the [`crate::Robot`]) and the robot's state into
//! bytes. The control module itself never names a link; [`crate::control::hal::control_step`]
//! takes the PC link as a [`crate::control::hal::PcLink`].
//!
//! | module | holds | SPEC |
//! | --- | --- | --- |
//! | [`sensor`] | the sensor module's frames (sync, payload, CRC-8) and a resynchronising reader | 3 |
//! | [`remote`] | `RemoteLink`: the robot's side of the ground-station protocol | 5 |

pub mod remote;
pub mod sensor;
