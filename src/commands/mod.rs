//! One file per command.

pub mod cycle;
pub mod paper;
pub mod sweep;
pub mod trim;
