//! The 44 C functions of FMI 2.0 (common, Model Exchange and Co-Simulation). Each one
//! checks its pointers, catches panics, logs refusals through the host's logger and maps
//! [`FmuError`] to an FMI status.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::os::raw::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use crate::calls::Func;
use crate::error::FmuError;
use crate::ffi::*;
use crate::instance::{c_str, Instance, Kind, Logger, Mode, Snapshot, INSTANCE_MAGIC};
use crate::variables::VarType;
use crate::xml::guid;

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

fn category(status: fmi2Status) -> &'static str {
    match status {
        FMI2_WARNING => "logStatusWarning",
        FMI2_DISCARD => "logStatusDiscard",
        FMI2_FATAL => "logStatusFatal",
        _ => "logStatusError",
    }
}

/// Runs `f` on the instance behind `c`: NULL or foreign pointers give fmi2Error; a call
/// the FMI 2.0 call sequence does not allow in the instance's interface type or state
/// ([`Func::allowed`], checked here and nowhere else) gives fmi2Error and changes nothing
/// (fmi2Fatal in the Fatal state); a panic gives fmi2Fatal (and the Fatal state), an
/// [`FmuError`] its status and a log message.
unsafe fn call(
    c: fmi2Component,
    name: &'static str,
    func: Func,
    f: impl FnOnce(&mut Instance) -> Result<fmi2Status, FmuError>,
) -> fmi2Status {
    if c.is_null() {
        return FMI2_ERROR;
    }
    let inst = c as *mut Instance;
    // SAFETY: a non-NULL component is a pointer this FMU returned from fmi2Instantiate
    // (the magic number catches some misuse).
    let inst = unsafe { &mut *inst };
    if inst.magic != INSTANCE_MAGIC {
        return FMI2_ERROR;
    }
    if inst.logger.calls_enabled() {
        inst.logger.log(FMI2_OK, "logCalls", name);
    }
    let (kinds, modes) = func.allowed();
    if !modes.contains(inst.mode) {
        if inst.mode == Mode::Fatal {
            inst.logger.log(
                FMI2_FATAL,
                "logStatusFatal",
                &format!("{name}: the instance is in the Fatal state"),
            );
            return FMI2_FATAL;
        }
        let e = FmuError::IllegalCall {
            state: inst.mode.name(),
        };
        inst.logger
            .log(FMI2_ERROR, "logStatusError", &format!("{name}: {e}"));
        return FMI2_ERROR;
    }
    if !kinds.contains(inst.kind) {
        let e = FmuError::WrongInterface {
            kind: inst.kind.name(),
        };
        inst.logger
            .log(FMI2_ERROR, "logStatusError", &format!("{name}: {e}"));
        return FMI2_ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
            let status = e.status();
            inst.logger
                .log(status, category(status), &format!("{name}: {e}"));
            status
        }
        Err(p) => {
            let e = FmuError::Panic(panic_text(p));
            inst.mode = Mode::Fatal;
            inst.logger
                .log(FMI2_FATAL, "logStatusFatal", &format!("{name}: {e}"));
            FMI2_FATAL
        }
    }
}

fn ok(r: Result<(), FmuError>) -> Result<fmi2Status, FmuError> {
    r.map(|()| FMI2_OK)
}

/// A slice from a C array, NULL allowed only when `n` is 0.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &'static str) -> Result<&'a [T], FmuError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(FmuError::NullPointer(what));
    }
    // SAFETY: the host passes `n` valid elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    what: &'static str,
) -> Result<&'a mut [T], FmuError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(FmuError::NullPointer(what));
    }
    // SAFETY: the host passes `n` writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

