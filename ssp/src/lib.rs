#![doc = include_str!("../README.md")]

pub mod error;
pub mod figure;
pub mod flight;
pub mod package;
pub mod ssd;
pub mod system;

pub use error::SspError;
pub use package::write_ssp;
