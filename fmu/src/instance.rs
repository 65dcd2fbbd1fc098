//! One FMU instance: the FMI 2.0 state machine, the logger, get/set through the variable
//! table, and the FMU state snapshots. Holds no raw FMI pointers except the host's
//! callbacks; the C exports in [`crate::export`] translate pointers into calls on it.

use std::f64::consts::TAU;
use std::ffi::{CStr, CString};

use batwing_model::integrate::STATE_LEN;
use batwing_model::{FlightState, WingBody, WingCommand};
use serde::{Deserialize, Serialize};

use crate::error::FmuError;
use crate::ffi::*;
use crate::sim::{default_command, next_boundary, Config, Sim, Wingbeat};
use crate::variables::{by_vr, Access, Causality, VarType, Variable, STATE_NAMES};

/// The interface type an instance was created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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

/// The FMI 2.0 state of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Co-Simulation: ready for fmi2DoStep.
    StepComplete,
    /// Co-Simulation: the last fmi2DoStep returned fmi2Discard.
    StepFailed,
    /// Model Exchange: event mode.
    EventMode,
    /// Model Exchange: continuous-time mode.
    ContinuousTimeMode,
    /// After fmi2Terminate.
    Terminated,
    /// After a caught panic: only fmi2FreeInstance (and fmi2Reset) are accepted.
    Fatal,
}

impl Mode {
    /// The state's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::InitializationMode => "InitializationMode",
            Mode::StepComplete => "StepComplete",
            Mode::StepFailed => "StepFailed",
            Mode::EventMode => "EventMode",
            Mode::ContinuousTimeMode => "ContinuousTimeMode",
            Mode::Terminated => "Terminated",
            Mode::Fatal => "Fatal",
        }
    }
}

/// Index of `logCalls` in [`LOG_CATEGORIES`].
const LOG_CALLS: usize = 5;

/// Log categories declared in modelDescription.xml, with what each one carries.
pub const LOG_CATEGORIES: [(&str, &str); 7] = [
    (
        "logEvents",
        "State changes of the instance, the trim result, saved and restored states",
    ),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    (
        "logStatusDiscard",
        "Calls that returned fmi2Discard (a diverged step)",
    ),
    (
        "logStatusError",
        "Calls that returned fmi2Error, with the reason",
    ),
    (
        "logStatusFatal",
        "Calls that returned fmi2Fatal (a caught panic)",
    ),
    ("logCalls", "Every FMI call as it is made"),
    ("logAll", "All of the above"),
];

/// The host's logger and which categories are on.
#[derive(Debug, Clone)]
pub struct Logger {
    callbacks: Option<fmi2CallbackFunctions>,
    name: CString,
    enabled: [bool; 6],
}

impl Logger {
    /// A logger with the host's callbacks. With `logging_on` every category is on; without,
    /// only the warning, discard, error and fatal categories.
    pub fn new(callbacks: Option<fmi2CallbackFunctions>, name: &str, logging_on: bool) -> Self {
        let mut l = Self {
            callbacks,
            name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
            enabled: [false; 6],
        };
        l.set_all(logging_on);
        if !logging_on {
            l.enabled[1..5].fill(true);
        }
        l
    }

    fn set_all(&mut self, on: bool) {
        self.enabled = [on; 6];
    }

