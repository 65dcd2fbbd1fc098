//! The control law the autopilot runs at each phase ψ_k = 2πk/M of the wingbeat:
//! u_k = u* − K_k (s − s*_k) − H_k (u_{k−1} − u*), each input kept within its authority
//! limits. s is the reduced state at ψ_k, estimated from a sample taken a little after ψ
//! crossed ψ_k (a host samples only at its communication points) by taking back the
//! orbit's own rate over the time since the crossing; u_{k−1} is the command still in
//! force while the new one reaches the plant (the host's delay the design models).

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

/// Most phase intervals per wingbeat the law (and BatWingAutopilot.fmu) holds.
pub const MAX_INTERVALS: usize = 6;

/// A gain on the reduced state (inputs × states).
pub type StateGain = [[f64; STATE_LEN]; INPUT_LEN];
/// A gain on the previous command (inputs × inputs).
pub type HeldGain = [[f64; INPUT_LEN]; INPUT_LEN];

/// The autopilot's law: the wingbeat split into `intervals` (M) equal phase intervals
/// starting at ψ_k = 2πk/M, a gain and the orbit's state for each (SI units, the orders of
/// [`crate::map::STATE_NAMES`] and [`crate::map::INPUT_NAMES`]). Entries k ≥ M are unused
/// (zero). M = 1 is the once-per-wingbeat law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Law {
    /// M, the phase intervals per wingbeat, 1 ..= [`MAX_INTERVALS`].
    pub intervals: usize,
    /// K_k, one row per input (Hz, rad, rad per unit of rad, m/s, m/s, rad/s, m).
    pub gain: [StateGain; MAX_INTERVALS],
    /// H_k, the gain on the previous command u_{k−1} − u*, one row per input (Hz, rad,
    /// rad per unit of Hz, rad, rad).
    pub held_gain: [HeldGain; MAX_INTERVALS],
    /// The orbit's reduced state s*_k at ψ_k (rad, m/s, m/s, rad/s, m).
    pub trim_state: [[f64; STATE_LEN]; MAX_INTERVALS],
    /// The orbit's rate ds*/dt at ψ_k (rad/s, m/s², m/s², rad/s², m/s).
    pub trim_rate: [[f64; STATE_LEN]; MAX_INTERVALS],
    /// The trim's held inputs u* = (f Hz, Θ_o rad, Θ_p rad).
    pub trim_input: [f64; INPUT_LEN],
    /// Largest |u − u*| of each input (Hz, rad, rad): the autopilot's authority.
    pub authority: [f64; INPUT_LEN],
}

impl Law {
    /// The interval k whose start ψ_k = 2πk/M is the last at or below the wrapped phase
    /// `phase` (rad, in [0, 2π)).
    pub fn interval_of(&self, phase: f64) -> usize {
        let m = self.intervals.clamp(1, MAX_INTERVALS);
        ((phase * m as f64 / TAU).floor().max(0.0) as usize).min(m - 1)
    }

    /// The start ψ_k of interval `k`, rad.
    pub fn interval_start(&self, k: usize) -> f64 {
        if k == 0 {
            0.0
        } else {
            TAU * k as f64 / self.intervals.clamp(1, MAX_INTERVALS) as f64
        }
    }

    /// The state at ψ_k estimated from `sample`, taken `since` s after the crossing:
    /// sample − ds*/dt(ψ_k) · since.
    pub fn at_crossing(&self, k: usize, sample: &[f64; STATE_LEN], since: f64) -> [f64; STATE_LEN] {
        std::array::from_fn(|i| sample[i] - self.trim_rate[k][i] * since)
    }

    /// The held inputs for interval `k` that starts in state `s` (at ψ_k) with `before`
    /// still in force: u* − K_k (s − s*_k) − H_k (before − u*), each within u* ± authority
    /// and within [`INPUT_RANGE`].
    pub fn command(
        &self,
        k: usize,
        s: &[f64; STATE_LEN],
        before: &[f64; INPUT_LEN],
    ) -> [f64; INPUT_LEN] {
        std::array::from_fn(|j| {
            let ds: f64 = (0..STATE_LEN)
                .map(|i| self.gain[k][j][i] * (s[i] - self.trim_state[k][i]))
                .sum();
            let dh: f64 = (0..INPUT_LEN)
                .map(|i| self.held_gain[k][j][i] * (before[i] - self.trim_input[i]))
                .sum();
            let du = ds + dh;
            let limit = self.authority[j];
            let (low, high) = INPUT_RANGE[j];
            (self.trim_input[j] - du.clamp(-limit, limit)).clamp(low, high)
        })
    }

