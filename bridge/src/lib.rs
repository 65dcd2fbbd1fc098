#![doc = include_str!("../README.md")]
//! `batwing-bridge`: the commanding side of a rig over Zenoh.
//!
//! - [`client`]: the connection to one rig: a publisher per command key, the telemetry and
//!   status subscriptions with drop and gap counters, the rig's liveliness.
//! - [`plan`]: the kinematics to fly, trimmed by the model; [`wingbeat`]: telemetry averaged
//!   per crank revolution against the model's clamped-body prediction.
//! - [`flight`]: the flight loop ([`flight::run_bridge`], [`flight::Flight`]).
//! - [`local_link`]: the bridge's iceoryx2 side (republisher and local command ingress,
//!   payloads from `batwing-local`).
//! - [`stamps`]: the controller's own signature stamps on disk, so that a restart signs
//!   above every earlier stamp whatever the wall clock did.
//! - [`watch`]: what the rig does that the bridge did not command, and a lost rig.
//! - [`tail`]: decode and print everything under a rig's keys.
//! - [`cli`]: `batwing bridge run|estop` and `batwing tail`.
//!
//! The Zenoh options and keys are `batwing-session`'s; the messages and the safety
//! contract are `batwing-protocol`'s.

pub mod cli;
pub mod client;
pub mod error;
pub mod flight;
pub mod local_link;
pub mod plan;
pub mod stamps;
pub mod tail;
pub mod watch;
pub mod wingbeat;

pub use error::BridgeError;
