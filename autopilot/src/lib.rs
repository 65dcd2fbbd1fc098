#![doc = include_str!("../README.md")]

pub mod design;
pub mod error;
pub mod fmu;
pub mod law;
pub mod lqr;
pub mod map;
pub mod periodic;
pub mod weights;

pub use design::{design, Design, Weights};
pub use error::DesignError;
pub use law::Law;