    /// True when M is within 1 ..= [`MAX_INTERVALS`], every number is finite and every
    /// authority ≥ 0.
    pub fn is_valid(&self) -> bool {
        (1..=MAX_INTERVALS).contains(&self.intervals)
            && self.gain.iter().flatten().flatten().all(|v| v.is_finite())
            && self
                .held_gain
                .iter()
                .flatten()
                .flatten()
                .all(|v| v.is_finite())
            && self
                .trim_state
                .iter()
                .chain(&self.trim_rate)
                .flatten()
                .chain(&self.trim_input)
                .all(|v| v.is_finite())
            && self.authority.iter().all(|a| a.is_finite() && *a >= 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> Law {
        let mut gain = [[[0.0; 5]; 3]; MAX_INTERVALS];
        gain[0] = [
            [1.0, 0.0, 0.0, 0.0, 2.0],
            [0.0; 5],
            [0.0, 0.0, 0.0, 3.0, 0.0],
        ];
        let mut trim_state = [[0.0; 5]; MAX_INTERVALS];
        trim_state[0] = [0.3, 5.0, 0.0, 0.0, 0.0];
        let mut trim_rate = [[0.0; 5]; MAX_INTERVALS];
        trim_rate[0] = [1.0, 0.0, 0.0, 0.0, 0.5];
        Law {
            intervals: 1,
            gain,
            held_gain: [[[0.0; 3]; 3]; MAX_INTERVALS],
            trim_state,
            trim_rate,
            trim_input: [10.0, 0.1, 0.2],
            authority: [1.0, 0.1, 0.05],
        }
    }

    #[test]
    fn on_the_trim_the_command_is_the_trim() {
        let l = law();
        assert_eq!(l.command(0, &l.trim_state[0], &l.trim_input), l.trim_input);
    }

    #[test]
    fn errors_move_the_inputs_against_the_gain_within_authority() {
        let l = law();
        let mut s = l.trim_state[0];
        s[0] += 0.1;
        s[4] += 0.1;
        let u = l.command(0, &s, &l.trim_input);
        assert!((u[0] - (10.0 - 0.3)).abs() < 1e-12, "{u:?}");
        s[3] = 1.0;
        assert_eq!(
            l.command(0, &s, &l.trim_input)[2],
            0.2 - 0.05,
            "clamped at the authority"
        );
    }

    #[test]
    fn the_command_in_force_moves_the_new_one_by_the_held_gain() {
        let mut l = law();
        l.held_gain[0][1][0] = 0.02;
        let mut before = l.trim_input;
        before[0] += 1.0;
        let u = l.command(0, &l.trim_state[0], &before);
        assert!((u[1] - (0.1 - 0.02)).abs() < 1e-15, "{u:?}");
        assert_eq!((u[0], u[2]), (10.0, 0.2));
    }

    #[test]
    fn a_late_sample_is_taken_back_along_the_orbit() {
        let l = law();
        let s = l.at_crossing(0, &[0.31, 5.0, 0.0, 0.0, 0.005], 0.01);
        assert!((s[0] - 0.3).abs() < 1e-12 && s[4].abs() < 1e-12, "{s:?}");
    }

    #[test]
    fn the_phase_names_its_interval() {
        let mut l = law();
        assert_eq!(l.interval_of(6.0), 0);
        l.intervals = 4;
        assert_eq!(l.interval_of(0.0), 0);
        assert_eq!(l.interval_of(TAU / 4.0 + 1e-9), 1);
        assert_eq!(l.interval_of(TAU - 1e-9), 3);
        assert!((l.interval_start(2) - TAU / 2.0).abs() < 1e-15);
        l.intervals = MAX_INTERVALS + 1;
        assert!(!l.is_valid(), "M above MAX_INTERVALS");
    }
}
