//! A saved FMU state of an FMI 2.0 instance: its mode, settings and inputs, and what the
//! model saves of its running simulation. Its bytes are [`crate::fmu_state`]'s format.

use serde::{Deserialize, Serialize};

use super::mode::Mode;
use crate::error::FmuError;
use crate::fmu_state::{self, finite, refuse, stop_tolerance};
use crate::model::{validate_config, Kind, Model, SavedTimes};

/// A saved FMU state: everything that evolves, plus the settings.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Snapshot<M: Model> {
    /// The instance's state.
    pub mode: Mode,
    /// The settings.
    pub config: M::Config,
    /// The inputs as set before initialisation.
    pub inputs: M::Inputs,
    /// Start time from fmi2SetupExperiment, s.
    pub start_time: f64,
    /// Stop time from fmi2SetupExperiment, s.
    pub stop_time: Option<f64>,
    /// Whether the simulation reflects the settings (initialisation has run on them).
    pub started: bool,
    /// What the model saves of its simulation.
    pub sim: M::Saved,
}

impl<M: Model> PartialEq for Snapshot<M> {
    fn eq(&self, other: &Self) -> bool {
        self.mode == other.mode
            && self.config == other.config
            && self.inputs == other.inputs
            && self.start_time == other.start_time
            && self.stop_time == other.stop_time
            && self.started == other.started
            && self.sim == other.sim
    }
}

impl<M: Model> std::fmt::Debug for Snapshot<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Snapshot")
            .field("mode", &self.mode)
            .field("config", &self.config)
            .field("inputs", &self.inputs)
            .field("start_time", &self.start_time)
            .field("stop_time", &self.stop_time)
            .field("started", &self.started)
            .field("sim", &self.sim)
            .finish()
    }
}

impl<M: Model> Snapshot<M> {
    /// Checks every field before an instance of `kind` takes the state: a mode this
    /// interface type has, the settings as fmi2SetReal and initialisation check them, the
    /// inputs, finite times, then the model's part ([`Model::check_saved`]). The error
    /// names the first field refused.
    pub fn validate(&self, kind: Kind) -> Result<(), FmuError> {
        self.check_mode(kind)?;
        validate_config::<M>(&self.config).map_err(|e| refuse("config", e))?;
        fmu_state::check_inputs::<M>("inputs", &self.inputs)?;
        finite("start_time", self.start_time)?;
        if let Some(stop) = self.stop_time {
            if !(stop.is_finite() && stop >= self.start_time) {
                return Err(refuse(
                    "stop_time",
                    format_args!("{stop} is not finite and ≥ start_time"),
                ));
            }
        }
        let before_start = matches!(self.mode, Mode::Instantiated | Mode::InitializationMode);
        if !before_start && !self.started {
            return Err(refuse(
                "started",
                format_args!("false in {}", self.mode.name()),
            ));
        }
        self.check_times(kind, before_start)?;
        M::check_saved(&self.sim, kind)
    }

    /// Checks the simulation's times: each a time an instance may hold
    /// ([`fmu_state::check_time`]); before initialisation both the start time; in
    /// Co-Simulation the time not past the stop time and the last successful time equal to it
    /// (every step ends with both equal).
    fn check_times(&self, kind: Kind, before_start: bool) -> Result<(), FmuError> {
        let SavedTimes {
            time,
            last_successful_time: last,
        } = M::saved_times(&self.sim);
        let resolution = M::time_resolution(&self.config);
        let check = |name, t| {
            fmu_state::check_time(name, t, self.start_time, resolution)
                .map_err(|e| FmuError::BadState(e.to_string()))
        };
        check("time", time)?;
        check("last_successful_time", last)?;
        if before_start && (time != self.start_time || last != self.start_time) {
            return Err(refuse(
                "time",
                format_args!(
                    "{time} s (last successful {last} s) in {}, where both are the start time {} s",
                    self.mode.name(),
                    self.start_time
                ),
            ));
        }
        if let Some(stop) = self.stop_time {
            if kind == Kind::CoSimulation && time > stop + stop_tolerance(stop) {
                return Err(refuse(
                    "time",
                    format_args!("{time} s is past the stop time {stop} s"),
                ));
            }
        }
        if kind == Kind::CoSimulation && last != time {
            return Err(refuse(
                "last_successful_time",
                format_args!(
                    "{last} s differs from the time {time} s (a Co-Simulation step ends with both equal)"
                ),
            ));
        }
        Ok(())
    }

    /// Refuses a state saved in Fatal or in a mode of the other interface type.
    fn check_mode(&self, kind: Kind) -> Result<(), FmuError> {
        let kind_ok = match self.mode {
            Mode::Fatal => return Err(refuse("mode", "the state was saved in Fatal")),
            Mode::StepComplete | Mode::StepFailed => kind == Kind::CoSimulation,
            Mode::EventMode | Mode::ContinuousTimeMode => kind == Kind::ModelExchange,
            _ => true,
        };
        if kind_ok {
            Ok(())
        } else {
            Err(refuse(
                "mode",
                format_args!(
                    "saved in {} by an instance of the other interface type",
                    self.mode.name()
                ),
            ))
        }
    }

    /// Serialises: the model's tag, the version (u32 little-endian), then the postcard
    /// encoding.
    pub fn to_bytes(&self) -> Vec<u8> {
        fmu_state::encode(&M::INFO, self)
    }

    /// Deserialises, refusing a wrong tag, version or length (the fields are checked by
    /// [`Snapshot::validate`]).
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, FmuError> {
        fmu_state::decode(&M::INFO, bytes)
    }
}
