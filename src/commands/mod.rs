//! One file per command.

pub mod atlas;
pub mod certs;
pub mod cycle;
pub mod paper;
pub mod router;
pub mod sweep;
pub mod trim;
