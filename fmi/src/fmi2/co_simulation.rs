//! The Co-Simulation functions: the step, and the status queries. There is no asynchronous
//! step (`fmi2DoStep` never returns fmi2Pending) and no input or output derivatives.
#![allow(clippy::missing_safety_doc)]

use std::os::raw::c_int;

use super::calls::Func;
use super::ffi::*;
use super::guard::{call, ok, out};
use super::instance::Instance;
use crate::error::FmuError;
use crate::model::Model;
use crate::status::Status;

/// The prologue of the fmi2Get*Status functions: refuses a NULL `value`, then `f` answers
/// for status kind `s` (Discard when there is nothing to report).
pub unsafe fn status_query<M: Model, T>(
    c: fmi2Component,
    name: &'static str,
    s: c_int,
    value: *mut T,
    f: impl FnOnce(&Instance<M>, c_int, &mut T) -> Status,
) -> fmi2Status {
    call::<M>(c, name, Func::GetStatus, |inst| {
        let value = out(value, "value")?;
        Ok(f(inst, s, value))
    })
}

/// fmi2SetRealInputDerivatives: not provided.
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(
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

/// fmi2GetRealOutputDerivatives: not provided.
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(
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

/// fmi2DoStep.
pub unsafe fn do_step<M: Model>(c: fmi2Component, current: fmi2Real, h: fmi2Real) -> fmi2Status {
    call::<M>(c, "fmi2DoStep", Func::DoStep, |inst| {
        ok(inst.do_step(current, h))
    })
}

/// fmi2CancelStep: not provided.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2CancelStep", Func::CancelStep, |_| {
        Err(FmuError::Unsupported(
            "fmi2CancelStep (fmi2DoStep never returns fmi2Pending)",
        ))
    })
}

/// fmi2GetStatus: no asynchronous step is ever pending, so no status to report.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Status,
) -> fmi2Status {
    status_query::<M, _>(c, "fmi2GetStatus", s, value, |_, _, _| Status::Discard)
}

/// fmi2GetRealStatus: the last successful time.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Real,
) -> fmi2Status {
    status_query::<M, _>(c, "fmi2GetRealStatus", s, value, |inst, s, v| {
        if s == FMI2_LAST_SUCCESSFUL_TIME {
            *v = inst.sim.last_successful_time();
            Status::Ok
        } else {
            Status::Discard
        }
    })
}

/// fmi2GetIntegerStatus: nothing to report.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Integer,
) -> fmi2Status {
    status_query::<M, _>(c, "fmi2GetIntegerStatus", s, value, |_, _, _| {
        Status::Discard
    })
}

/// fmi2GetBooleanStatus: the slave never asks to stop.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    status_query::<M, _>(c, "fmi2GetBooleanStatus", s, value, |_, s, v| {
        if s == FMI2_TERMINATED {
            *v = FMI2_FALSE;
            Status::Ok
        } else {
            Status::Discard
        }
    })
}

/// fmi2GetStringStatus: nothing to report.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2String,
) -> fmi2Status {
    status_query::<M, _>(c, "fmi2GetStringStatus", s, value, |_, _, _| {
        Status::Discard
    })
}
