#![doc = include_str!("../README.md")]
//! `batwing-rig-sim`: the virtual wind-tunnel rig that stands in for the real one behind the
//! rig protocol.
//!
//! - [`physics`]: the drive, the four-bar linkage, the servo, the passive fold and the
//!   balance, whose loads come from the model's clamped-body mode ([`VirtualRig`]).
//! - [`node`]: the rig as a Zenoh node ([`RigNode`]): commands in, the safety contract of
//!   `batwing_protocol::safety`, physics on the rig's clock, telemetry and status out.
//! - [`events`]: the rig's events as logging lines, rate-limited and off the control loop ([`events::RigEvents`]).
//! - [`replay`]: the last signature stamp per sender on disk, so that a restarted rig
//!   refuses frames from before its restart.
//! - [`cli`]: `batwing rig sim`.

pub mod cli;
pub mod error;
pub mod events;
pub mod node;
pub mod physics;
pub mod replay;

pub use error::RigError;
pub use node::{RigConfig, RigNode, RigSummary};
pub use physics::{RigParams, VirtualRig};
