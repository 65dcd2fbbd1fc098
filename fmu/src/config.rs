//! What a host sets before initialisation: the model parameters, the initial body state,
//! the numerics, the body mode and the trim request ([`Config`]); the inputs' start values;
//! and the checks one row of the variable table cannot make.

use batwing_model::clamped::Mount;
use batwing_model::FlightCase;
use batwing_model::{BodyState, FlightState, Params, WingCommand};
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::inputs::Inputs;

/// How the body moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BodyMode {
    /// Free longitudinal flight: X, Z, θ_b follow (9).
    Free = 0,
    /// Clamped on a balance in a wind tunnel: the body moves at the wind speed, level at the
    /// mount pitch, and never accelerates.
    Clamped = 1,
}

/// Everything a host may set before initialisation: the model parameters, the initial body
/// state, the numerics, the body mode and the trim request. SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// Morphology, aerodynamic constants and trim numerics.
    pub params: Params,
    /// Initial body state in free flight (m, rad, m/s, rad/s).
    pub initial_body: BodyState,
    /// Initial wingbeat phase ψ(0), rad.
    pub initial_wingbeat_phase: f64,
    /// Largest internal RK4 sub-step, s.
    pub step_size: f64,
    /// Free flight or clamped body.
    pub body_mode: BodyMode,
    /// Wind speed (m/s) and mount pitch (rad) of the clamped mode.
    pub mount: Mount,
    /// At initialisation, trim and start on the periodic orbit.
    pub start_on_trim: bool,
    /// Trim: forward speed, m/s.
    pub trim_speed: f64,
    /// Trim: twist ratio ξ.
    pub trim_twist: f64,
    /// Trim: fold amplitude Σ, rad.
    pub trim_fold: f64,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            params: Params::default(),
            initial_body: BodyState {
                vx: 5.0,
                ..BodyState::default()
            },
            initial_wingbeat_phase: 0.0,
            step_size: 1e-3,
            body_mode: BodyMode::Free,
            mount: Mount {
                wind_speed: 5.0,
                pitch: 0.0,
            },
            start_on_trim: false,
            trim_speed: 5.0,
            trim_twist: 1.0,
            trim_fold: 45f64.to_radians(),
        }
    }
}

/// The inputs' start values: [`default_command`] and no disturbance.
pub fn default_inputs() -> Inputs {
    default_command().into()
}

/// The wing command's start values (before any trim): f = 8 Hz, Θ_p = 0, Θ_o = 0.1 rad,
/// flat wing, no fold.
pub fn default_command() -> WingCommand {
    WingCommand {
        frequency_hz: 8.0,
        pitch_phase: 0.0,
        pitch_offset: 0.1,
        twist_ratio: 1.0,
        fold_amplitude: 0.0,
    }
}

impl Config {
    /// Checks what one row of the variable table cannot say (each row's range is checked
    /// by the framework first): the model's cross-checks, such as wing mass below total
    /// mass, and the trim case when `start_on_trim` is set.
    pub fn check(&self) -> Result<(), SimError> {
        self.params.validate()?;
        self.mount.validate()?;
        if self.start_on_trim {
            self.trim_case().validate()?;
        }
        Ok(())
    }

    /// The trim case `start_on_trim` asks for: level flight at the trim speed, twist and
    /// fold.
    pub fn trim_case(&self) -> FlightCase {
        FlightCase::level(self.trim_speed, self.trim_twist, self.trim_fold)
    }

    /// The state the simulation starts from when no trim is asked for.
    pub fn initial_state(&self) -> FlightState {
        let body = match self.body_mode {
            BodyMode::Free => self.initial_body,
            BodyMode::Clamped => self.mount.body(),
        };
        FlightState {
            body,
            wingbeat_phase: self.initial_wingbeat_phase,
            positive_work: 0.0,
        }
    }
}
