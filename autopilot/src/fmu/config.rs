//! What a host sets before initialisation: the law (gains, trim, authority) and the twist
//! and fold the autopilot passes on ([`Config`]), with the checks one row of the variable
//! table cannot make.

use crate::law::{Law, MAX_INTERVALS};
use serde::{Deserialize, Serialize};

/// The autopilot's parameters, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// Gain, trim and authority of the law.
    pub law: Law,
    /// Twist ratio ξ passed on to the plant.
    pub twist_ratio: f64,
    /// Fold amplitude Σ passed on to the plant, rad.
    pub fold_amplitude: f64,
}

impl Default for Config {
    /// No gain: the autopilot holds the trim command of BatWing.fmu's default inputs
    /// (f = 8 Hz, Θo = 0.1 rad, Θp = 0, flat wing, no fold).
    fn default() -> Self {
        Self {
            law: Law {
                intervals: 1,
                gain: [[[0.0; 5]; 3]; MAX_INTERVALS],
                held_gain: [[[0.0; 3]; 3]; MAX_INTERVALS],
                trim_state: [[0.0; 5]; MAX_INTERVALS],
                trim_rate: [[0.0; 5]; MAX_INTERVALS],
                trim_input: [8.0, 0.1, 0.0],
                authority: [3.0, 0.25, 0.75],
            },
            twist_ratio: 1.0,
            fold_amplitude: 0.0,
        }
    }
}
