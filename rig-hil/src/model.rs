//! The glue between the rig link and the FMI framework: `impl Model for Sim`. The rig
//! has no continuous states and cannot go back in time: an FMU state can be saved (its
//! times and inputs) but not restored.

use batwing_fmi::model::SavedTimes;
use batwing_fmi::variable::StringParam;
use batwing_fmi::{Documentation, FmuError, Kind, Model, ModelInfo, Var};
use batwing_session::RigKeys;
use serde::{Deserialize, Serialize};

use crate::config::Config;
use crate::error::RigFault;
use crate::inputs::Inputs;
use crate::sim::Sim;

/// Model identifier: the name of the shared library in `binaries/<platform>/`.
pub const MODEL_IDENTIFIER: &str = "BatWingRig";

/// First bytes of a serialised BatWingRig state.
pub const STATE_TAG: &[u8; 8] = b"BWRIG\0\0\0";

/// Version of the serialised state's layout.
pub const STATE_VERSION: u32 = 1;

/// Time resolution, s (the rig's clock counts ns).
const TIME_RESOLUTION: f64 = 1e-9;

const INFO: ModelInfo = ModelInfo {
    identifier: MODEL_IDENTIFIER,
    name: "BatWingRig",
    description: "The BatWing wind-tunnel rig behind FMI: the wing command goes to the rig over Zenoh (signed, with heartbeats) and the clamped body's measured balance, crank and power come back, interpolated at each communication point",
    author: "BatWing",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!(env!("CARGO_PKG_NAME"), " ", env!("CARGO_PKG_VERSION")),
    default_experiment: [0.0, 10.0, 0.001],
    state_tag: STATE_TAG,
    state_version: STATE_VERSION,
};

/// What a saved FMU state holds: the times and the inputs (the rig itself cannot be saved).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Saved {
    /// FMU time, s.
    pub time: f64,
    /// End of the last successful step, s.
    pub last_successful_time: f64,
    /// The inputs in use.
    pub inputs: Inputs,
}

impl Model for Sim {
    type Config = Config;
    type Inputs = Inputs;
    type Saved = Saved;

    const INFO: ModelInfo = INFO;
    const STATES: &'static [&'static str] = &[];
    const DERIVATIVES: &'static [&'static str] = &[];
    /// Co-Simulation only: in Model Exchange nothing would pace the rig.
    const INTERFACES: &'static [Kind] = &[Kind::CoSimulation];

    fn variables() -> &'static [Var<Self>] {
        crate::variables::variables()
    }

    fn string_parameters() -> &'static [StringParam<Config>] {
        &crate::variables::STRING_PARAMETERS
    }

    fn documentation() -> Documentation {
        crate::doc::documentation()
    }

    fn default_inputs() -> Inputs {
        Inputs::default()
    }

    fn check_config(config: &Config) -> Result<(), FmuError> {
        RigKeys::new(&config.rig_id)
            .map(drop)
            .map_err(|e| RigFault::Setup(e.to_string()).into())
    }

    fn check_inputs(_inputs: &Inputs) -> Result<(), FmuError> {
        Ok(())
    }

    fn preview(config: &Config, inputs: Inputs, time: f64) -> Self {
        Sim::preview(config, inputs, time)
    }

    fn start(
        config: &Config,
        inputs: Inputs,
        time: f64,
    ) -> Result<(Self, Option<String>), FmuError> {
        let (sim, message) = Sim::start(config, inputs, time)?;
        Ok((sim, Some(message)))
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn set_time(&mut self, time: f64) {
        self.time = time;
    }

    fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    fn set_inputs(&mut self, inputs: Inputs) {
        self.inputs = inputs;
    }

    fn state(&self, _i: usize) -> f64 {
        0.0
    }

    fn set_states(&mut self, _x: &[f64]) {}

    fn derivatives(&self, _dx: &mut [f64]) {}

    fn do_step(&mut self, h: f64) -> Result<(), FmuError> {
        Sim::do_step(self, h)
    }

    fn completed_integrator_step(&mut self) {}

    fn terminate(&mut self) -> Result<(), FmuError> {
        Sim::terminate(self);
        Ok(())
    }

    fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    fn time_resolution(_config: &Config) -> f64 {
        TIME_RESOLUTION
    }

    fn save(&self) -> Saved {
        Saved {
            time: self.time,
            last_successful_time: self.last_successful_time,
            inputs: self.inputs,
        }
    }

    fn saved_times(saved: &Saved) -> SavedTimes {
        SavedTimes {
            time: saved.time,
            last_successful_time: saved.last_successful_time,
        }
    }

    fn check_saved(_saved: &Saved, _kind: Kind) -> Result<(), FmuError> {
        Err(FmuError::Unsupported(
            "restoring an FMU state (the rig cannot go back in time)",
        ))
    }

    fn restore(config: &Config, saved: &Saved) -> Self {
        Sim::preview(config, saved.inputs, saved.time)
    }
}
