//! What a saved FMU state holds of a running BatWing simulation, and its checks (the
//! framework checks the settings, the inputs and the times around it).

use std::f64::consts::TAU;

use batwing_fmi::fmu_state::{finite, refuse};
use batwing_fmi::{FmuError, Kind};
use batwing_model::FlightState;
use serde::{Deserialize, Serialize};

use crate::config::Config;
use crate::inputs::Inputs;
use crate::sim::{Sim, STATE_NAMES};
use crate::wingbeat::{next_boundary, Wingbeat};

/// The evolving part of a [`Sim`]: time, state, inputs in use and the wingbeat averages.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Saved {
    /// Simulated time, s.
    pub time: f64,
    /// [X, Z, θ_b, Ẋ, Ż, θ̇_b, ψ, ∫P⁺dt].
    pub state: FlightState,
    /// The inputs in use.
    pub inputs: Inputs,
    /// Wingbeat averages.
    pub wingbeat: Wingbeat,
    /// Time and state at the last completed step (model exchange's wingbeat tracking).
    pub last_step: (f64, FlightState),
    /// End time of the last successful communication step, s.
    pub last_successful_time: f64,
}

impl Saved {
    /// The saved part of `sim`.
    pub fn of(sim: &Sim) -> Self {
        Self {
            time: sim.time,
            state: sim.state,
            inputs: sim.inputs,
            wingbeat: sim.wingbeat,
            last_step: sim.last_step,
            last_successful_time: sim.last_successful_time,
        }
    }

    /// The simulation it was saved from, with the settings `config`.
    pub fn restore(&self, config: &Config) -> Sim {
        let model = batwing_model::WingBody::new(config.params.clone());
        let mut sim = Sim::from_parts(config, model, self.time, self.state, self.inputs);
        sim.wingbeat = self.wingbeat;
        sim.last_step = self.last_step;
        sim.last_successful_time = self.last_successful_time;
        sim
    }

    /// Checks the states (finite), in Co-Simulation a phase within a wingbeat and the last
    /// step at the current time and state (every step ends there), and the wingbeat tracker
    /// consistent with the phase (the framework checks the time and the last successful
    /// time; the caller the inputs in use). The error names the field.
    pub fn check(&self, kind: Kind) -> Result<(), FmuError> {
        check_flight_state("state", &self.state)?;
        finite("last_step.time", self.last_step.0)?;
        check_flight_state("last_step.state", &self.last_step.1)?;
        if kind == Kind::CoSimulation {
            self.check_co_simulation()?;
        }
        self.check_wingbeat()
    }

    /// What holds after every Co-Simulation step: ψ within a wingbeat, the last step at the
    /// current time and state.
    fn check_co_simulation(&self) -> Result<(), FmuError> {
        if self.state.wingbeat_phase.abs() > 2.0 * TAU {
            return Err(refuse(
                "state.phase",
                format_args!(
                    "{} rad; Co-Simulation keeps ψ within a wingbeat of [0, 2π)",
                    self.state.wingbeat_phase
                ),
            ));
        }
        if self.last_step != (self.time, self.state) {
            return Err(refuse(
                "last_step",
                format_args!(
                    "at {} s differs from the time {} s and its state (a Co-Simulation step ends on both)",
                    self.last_step.0, self.time
                ),
            ));
        }
        Ok(())
    }

    /// Checks the wingbeat tracker: finite, non-negative averages, and its next boundary
    /// within one of the phase's.
    fn check_wingbeat(&self) -> Result<(), FmuError> {
        let w = &self.wingbeat;
        if let Some((t, x, work)) = w.start {
            finite("wingbeat.start.time", t)?;
            finite("wingbeat.start.x", x)?;
            finite("wingbeat.start.work", work)?;
        }
        for (name, v) in [
            ("wingbeat.mean_positive_power", w.mean_positive_power),
            ("wingbeat.cost_of_transport", w.cost_of_transport),
            ("wingbeat.period", w.period),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(refuse(name, format_args!("{v} is not finite and ≥ 0")));
            }
        }
        finite("wingbeat.mean_speed", w.mean_speed)?;
        let expected = next_boundary(self.state.wingbeat_phase);
        if w.next.abs_diff(expected) > 1 {
            return Err(refuse(
                "wingbeat.next",
                format_args!(
                    "{} for a phase of {} rad (expected {expected} ± 1)",
                    w.next, self.state.wingbeat_phase
                ),
            ));
        }
        Ok(())
    }
}

/// Checks a saved flight state, the field `field`: every component finite.
fn check_flight_state(field: &str, s: &FlightState) -> Result<(), FmuError> {
    for (name, v) in STATE_NAMES.iter().zip(s.to_array()) {
        finite(&format!("{field}.{name}"), v)?;
    }
    Ok(())
}
