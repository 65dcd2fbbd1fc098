//! `batwing-bridge`: the rig bridge over Zenoh and the virtual rig that stands in for the
//! wind-tunnel hardware.
//!
//! - [`session`]: Zenoh options (one clap struct), the embedded default configuration,
//!   keys and QoS.
//! - [`safety`]: the rig's safety state machine (pure, no I/O).
//! - [`rig_sim`]: the virtual rig's physics; [`rig`]: its Zenoh loop.
//! - [`client`]: the commanding side's connection to a rig; [`bridge`]: the bridge loop.
//! - [`tail`]: decode and print; [`cli`]: the clap commands the `batwing` CLI mounts.
//! - [`local`]: the iceoryx2 republisher and local command ingress of the bridge
//!   (payload types in `batwing-local`, re-exported as [`local_types`]).
//! - [`log`]: the MCAP logger of the local streams and the tools that read its files.
//!
//! The message types are in `batwing-protocol` (re-exported as [`protocol`]).

pub mod bridge;
pub mod cli;
pub mod client;
pub mod error;
pub mod local;
pub mod log;
pub mod rig;
pub mod rig_sim;
pub mod safety;
pub mod session;
pub mod tail;

pub use batwing_local as local_types;
pub use batwing_protocol as protocol;
pub use error::BridgeError;