// ---------------------------------------------------------------- common functions

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetDebugLogging", Func::SetDebugLogging, |inst| {
        let cats = slice(categories, nCategories, "categories")?;
        let mut names = Vec::with_capacity(cats.len());
        for &p in cats {
            names.push(c_str(p, "category")?);
        }
        ok(inst.logger.set(loggingOn != 0, &names))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: c_int,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(|| {
        if functions.is_null() {
            return ptr::null_mut();
        }
        // SAFETY: non-NULL, points to the host's callback struct; we copy it.
        let callbacks = unsafe { *functions };
        let name = unsafe { c_str(instanceName, "instanceName") }.unwrap_or_default();
        let logger = Logger::new(Some(callbacks), &name, loggingOn != 0);
        let refuse = |why: String| {
            logger.log(
                FMI2_ERROR,
                "logStatusError",
                &format!("fmi2Instantiate: {why}"),
            );
            ptr::null_mut()
        };
        if instanceName.is_null() || name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        let kind = match fmuType {
            FMI2_MODEL_EXCHANGE => Kind::ModelExchange,
            FMI2_CO_SIMULATION => Kind::CoSimulation,
            other => return refuse(format!("unknown fmuType {other}")),
        };
        match unsafe { c_str(fmuGUID, "fmuGUID") } {
            Ok(g) if g == guid() => {}
            Ok(g) => return refuse(format!("GUID {g} does not match this FMU's {}", guid())),
            Err(e) => return refuse(e.to_string()),
        }
        let inst = Instance::new(kind, logger);
        inst.event(&format!("instantiated as {kind:?}"));
        Box::into_raw(Box::new(inst)) as fmi2Component
    });
    r.unwrap_or(ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let inst = c as *mut Instance;
        // SAFETY: a pointer from fmi2Instantiate, freed once.
        if unsafe { (*inst).magic } != INSTANCE_MAGIC {
            return;
        }
        let mut boxed = unsafe { Box::from_raw(inst) };
        for s in boxed.states.drain(..) {
            // SAFETY: states in the list were made by Box::into_raw and not yet freed.
            drop(unsafe { Box::from_raw(s) });
        }
        boxed.magic = 0;
    }));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetupExperiment", Func::SetupExperiment, |inst| {
        ok(inst.setup_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime)))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(
        c,
        "fmi2EnterInitializationMode",
        Func::EnterInitializationMode,
        |inst| ok(inst.enter_initialization()),
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(
        c,
        "fmi2ExitInitializationMode",
        Func::ExitInitializationMode,
        |inst| ok(inst.exit_initialization()),
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Terminate", Func::Terminate, |inst| {
        ok(inst.terminate())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Reset", Func::Reset, |inst| {
        inst.reset();
        Ok(FMI2_OK)
    })
}

unsafe fn get_as<T: Copy>(
    c: fmi2Component,
    func: &'static str,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    conv: fn(f64) -> T,
) -> fmi2Status {
    call(c, func, Func::GetValues, |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        let mut tmp = vec![0.0; nvr];
        inst.get(ty, vrs, &mut tmp)?;
        for (o, v) in out.iter_mut().zip(tmp) {
            *o = conv(v);
        }
        Ok(FMI2_OK)
    })
}

