//! The FMI 2.0 functions common to Model Exchange and Co-Simulation: instantiation, the
//! experiment, initialisation, termination, reset, debug logging.
#![allow(clippy::missing_safety_doc)]

use std::os::raw::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use super::calls::Func;
use super::ffi::*;
use super::guard::{call, ok, slice, slice_mut};
use super::instance::{c_str, Instance, INSTANCE_MAGIC};
use super::logger::Logger;
use super::xml::guid;
use crate::error::FmuError;
use crate::model::{Kind, Model};
use crate::status::Status;

/// fmi2GetTypesPlatform.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2SetDebugLogging.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call::<M>(c, "fmi2SetDebugLogging", Func::SetDebugLogging, |inst| {
        let cats = slice(categories, n_categories, "categories")?;
        let mut names = Vec::with_capacity(cats.len());
        for &p in cats {
            names.push(c_str(p, "category")?);
        }
        ok(inst.logger.set(logging_on != 0, &names))
    })
}

/// The interface types `M` provides, in words ("Co-Simulation and Model Exchange").
pub fn interfaces_text<M: Model>() -> String {
    let mut names: Vec<&str> = M::INTERFACES.iter().map(|k| k.name()).collect();
    names.sort_unstable();
    names.join(" and ")
}

/// fmi2Instantiate: NULL (with a message through the host's logger) for an unknown
/// fmuType or one the model does not provide ([`Model::INTERFACES`]), a GUID of another FMU or an empty instance name.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(|| {
        if functions.is_null() {
            return ptr::null_mut();
        }
        // SAFETY: non-NULL, points to the host's callback struct; we copy it.
        let callbacks = unsafe { *functions };
        let name = unsafe { c_str(instance_name, "instanceName") }.unwrap_or_default();
        let logger = Logger::new(Some(callbacks), &name, logging_on != 0);
        let refuse = |why: String| {
            logger.log(
                FMI2_ERROR,
                "logStatusError",
                &format!("fmi2Instantiate: {why}"),
            );
            ptr::null_mut()
        };
        if instance_name.is_null() || name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        let kind = match fmu_type {
            FMI2_MODEL_EXCHANGE => Kind::ModelExchange,
            FMI2_CO_SIMULATION => Kind::CoSimulation,
            other => return refuse(format!("unknown fmuType {other}")),
        };
        if !M::INTERFACES.contains(&kind) {
            return refuse(format!(
                "fmuType {fmu_type} ({}): this FMU provides only {}",
                kind.name(),
                interfaces_text::<M>()
            ));
        }
        match unsafe { c_str(fmu_guid, "fmuGUID") } {
            Ok(g) if g == guid::<M>() => {}
            Ok(g) => {
                return refuse(format!(
                    "GUID {g} does not match this FMU's {}",
                    guid::<M>()
                ))
            }
            Err(e) => return refuse(e.to_string()),
        }
        let inst = Instance::<M>::new(kind, logger);
        inst.event(&format!("instantiated as {kind:?}"));
        Box::into_raw(Box::new(inst)) as fmi2Component
    });
    r.unwrap_or(ptr::null_mut())
}

/// fmi2FreeInstance: frees the instance and the FMU states it handed out.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let inst = c as *mut Instance<M>;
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

/// fmi2SetupExperiment (the tolerance is not used).
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    call::<M>(c, "fmi2SetupExperiment", Func::SetupExperiment, |inst| {
        ok(inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time)))
    })
}

/// fmi2EnterInitializationMode.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(
        c,
        "fmi2EnterInitializationMode",
        Func::EnterInitializationMode,
        |inst| ok(inst.enter_initialization()),
    )
}

/// fmi2ExitInitializationMode.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(
        c,
        "fmi2ExitInitializationMode",
        Func::ExitInitializationMode,
        |inst| ok(inst.exit_initialization()),
    )
}

/// fmi2Terminate.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2Terminate", Func::Terminate, |inst| {
        ok(inst.terminate())
    })
}

/// fmi2Reset.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2Reset", Func::Reset, |inst| {
        inst.reset();
        Ok(Status::Ok)
    })
}

/// fmi2GetDirectionalDerivative: the unknowns `(vUnknown_ref, nUnknown)` along the seed
/// `dvKnown` over the knowns `(vKnown_ref, nKnown)`, into `dvUnknown` (refused when the
/// model does not provide it).
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    (unknown, n_unknown): (*const fmi2ValueReference, usize),
    (known, n_known): (*const fmi2ValueReference, usize),
    seed: *const fmi2Real,
    out: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(
        c,
        "fmi2GetDirectionalDerivative",
        Func::GetDirectionalDerivative,
        |inst| {
            if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
                return Err(FmuError::Unsupported(
                    "fmi2GetDirectionalDerivative (providesDirectionalDerivative=\"false\")",
                ));
            }
            let unknowns = slice(unknown, n_unknown, "vUnknown_ref")?;
            let knowns = slice(known, n_known, "vKnown_ref")?;
            let seed = slice(seed, n_known, "dvKnown")?;
            let out = slice_mut(out, n_unknown, "dvUnknown")?;
            ok(inst.directional_derivative(unknowns, knowns, seed, out))
        },
    )
}