    /// fmi2SetDebugLogging: with no categories switches all; otherwise the named ones
    /// (`logAll` names all). An unknown category is an error.
    pub fn set(&mut self, on: bool, categories: &[String]) -> Result<(), FmuError> {
        if categories.is_empty() {
            self.set_all(on);
            return Ok(());
        }
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(6) => self.set_all(on),
                Some(k) => self.enabled[k] = on,
                None => {
                    return Err(FmuError::OutOfRange {
                        name: format!("log category \"{c}\""),
                        value: f64::NAN,
                        allowed: format!("one of {}", LOG_CATEGORIES.map(|(n, _)| n).join(", ")),
                    })
                }
            }
        }
        Ok(())
    }

    /// True when `logCalls` is on (checked on every call, so by index).
    pub fn calls_enabled(&self) -> bool {
        self.enabled[LOG_CALLS]
    }

    /// True when `category` is on.
    pub fn enabled(&self, category: &str) -> bool {
        LOG_CATEGORIES[..6]
            .iter()
            .position(|(n, _)| *n == category)
            .is_some_and(|k| self.enabled[k])
    }

    /// Sends `message` to the host under `category` with `status`, when that category is on.
    pub fn log(&self, status: fmi2Status, category: &str, message: &str) {
        if !self.enabled(category) {
            return;
        }
        let Some(cb) = self.callbacks else { return };
        let Some(logger) = cb.logger else { return };
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let cat = CString::new(category).unwrap_or_default();
        // SAFETY: the host gave us this function pointer; "%s" with one C string matches
        // the printf-style contract.
        unsafe {
            logger(
                cb.componentEnvironment,
                self.name.as_ptr(),
                status,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }
}

/// A saved FMU state: everything that evolves, plus the settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    mode: Mode,
    config: Config,
    inputs: WingCommand,
    start_time: f64,
    stop_time: Option<f64>,
    started: bool,
    time: f64,
    state: FlightState,
    command: WingCommand,
    wingbeat: Wingbeat,
    last_step: (f64, FlightState),
    last_successful_time: f64,
}

/// Refuses a field of a saved state.
fn bad(field: &str, why: impl std::fmt::Display) -> FmuError {
    FmuError::BadState(format!("{field}: {why}"))
}

/// Checks that `value`, the field `field` of a saved state, is finite.
fn finite(field: &str, value: f64) -> Result<(), FmuError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(bad(field, format_args!("{value} is not finite")))
    }
}

/// Checks a saved wing command: every input against its row of the variable table, then
/// the model's own check.
fn check_command(field: &str, c: &WingCommand) -> Result<(), FmuError> {
    for v in crate::variables::variables() {
        if let Access::Input { get, .. } = v.access {
            v.check_value(get(c))
                .map_err(|e| bad(&format!("{field}.{}", v.name), e))?;
        }
    }
    c.validate().map_err(|e| bad(field, e))
}

/// Checks a saved flight state: every component finite.
fn check_flight_state(field: &str, s: &FlightState) -> Result<(), FmuError> {
    for (name, v) in STATE_NAMES.iter().zip(s.to_array()) {
        finite(&format!("{field}.{name}"), v)?;
    }
    Ok(())
}

