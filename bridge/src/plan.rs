//! Plans: the kinematics to fly over time (one trim, or TOML `[[step]]` tables), each step
//! trimmed by the model into the motor and servo commands the bridge sends.

use std::path::Path;

use batwing_model::{trim::trim, FlightCase};
use batwing_model::{Params, WingCommand};
use batwing_protocol::safety::ServoWave;
use serde::{Deserialize, Serialize};

use crate::error::BridgeError;

/// One step of a plan: from `at` seconds on, fly the trim of (speed, twist, fold).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanStep {
    /// Start of the step, s from the start of the run.
    pub at: f64,
    /// Flight speed of the trim, m/s.
    pub speed: f64,
    /// Twist ratio ξ.
    pub twist: f64,
    /// Fold amplitude Σ, degrees.
    pub fold: f64,
    /// Motor ramp to the step's frequency, Hz/s.
    #[serde(default = "default_ramp")]
    pub ramp: f64,
}

fn default_ramp() -> f64 {
    10.0
}

/// A schedule of kinematics over time (TOML: `[[step]]` tables).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The steps, in time order.
    pub step: Vec<PlanStep>,
}

impl Plan {
    /// One step at t = 0.
    pub fn single(speed: f64, twist: f64, fold_deg: f64, ramp: f64) -> Self {
        Self {
            step: vec![PlanStep {
                at: 0.0,
                speed,
                twist,
                fold: fold_deg,
                ramp,
            }],
        }
    }

    /// Reads a TOML plan.
    pub fn from_file(path: &Path) -> Result<Self, BridgeError> {
        let err = |m: String| BridgeError::Plan {
            path: path.display().to_string(),
            message: m,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        let mut plan: Plan = toml::from_str(&text).map_err(|e| err(e.to_string()))?;
        if plan.step.is_empty() {
            return Err(err("no [[step]]".into()));
        }
        plan.step.sort_by(|a, b| a.at.total_cmp(&b.at));
        Ok(plan)
    }
}

/// A plan step with its trimmed command and prediction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrimmedStep {
    /// The step.
    pub step: PlanStep,
    /// The trimmed command.
    #[serde(skip)]
    pub command: WingCommand,
    /// Flapping frequency of the trim, Hz.
    pub frequency_hz: f64,
    /// Pitch phase Θ_p, rad.
    pub pitch_phase: f64,
    /// Pitch offset Θ_o, rad.
    pub pitch_offset: f64,
}

/// Trims every step of a plan with the default model parameters.
pub fn trim_plan(plan: &Plan) -> Result<Vec<TrimmedStep>, BridgeError> {
    let params = Params::default();
    plan.step
        .iter()
        .map(|s| {
            let r = trim(
                &params,
                &FlightCase::level(s.speed, s.twist, s.fold.to_radians()),
            )?;
            let cmd = r.command().ok_or(BridgeError::NoTrim {
                speed: s.speed,
                twist: s.twist,
                fold_deg: s.fold,
            })?;
            Ok(TrimmedStep {
                step: *s,
                command: cmd,
                frequency_hz: cmd.frequency_hz,
                pitch_phase: cmd.pitch_phase,
                pitch_offset: cmd.pitch_offset,
            })
        })
        .collect()
}

/// The servo waveform of a trimmed command (root pitch amplitude from the model's Θ_r).
pub fn servo_wave(cmd: &WingCommand) -> ServoWave {
    ServoWave {
        pitch_amplitude: Params::default().pitch_amplitude as f32,
        pitch_phase: cmd.pitch_phase as f32,
        pitch_offset: cmd.pitch_offset as f32,
        twist_ratio: cmd.twist_ratio as f32,
    }
}
