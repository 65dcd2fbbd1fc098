//! Errors of the model crate.

use thiserror::Error;

/// What can go wrong in the model: bad parameters or inputs, or a solve that failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter or input value is outside what the model allows.
    #[error("invalid {field} = {value}: must be {allowed}")]
    Invalid {
        /// Name of the offending field.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed, in words.
        allowed: &'static str,
    },
    /// A TOML parameter file could not be parsed (syntax, type or unknown key).
    #[error("bad parameter file: {0}")]
    ParamsParse(String),
    /// A parameter file could not be read.
    #[error("cannot read parameter file {path}: {reason}")]
    ParamsRead {
        /// The path given.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The state left the finite numbers during a simulation.
    #[error("simulation diverged at t = {time_s} s (non-finite state)")]
    Diverged {
        /// Simulated time at which the state stopped being finite, s.
        time_s: f64,
    },
    /// A linear system in the trim was singular.
    #[error("singular Jacobian in the trim")]
    Singular,
}

impl ModelError {
    /// Shorthand for [`ModelError::Invalid`].
    pub fn invalid(field: &'static str, value: f64, allowed: &'static str) -> Self {
        ModelError::Invalid {
            field,
            value,
            allowed,
        }
    }
}
