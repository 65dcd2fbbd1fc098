//! The design's weights (Bryson's rule), the autopilot's authority and the defaults, and
//! the step of the map's differences.

use serde::{Deserialize, Serialize};

use crate::error::DesignError;
use crate::law::MAX_INTERVALS;
use crate::map::{INPUT_LEN, STATE_LEN};

/// Relative step of the central differences of the wingbeat map.
pub const DIFFERENCE_STEP: f64 = 1e-6;

/// Bryson's rule: each weight is 1/(largest acceptable value)², in SI units. Q weighs the
/// reduced state's deviation and the command's deviation from the trim at each interval
/// start, R the command's change from one interval to the next.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Weights {
    /// Acceptable deviations of (θ_b rad, Ẋ m/s, Ż m/s, θ̇_b rad/s, Z m).
    pub state: [f64; STATE_LEN],
    /// Acceptable deviations of the command from the trim's (f Hz, Θ_o rad, Θ_p rad).
    pub input: [f64; INPUT_LEN],
    /// Acceptable changes of the command from one interval to the next (f Hz, Θ_o rad,
    /// Θ_p rad).
    pub input_step: [f64; INPUT_LEN],
    /// The autopilot's authority: largest |u − u*| of (f Hz, Θ_o rad, Θ_p rad).
    pub authority: [f64; INPUT_LEN],
    /// M, the phase intervals per wingbeat at whose starts the law acts.
    pub intervals: usize,
    /// The host's communication step the design expects, s (the delay it models is 1.5
    /// of them: [`crate::periodic::host_delay`]).
    pub host_step: f64,
}

/// The default M: see docs/closed_loop.md for the measurements behind it.
pub const DEFAULT_INTERVALS: usize = MAX_INTERVALS;
/// The default host step, s: BatWing.fmu's default experiment step.
pub const DEFAULT_HOST_STEP: f64 = 1e-3;

impl Default for Weights {
    fn default() -> Self {
        let deg = 1f64.to_radians();
        Self {
            state: [0.5 * deg, 0.02, 0.02, 10.0 * deg, 0.002],
            input: [0.5, 2.0 * deg, 5.0 * deg],
            input_step: [0.05, 0.2 * deg, 0.5 * deg],
            authority: [3.0, 15.0 * deg, 45.0 * deg],
            intervals: DEFAULT_INTERVALS,
            host_step: DEFAULT_HOST_STEP,
        }
    }
}

impl Weights {
    /// Checks that every number is finite and > 0.
    pub fn validate(&self) -> Result<(), DesignError> {
        let names = [
            "pitch",
            "vx",
            "vz",
            "pitch_rate",
            "z",
            "frequency",
            "pitch_offset",
            "pitch_phase",
        ];
        let values = self.state.iter().chain(&self.input);
        for (name, &value) in names.iter().zip(values) {
            if !(value.is_finite() && value > 0.0) {
                return Err(DesignError::Weight { name, value });
            }
        }
        for (name, &value) in names[5..].iter().zip(&self.input_step) {
            if !(value.is_finite() && value > 0.0) {
                return Err(DesignError::Weight { name, value });
            }
        }
        for (name, &value) in names[5..].iter().zip(&self.authority) {
            if !(value.is_finite() && value > 0.0) {
                return Err(DesignError::Weight { name, value });
            }
        }
        if !(self.host_step.is_finite() && self.host_step >= 0.0) {
            return Err(DesignError::Weight {
                name: "host_step",
                value: self.host_step,
            });
        }
        Ok(())
    }
}
