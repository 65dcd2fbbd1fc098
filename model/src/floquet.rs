//! Floquet multipliers of a periodic orbit (docs/model.md §6, stability): the eigenvalues of the
//! monodromy of the reduced wingbeat map r = (θ_b, Ẋ, Ż, θ̇_b) ↦ r after one wingbeat, at
//! fixed kinematics (f, Θ_p, Θ_o held). The shooting solver assembles the monodromy as the product of
//! its shooting intervals' 4×4 state Jacobians; [`finite_difference_monodromy`] builds it
//! independently from whole-wingbeat integrations. |μ| > 1 is an unstable mode (the body
//! pitch has no stiffness, so one is expected).

use nalgebra::Matrix4;
use serde::{Deserialize, Serialize};

use crate::dynamics::{BodyState, WingBody};
use crate::integrate::FlightState;
use crate::kinematics::WingCommand;

/// One Floquet multiplier μ in polar form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FloquetMultiplier {
    /// |μ| (dimensionless; > 1 grows per wingbeat).
    pub modulus: f64,
    /// arg μ, rad in (−π, π].
    pub argument: f64,
}

/// The eigenvalues of `monodromy`, by falling modulus (ties: rising argument).
pub fn multipliers(monodromy: &Matrix4<f64>) -> Vec<FloquetMultiplier> {
    if !monodromy.iter().all(|v| v.is_finite()) {
        return Vec::new();
    }
    sorted(monodromy.complex_eigenvalues().iter())
}

/// Complex eigenvalues as multipliers, by falling modulus (ties: rising argument): the
/// order of [`multipliers`], for a matrix of any size.
pub fn sorted<'a>(
    eigenvalues: impl IntoIterator<Item = &'a nalgebra::Complex<f64>>,
) -> Vec<FloquetMultiplier> {
    let mut mu: Vec<FloquetMultiplier> = eigenvalues
        .into_iter()
        .map(|c| FloquetMultiplier {
            modulus: c.norm(),
            argument: c.arg(),
        })
        .collect();
    mu.sort_by(|a, b| {
        b.modulus
            .total_cmp(&a.modulus)
            .then(a.argument.total_cmp(&b.argument))
    });
    mu
}

/// The largest |μ| of `multipliers` (NaN when there are none).
pub fn max_modulus(multipliers: &[FloquetMultiplier]) -> f64 {
    multipliers
        .iter()
        .map(|m| m.modulus)
        .fold(f64::NAN, f64::max)
}

/// The monodromy of the orbit under `command` through the reduced state `start`
/// (θ_b rad, Ẋ m/s, Ż m/s, θ̇_b rad/s at ψ = 0) by central differences of
/// whole-wingbeat RK4 integrations (steps_per_wingbeat steps from ψ = 0) in each reduced
/// state, relative step `eps`.
pub fn finite_difference_monodromy(
    model: &WingBody,
    command: &WingCommand,
    start: &[f64; 4],
    eps: f64,
) -> Matrix4<f64> {
    let steps = model.params().steps_per_wingbeat;
    let h = 1.0 / (command.frequency_hz * steps as f64);
    let end = |r: [f64; 4]| {
        let s = FlightState {
            body: BodyState::from_reduced(&r, 0.0, 0.0),
            wingbeat_phase: 0.0,
            positive_work: 0.0,
        };
        let b = model.integrate_steps(command, &s, h, steps).body;
        [b.pitch, b.vx, b.vz, b.pitch_rate]
    };
    let r0 = *start;
    let mut m = Matrix4::zeros();
    for k in 0..4 {
        let dk = eps * (1.0 + r0[k].abs());
        let (mut plus, mut minus) = (r0, r0);
        plus[k] += dk;
        minus[k] -= dk;
        let (a, b) = (end(plus), end(minus));
        for i in 0..4 {
            m[(i, k)] = (a[i] - b[i]) / (2.0 * dk);
        }
    }
    m
}
