//! The glue between the autopilot and the FMI framework: `impl Model for Sim`. The
//! autopilot has no continuous states: in Co-Simulation it samples at each communication
//! point, in Model Exchange at each completed integrator step, and holds its outputs in
//! between.

use batwing_fmi::fmu_state::check_inputs;
use batwing_fmi::model::SavedTimes;
use batwing_fmi::{Documentation, FmuError, Kind, Model, ModelInfo, Var};

use crate::fmu::config::Config;
use crate::fmu::saved::Saved;
use crate::fmu::sim::{Plant, Sim};

/// Model identifier: the name of the shared library in `binaries/<platform>/`.
pub const MODEL_IDENTIFIER: &str = "BatWingAutopilot";

/// First bytes of a serialised autopilot state.
pub const STATE_TAG: &[u8; 8] = b"BWAUTOP\0";

/// Version of the serialised state's layout.
pub const STATE_VERSION: u32 = 1;

/// Time resolution the autopilot needs, s (it has no internal step).
const TIME_RESOLUTION: f64 = 1e-9;

const INFO: ModelInfo = ModelInfo {
    identifier: MODEL_IDENTIFIER,
    name: "BatWingAutopilot",
    description: "Wingbeat-synchronous periodic LQR autopilot of BatWing: at each of M phase-interval starts ψk = 2πk/M of the plant's wingbeat it sets f, Θo, Θp = u* − Kk (s − s*k) − Hk (u_prev − u*) from the body state s = (θb, Ẋ, Ż, θ̇b, Z) and the command in force, and holds them until the next",
    author: "BatWing",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!(env!("CARGO_PKG_NAME"), " ", env!("CARGO_PKG_VERSION")),
    default_experiment: [0.0, 10.0, 0.001],
    state_tag: STATE_TAG,
    state_version: STATE_VERSION,
};

impl Model for Sim {
    type Config = Config;
    type Inputs = Plant;
    type Saved = Saved;

    const INFO: ModelInfo = INFO;
    const STATES: &'static [&'static str] = &[];
    const DERIVATIVES: &'static [&'static str] = &[];

    fn variables() -> &'static [Var<Self>] {
        crate::fmu::variables::variables()
    }

    fn documentation() -> Documentation {
        crate::fmu::doc::documentation()
    }

    fn default_inputs() -> Plant {
        Plant::default()
    }

    fn check_config(config: &Config) -> Result<(), FmuError> {
        if config.law.is_valid() {
            Ok(())
        } else {
            Err(FmuError::Model(
                "the law has a non-finite number or a negative authority".into(),
            ))
        }
    }

    fn check_inputs(_inputs: &Plant) -> Result<(), FmuError> {
        Ok(())
    }

    fn preview(config: &Config, inputs: Plant, time: f64) -> Self {
        Sim::new(config, inputs, time)
    }

    fn start(
        config: &Config,
        inputs: Plant,
        time: f64,
    ) -> Result<(Self, Option<String>), FmuError> {
        Ok((Sim::new(config, inputs, time), None))
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn set_time(&mut self, time: f64) {
        self.time = time;
    }

    fn inputs(&self) -> &Plant {
        &self.plant
    }

    fn set_inputs(&mut self, inputs: Plant) {
        self.plant = inputs;
    }

    fn state(&self, _i: usize) -> f64 {
        0.0
    }

    fn set_states(&mut self, _x: &[f64]) {}

    fn derivatives(&self, _dx: &mut [f64]) {}

    fn do_step(&mut self, h: f64) -> Result<(), FmuError> {
        Sim::do_step(self, h);
        Ok(())
    }

    fn completed_integrator_step(&mut self) {
        self.sample();
    }

    fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    fn time_resolution(_config: &Config) -> f64 {
        TIME_RESOLUTION
    }

    fn save(&self) -> Saved {
        Saved::of(self)
    }

    fn saved_times(saved: &Saved) -> SavedTimes {
        SavedTimes {
            time: saved.time,
            last_successful_time: saved.last_successful_time,
        }
    }

    fn check_saved(saved: &Saved, _kind: Kind) -> Result<(), FmuError> {
        check_inputs::<Sim>("plant", &saved.plant)?;
        saved.check()
    }

    fn restore(config: &Config, saved: &Saved) -> Self {
        saved.restore(config)
    }
}
