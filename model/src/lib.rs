#![doc = include_str!("../README.md")]
//!
//! ## Modules, bottom-up
//!
//! Each module imports only modules above it in this list:
//!
//! 1. [`error`], [`params`]: the model's errors and parameters.
//! 2. [`kinematics`] (prescribed flapping, pitching, linear twist and handwing fold),
//!    [`aero`] (quasi-steady blade elements) and [`disturbance`] (a gust and an external
//!    load on the body).
//! 3. [`dynamics`]: the Lagrangian equations of motion of the free body.
//! 4. [`clamped`] (the clamped-body wind-tunnel mode), [`integrate`] (RK4),
//!    [`floquet`] (Floquet multipliers of a wingbeat map) and [`tangent`] (the right-hand
//!    side over a generic scalar, for exact derivatives by dual numbers).
//! 5. [`orbit`]: the vocabulary of periodic flight (flight case, start guess, orbit,
//!    solver tolerances, the flyable limit).
//! 6. [`shooting`] (multiple shooting of one wingbeat), [`continuation`] (the family of
//!    orbits and its minima in f), [`atlas`] (every branch of one case) and [`trim`] (the
//!    lowest flyable minimum-frequency orbit).
//! 7. [`wingbeat`] (one wingbeat's time series), [`power`] (power and cost of transport)
//!    and [`sweep`] (grids of cases).
//!
//! SI units throughout: m, s, kg, rad, N, W.

pub mod aero;
pub mod atlas;
pub mod clamped;
pub mod continuation;
pub mod disturbance;
pub mod dynamics;
pub mod error;
pub mod floquet;
pub mod integrate;
pub mod kinematics;
pub mod orbit;
pub mod params;
pub mod power;
pub mod shooting;
pub mod sweep;
pub mod tangent;
pub mod trim;
pub mod wingbeat;

pub use disturbance::Disturbance;
pub use dynamics::{BodyState, WingBody};
pub use error::ModelError;
pub use integrate::FlightState;
pub use kinematics::{WingCommand, WingPose};
pub use orbit::{FlightCase, Orbit};
pub use params::Params;
pub use trim::{trim, TrimResult};
