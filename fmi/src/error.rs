//! Why a call was refused or failed, and the status each reason is returned with.

use thiserror::Error;

use crate::status::Status;

/// Why an FMI call was refused or failed. Every variant is logged through the host's logger
/// and returned as the status of [`FmuError::status`].
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FmuError {
    /// A pointer argument the call needs was NULL.
    #[error("{0} is NULL")]
    NullPointer(&'static str),
    /// The call is not allowed in the instance's current state (FMI 2.0 state machine).
    #[error("not allowed in state {state} (FMI call sequence)")]
    IllegalCall {
        /// The state the instance was in.
        state: &'static str,
    },
    /// The function belongs to the other interface type (a Co-Simulation call on a Model
    /// Exchange instance or the reverse).
    #[error("not a function of a {kind} instance")]
    WrongInterface {
        /// The instance's interface type.
        kind: &'static str,
    },
    /// No variable of that type has this value reference.
    #[error("unknown value reference {vr} for a {kind} variable")]
    UnknownValueReference {
        /// The value reference given.
        vr: u32,
        /// The type that was asked for (Real, Integer, Boolean, String).
        kind: &'static str,
    },
    /// The variable cannot be set in this state (or never: an output or calculated value).
    #[error("variable {name} (vr {vr}) cannot be set {when}")]
    NotSettable {
        /// Variable name.
        name: &'static str,
        /// Value reference.
        vr: u32,
        /// In which situation, in words.
        when: &'static str,
    },
    /// A value is NaN, infinite or outside the variable's min/max.
    #[error("{name} = {} is out of range: {allowed}", Compact(*value))]
    OutOfRange {
        /// Variable or argument name.
        name: String,
        /// The value given.
        value: f64,
        /// What is allowed, in words.
        allowed: String,
    },
    /// The model refused the call; the message is the model's own (its inputs are not a
    /// valid model, its initialisation failed, a step is too long for it).
    #[error("{0}")]
    Model(String),
    /// A serialised FMU state was refused.
    #[error("serialized FMU state refused: {0}")]
    BadState(String),
    /// A value reference of fmi2GetDirectionalDerivative names a variable that cannot take
    /// that part: an unknown must be an output, a state or a state derivative; a known an
    /// input or (in Model Exchange) a state.
    #[error("{name} (vr {vr}) cannot be {part} of a directional derivative in a {kind} instance")]
    NotDifferentiable {
        /// Variable name.
        name: &'static str,
        /// Value reference.
        vr: u32,
        /// "an unknown" or "a known".
        part: &'static str,
        /// The instance's interface type.
        kind: &'static str,
    },
    /// The function is not provided by this FMU.
    #[error("{0} is not supported by this FMU")]
    Unsupported(&'static str),
    /// The simulation left the finite numbers (the model's domain); see `fmi2Discard`.
    #[error("the state became non-finite at t = {time} s; last good time kept")]
    Diverged {
        /// Simulated time reached before the failure, s.
        time: f64,
    },
    /// A Rust panic was caught at the C boundary (a bug in the FMU).
    #[error("internal error (panic caught): {0}")]
    Panic(String),
}

/// A value in a message: as Rust prints it, but with an exponent when it is huge or tiny
/// (1.8e306, not 309 digits).
struct Compact(f64);

impl std::fmt::Display for Compact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if self.0.is_finite() && a != 0.0 && !(1e-6..1e16).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

impl FmuError {
    /// The status the error is returned with: Discard for a diverged step (the host may
    /// retry with a smaller step or from a saved state), Fatal for a panic, Error otherwise.
    pub fn status(&self) -> Status {
        match self {
            FmuError::Diverged { .. } => Status::Discard,
            FmuError::Panic(_) => Status::Fatal,
            _ => Status::Error,
        }
    }

    /// An argument or setting `name` = `value` refused, with what is allowed in words.
    pub fn out_of_range(name: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        FmuError::OutOfRange {
            name: name.into(),
            value,
            allowed: allowed.into(),
        }
    }
}
