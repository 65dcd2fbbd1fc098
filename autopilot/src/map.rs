//! The once-per-wingbeat map of the reduced body state: s = (θ_b, Ẋ, Ż, θ̇_b, Z) at ψ = 0
//! to s at the next ψ = 0, with the inputs u = (f, Θ_o, Θ_p) held over the wingbeat (twist
//! and fold fixed at the trim's). X is cyclic and left out; Z is cyclic too, so its row
//! integrates Ż and its column is the identity alone. Its linearisation about a trimmed
//! orbit is by central differences of whole-wingbeat RK4 integrations. The interval map
//! (`WingbeatMap::interval`) is the part of a wingbeat between two phases with a command that
//! arrives late, what the periodic design linearises.

use batwing_model::{BodyState, FlightState, WingBody, WingCommand};
use std::f64::consts::TAU;

use nalgebra::{SMatrix, SVector};

/// Length of the reduced state s = (θ_b, Ẋ, Ż, θ̇_b, Z).
pub const STATE_LEN: usize = 5;
/// Length of the held inputs u = (f, Θ_o, Θ_p).
pub const INPUT_LEN: usize = 3;

/// Names of the reduced state's components, in order (the FMU's variable names).
pub const STATE_NAMES: [&str; STATE_LEN] = ["pitch", "vx", "vz", "pitch_rate", "z"];
/// Names of the held inputs, in order (the FMU's variable names).
pub const INPUT_NAMES: [&str; INPUT_LEN] = ["frequency", "pitch_offset", "pitch_phase"];

/// A reduced state s = (θ_b rad, Ẋ m/s, Ż m/s, θ̇_b rad/s, Z m) at ψ = 0.
pub type Reduced = SVector<f64, STATE_LEN>;
/// Held inputs u = (f Hz, Θ_o rad, Θ_p rad).
pub type Held = SVector<f64, INPUT_LEN>;
/// The state block A = ∂s⁺/∂s.
pub type StateMatrix = SMatrix<f64, STATE_LEN, STATE_LEN>;
/// The input block B = ∂s⁺/∂u.
pub type InputMatrix = SMatrix<f64, STATE_LEN, INPUT_LEN>;

/// The wingbeat map of one model at fixed twist and fold.
#[derive(Debug, Clone)]
pub struct WingbeatMap {
    model: WingBody,
    twist_ratio: f64,
    fold_amplitude: f64,
}

impl WingbeatMap {
    /// The map of `model` with twist ratio `twist_ratio` and fold `fold_amplitude` (rad).
    pub fn new(model: WingBody, twist_ratio: f64, fold_amplitude: f64) -> Self {
        Self {
            model,
            twist_ratio,
            fold_amplitude,
        }
    }

    /// The wing command of held inputs `u`.
    pub fn command(&self, u: &Held) -> WingCommand {
        WingCommand {
            frequency_hz: u[0],
            pitch_offset: u[1],
            pitch_phase: u[2],
            twist_ratio: self.twist_ratio,
            fold_amplitude: self.fold_amplitude,
        }
    }

    /// The state at the next ψ = 0 from `s` at ψ = 0 under `u`: one wingbeat of
    /// steps_per_wingbeat equal RK4 steps (the trim's integration).
    pub fn next(&self, s: &Reduced, u: &Held) -> Reduced {
        let steps = self.steps_per_wingbeat();
        let h = 1.0 / (u[0] * steps as f64);
        self.run(s, 0.0, u, h, steps).0
    }

    /// The steps of one wingbeat (the trim's).
    pub fn steps_per_wingbeat(&self) -> usize {
        self.model.params().steps_per_wingbeat
    }

    /// The reduced state and the phase (rad) after `steps` RK4 steps of `h` s from `s` at
    /// phase `phase` (rad) under `u`.
    pub fn run(&self, s: &Reduced, phase: f64, u: &Held, h: f64, steps: usize) -> (Reduced, f64) {
        let start = FlightState {
            body: BodyState::from_reduced(&[s[0], s[1], s[2], s[3]], 0.0, s[4]),
            wingbeat_phase: phase,
            positive_work: 0.0,
        };
        let end = self
            .model
            .integrate_steps(&self.command(u), &start, h, steps);
        let b = end.body;
        (
            Reduced::new(b.pitch, b.vx, b.vz, b.pitch_rate, b.z),
            end.wingbeat_phase,
        )
    }

    /// The part-wingbeat map with a late command: from `s` at phase `from` (rad), `delay` s
    /// under the previous inputs `before`, then under `u` until the phase reaches `to`
    /// (rad). Each part takes RK4 steps of at most the trim's 1/(f · steps_per_wingbeat);
    /// `None` when the delay reaches past `to`.
    pub fn interval(
        &self,
        s: &Reduced,
        (from, to): (f64, f64),
        before: &Held,
        u: &Held,
        delay: f64,
    ) -> Option<Reduced> {
        let per = self.steps_per_wingbeat() as f64;
        let (mut s, mut phase) = (*s, from);
        if delay > 0.0 {
            let n = (delay * before[0] * per).ceil().max(1.0);
            (s, phase) = self.run(&s, phase, before, delay / n, n as usize);
        }
        let left = to - phase;
        if left.is_nan() || left <= 0.0 {
            return None;
        }
        let n = (left / TAU * per).ceil().max(1.0);
        let h = left / (TAU * u[0] * n);
        Some(self.run(&s, phase, u, h, n as usize).0)
    }

    /// A = ∂s⁺/∂s and B = ∂s⁺/∂u at (`s`, `u`) by central differences with relative step
    /// `eps` (each component perturbed by eps·(1 + |value|)); `None` when a perturbed
    /// wingbeat is not finite.
    pub fn linearise(&self, s: &Reduced, u: &Held, eps: f64) -> Option<(StateMatrix, InputMatrix)> {
        let mut a = StateMatrix::zeros();
        for k in 0..STATE_LEN {
            let d = eps * (1.0 + s[k].abs());
            let (mut plus, mut minus) = (*s, *s);
            plus[k] += d;
            minus[k] -= d;
            a.set_column(
                k,
                &((self.next(&plus, u) - self.next(&minus, u)) / (2.0 * d)),
            );
        }
        let mut b = InputMatrix::zeros();
        for k in 0..INPUT_LEN {
            let d = eps * (1.0 + u[k].abs());
            let (mut plus, mut minus) = (*u, *u);
            plus[k] += d;
            minus[k] -= d;
            b.set_column(
                k,
                &((self.next(s, &plus) - self.next(s, &minus)) / (2.0 * d)),
            );
        }
        (a.iter().chain(b.iter()).all(|v| v.is_finite())).then_some((a, b))
    }
}
