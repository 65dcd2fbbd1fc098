//! Why a design is refused.

use thiserror::Error;

/// Why the autopilot design refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DesignError {
    /// The model refused the case or its parameters.
    #[error("{0}")]
    Model(#[from] batwing_model::ModelError),
    /// The trim found no orbit to design about.
    #[error("no trimmed orbit at {speed} m/s, ξ = {twist}, Σ = {fold_deg:.1}°: {why}")]
    NoTrim {
        /// Forward speed, m/s.
        speed: f64,
        /// Twist ratio ξ.
        twist: f64,
        /// Fold amplitude Σ, degrees (for the message only).
        fold_deg: f64,
        /// The trim's stop reason.
        why: String,
    },
    /// A weight is not a finite number > 0.
    #[error("weight {name} = {value}: must be a finite number > 0")]
    Weight {
        /// Which weight.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The wingbeat map is not finite where it is differentiated (a perturbed wingbeat
    /// diverges).
    #[error("the wingbeat map is not finite near the trim (a perturbed wingbeat diverged)")]
    NonFiniteMap,
    /// The Riccati iteration did not converge: the map is not stabilisable with these inputs.
    #[error("the discrete Riccati equation did not converge in {iterations} iterations (relative change {change:e}): the wingbeat map cannot be stabilised through f, Θo, Θp with these weights")]
    RiccatiDiverged {
        /// Iterations run.
        iterations: usize,
        /// Last relative change of P.
        change: f64,
    },
    /// The closed loop is not stable: a multiplier has |μ| ≥ 1.
    #[error("refused: the closed loop is not stable, its largest multiplier has |μ| = {max_modulus:.6} ≥ 1")]
    Unstable {
        /// The largest closed-loop |μ|.
        max_modulus: f64,
    },
    /// The phase intervals per wingbeat are out of range, or the host's delay is not
    /// shorter than half an interval.
    #[error("{intervals} phase intervals per wingbeat with a host delay of {delay} s: M must be within 1..=6 and the delay shorter than half an interval ({interval} s)")]
    Intervals {
        /// M asked for.
        intervals: usize,
        /// The delay the design assumes, s.
        delay: f64,
        /// One interval at the trim's frequency, s.
        interval: f64,
    },
}
