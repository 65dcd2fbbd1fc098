//! The autopilot's design about one trimmed orbit: trim the case, linearise the wingbeat
//! map there (the open loop), design the periodic law ([`crate::periodic`]), check the
//! closed loop, and keep it all as a [`Design`] (the
//! JSON file `batwing autopilot design` writes and the FMU's parameters come from).

use std::path::Path;

use batwing_model::floquet::{self, FloquetMultiplier};
use batwing_model::trim::trim;
use batwing_model::{FlightCase, Params, WingBody};
use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};

use crate::error::DesignError;
use crate::law::Law;
use crate::map::{Held, Reduced, WingbeatMap, INPUT_LEN, STATE_LEN};
use crate::periodic::{periodic_design, refuse_unstable};
pub use crate::weights::{Weights, DEFAULT_HOST_STEP, DEFAULT_INTERVALS, DIFFERENCE_STEP};

/// A matrix as rows, for the file.
pub type Rows<const R: usize, const C: usize> = [[f64; C]; R];

/// The autopilot designed about one trimmed orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// The trimmed case.
    pub case: FlightCase,
    /// The model parameters of the trim (the plant's in the system).
    pub params: Params,
    /// The LQR's weights.
    pub weights: Weights,
    /// The law the autopilot runs (gain, trim, authority).
    pub law: Law,
    /// A = ∂s⁺/∂s of the wingbeat map at the trim.
    pub state_matrix: Rows<STATE_LEN, STATE_LEN>,
    /// B = ∂s⁺/∂u at the trim.
    pub input_matrix: Rows<STATE_LEN, INPUT_LEN>,
    /// The trim's own Floquet multipliers (the 4×4 monodromy of θ_b, Ẋ, Ż, θ̇_b).
    pub orbit_multipliers: Vec<FloquetMultiplier>,
    /// Multipliers of A (the orbit's and Z's 1), by falling modulus.
    pub open_loop: Vec<FloquetMultiplier>,
    /// The closed loop's multipliers over one wingbeat (the state s and the command in
    /// force, 5 + 3), by falling modulus; every |μ| < 1.
    pub closed_loop: Vec<FloquetMultiplier>,
}

/// Eigenvalues of `m` by falling modulus (ties: rising argument).
pub fn multipliers(m: &SMatrix<f64, STATE_LEN, STATE_LEN>) -> Vec<FloquetMultiplier> {
    floquet::sorted(m.complex_eigenvalues().iter())
}

fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Rows<R, C> {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// Designs the autopilot for `case` with `params` (the FMU's trim: the same atlas trim)
/// and `weights`; refuses a closed loop that is not stable.
pub fn design(
    params: &Params,
    case: &FlightCase,
    weights: &Weights,
) -> Result<Design, DesignError> {
    weights.validate()?;
    case.validate()?;
    let result = trim(params, case)?;
    let orbit = result.orbit.ok_or_else(|| DesignError::NoTrim {
        speed: case.speed,
        twist: case.twist_ratio,
        fold_deg: case.fold_amplitude.to_degrees(),
        why: result.stop_reason.describe().into(),
    })?;
    let model = WingBody::new(params.clone());
    let c = orbit.command;
    let map = WingbeatMap::new(model.clone(), c.twist_ratio, c.fold_amplitude);
    let r = orbit.initial_reduced();
    let s = Reduced::new(r[0], r[1], r[2], r[3], 0.0);
    let u = Held::new(c.frequency_hz, c.pitch_offset, c.pitch_phase);
    let (a, b) = map
        .linearise(&s, &u, DIFFERENCE_STEP)
        .ok_or(DesignError::NonFiniteMap)?;
    let (law, closed_loop) = periodic_design(&model, &orbit, weights)?;
    Ok(Design {
        case: *case,
        params: params.clone(),
        weights: *weights,
        law,
        state_matrix: rows(&a),
        input_matrix: rows(&b),
        orbit_multipliers: orbit.multipliers.clone(),
        open_loop: multipliers(&a),
        closed_loop,
    })
}

impl Design {
    /// The largest closed-loop |μ|.
    pub fn max_closed_loop(&self) -> f64 {
        self.closed_loop
            .iter()
            .map(|m| m.modulus)
            .fold(0.0, f64::max)
    }

    /// Writes the design as pretty JSON to `path`.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let text = serde_json::to_string_pretty(self).map_err(std::io::Error::other)?;
        std::fs::write(path, text + "\n")
    }

    /// Reads a design written by [`Design::write`], refusing one whose law is not finite
    /// or whose closed loop is not stable.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let d: Design =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        if !d.law.is_valid() {
            return Err(format!(
                "{}: the law has a non-finite number or a negative authority",
                path.display()
            ));
        }
        refuse_unstable(&d.closed_loop).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On the real 5 m/s trim: the open loop (no gain) is refused, the LQR's loop is not.
    #[test]
    fn an_unstable_loop_is_refused_and_the_design_is_stable() {
        let case = FlightCase::level(5.0, 1.0, 45f64.to_radians());
        let d = design(&Params::default(), &case, &Weights::default()).unwrap();
        let a = SMatrix::<f64, STATE_LEN, STATE_LEN>::from_fn(|i, j| d.state_matrix[i][j]);
        let open = refuse_unstable(&multipliers(&a));
        assert!(
            matches!(open, Err(DesignError::Unstable { max_modulus }) if max_modulus > 1.2),
            "{open:?}"
        );
        refuse_unstable(&d.closed_loop).unwrap();
        assert_eq!(d.closed_loop.len(), 8, "the state and the command in force");
        assert!(
            (d.open_loop[0].modulus - d.orbit_multipliers[0].modulus).abs() < 1e-4,
            "A's own multiplier is the orbit's: {:?} / {:?}",
            d.open_loop,
            d.orbit_multipliers
        );
        let dir = std::env::temp_dir().join(format!("batwing-design-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("d.json");
        d.write(&path).unwrap();
        // serde_json's parser may differ from the written number in the last bit.
        let back = Design::read(&path).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * a.abs().max(b.abs()).max(1.0);
        let (g, h) = (
            back.law.gain.concat().concat(),
            d.law.gain.concat().concat(),
        );
        assert!(
            g.iter().zip(&h).all(|(a, b)| close(*a, *b)),
            "{g:?} / {h:?}"
        );
        let mut bad = d.clone();
        bad.closed_loop[0].modulus = 1.5;
        bad.write(&path).unwrap();
        assert!(Design::read(&path).unwrap_err().contains("not stable"));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_weight_of_zero_is_refused() {
        let mut w = Weights::default();
        w.input[1] = 0.0;
        assert!(matches!(
            w.validate(),
            Err(DesignError::Weight {
                name: "pitch_offset",
                ..
            })
        ));
    }
}
