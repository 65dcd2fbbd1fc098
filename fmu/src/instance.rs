//! One FMU instance: the FMI 2.0 state machine, the logger, get/set through the variable
//! table, and the FMU state snapshots. Holds no raw FMI pointers except the host's
//! callbacks; the C exports in [`crate::export`] translate pointers into calls on it.

use std::ffi::{CStr, CString};

use batwing_model::integrate::STATE_LEN;
use batwing_model::{FlightState, WingBody, WingCommand};
use serde::{Deserialize, Serialize};

use crate::error::FmuError;
use crate::ffi::*;
use crate::sim::{default_command, Config, Sim, Wingbeat};
use crate::variables::{by_vr, Access, Causality, VarType, Variable};

/// The interface type an instance was created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Kind {
    /// Model Exchange: the host integrates the states.
    ModelExchange,
    /// Co-Simulation: the FMU integrates between communication points.
    CoSimulation,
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

    /// Refuses the call unless the instance is in one of `allowed`.
    pub fn require(&self, allowed: &[Mode]) -> Result<(), FmuError> {
        if allowed.contains(&self.mode) {
            Ok(())
        } else {
            Err(FmuError::IllegalCall {
                state: self.mode.name(),
            })
        }
    }

    /// Refuses the call unless the instance is of `kind`.
    pub fn require_kind(&self, kind: Kind, func: &'static str) -> Result<(), FmuError> {
        if self.kind == kind {
            Ok(())
        } else {
            Err(FmuError::Unsupported(match kind {
                Kind::ModelExchange if func.is_empty() => "this call on a Co-Simulation instance",
                Kind::ModelExchange => func,
                Kind::CoSimulation => func,
            }))
        }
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
        self.require(&[Mode::Instantiated])?;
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
        self.require(&[Mode::Instantiated])?;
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
        self.require(&[Mode::InitializationMode])?;
        self.ensure_started()?;
        self.go(match self.kind {
            Kind::CoSimulation => Mode::StepComplete,
            Kind::ModelExchange => Mode::EventMode,
        });
        Ok(())
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<(), FmuError> {
        self.require(&[
            Mode::StepComplete,
            Mode::StepFailed,
            Mode::EventMode,
            Mode::ContinuousTimeMode,
        ])?;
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
        self.require(&[
            Mode::InitializationMode,
            Mode::StepComplete,
            Mode::StepFailed,
            Mode::EventMode,
            Mode::ContinuousTimeMode,
            Mode::Terminated,
        ])?;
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
        self.require(&[
            Mode::Instantiated,
            Mode::InitializationMode,
            Mode::StepComplete,
            Mode::EventMode,
            Mode::ContinuousTimeMode,
        ])?;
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
            v.check(value).map_err(|allowed| FmuError::OutOfRange {
                name: v.name.to_string(),
                value,
                allowed,
            })?;
            if v.ty == VarType::Integer && value.fract() != 0.0 {
                return Err(FmuError::OutOfRange {
                    name: v.name.to_string(),
                    value,
                    allowed: "an integer".into(),
                });
            }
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
        self.require(&[Mode::StepComplete])?;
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
        match self.sim.do_step(h) {
            Ok(()) => Ok(()),
            Err(e) => {
                self.go(Mode::StepFailed);
                Err(e)
            }
        }
    }

    /// Model Exchange: fmi2SetTime.
    pub fn set_time(&mut self, time: f64) -> Result<(), FmuError> {
        self.require(&[Mode::EventMode, Mode::ContinuousTimeMode])?;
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
        self.require(&[Mode::ContinuousTimeMode])?;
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

    fn require_states_readable(&mut self) -> Result<(), FmuError> {
        self.require(&[
            Mode::InitializationMode,
            Mode::EventMode,
            Mode::ContinuousTimeMode,
            Mode::Terminated,
        ])?;
        self.ensure_started()
    }

    /// Model Exchange: fmi2GetContinuousStates.
    pub fn get_states(&mut self, x: &mut [f64]) -> Result<(), FmuError> {
        self.require_states_readable()?;
        check_len(x.len())?;
        x.copy_from_slice(&self.sim.state.to_array());
        Ok(())
    }

    /// Model Exchange: fmi2GetDerivatives; fmi2Discard when they are not finite.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), FmuError> {
        self.require_states_readable()?;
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

    /// Restores a snapshot exactly.
    pub fn restore(&mut self, s: &Snapshot) -> Result<(), FmuError> {
        if s.mode == Mode::Fatal {
            return Err(FmuError::BadState("the state was saved in Fatal".into()));
        }
        let kind_ok = match s.mode {
            Mode::StepComplete | Mode::StepFailed => self.kind == Kind::CoSimulation,
            Mode::EventMode | Mode::ContinuousTimeMode => self.kind == Kind::ModelExchange,
            _ => true,
        };
        if !kind_ok {
            return Err(FmuError::BadState(format!(
                "saved in {} by an instance of the other interface type",
                s.mode.name()
            )));
        }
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

    #[test]
    fn the_calls_category_is_found_by_index() {
        assert_eq!(LOG_CATEGORIES[LOG_CALLS].0, "logCalls");
        let mut logger = Logger::new(None, "t", false);
        assert!(!logger.calls_enabled());
        logger.set(true, &["logCalls".to_string()]).unwrap();
        assert!(logger.calls_enabled() && logger.enabled("logCalls"));
    }
}
