//! The control law the autopilot runs once per wingbeat: u = u* − K (s − s*), each input
//! kept within its authority limits. s is the reduced state at ψ = 0, estimated from a
//! sample taken a little after ψ crossed 0 (a host samples only at its communication
//! points) by taking back the orbit's own rate over the time since the crossing.

use serde::{Deserialize, Serialize};

use std::f64::consts::{FRAC_PI_2, TAU};

use batwing_model::WingCommand;

use crate::map::{INPUT_LEN, STATE_LEN};

/// The range each held input is kept in whatever the law asks, (low, high) in Hz, rad,
/// rad: what BatWing.fmu's inputs accept (f from 0 to the model's 100 Hz, Θ_o within
/// ±π/2, Θ_p within ±2π).
pub const INPUT_RANGE: [(f64, f64); INPUT_LEN] = [
    (0.0, WingCommand::MAX_FREQUENCY_HZ),
    (-FRAC_PI_2, FRAC_PI_2),
    (-TAU, TAU),
];

/// The autopilot's law: its gain and the trim it holds (SI units, the orders of
/// [`crate::map::STATE_NAMES`] and [`crate::map::INPUT_NAMES`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Law {
    /// K, one row per input (Hz, rad, rad per unit of rad, m/s, m/s, rad/s, m).
    pub gain: [[f64; STATE_LEN]; INPUT_LEN],
    /// The trim's reduced state s* at ψ = 0 (rad, m/s, m/s, rad/s, m).
    pub trim_state: [f64; STATE_LEN],
    /// The orbit's rate ds*/dt at ψ = 0 (rad/s, m/s², m/s², rad/s², m/s).
    pub trim_rate: [f64; STATE_LEN],
    /// The trim's held inputs u* = (f Hz, Θ_o rad, Θ_p rad).
    pub trim_input: [f64; INPUT_LEN],
    /// Largest |u − u*| of each input (Hz, rad, rad): the autopilot's authority.
    pub authority: [f64; INPUT_LEN],
}

impl Law {
    /// The state at ψ = 0 estimated from `sample`, taken `since` s after the crossing:
    /// sample − ds*/dt · since.
    pub fn at_crossing(&self, sample: &[f64; STATE_LEN], since: f64) -> [f64; STATE_LEN] {
        std::array::from_fn(|i| sample[i] - self.trim_rate[i] * since)
    }

    /// The held inputs for the wingbeat that starts in state `s` (at ψ = 0):
    /// u* − K (s − s*), each within u* ± authority and within [`INPUT_RANGE`].
    pub fn command(&self, s: &[f64; STATE_LEN]) -> [f64; INPUT_LEN] {
        std::array::from_fn(|j| {
            let du: f64 = (0..STATE_LEN)
                .map(|i| self.gain[j][i] * (s[i] - self.trim_state[i]))
                .sum();
            let limit = self.authority[j];
            let (low, high) = INPUT_RANGE[j];
            (self.trim_input[j] - du.clamp(-limit, limit)).clamp(low, high)
        })
    }

    /// True when every number is finite and every authority ≥ 0.
    pub fn is_valid(&self) -> bool {
        self.gain.iter().flatten().all(|v| v.is_finite())
            && self
                .trim_state
                .iter()
                .chain(&self.trim_rate)
                .chain(&self.trim_input)
                .all(|v| v.is_finite())
            && self.authority.iter().all(|a| a.is_finite() && *a >= 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> Law {
        Law {
            gain: [
                [1.0, 0.0, 0.0, 0.0, 2.0],
                [0.0; 5],
                [0.0, 0.0, 0.0, 3.0, 0.0],
            ],
            trim_state: [0.3, 5.0, 0.0, 0.0, 0.0],
            trim_rate: [1.0, 0.0, 0.0, 0.0, 0.5],
            trim_input: [10.0, 0.1, 0.2],
            authority: [1.0, 0.1, 0.05],
        }
    }

    #[test]
    fn on_the_trim_the_command_is_the_trim() {
        let l = law();
        assert_eq!(l.command(&l.trim_state), l.trim_input);
    }

    #[test]
    fn errors_move_the_inputs_against_the_gain_within_authority() {
        let l = law();
        let mut s = l.trim_state;
        s[0] += 0.1;
        s[4] += 0.1;
        let u = l.command(&s);
        assert!((u[0] - (10.0 - 0.3)).abs() < 1e-12, "{u:?}");
        s[3] = 1.0;
        assert_eq!(l.command(&s)[2], 0.2 - 0.05, "clamped at the authority");
    }

    #[test]
    fn a_late_sample_is_taken_back_along_the_orbit() {
        let l = law();
        let s = l.at_crossing(&[0.31, 5.0, 0.0, 0.0, 0.005], 0.01);
        assert!((s[0] - 0.3).abs() < 1e-12 && s[4].abs() < 1e-12, "{s:?}");
    }
}
