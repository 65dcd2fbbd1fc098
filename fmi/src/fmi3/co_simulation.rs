//! The FMI 3.0 Co-Simulation functions: the step. No event mode, no early return, no
//! intermediate update, no output derivatives.
#![allow(clippy::missing_safety_doc)]

use super::calls::Func;
use super::ffi::*;
use super::guard::call;
use super::model::Fmi3Model;
use crate::error::FmuError;
use crate::status::Status;

/// The out-pointers of fmi3DoStep: eventHandlingNeeded, terminateSimulation, earlyReturn,
/// lastSuccessfulTime.
pub type StepOut = (
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Float64,
);

/// fmi3DoStep: one communication step; the out-pointers are checked before it and written
/// after it, also when it fails (the last successful time then says how far it got).
pub unsafe fn do_step<M: Fmi3Model>(
    c: fmi3Instance,
    current: fmi3Float64,
    h: fmi3Float64,
    (event, terminate, early, last): StepOut,
) -> fmi3Status {
    call::<M>(c, "fmi3DoStep", Func::DoStep, |inst| {
        if event.is_null() || terminate.is_null() || early.is_null() || last.is_null() {
            return Err(FmuError::NullPointer(
                "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime",
            ));
        }
        let r = inst.do_step(current, h);
        // SAFETY: checked non-NULL; the host passes valid out-pointers.
        unsafe {
            *event = FMI3_FALSE;
            *terminate = FMI3_FALSE;
            *early = FMI3_FALSE;
            *last = inst.sim.last_successful_time();
        }
        r.map(|()| Status::Ok)
    })
}

/// fmi3GetOutputDerivatives: not provided (maxOutputDerivativeOrder="0").
pub unsafe fn get_output_derivatives<M: Fmi3Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(
        c,
        "fmi3GetOutputDerivatives",
        Func::GetOutputDerivatives,
        |_| {
            Err(FmuError::Unsupported(
                "fmi3GetOutputDerivatives (maxOutputDerivativeOrder=\"0\")",
            ))
        },
    )
}

/// fmi3EnterStepMode: Co-Simulation without event mode is never in Event Mode, so the call
/// table refuses it.
pub unsafe fn enter_step_mode<M: Fmi3Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, "fmi3EnterStepMode", Func::EnterStepMode, |_| {
        Ok(Status::Ok)
    })
}
