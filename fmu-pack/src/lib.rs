#![doc = include_str!("../README.md")]

pub mod cli;
pub mod error;
pub mod locate;
pub mod pack;
pub mod zigbuild;

pub use error::PackageError;
pub use pack::{pack, pack3, pack_autopilot, pack_files, pack_rig, FmuFiles};
