//! The glue between the BatWing simulation and the FMI framework: `impl Model for Sim`
//! (what modelDescription.xml says of BatWing, its variable table, its checks, its step,
//! its derivatives and its saved state).

use batwing_fmi::fmu_state::check_inputs;
use batwing_fmi::model::SavedTimes;
use batwing_fmi::{Documentation, FmuError, Kind, Model, ModelInfo, Var};
use batwing_model::{FlightState, WingBody};

use crate::config::{default_inputs, Config};
use crate::inputs::Inputs;
use crate::saved::Saved;
use crate::sim::{Sim, DERIVATIVE_NAMES, STATE_NAMES};

/// Model identifier: the name of the shared library in `binaries/<platform>/`.
pub const MODEL_IDENTIFIER: &str = "BatWing";

/// First bytes of a serialised BatWing state.
pub const STATE_TAG: &[u8; 8] = b"BATWING\0";

/// Version of the serialised state's layout.
pub const STATE_VERSION: u32 = 2;

/// What modelDescription.xml says of BatWing.
const INFO: ModelInfo = ModelInfo {
    identifier: MODEL_IDENTIFIER,
    name: "BatWing",
    description: "Bat-scale flapping-wing robot with wing twist and fold: two prescribed wings (flap, pitch, linear twist, handwing fold), quasi-steady blade elements, free longitudinal body (or clamped in a wind tunnel)",
    author: "BatWing",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!(env!("CARGO_PKG_NAME"), " ", env!("CARGO_PKG_VERSION")),
    default_experiment: [0.0, 1.0, 0.001],
    state_tag: STATE_TAG,
    state_version: STATE_VERSION,
};

impl Model for Sim {
    type Config = Config;
    type Inputs = Inputs;
    type Saved = Saved;

    const INFO: ModelInfo = INFO;
    const STATES: &'static [&'static str] = &STATE_NAMES;
    const DERIVATIVES: &'static [&'static str] = &DERIVATIVE_NAMES;
    /// The states start from the settings (x0 … or the trim), never from the inputs.
    const STATES_START_FROM_INPUTS: bool = false;

    fn variables() -> &'static [Var<Self>] {
        crate::variables::variables()
    }

    fn documentation() -> Documentation {
        crate::doc::documentation()
    }

    fn default_inputs() -> Inputs {
        default_inputs()
    }

    fn check_config(config: &Config) -> Result<(), FmuError> {
        Ok(config.check()?)
    }

    fn check_inputs(inputs: &Inputs) -> Result<(), FmuError> {
        Ok(inputs.validate()?)
    }

    fn preview(config: &Config, inputs: Inputs, time: f64) -> Self {
        let model = WingBody::new(config.params.clone());
        Sim::from_parts(config, model, time, config.initial_state(), inputs)
    }

    fn start(
        config: &Config,
        inputs: Inputs,
        time: f64,
    ) -> Result<(Self, Option<String>), FmuError> {
        let sim = Sim::start(config, inputs, time)?;
        let message = config.start_on_trim.then(|| {
            let c = sim.inputs.command;
            format!(
                "trimmed at {} m/s: f = {} Hz, Θp = {} rad, Θo = {} rad; start state {:?}",
                config.trim_speed, c.frequency_hz, c.pitch_phase, c.pitch_offset, sim.state
            )
        });
        Ok((sim, message))
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn set_time(&mut self, time: f64) {
        self.time = time;
        self.invalidate();
    }

    fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    fn set_inputs(&mut self, inputs: Inputs) {
        self.inputs = inputs;
        self.invalidate();
    }

    fn state(&self, i: usize) -> f64 {
        self.state.to_array()[i]
    }

    fn set_states(&mut self, x: &[f64]) {
        let mut a = [0.0; batwing_model::integrate::STATE_LEN];
        a.copy_from_slice(x);
        self.state = FlightState::from_array(a);
        self.invalidate();
    }

    fn derivatives(&self, dx: &mut [f64]) {
        dx.copy_from_slice(&self.derivative_at(&self.state));
    }

    fn do_step(&mut self, h: f64) -> Result<(), FmuError> {
        Ok(Sim::do_step(self, h)?)
    }

    fn completed_integrator_step(&mut self) {
        Sim::completed_integrator_step(self);
    }

    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        Ok(self.directional(unknowns, knowns, seed, out)?)
    }

    fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    fn time_resolution(config: &Config) -> f64 {
        config.step_size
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

    fn check_saved(saved: &Saved, kind: Kind) -> Result<(), FmuError> {
        check_inputs::<Sim>("inputs", &saved.inputs)?;
        saved.check(kind)
    }

    fn restore(config: &Config, saved: &Saved) -> Self {
        saved.restore(config)
    }
}