impl Snapshot {
    /// Checks every field of a state before an instance of `kind` takes it: the settings as
    /// fmi2SetReal and initialisation check them, the inputs, finite times and states, a
    /// mode this interface type has, and the wingbeat tracker consistent with the phase.
    /// The error names the first field refused.
    pub fn validate(&self, kind: Kind) -> Result<(), FmuError> {
        let kind_ok = match self.mode {
            Mode::Fatal => return Err(bad("mode", "the state was saved in Fatal")),
            Mode::StepComplete | Mode::StepFailed => kind == Kind::CoSimulation,
            Mode::EventMode | Mode::ContinuousTimeMode => kind == Kind::ModelExchange,
            _ => true,
        };
        if !kind_ok {
            return Err(bad(
                "mode",
                format_args!(
                    "saved in {} by an instance of the other interface type",
                    self.mode.name()
                ),
            ));
        }
        self.config.validate().map_err(|e| bad("config", e))?;
        check_command("inputs", &self.inputs)?;
        check_command("command", &self.command)?;
        finite("start_time", self.start_time)?;
        if let Some(stop) = self.stop_time {
            if !(stop.is_finite() && stop >= self.start_time) {
                return Err(bad(
                    "stop_time",
                    format_args!("{stop} is not finite and ≥ start_time"),
                ));
            }
        }
        let before_start = matches!(self.mode, Mode::Instantiated | Mode::InitializationMode);
        if !before_start && !self.started {
            return Err(bad(
                "started",
                format_args!("false in {}", self.mode.name()),
            ));
        }
        finite("time", self.time)?;
        finite("last_successful_time", self.last_successful_time)?;
        check_flight_state("state", &self.state)?;
        finite("last_step.time", self.last_step.0)?;
        check_flight_state("last_step.state", &self.last_step.1)?;
        if kind == Kind::CoSimulation && self.state.phase.abs() > 2.0 * TAU {
            return Err(bad(
                "state.phase",
                format_args!(
                    "{} rad; Co-Simulation keeps ψ within a wingbeat of [0, 2π)",
                    self.state.phase
                ),
            ));
        }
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
                return Err(bad(name, format_args!("{v} is not finite and ≥ 0")));
            }
        }
        finite("wingbeat.mean_speed", w.mean_speed)?;
        let expected = next_boundary(self.state.phase);
        if w.next.abs_diff(expected) > 1 {
            return Err(bad(
                "wingbeat.next",
                format_args!(
                    "{} for a phase of {} rad (expected {expected} ± 1)",
                    w.next, self.state.phase
                ),
            ));
        }
        Ok(())
    }
}

/// First bytes of a serialised state.
pub const STATE_MAGIC: &[u8; 8] = b"BATWING\0";
/// Version of the serialised state's layout.
pub const STATE_VERSION: u32 = 1;

impl Snapshot {
    /// Serialises: magic, version (u32 little-endian), then the postcard encoding.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = STATE_MAGIC.to_vec();
        out.extend_from_slice(&STATE_VERSION.to_le_bytes());
        out.extend(postcard::to_stdvec(self).expect("snapshot encodes"));
        out
    }

    /// Deserialises, refusing a wrong magic, version or length.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, FmuError> {
        if bytes.len() < 12 {
            return Err(FmuError::BadState(format!(
                "{} bytes is too short",
                bytes.len()
            )));
        }
        if &bytes[..8] != STATE_MAGIC {
            return Err(FmuError::BadState("not a BatWing state (wrong tag)".into()));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != STATE_VERSION {
            return Err(FmuError::BadState(format!(
                "version {version}, this FMU reads version {STATE_VERSION}"
            )));
        }
        let (snap, rest): (Snapshot, &[u8]) = postcard::take_from_bytes(&bytes[12..])
            .map_err(|e| FmuError::BadState(format!("cannot decode: {e}")))?;
        if !rest.is_empty() {
            return Err(FmuError::BadState(format!("{} bytes too many", rest.len())));
        }
        Ok(snap)
    }
}

/// Identifies a live instance behind an `fmi2Component`.
pub const INSTANCE_MAGIC: u64 = 0xBA7_3149_F3F2_0001;

/// An FMU instance.
pub struct Instance {
    /// [`INSTANCE_MAGIC`] while alive.
    pub magic: u64,
    /// Interface type.
    pub kind: Kind,
    /// FMI state.
    pub mode: Mode,
    /// The host's logger.
    pub logger: Logger,
    /// Settings (parameters).
    pub config: Config,
    /// The inputs as set before initialisation (the trim may replace them).
    pub inputs: WingCommand,
    /// Start time from fmi2SetupExperiment, s.
    pub start_time: f64,
    /// Stop time from fmi2SetupExperiment, s.
    pub stop_time: Option<f64>,
    /// The simulation; `started` says whether it reflects the current settings.
    pub sim: Sim,
    started: bool,
    /// The last started simulation and the settings it came from (spares a repeated trim
    /// after fmi2Reset).
    started_cache: Option<(Config, WingCommand, f64, Sim)>,
    /// FMU states handed out by fmi2GetFMUstate and not yet freed.
    pub states: Vec<*mut Snapshot>,
}

