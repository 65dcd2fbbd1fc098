//! The FMI 3.0 functions common to the interface types: instantiation, initialisation,
//! termination, reset, debug logging, and what this framework does not provide
//! (Scheduled Execution, Configuration Mode, clocks), each refused with fmi3Error.
#![allow(clippy::missing_safety_doc)]

use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use super::calls::Func;
use super::ffi::*;
use super::guard::call;
use super::model::Fmi3Model;
use super::xml::instantiation_token;
use crate::error::FmuError;
use crate::fmi2::guard::{ok, slice};
use crate::fmi2::instance::{c_str, INSTANCE_MAGIC};
use crate::fmi2::{Instance, Logger};
use crate::model::Kind;
use crate::status::Status;

/// fmi3GetVersion.
pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// fmi3SetDebugLogging.
pub unsafe fn set_debug_logging<M: Fmi3Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    call::<M>(c, "fmi3SetDebugLogging", Func::SetDebugLogging, |inst| {
        let cats = unsafe { slice(categories, n_categories, "categories") }?;
        let mut names = Vec::with_capacity(cats.len());
        for &p in cats {
            names.push(unsafe { c_str(p, "category") }?);
        }
        ok(inst.logger.set(logging_on != 0, &names))
    })
}

/// What the instantiate functions share: NULL (with a message through the host's logger)
/// for an empty instance name or a token of another FMU; otherwise a new instance of
/// `kind`.
pub unsafe fn instantiate<M: Fmi3Model>(
    kind: Kind,
    instance_name: fmi3String,
    token: fmi3String,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let r = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { c_str(instance_name, "instanceName") }.unwrap_or_default();
        let logger = Logger::fmi3(environment, log_message, &name, logging_on != 0);
        let refuse = |why: String| {
            logger.log(
                FMI3_ERROR,
                "logStatusError",
                &format!("fmi3Instantiate: {why}"),
            );
            ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        match unsafe { c_str(token, "instantiationToken") } {
            Ok(g) if g == instantiation_token::<M>() => {}
            Ok(g) => {
                return refuse(format!(
                    "instantiationToken {g} does not match this FMU's {}",
                    instantiation_token::<M>()
                ))
            }
            Err(e) => return refuse(e.to_string()),
        }
        let inst = Instance::<M>::new(kind, logger);
        inst.event(&format!("instantiated as {kind:?}"));
        Box::into_raw(Box::new(inst)) as fmi3Instance
    }));
    r.unwrap_or(ptr::null_mut())
}

/// fmi3InstantiateCoSimulation: refuses event mode and early return (NULL with a message).
#[allow(clippy::too_many_arguments, reason = "the C signature")]
pub unsafe fn instantiate_co_simulation<M: Fmi3Model>(
    instance_name: fmi3String,
    token: fmi3String,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    n_required_intermediate: usize,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    if event_mode_used != 0 || early_return_allowed != 0 || n_required_intermediate != 0 {
        let logger = Logger::fmi3(environment, log_message, "", true);
        logger.log(FMI3_ERROR, "logStatusError", "fmi3InstantiateCoSimulation: eventModeUsed, earlyReturnAllowed and requiredIntermediateVariables are not supported (hasEventMode=\"false\", no early return, no intermediate update)");
        return ptr::null_mut();
    }
    unsafe {
        instantiate::<M>(
            Kind::CoSimulation,
            instance_name,
            token,
            logging_on,
            environment,
            log_message,
        )
    }
}

/// fmi3InstantiateScheduledExecution: not provided, always NULL (with a message).
pub unsafe fn instantiate_scheduled_execution(
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let logger = Logger::fmi3(environment, log_message, "", true);
    logger.log(
        FMI3_ERROR,
        "logStatusError",
        "fmi3InstantiateScheduledExecution: this FMU has no Scheduled Execution interface",
    );
    ptr::null_mut()
}

/// fmi3FreeInstance: the FMI 2.0 adapter's (frees the instance and its FMU states).
pub unsafe fn free_instance<M: Fmi3Model>(c: fmi3Instance) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let inst = c as *mut Instance<M>;
        // SAFETY: a pointer from fmi3Instantiate…, freed once.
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

/// fmi3EnterInitializationMode: the experiment (the tolerance is not used), then
/// Initialization Mode.
pub unsafe fn enter_initialization_mode<M: Fmi3Model>(
    c: fmi3Instance,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3EnterInitializationMode",
        Func::EnterInitializationMode,
        |inst| {
            inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))?;
            ok(inst.enter_initialization())
        },
    )
}

/// fmi3ExitInitializationMode.
pub unsafe fn exit_initialization_mode<M: Fmi3Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(
        c,
        "fmi3ExitInitializationMode",
        Func::ExitInitializationMode,
        |inst| ok(inst.exit_initialization()),
    )
}

/// fmi3Terminate.
pub unsafe fn terminate<M: Fmi3Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, "fmi3Terminate", Func::Terminate, |inst| {
        ok(inst.terminate())
    })
}

/// fmi3Reset.
pub unsafe fn reset<M: Fmi3Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, "fmi3Reset", Func::Reset, |inst| {
        inst.reset();
        Ok(Status::Ok)
    })
}

/// A function this FMU does not provide: fmi3Error naming it, nothing changed.
pub unsafe fn not_provided<M: Fmi3Model>(c: fmi3Instance, name: &'static str) -> fmi3Status {
    call::<M>(c, name, Func::NotProvided, |_| {
        Err(FmuError::Unsupported(name))
    })
}
