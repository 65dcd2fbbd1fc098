#![doc = include_str!("../README.md")]

pub mod doc;
pub mod error;
pub mod fmi2;
pub mod fmi3;
pub mod fmu_state;
pub mod log_categories;
pub mod model;
pub mod platform;
pub mod status;
pub mod units;
pub mod variable;

pub use error::FmuError;
pub use model::{Documentation, Kind, Model, ModelInfo, Var};
pub use status::Status;
