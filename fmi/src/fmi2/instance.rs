//! One FMI 2.0 instance of a model: the state machine, the logger, get/set through the
//! variable table, and the FMU state snapshots. Holds no raw FMI pointers except the host's
//! callbacks and the saved states it handed out; the C functions translate pointers into
//! calls on it.

use std::ffi::{CStr, CString};
use std::os::raw::c_char;

use super::ffi::{fmi2String, FMI2_OK};
use super::logger::Logger;
use super::mode::Mode;
use super::snapshot::Snapshot;
use crate::error::FmuError;
use crate::fmu_state::{check_time, stop_tolerance};
use crate::model::{by_vr, string_by_vr, validate_config, Kind, Model, Var};
use crate::variable::{Access, Causality, StringParam, VarType};

/// Identifies a live instance behind an `fmi2Component`.
pub const INSTANCE_MAGIC: u64 = 0xBA7_3149_F3F2_0001;

/// The last started simulation and the settings it came from (spares a repeated trim
/// after fmi2Reset): settings, inputs, start time, simulation.
type Started<M> = (<M as Model>::Config, <M as Model>::Inputs, f64, M);

/// An FMU instance of model `M`.
pub struct Instance<M: Model> {
    /// [`INSTANCE_MAGIC`] while alive.
    pub magic: u64,
    /// Interface type.
    pub kind: Kind,
    /// FMI state.
    pub mode: Mode,
    /// The host's logger.
    pub logger: Logger,
    /// Settings (parameters).
    pub config: M::Config,
    /// The inputs as set before initialisation (the model's start may replace them).
    pub inputs: M::Inputs,
    /// Start time from fmi2SetupExperiment, s.
    pub start_time: f64,
    /// Stop time from fmi2SetupExperiment, s.
    pub stop_time: Option<f64>,
    /// The simulation; `started` says whether it reflects the current settings.
    pub sim: M,
    started: bool,
    started_cache: Option<Started<M>>,
    /// FMU states handed out by fmi2GetFMUstate and not yet freed.
    pub states: Vec<*mut Snapshot<M>>,
    /// The texts the last fmi2GetString returned (the host's pointers stay valid until the
    /// next fmi2GetString).
    strings_out: Vec<CString>,
}

impl<M: Model> Instance<M> {
    /// A new instance with the default settings.
    pub fn new(kind: Kind, logger: Logger) -> Self {
        let config = M::Config::default();
        let inputs = M::default_inputs();
        let sim = M::preview(&config, inputs, 0.0);
        Self {
            magic: INSTANCE_MAGIC,
            kind,
            mode: Mode::Instantiated,
            logger,
            config,
            inputs,
            start_time: 0.0,
            stop_time: None,
            sim,
            started: false,
            started_cache: None,
            states: Vec::new(),
            strings_out: Vec::new(),
        }
    }

    /// Logs under `logEvents`.
    pub fn event(&self, message: &str) {
        self.logger.log(FMI2_OK, "logEvents", message);
    }

    /// Moves to `mode`, logging the change.
    fn go(&mut self, mode: Mode) {
        if self.mode != mode {
            self.event(&format!("{} -> {}", self.mode.name(), mode.name()));
            self.mode = mode;
        }
    }