impl Instance {
    /// A new instance with the default settings.
    pub fn new(kind: Kind, logger: Logger) -> Self {
        let config = Config::default();
        let inputs = default_command();
        let sim = Self::preview(&config, inputs, 0.0);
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
        }
    }

    fn preview(config: &Config, inputs: WingCommand, time: f64) -> Sim {
        Sim::from_parts(
            config,
            WingBody::new(config.params.clone()),
            time,
            config.initial_state(),
            inputs,
        )
    }

    /// Logs under `logEvents`.
    pub fn event(&self, message: &str) {
        self.logger.log(FMI2_OK, "logEvents", message);
    }

    fn go(&mut self, mode: Mode) {
        if self.mode != mode {
            self.event(&format!("{} -> {}", self.mode.name(), mode.name()));
            self.mode = mode;
        }
    }

    /// fmi2Reset: back to Instantiated with the default settings and inputs.
    pub fn reset(&mut self) {
        self.config = Config::default();
        self.inputs = default_command();
        self.start_time = 0.0;
        self.stop_time = None;
        self.sim = Self::preview(&self.config, self.inputs, 0.0);
        self.started = false;
        self.go(Mode::Instantiated);
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuError> {
        if !start.is_finite() {
            return Err(FmuError::OutOfRange {
                name: "startTime".into(),
                value: start,
                allowed: "finite".into(),
            });
        }
        if let Some(s) = stop {
            if !(s.is_finite() && s >= start) {
                return Err(FmuError::OutOfRange {
                    name: "stopTime".into(),
                    value: s,
                    allowed: "finite and ≥ startTime".into(),
                });
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        self.started = false;
        self.sim = Self::preview(&self.config, self.inputs, start);
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self) -> Result<(), FmuError> {
        self.go(Mode::InitializationMode);
        Ok(())
    }

    /// Builds the simulation from the settings (and runs the trim) if they changed.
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
        let sim = Sim::start(&self.config, self.inputs, self.start_time)?;
        if self.config.start_on_trim {
            let c = sim.command;
            self.event(&format!(
                "trimmed at {} m/s: f = {} Hz, Θp = {} rad, Θo = {} rad; start state {:?}",
                self.config.trim_speed, c.frequency_hz, c.pitch_phase, c.pitch_offset, sim.state
            ));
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

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<(), FmuError> {
        self.go(Mode::Terminated);
        Ok(())
    }

    #[inline]
    fn variable(&self, vr: u32, ty: VarType) -> Result<&'static Variable, FmuError> {
        match by_vr(vr) {
            Some(v) if v.ty == ty => Ok(v),
            _ => Err(FmuError::UnknownValueReference {
                vr,
                kind: ty.name(),
            }),
        }
    }

    /// Reads variables of type `ty` (values as f64).
    pub fn get(&mut self, ty: VarType, vrs: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        if self.mode == Mode::InitializationMode {
            self.ensure_started()?;
        }
        let state = self.sim.state.to_array();
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            let v = self.variable(vr, ty)?;
            *slot = match v.access {
                Access::Param { get, .. } => get(&self.config),
                Access::Input { get, .. } => get(&self.sim.command),
                Access::State(i) => state[i],
                Access::Computed(f) => f(&mut self.sim),
            };
        }
        Ok(())
    }

    /// Writes variables of type `ty`; checks every value first, so that a refused call
    /// changes nothing.
    pub fn set(&mut self, ty: VarType, vrs: &[u32], values: &[f64]) -> Result<(), FmuError> {
        let before_start = matches!(self.mode, Mode::Instantiated | Mode::InitializationMode);
        let mut checked = Vec::with_capacity(vrs.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = self.variable(vr, ty)?;
            match v.access {
                Access::Param { .. } if !before_start => {
                    return Err(FmuError::NotSettable {
                        name: v.name,
                        vr,
                        when: "after initialisation (variability fixed)",
                    })
                }
                Access::State(_) | Access::Computed(_) => {
                    return Err(FmuError::NotSettable {
                        name: v.name,
                        vr,
                        when: match v.causality {
                            Causality::Output => "ever (an output)",
                            _ => "ever (calculated)",
                        },
                    })
                }
                _ => {}
            }
            v.check_value(value)?;
            checked.push((v, value));
        }
        // Inputs after the start must keep the wing command valid.
        if !before_start {
            let mut cmd = self.sim.command;
            for (v, value) in &checked {
                if let Access::Input { set, .. } = v.access {
                    set(&mut cmd, *value);
                }
            }
            cmd.validate()?;
        }
        for (v, value) in checked {
            match v.access {
                Access::Param { set, .. } => {
                    set(&mut self.config, value);
                    self.started = false;
                }
                Access::Input { set, .. } => {
                    if before_start {
                        set(&mut self.inputs, value);
                        self.started = false;
                    } else {
                        set(&mut self.sim.command, value);
                        self.sim.invalidate();
                    }
                }
                _ => unreachable!("checked above"),
            }
        }
        if !self.started {
            self.sim = Self::preview(&self.config, self.inputs, self.start_time);
        }
        Ok(())
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, current: f64, h: f64) -> Result<(), FmuError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(FmuError::OutOfRange {
                name: "communicationStepSize".into(),
                value: h,
                allowed: "finite and > 0".into(),
            });
        }
        let t = self.sim.time;
        if !(current.is_finite() && (current - t).abs() <= 1e-9 * t.abs().max(1.0)) {
            return Err(FmuError::OutOfRange {
                name: "currentCommunicationPoint".into(),
                value: current,
                allowed: format!("the FMU's time {t} s"),
            });
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                return Err(FmuError::OutOfRange {
                    name: "currentCommunicationPoint + communicationStepSize".into(),
                    value: t + h,
                    allowed: format!("≤ stopTime {stop} s"),
                });
            }
        }
        let r = self.sim.do_step(h);
        if let Err(FmuError::Diverged { .. }) = r {
            self.go(Mode::StepFailed);
        }
        r
    }

    /// Model Exchange: fmi2SetTime.
    pub fn set_time(&mut self, time: f64) -> Result<(), FmuError> {
        if !time.is_finite() {
            return Err(FmuError::OutOfRange {
                name: "time".into(),
                value: time,
                allowed: "finite".into(),
            });
        }
        self.sim.time = time;
        self.sim.invalidate();
        Ok(())
    }

    /// Model Exchange: fmi2SetContinuousStates.
    pub fn set_states(&mut self, x: &[f64]) -> Result<(), FmuError> {
        check_len(x.len())?;
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            return Err(FmuError::OutOfRange {
                name: format!("continuous state {k}"),
                value: x[k],
                allowed: "finite".into(),
            });
        }
        let mut a = [0.0; STATE_LEN];
        a.copy_from_slice(x);
        self.sim.state = FlightState::from_array(a);
        self.sim.invalidate();
        Ok(())
    }

    /// Model Exchange: fmi2GetContinuousStates.
    pub fn get_states(&mut self, x: &mut [f64]) -> Result<(), FmuError> {
        self.ensure_started()?;
        check_len(x.len())?;
        x.copy_from_slice(&self.sim.state.to_array());
        Ok(())
    }

    /// Model Exchange: fmi2GetDerivatives; fmi2Discard when they are not finite.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), FmuError> {
        self.ensure_started()?;
        check_len(dx.len())?;
        let d = self.sim.derivative_at(&self.sim.state);
        dx.copy_from_slice(&d);
        if d.iter().any(|v| !v.is_finite()) {
            return Err(FmuError::Diverged {
                time: self.sim.time,
            });
        }
        Ok(())
    }

    /// Takes a snapshot of everything that evolves.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            mode: self.mode,
            config: self.config.clone(),
            inputs: self.inputs,
            start_time: self.start_time,
            stop_time: self.stop_time,
            started: self.started,
            time: self.sim.time,
            state: self.sim.state,
            command: self.sim.command,
            wingbeat: self.sim.wingbeat,
            last_step: self.sim.last_step,
            last_successful_time: self.sim.last_successful_time,
        }
    }

    /// Restores a snapshot exactly, after [`Snapshot::validate`]: a refused snapshot
    /// changes nothing.
    pub fn restore(&mut self, s: &Snapshot) -> Result<(), FmuError> {
        s.validate(self.kind)?;
        self.config = s.config.clone();
        self.inputs = s.inputs;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.started = s.started;
        let model = WingBody::new(s.config.params.clone());
        let mut sim = Sim::from_parts(&s.config, model, s.time, s.state, s.command);
        sim.wingbeat = s.wingbeat;
        sim.last_step = s.last_step;
        sim.last_successful_time = s.last_successful_time;
        self.sim = sim;
        self.go(s.mode);
        Ok(())
    }
}

