//! One file per command.

pub mod atlas;
pub mod cycle;
pub mod paper;
pub mod sweep;
pub mod trim;
