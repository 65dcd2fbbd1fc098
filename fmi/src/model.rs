//! What a model crate implements to become an FMU: the [`Model`] trait (its variables, its
//! settings and inputs, its step, its derivatives and its saved state) and [`ModelInfo`]
//! (what modelDescription.xml says of it). The framework does the rest: the C functions,
//! the call sequence, the logger, get/set through the variable table, the FMU-state bytes.

use std::fmt::Debug;

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::FmuError;
use crate::variable::{Access, StringParam, Variable};

/// The interface type an instance was created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Model Exchange: the host integrates the states.
    ModelExchange,
    /// Co-Simulation: the FMU integrates between communication points.
    CoSimulation,
}

impl Kind {
    /// The interface type's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Kind::ModelExchange => "Model Exchange",
            Kind::CoSimulation => "Co-Simulation",
        }
    }
}

/// What modelDescription.xml and the saved FMU states say of a model.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// Model identifier: the name of the shared library in `binaries/<platform>/`.
    pub identifier: &'static str,
    /// `modelName`.
    pub name: &'static str,
    /// `description`: what the model is, one sentence.
    pub description: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `version` of the model.
    pub version: &'static str,
    /// `generationTool`: the crate and version that wrote the FMU.
    pub generation_tool: &'static str,
    /// DefaultExperiment: start time, stop time and step size, s.
    pub default_experiment: [f64; 3],
    /// First bytes of a serialised FMU state.
    pub state_tag: &'static [u8; 8],
    /// Version of the serialised state's layout (a little-endian u32 after the tag).
    pub state_version: u32,
}

/// The model's parts of its documentation page (the framework adds the title, the GUID,
/// the platforms, the refusal and variable tables).
#[derive(Debug, Clone, Default)]
pub struct Documentation {
    /// HTML paragraphs after the title: what the model is and how it runs.
    pub intro_html: String,
    /// Sections after the platforms: (heading, HTML body).
    pub sections: Vec<(String, String)>,
    /// What each refusal says and means: (message, meaning), Markdown inline code in
    /// backticks and **bold**.
    pub refusals: &'static [(&'static str, &'static str)],
}

