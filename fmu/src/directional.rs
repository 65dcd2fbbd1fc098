//! fmi2GetDirectionalDerivative of BatWing.fmu: exact derivatives of the outputs and the
//! state derivatives along a seed over the inputs and the states, by forward-mode automatic
//! differentiation through the model's right-hand side (`batwing_model::tangent`, one pass
//! of `num-dual`'s dual numbers per call, whatever the number of unknowns).

use batwing_model::tangent::{evaluate, Evaluation, Knowns};
use num_dual::Dual64;

use crate::error::SimError;
use crate::inputs::Inputs;
use crate::sim::{segment_at, Sim};
use crate::variables::{variables, Access};

/// The input names in [`Knowns`] order: the command, then the disturbance.
const INPUT_NAMES: [&str; 10] = [
    "frequency",
    "pitch_phase",
    "pitch_offset",
    "twist_ratio",
    "fold_amplitude",
    "gust_vx",
    "gust_vz",
    "external_force_x",
    "external_force_z",
    "external_pitch_moment",
];

/// The inputs as the knowns' values.
fn input_values(i: &Inputs) -> [f64; 10] {
    let (c, d) = (&i.command, &i.disturbance);
    [
        c.frequency_hz,
        c.pitch_phase,
        c.pitch_offset,
        c.twist_ratio,
        c.fold_amplitude,
        d.gust_vx,
        d.gust_vz,
        d.external_force_x,
        d.external_force_z,
        d.external_pitch_moment,
    ]
}

impl Sim {
    /// The seeds over the 10 inputs and the 8 states, summed per known (a known listed
    /// twice counts twice).
    fn seeds(knowns: &[u32], seed: &[f64]) -> ([f64; 10], [f64; 8]) {
        let (mut inputs, mut states) = ([0.0; 10], [0.0; 8]);
        for (&vr, &s) in knowns.iter().zip(seed) {
            let v = &variables()[vr as usize];
            if let Access::State(i) = v.access {
                states[i] += s;
            } else if let Some(k) = INPUT_NAMES.iter().position(|n| *n == v.name) {
                inputs[k] += s;
            }
        }
        (inputs, states)
    }

    /// The directional derivative of `unknowns` along `seed` over `knowns` (value
    /// references checked by the framework), into `out`.
    pub fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), SimError> {
        let (di, ds) = Self::seeds(knowns, seed);
        let x = input_values(&self.inputs);
        let s = self.state.to_array();
        let k = Knowns {
            command: std::array::from_fn(|j| Dual64::new(x[j], di[j])),
            disturbance: std::array::from_fn(|j| Dual64::new(x[5 + j], di[5 + j])),
            state: std::array::from_fn(|j| Dual64::new(s[j], ds[j])),
        };
        let held = match self.body_mode {
            crate::config::BodyMode::Free => None,
            crate::config::BodyMode::Clamped => Some(&self.mount),
        };
        let e = evaluate(&self.model, held, &k);
        for (o, &vr) in out.iter_mut().zip(unknowns) {
            let v = &variables()[vr as usize];
            *o = match v.access {
                Access::State(i) => ds[i],
                _ => self.tangent_of(v.name, &e, ds[6])?,
            };
        }
        Ok(())
    }

    /// The derivative part of the computed variable `name` in the evaluation `e`
    /// (`phase_seed` is the seed on ψ).
    fn tangent_of(
        &self,
        name: &str,
        e: &Evaluation<Dual64>,
        phase_seed: f64,
    ) -> Result<f64, SimError> {
        let p = self.model.params();
        let weight = p.weight();
        let (q, tq) = (segment_at(0.25, p.segments), segment_at(0.75, p.segments));
        let el = &e.elements;
        Ok(match name {
            "lift" => e.aero_force[1].eps / weight,
            "thrust" => e.aero_force[0].eps / weight,
            "lift_quarter" => el[q].force_z.eps / weight,
            "thrust_quarter" => el[q].force_x.eps / weight,
            "aoa_quarter" => el[q].alpha.eps,
            "lift_three_quarter" => el[tq].force_z.eps / weight,
            "thrust_three_quarter" => el[tq].force_x.eps / weight,
            "aoa_three_quarter" => el[tq].alpha.eps,
            "flap_angle" => e.angles[0].eps,
            "pitch_angle" => e.angles[1].eps,
            "fold_angle" => e.angles[2].eps,
            "joint_torque" => e.flap_torque.eps,
            "power" => e.power.eps,
            "fold_power" => e.fold_power.eps,
            // Taken over whole wingbeats: constant between boundaries.
            "mean_positive_power" | "cost_of_transport" => 0.0,
            // ψ wrapped: the identity between wraps.
            "wingbeat_phase" => phase_seed,
            "ax" => e.derivative[3].eps,
            "az" => e.derivative[4].eps,
            "pitch_accel" => e.derivative[5].eps,
            "phase_rate" => e.derivative[6].eps,
            "positive_power" => e.derivative[7].eps,
            other => return Err(SimError::NoDerivative(other.to_string())),
        })
    }
}