fn check_len(n: usize) -> Result<(), FmuError> {
    if n != STATE_LEN {
        return Err(FmuError::OutOfRange {
            name: "number of continuous states".into(),
            value: n as f64,
            allowed: format!("{STATE_LEN}"),
        });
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
        .map_err(|_| FmuError::OutOfRange {
            name: what.to_string(),
            value: f64::NAN,
            allowed: "UTF-8".into(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refusal(edit: impl FnOnce(&mut Snapshot)) -> String {
        let mut inst = Instance::new(Kind::CoSimulation, Logger::new(None, "t", false));
        inst.mode = Mode::InitializationMode;
        inst.exit_initialization().unwrap();
        let mut snap = inst.snapshot();
        snap.validate(Kind::CoSimulation)
            .expect("a state the FMU saved is valid");
        edit(&mut snap);
        let bytes = snap.to_bytes();
        let back = Snapshot::from_bytes(&bytes).unwrap();
        let before = inst.snapshot();
        let e = inst.restore(&back).unwrap_err().to_string();
        assert_eq!(
            inst.snapshot(),
            before,
            "a refused state changed the instance"
        );
        e
    }

    #[test]
    fn a_refused_state_names_the_field() {
        for bad in [0.0, 1e-300, 2.9e-42] {
            let e = refusal(|s| s.config.step_size = bad);
            assert!(e.contains("config") && e.contains("step_size"), "{e}");
        }
        for bad in [0, 1, 3, 66, 200, 1 << 40] {
            let e = refusal(|s| s.config.params.segments = bad);
            assert!(e.contains("segments"), "{e}");
        }
        let e = refusal(|s| s.state.body.vx = f64::NAN);
        assert!(e.contains("state.vx"), "{e}");
        let e = refusal(|s| s.command.frequency_hz = 1e3);
        assert!(e.contains("command.frequency"), "{e}");
        let e = refusal(|s| s.wingbeat.next = 1 << 50);
        assert!(e.contains("wingbeat.next"), "{e}");
        let e = refusal(|s| s.state.phase = 6e16);
        assert!(e.contains("state.phase"), "{e}");
        let e = refusal(|s| s.mode = Mode::EventMode);
        assert!(e.contains("mode"), "{e}");
        let e = refusal(|s| s.time = f64::INFINITY);
        assert!(e.contains("time"), "{e}");
    }

    #[test]
    fn the_calls_category_is_found_by_index() {
        assert_eq!(LOG_CATEGORIES[LOG_CALLS].0, "logCalls");
        let mut logger = Logger::new(None, "t", false);
        assert!(!logger.calls_enabled());
        logger.set(true, &["logCalls".to_string()]).unwrap();
        assert!(logger.calls_enabled() && logger.enabled("logCalls"));
    }
}
