//! # batwing-model
//!
//! The wing–body model of a bat-scale flapping-wing robot with wing twist and fold, as
//! stated in docs/model.md: prescribed flapping, pitching, linear twist and
//! handwing fold ([`kinematics`]); quasi-steady blade elements ([`aero`]); the Lagrangian
//! equations of motion of the free body ([`dynamics`]) integrated by RK4 ([`integrate`]);
//! periodic steady flight by multiple shooting ([`shooting`]), continuation of the family
//! of orbits ([`continuation`]), the atlas of its branches ([`atlas`]), the lowest flyable
//! minimum-frequency trim ([`trim`]) and the orbits' Floquet multipliers ([`floquet`]);
//! power and cost of transport ([`power`]); one wingbeat's time series ([`cycle`]); the
//! clamped-body wind-tunnel mode ([`clamped`]); and sweeps over twist and fold ([`sweep`]).
//!
//! SI units throughout: m, s, kg, rad, N, W.

pub mod aero;
pub mod atlas;
pub mod clamped;
pub mod continuation;
pub mod cycle;
pub mod dynamics;
pub mod error;
pub mod findings;
pub mod floquet;
pub mod integrate;
pub mod kinematics;
pub mod params;
pub mod power;
pub mod shooting;
pub mod sweep;
pub mod trim;

pub use dynamics::{BodyState, WingBody};
pub use error::ModelError;
pub use integrate::FlightState;
pub use kinematics::{WingCommand, WingPose};
pub use params::Params;
pub use trim::{trim, TrimCase, TrimResult};