    /// fmi2Reset: back to Instantiated with the default settings and inputs.
    pub fn reset(&mut self) {
        self.config = M::Config::default();
        self.inputs = M::default_inputs();
        self.start_time = 0.0;
        self.stop_time = None;
        self.sim = M::preview(&self.config, self.inputs, 0.0);
        self.started = false;
        self.go(Mode::Instantiated);
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuError> {
        if !start.is_finite() {
            return Err(FmuError::out_of_range("startTime", start, "finite"));
        }
        if let Some(s) = stop {
            if !(s.is_finite() && s >= start) {
                return Err(FmuError::out_of_range(
                    "stopTime",
                    s,
                    "finite and ≥ startTime",
                ));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        self.started = false;
        self.sim = M::preview(&self.config, self.inputs, start);
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self) -> Result<(), FmuError> {
        self.go(Mode::InitializationMode);
        Ok(())
    }

    /// Builds the simulation from the settings (and runs the model's start) if they
    /// changed.
    pub fn ensure_started(&mut self) -> Result<(), FmuError> {
        if self.started {
            return Ok(());
        }
        if let Some((c, i, t, sim)) = &self.started_cache {
            if *c == self.config && *i == self.inputs && *t == self.start_time {
                self.sim = sim.clone();
                self.started = true;
                return Ok(());
            }
        }
        validate_config::<M>(&self.config)?;
        let (sim, message) = M::start(&self.config, self.inputs, self.start_time)?;
        if let Some(m) = message {
            self.event(&m);
        }
        self.started_cache = Some((
            self.config.clone(),
            self.inputs,
            self.start_time,
            sim.clone(),
        ));
        self.sim = sim;
        self.started = true;
        Ok(())
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization(&mut self) -> Result<(), FmuError> {
        self.ensure_started()?;
        self.go(match self.kind {
            Kind::CoSimulation => Mode::StepComplete,
            Kind::ModelExchange => Mode::EventMode,
        });
        Ok(())
    }

    /// fmi2Terminate: the model's [`Model::terminate`], then the Terminated state (also
    /// when the model reports a failure, which is returned). A terminated simulation is
    /// not kept for a start after fmi2Reset: that start runs the model's start again.
    pub fn terminate(&mut self) -> Result<(), FmuError> {
        let r = self.sim.terminate();
        self.started_cache = None;
        self.go(Mode::Terminated);
        r
    }

    #[inline]
    fn variable(&self, vr: u32, ty: VarType) -> Result<&'static Var<M>, FmuError> {
        match by_vr::<M>(vr) {
            Some(v) if v.ty == ty => Ok(v),
            _ => Err(FmuError::UnknownValueReference {
                vr,
                kind: ty.name(),
            }),
        }
    }

    /// The String parameter with value reference `vr`, or the refusal naming it.
    pub fn string_variable(&self, vr: u32) -> Result<&'static StringParam<M::Config>, FmuError> {
        string_by_vr::<M>(vr).ok_or(FmuError::UnknownValueReference { vr, kind: "String" })
    }

    /// fmi2GetString: the values of String parameters `vrs`, as pointers to copies this
    /// instance keeps until the next call (a value is text without NUL bytes: set through
    /// C, it cannot hold one).
    pub fn get_strings(&mut self, vrs: &[u32]) -> Result<Vec<*const c_char>, FmuError> {
        let mut texts = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let p = self.string_variable(vr)?;
            let text = (p.get)(&self.config);
            texts.push(CString::new(text).map_err(|_| {
                FmuError::Model(format!("String parameter {} holds a NUL byte", p.name))
            })?);
        }
        self.strings_out = texts;
        Ok(self.strings_out.iter().map(|c| c.as_ptr()).collect())
    }

    /// fmi2SetString: sets String parameters, each checked (its value reference) before any
    /// is set; only before initialisation ends (variability fixed).
    pub fn set_strings(&mut self, vrs: &[u32], values: Vec<String>) -> Result<(), FmuError> {
        let mut checked = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let p = self.string_variable(vr)?;
            if !matches!(self.mode, Mode::Instantiated | Mode::InitializationMode) {
                return Err(FmuError::NotSettable {
                    name: p.name,
                    vr,
                    when: "after initialisation (variability fixed)",
                });
            }
            checked.push(p);
        }
        for (p, value) in checked.into_iter().zip(values) {
            (p.set)(&mut self.config, value);
            self.started = false;
        }
        if !self.started {
            self.sim = M::preview(&self.config, self.inputs, self.start_time);
        }
        Ok(())
    }

