//! One file per command; they share argument groups from [`crate::args`] and helpers
//! from [`crate::common`], never each other.

pub mod atlas;
pub mod autopilot;
pub mod certs;
pub mod keys;
pub mod paper;
pub mod router;
pub mod ssp;
pub mod study;
pub mod sweep;
pub mod trim;
pub mod wingbeat;