/// The times a saved state holds of its simulation ([`Model::saved_times`]), s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SavedTimes {
    /// Simulated time, s.
    pub time: f64,
    /// End time of the last successful communication step, s (what Co-Simulation's
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)` reads).
    pub last_successful_time: f64,
}

/// A variable of model `M`.
pub type Var<M> = Variable<<M as Model>::Config, <M as Model>::Inputs, M>;

/// A model run by the framework. `Self` is the running simulation of one instance.
pub trait Model: Clone + Sized + 'static {
    /// Everything a host may set before initialisation (the parameters).
    type Config: Clone + PartialEq + Default + Debug + Serialize + DeserializeOwned;
    /// The inputs, settable at any communication point.
    type Inputs: Copy + PartialEq + Debug + Serialize + DeserializeOwned;
    /// What a saved FMU state holds of the running simulation (time, state, inputs in use).
    type Saved: Clone + PartialEq + Debug + Serialize + DeserializeOwned;

    /// What modelDescription.xml says of the model.
    const INFO: ModelInfo;
    /// Names of the continuous states, in state-vector order.
    const STATES: &'static [&'static str];
    /// Names of the state derivatives, in state order.
    const DERIVATIVES: &'static [&'static str];
    /// Whether the continuous states' start values may depend on the inputs set before
    /// initialisation (the initial unknowns' dependencies then list them); true unless the
    /// model says otherwise.
    const STATES_START_FROM_INPUTS: bool = true;

    /// The interface types the FMU provides: modelDescription.xml declares these and
    /// fmi2Instantiate refuses the others. Both unless the model says otherwise.
    const INTERFACES: &'static [Kind] = &[Kind::ModelExchange, Kind::CoSimulation];

    /// Every variable, in value-reference order.
    fn variables() -> &'static [Var<Self>];
    /// The String parameters, in value-reference order after [`Model::variables`]; none
    /// unless the model says otherwise.
    fn string_parameters() -> &'static [StringParam<Self::Config>] {
        &[]
    }
    /// The model's parts of its documentation page.
    fn documentation() -> Documentation;
    /// The inputs' start values.
    fn default_inputs() -> Self::Inputs;
    /// What one row of the variable table cannot check of the settings (each row's range is
    /// checked before).
    fn check_config(config: &Self::Config) -> Result<(), FmuError>;
    /// What one row cannot check of the inputs.
    fn check_inputs(inputs: &Self::Inputs) -> Result<(), FmuError>;

    /// The simulation as the settings describe it, unchecked: what get reads before
    /// initialisation.
    fn preview(config: &Self::Config, inputs: Self::Inputs, time: f64) -> Self;
    /// The simulation at initialisation from checked settings (the rows and
    /// [`Model::check_config`]), with the work it asks for (a trim). Returns it and a
    /// message for the `logEvents` category, if any.
    fn start(
        config: &Self::Config,
        inputs: Self::Inputs,
        time: f64,
    ) -> Result<(Self, Option<String>), FmuError>;

    /// Simulated time, s.
    fn time(&self) -> f64;
    /// Model Exchange: sets the time, s.
    fn set_time(&mut self, time: f64);
    /// The inputs in use.
    fn inputs(&self) -> &Self::Inputs;
    /// Replaces the inputs in use (checked before).
    fn set_inputs(&mut self, inputs: Self::Inputs);
    /// Component `i` of the continuous state.
    fn state(&self, i: usize) -> f64;
    /// Model Exchange: sets the continuous state (its length and finiteness checked).
    fn set_states(&mut self, x: &[f64]);
    /// Model Exchange: the derivatives of the continuous state at the current time.
    fn derivatives(&self, dx: &mut [f64]);
    /// Co-Simulation: one communication step of `h` s (h > 0, finite, checked).
    fn do_step(&mut self, h: f64) -> Result<(), FmuError>;
    /// Model Exchange: the host accepted the current time and state as a completed step.
    fn completed_integrator_step(&mut self);
    /// fmi2Terminate: the simulation is over; the model releases what it holds outside
    /// itself (a connection, a device). Called once per started simulation; nothing unless
    /// the model says otherwise.
    fn terminate(&mut self) -> Result<(), FmuError> {
        Ok(())
    }
    /// Whether [`Model::directional_derivative`] is provided (`providesDirectionalDerivative`
    /// for both interface types); false unless the model says so.
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = false;
    /// The directional derivative of the unknowns `unknowns` (value references of outputs,
    /// states or state derivatives) along the seed `seed` over the knowns `knowns` (inputs
    /// and states), at the current time, state and inputs, written to `out`. The framework
    /// checks the lists, their lengths and the seed's finiteness before. Unsupported unless
    /// the model provides it.
    fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        let _ = (unknowns, knowns, seed, out);
        Err(FmuError::Unsupported("fmi2GetDirectionalDerivative"))
    }
    /// End time of the last successful communication step, s. In Co-Simulation it equals
    /// the time after every step (a refused step changes neither, a failed one leaves both at
    /// the last time reached); before initialisation both are the start time.
    fn last_successful_time(&self) -> f64;
    /// The shortest step the model's time must be able to advance by, s (its internal step
    /// size): a time t with t + resolution = t is refused by fmi2SetTime and in a saved state.
    fn time_resolution(config: &Self::Config) -> f64;

    /// What an FMU state saves of the simulation.
    fn save(&self) -> Self::Saved;
    /// The simulated time and the last successful time a saved part holds, s (the
    /// framework checks them against each other and the start time).
    fn saved_times(saved: &Self::Saved) -> SavedTimes;
    /// Checks a saved part before an instance of `kind` takes it; the error names the field
    /// (the framework's `fmu_state` module has the helpers for this).
    fn check_saved(saved: &Self::Saved, kind: Kind) -> Result<(), FmuError>;
    /// The simulation of a checked saved part, with its settings.
    fn restore(config: &Self::Config, saved: &Self::Saved) -> Self;
}

/// The variable of `M` with value reference `vr`.
pub fn by_vr<M: Model>(vr: u32) -> Option<&'static Var<M>> {
    M::variables().get(vr as usize)
}

/// The String parameter of `M` with value reference `vr` (the table after
/// [`Model::variables`]).
pub fn string_by_vr<M: Model>(vr: u32) -> Option<&'static StringParam<M::Config>> {
    (vr as usize)
        .checked_sub(M::variables().len())
        .and_then(|k| M::string_parameters().get(k))
}

/// The value reference of `M`'s String parameter `name`, and the parameter.
pub fn string_by_name<M: Model>(name: &str) -> Option<(u32, &'static StringParam<M::Config>)> {
    let first = M::variables().len();
    M::string_parameters()
        .iter()
        .enumerate()
        .find(|(_, p)| p.name == name)
        .map(|(k, p)| ((first + k) as u32, p))
}

/// The variable of `M` named `name`.
pub fn by_name<M: Model>(name: &str) -> Option<&'static Var<M>> {
    M::variables().iter().find(|v| v.name == name)
}

/// The start value of `v` in modelDescription.xml: its value in the default settings and
/// inputs.
pub fn start_value<M: Model>(v: &Var<M>) -> Option<f64> {
    v.start(&M::Config::default(), &M::default_inputs())
}

/// Checks every setting: each parameter against its row of the variable table (finite,
/// min/max, whole numbers for Integers; the same check as fmi2SetReal), then what one row
/// cannot say ([`Model::check_config`]). The error names the field.
pub fn validate_config<M: Model>(config: &M::Config) -> Result<(), FmuError> {
    for v in M::variables() {
        if let Access::Param { get, .. } = v.access {
            v.check_value(get(config))?;
        }
    }
    M::check_config(config)
}