    /// Reads variables of type `ty` (values as f64).
    pub fn get(&mut self, ty: VarType, vrs: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        if self.mode == Mode::InitializationMode {
            self.ensure_started()?;
        }
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            let v = self.variable(vr, ty)?;
            *slot = match v.access {
                Access::Param { get, .. } => get(&self.config),
                Access::Input { get, .. } => get(self.sim.inputs()),
                Access::State(i) => self.sim.state(i),
                Access::Computed(f) => f(&mut self.sim),
            };
        }
        Ok(())
    }

    /// fmi2GetDirectionalDerivative: checks that every unknown is a Real output, state or
    /// state derivative and every known a Real input or (Model Exchange) a state, and the
    /// seed finite, then asks the model. A refusal writes nothing.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        let refuse = |v: &Var<M>, part| FmuError::NotDifferentiable {
            name: v.name,
            vr: v.vr,
            part,
            kind: self.kind.name(),
        };
        for &vr in unknowns {
            let v = self.variable(vr, VarType::Real)?;
            let state = matches!(v.access, Access::State(_));
            if !(v.causality == Causality::Output || state || M::DERIVATIVES.contains(&v.name)) {
                return Err(refuse(v, "an unknown"));
            }
        }
        for (&vr, &s) in knowns.iter().zip(seed) {
            let v = self.variable(vr, VarType::Real)?;
            let state = matches!(v.access, Access::State(_));
            let me = self.kind == Kind::ModelExchange;
            if !(v.causality == Causality::Input || (state && me)) {
                return Err(refuse(v, "a known"));
            }
            if !s.is_finite() {
                return Err(FmuError::out_of_range(v.name, s, "a finite seed"));
            }
        }
        if self.mode == Mode::InitializationMode {
            self.ensure_started()?;
        }
        self.sim.directional_derivative(unknowns, knowns, seed, out)
    }

    /// Writes variables of type `ty`; checks every value first, so that a refused call
    /// changes nothing.
    pub fn set(&mut self, ty: VarType, vrs: &[u32], values: &[f64]) -> Result<(), FmuError> {
        let before_start = matches!(self.mode, Mode::Instantiated | Mode::InitializationMode);
        let checked = self.check_settable(ty, vrs, values, before_start)?;
        if before_start {
            for (v, value) in checked {
                match v.access {
                    Access::Param { set, .. } => set(&mut self.config, value),
                    Access::Input { set, .. } => set(&mut self.inputs, value),
                    _ => unreachable!("checked settable"),
                }
                self.started = false;
            }
        } else {
            // Inputs after the start must keep the model's inputs valid.
            let mut inputs = *self.sim.inputs();
            let mut any = false;
            for (v, value) in checked {
                if let Access::Input { set, .. } = v.access {
                    set(&mut inputs, value);
                    any = true;
                }
            }
            M::check_inputs(&inputs)?;
            if any {
                self.sim.set_inputs(inputs);
            }
        }
        if !self.started {
            self.sim = M::preview(&self.config, self.inputs, self.start_time);
        }
        Ok(())
    }

    /// The variables and values of a set call, each checked: settable now and in range.
    fn check_settable(
        &self,
        ty: VarType,
        vrs: &[u32],
        values: &[f64],
        before_start: bool,
    ) -> Result<Vec<(&'static Var<M>, f64)>, FmuError> {
        let mut checked = Vec::with_capacity(vrs.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = self.variable(vr, ty)?;
            let when = match v.access {
                Access::Param { .. } if !before_start => {
                    Some("after initialisation (variability fixed)")
                }
                Access::State(_) | Access::Computed(_) => Some(match v.causality {
                    Causality::Output => "ever (an output)",
                    _ => "ever (calculated)",
                }),
                _ => None,
            };
            if let Some(when) = when {
                return Err(FmuError::NotSettable {
                    name: v.name,
                    vr,
                    when,
                });
            }
            v.check_value(value)?;
            checked.push((v, value));
        }
        Ok(checked)
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, current: f64, h: f64) -> Result<(), FmuError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(FmuError::out_of_range(
                "communicationStepSize",
                h,
                "finite and > 0",
            ));
        }
        let t = self.sim.time();
        if !(current.is_finite() && (current - t).abs() <= 1e-9 * t.abs().max(1.0)) {
            return Err(FmuError::out_of_range(
                "currentCommunicationPoint",
                current,
                format!("the FMU's time {t} s"),
            ));
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + stop_tolerance(stop) {
                return Err(FmuError::out_of_range(
                    "currentCommunicationPoint + communicationStepSize",
                    t + h,
                    format!("≤ stopTime {stop} s"),
                ));
            }
        }
        let r = self.sim.do_step(h);
        if let Err(FmuError::Diverged { .. }) = r {
            self.go(Mode::StepFailed);
        }
        r
    }

    /// Model Exchange: fmi2SetTime; the time must be one an instance may hold
    /// ([`check_time`]: finite, not before the start time, advanced by a step).
    pub fn set_time(&mut self, time: f64) -> Result<(), FmuError> {
        check_time(
            "time",
            time,
            self.start_time,
            M::time_resolution(&self.config),
        )?;
        self.sim.set_time(time);
        Ok(())
    }

    /// Model Exchange: fmi2SetContinuousStates.
    pub fn set_states(&mut self, x: &[f64]) -> Result<(), FmuError> {
        check_len::<M>(x.len())?;
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            return Err(FmuError::out_of_range(
                format!("continuous state {k}"),
                x[k],
                "finite",
            ));
        }
        self.sim.set_states(x);
        Ok(())
    }

    /// Model Exchange: fmi2GetContinuousStates.
    pub fn get_states(&mut self, x: &mut [f64]) -> Result<(), FmuError> {
        self.ensure_started()?;
        check_len::<M>(x.len())?;
        for (i, slot) in x.iter_mut().enumerate() {
            *slot = self.sim.state(i);
        }
        Ok(())
    }

    /// Model Exchange: fmi2GetDerivatives; fmi2Discard when they are not finite.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), FmuError> {
        self.ensure_started()?;
        check_len::<M>(dx.len())?;
        self.sim.derivatives(dx);
        if dx.iter().any(|v| !v.is_finite()) {
            return Err(FmuError::Diverged {
                time: self.sim.time(),
            });
        }
        Ok(())
    }

    /// Takes a snapshot of everything that evolves.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            mode: self.mode,
            config: self.config.clone(),
            inputs: self.inputs,
            start_time: self.start_time,
            stop_time: self.stop_time,
            started: self.started,
            sim: self.sim.save(),
        }
    }

    /// Restores a snapshot exactly, after [`Snapshot::validate`]: a refused snapshot
    /// changes nothing.
    pub fn restore(&mut self, s: &Snapshot<M>) -> Result<(), FmuError> {
        s.validate(self.kind)?;
        self.config = s.config.clone();
        self.inputs = s.inputs;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.started = s.started;
        self.sim = M::restore(&s.config, &s.sim);
        self.go(s.mode);
        Ok(())
    }
}

/// Refuses a state vector whose length is not the model's number of states.
pub fn check_len<M: Model>(n: usize) -> Result<(), FmuError> {
    let want = M::STATES.len();
    if n != want {
        return Err(FmuError::out_of_range(
            "number of continuous states",
            n as f64,
            format!("{want}"),
        ));
    }
    Ok(())
}

/// Reads a C string argument, refusing NULL or invalid UTF-8.
///
/// # Safety
/// `p` must be NULL or point to a zero-terminated string.
pub unsafe fn c_str(p: fmi2String, what: &'static str) -> Result<String, FmuError> {
    if p.is_null() {
        return Err(FmuError::NullPointer(what));
    }
    // SAFETY: the caller guarantees a zero-terminated string.
    let s = unsafe { CStr::from_ptr(p) };
    s.to_str()
        .map(str::to_owned)
        .map_err(|_| FmuError::out_of_range(what, f64::NAN, "UTF-8"))
}
