//! Why the BatWing simulation refuses settings, a start or a step; each reason becomes the
//! framework's [`FmuError`] with the same message.

use batwing_fmi::FmuError;
use thiserror::Error;

/// Why the simulation refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// The parameters or inputs are inconsistent (the model's own validation refused them).
    #[error("invalid model input: {0}")]
    Model(#[from] batwing_model::ModelError),
    /// The trim asked for by `start_on_trim` found no periodic orbit.
    #[error("start_on_trim: {0}")]
    Trim(String),
    /// A co-simulation step would need more internal sub-steps than one call may take.
    #[error("a step of {step} s needs {needed} sub-steps of at most step_size = {step_size} s; one fmi2DoStep takes at most {max}: call it with shorter steps")]
    TooManySubsteps {
        /// The communication step asked for, s.
        step: f64,
        /// The instance's largest sub-step, s.
        step_size: f64,
        /// Sub-steps the step would need.
        needed: usize,
        /// The bound.
        max: usize,
    },
    /// A directional derivative was asked of a variable that has none.
    #[error("no directional derivative of {0}")]
    NoDerivative(String),
    /// The simulation left the finite numbers at `time` s (the last finite state is kept).
    #[error("the state became non-finite at t = {time} s")]
    Diverged {
        /// Simulated time reached before the failure, s.
        time: f64,
    },
}

impl From<SimError> for FmuError {
    fn from(e: SimError) -> Self {
        match e {
            SimError::Diverged { time } => FmuError::Diverged { time },
            other => FmuError::Model(other.to_string()),
        }
    }
}