unsafe fn set_as<T: Copy>(
    c: fmi2Component,
    func: &'static str,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    conv: fn(T) -> f64,
) -> fmi2Status {
    call(c, func, Func::SetValues, |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let vals: Vec<f64> = slice(value, nvr, "value")?
            .iter()
            .map(|&v| conv(v))
            .collect();
        ok(inst.set(ty, vrs, &vals))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetReal", Func::GetValues, |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        ok(inst.get(VarType::Real, vrs, out))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_as(c, "fmi2GetInteger", VarType::Integer, vr, nvr, value, |v| {
        v as fmi2Integer
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_as(c, "fmi2GetBoolean", VarType::Boolean, vr, nvr, value, |v| {
        (v != 0.0) as fmi2Boolean
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    call(c, "fmi2GetString", Func::GetValues, |_inst| {
        let vrs = slice(vr, nvr, "vr")?;
        match vrs.first() {
            None => Ok(FMI2_OK),
            Some(&v) => Err(FmuError::UnknownValueReference {
                vr: v,
                kind: "String",
            }),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set_as(c, "fmi2SetReal", VarType::Real, vr, nvr, value, |v| v)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set_as(c, "fmi2SetInteger", VarType::Integer, vr, nvr, value, |v| {
        v as f64
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set_as(c, "fmi2SetBoolean", VarType::Boolean, vr, nvr, value, |v| {
        (v != 0) as i32 as f64
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetString", Func::SetValues, |_inst| {
        let vrs = slice(vr, nvr, "vr")?;
        match vrs.first() {
            None => Ok(FMI2_OK),
            Some(&v) => Err(FmuError::UnknownValueReference {
                vr: v,
                kind: "String",
            }),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2GetFMUstate", Func::FmuState, |inst| {
        if state.is_null() {
            return Err(FmuError::NullPointer("FMUstate"));
        }
        let snap = inst.snapshot();
        // SAFETY: `state` is a valid out-pointer.
        let existing = unsafe { *state } as *mut Snapshot;
        if !existing.is_null() && inst.states.contains(&existing) {
            // SAFETY: one of ours, still alive.
            unsafe { *existing = snap };
        } else {
            let p = Box::into_raw(Box::new(snap));
            inst.states.push(p);
            unsafe { *state = p as fmi2FMUstate };
        }
        inst.event("state saved");
        Ok(FMI2_OK)
    })
}

fn own_state(inst: &Instance, s: fmi2FMUstate) -> Result<*mut Snapshot, FmuError> {
    let p = s as *mut Snapshot;
    if p.is_null() {
        return Err(FmuError::NullPointer("FMUstate"));
    }
    if !inst.states.contains(&p) {
        return Err(FmuError::BadState(
            "not a live state of this instance".into(),
        ));
    }
    Ok(p)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2SetFMUstate", Func::FmuState, |inst| {
        let p = own_state(inst, state)?;
        // SAFETY: a live state of this instance.
        let snap = unsafe { (*p).clone() };
        inst.restore(&snap)?;
        inst.event("state restored");
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2FreeFMUstate", Func::FmuState, |inst| {
        if state.is_null() {
            return Err(FmuError::NullPointer("FMUstate"));
        }
        // SAFETY: valid pointer to a state handle.
        let s = unsafe { *state };
        if s.is_null() {
            return Ok(FMI2_OK);
        }
        let p = own_state(inst, s)?;
        inst.states.retain(|&q| q != p);
        // SAFETY: made by Box::into_raw, removed from the list: freed once.
        drop(unsafe { Box::from_raw(p) });
        unsafe { *state = ptr::null_mut() };
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call(c, "fmi2SerializedFMUstateSize", Func::FmuState, |inst| {
        let p = own_state(inst, state)?;
        if size.is_null() {
            return Err(FmuError::NullPointer("size"));
        }
        // SAFETY: live state; valid out-pointer.
        unsafe { *size = (*p).to_bytes().len() };
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call(c, "fmi2SerializeFMUstate", Func::FmuState, |inst| {
        let p = own_state(inst, state)?;
        // SAFETY: live state.
        let bytes = unsafe { (*p).to_bytes() };
        if size != bytes.len() {
            return Err(FmuError::OutOfRange {
                name: "size".into(),
                value: size as f64,
                allowed: format!("{} (fmi2SerializedFMUstateSize)", bytes.len()),
            });
        }
        let out = slice_mut(serializedState as *mut u8, size, "serializedState")?;
        out.copy_from_slice(&bytes);
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2DeSerializeFMUstate", Func::FmuState, |inst| {
        if state.is_null() {
            return Err(FmuError::NullPointer("FMUstate"));
        }
        let bytes = slice(serializedState as *const u8, size, "serializedState")?;
        let snap = Snapshot::from_bytes(bytes)?;
        snap.validate(inst.kind)?;
        let p = Box::into_raw(Box::new(snap));
        inst.states.push(p);
        // SAFETY: valid out-pointer.
        unsafe { *state = p as fmi2FMUstate };
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    call(
        c,
        "fmi2GetDirectionalDerivative",
        Func::GetDirectionalDerivative,
        |_| {
            Err(FmuError::Unsupported(
                "fmi2GetDirectionalDerivative (providesDirectionalDerivative=\"false\")",
            ))
        },
    )
}

// ---------------------------------------------------------------- Model Exchange

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2EnterEventMode", Func::EnterEventMode, |inst| {
        inst.mode = Mode::EventMode;
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    call(c, "fmi2NewDiscreteStates", Func::NewDiscreteStates, |_| {
        if info.is_null() {
            return Err(FmuError::NullPointer("fmi2EventInfo"));
        }
        // SAFETY: valid out-pointer. This model has no events.
        unsafe {
            *info = fmi2EventInfo {
                newDiscreteStatesNeeded: FMI2_FALSE,
                terminateSimulation: FMI2_FALSE,
                nominalsOfContinuousStatesChanged: FMI2_FALSE,
                valuesOfContinuousStatesChanged: FMI2_FALSE,
                nextEventTimeDefined: FMI2_FALSE,
                nextEventTime: 0.0,
            }
        };
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    call(
        c,
        "fmi2EnterContinuousTimeMode",
        Func::EnterContinuousTimeMode,
        |inst| {
            inst.mode = Mode::ContinuousTimeMode;
            Ok(FMI2_OK)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    call(
        c,
        "fmi2CompletedIntegratorStep",
        Func::CompletedIntegratorStep,
        |inst| {
            if enterEventMode.is_null() || terminateSimulation.is_null() {
                return Err(FmuError::NullPointer(
                    "enterEventMode or terminateSimulation",
                ));
            }
            inst.sim.completed_integrator_step();
            // SAFETY: valid out-pointers.
            unsafe {
                *enterEventMode = FMI2_FALSE;
                *terminateSimulation = FMI2_FALSE;
            }
            Ok(FMI2_OK)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    call(c, "fmi2SetTime", Func::SetTime, |inst| {
        ok(inst.set_time(time))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    call(
        c,
        "fmi2SetContinuousStates",
        Func::SetContinuousStates,
        |inst| {
            let x = slice(x, nx, "x")?;
            ok(inst.set_states(x))
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    call(
        c,
        "fmi2GetDerivatives",
        Func::GetStatesAndDerivatives,
        |inst| {
            let dx = slice_mut(derivatives, nx, "derivatives")?;
            ok(inst.get_derivatives(dx))
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    _eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    call(
        c,
        "fmi2GetEventIndicators",
        Func::GetStatesAndDerivatives,
        |_| {
            if ni != 0 {
                return Err(FmuError::OutOfRange {
                    name: "ni".into(),
                    value: ni as f64,
                    allowed: "0 (numberOfEventIndicators=\"0\")".into(),
                });
            }
            Ok(FMI2_OK)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    call(
        c,
        "fmi2GetContinuousStates",
        Func::GetStatesAndDerivatives,
        |inst| {
            let x = slice_mut(x, nx, "x")?;
            ok(inst.get_states(x))
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    call(
        c,
        "fmi2GetNominalsOfContinuousStates",
        Func::GetNominalsOfContinuousStates,
        |_| {
            let x = slice_mut(x_nominal, nx, "x_nominal")?;
            if nx != batwing_model::integrate::STATE_LEN {
                return Err(FmuError::OutOfRange {
                    name: "nx".into(),
                    value: nx as f64,
                    allowed: format!("{}", batwing_model::integrate::STATE_LEN),
                });
            }
            x.fill(1.0);
            Ok(FMI2_OK)
        },
    )
}

// ---------------------------------------------------------------- Co-Simulation

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    call(
        c,
        "fmi2SetRealInputDerivatives",
        Func::SetRealInputDerivatives,
        |_| {
            Err(FmuError::Unsupported(
                "fmi2SetRealInputDerivatives (canInterpolateInputs=\"false\")",
            ))
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    call(
        c,
        "fmi2GetRealOutputDerivatives",
        Func::GetRealOutputDerivatives,
        |_| {
            Err(FmuError::Unsupported(
                "fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder=\"0\")",
            ))
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2DoStep", Func::DoStep, |inst| {
        ok(inst.do_step(currentCommunicationPoint, communicationStepSize))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2CancelStep", Func::CancelStep, |_| {
        Err(FmuError::Unsupported(
            "fmi2CancelStep (fmi2DoStep never returns fmi2Pending)",
        ))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _s: c_int,
    value: *mut fmi2Status,
) -> fmi2Status {
    call(c, "fmi2GetStatus", Func::GetStatus, |_| {
        if value.is_null() {
            return Err(FmuError::NullPointer("value"));
        }
        // No asynchronous step is ever pending: no status to report.
        Ok(FMI2_DISCARD)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetRealStatus", Func::GetStatus, |inst| {
        if value.is_null() {
            return Err(FmuError::NullPointer("value"));
        }
        if s == FMI2_LAST_SUCCESSFUL_TIME {
            // SAFETY: valid out-pointer.
            unsafe { *value = inst.sim.last_successful_time };
            Ok(FMI2_OK)
        } else {
            Ok(FMI2_DISCARD)
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _s: c_int,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2GetIntegerStatus", Func::GetStatus, |_| {
        if value.is_null() {
            return Err(FmuError::NullPointer("value"));
        }
        Ok(FMI2_DISCARD)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2GetBooleanStatus", Func::GetStatus, |_| {
        if value.is_null() {
            return Err(FmuError::NullPointer("value"));
        }
        if s == FMI2_TERMINATED {
            // SAFETY: valid out-pointer. The slave never asks to stop.
            unsafe { *value = FMI2_FALSE };
            Ok(FMI2_OK)
        } else {
            Ok(FMI2_DISCARD)
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _s: c_int,
    value: *mut fmi2String,
) -> fmi2Status {
    call(c, "fmi2GetStringStatus", Func::GetStatus, |_| {
        if value.is_null() {
            return Err(FmuError::NullPointer("value"));
        }
        Ok(FMI2_DISCARD)
    })
}

/// The names of the 44 exported functions (for the `nm -D` test).
pub const EXPORTED: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
