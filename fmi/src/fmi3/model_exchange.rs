//! The FMI 3.0 Model Exchange functions. The framework's models have continuous states
//! only: no event indicators, no time events, nothing to update in Event Mode.
#![allow(clippy::missing_safety_doc)]

use super::calls::Func;
use super::ffi::*;
use super::guard::call;
use super::model::Fmi3Model;
use crate::error::FmuError;
use crate::fmi2::guard::{ok, out, slice, slice_mut};
use crate::fmi2::Mode;
use crate::status::Status;

/// fmi3EnterEventMode.
pub unsafe fn enter_event_mode<M: Fmi3Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, "fmi3EnterEventMode", Func::EnterEventMode, |inst| {
        inst.mode = Mode::EventMode;
        Ok(Status::Ok)
    })
}

/// fmi3EnterContinuousTimeMode.
pub unsafe fn enter_continuous_time_mode<M: Fmi3Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(
        c,
        "fmi3EnterContinuousTimeMode",
        Func::EnterContinuousTimeMode,
        |inst| {
            inst.mode = Mode::ContinuousTimeMode;
            Ok(Status::Ok)
        },
    )
}

/// fmi3EvaluateDiscreteStates: there are none.
pub unsafe fn evaluate_discrete_states<M: Fmi3Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(
        c,
        "fmi3EvaluateDiscreteStates",
        Func::EvaluateDiscreteStates,
        |_| Ok(Status::Ok),
    )
}

/// fmi3UpdateDiscreteStates: nothing to update, no event ahead; every out-pointer must be
/// valid.
#[allow(clippy::too_many_arguments, reason = "the C signature")]
pub unsafe fn update_discrete_states<M: Fmi3Model>(
    c: fmi3Instance,
    need_update: *mut fmi3Boolean,
    terminate: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_time_defined: *mut fmi3Boolean,
    next_time: *mut fmi3Float64,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3UpdateDiscreteStates",
        Func::UpdateDiscreteStates,
        |_| {
            let flags = [
                (need_update, "discreteStatesNeedUpdate"),
                (terminate, "terminateSimulation"),
                (nominals_changed, "nominalsOfContinuousStatesChanged"),
                (values_changed, "valuesOfContinuousStatesChanged"),
                (next_time_defined, "nextEventTimeDefined"),
            ];
            if let Some((_, what)) = flags.iter().find(|(p, _)| p.is_null()) {
                return Err(FmuError::NullPointer(what));
            }
            let t = unsafe { out(next_time, "nextEventTime") }?;
            for (p, _) in flags {
                // SAFETY: checked non-NULL; the host passes valid out-pointers.
                unsafe { *p = FMI3_FALSE };
            }
            *t = 0.0;
            Ok(Status::Ok)
        },
    )
}

/// fmi3CompletedIntegratorStep: tells the model; never asks for an event or a stop.
pub unsafe fn completed_integrator_step<M: Fmi3Model>(
    c: fmi3Instance,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3CompletedIntegratorStep",
        Func::CompletedIntegratorStep,
        |inst| {
            if enter_event_mode.is_null() || terminate_simulation.is_null() {
                return Err(FmuError::NullPointer(
                    "enterEventMode or terminateSimulation",
                ));
            }
            inst.sim.completed_integrator_step();
            // SAFETY: valid out-pointers.
            unsafe {
                *enter_event_mode = FMI3_FALSE;
                *terminate_simulation = FMI3_FALSE;
            }
            Ok(Status::Ok)
        },
    )
}

/// fmi3SetTime.
pub unsafe fn set_time<M: Fmi3Model>(c: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    call::<M>(c, "fmi3SetTime", Func::SetTime, |inst| {
        ok(inst.set_time(time))
    })
}

/// fmi3SetContinuousStates.
pub unsafe fn set_continuous_states<M: Fmi3Model>(
    c: fmi3Instance,
    x: *const fmi3Float64,
    nx: usize,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3SetContinuousStates",
        Func::SetContinuousStates,
        |inst| ok(inst.set_states(unsafe { slice(x, nx, "continuousStates") }?)),
    )
}

/// fmi3GetContinuousStateDerivatives.
pub unsafe fn get_derivatives<M: Fmi3Model>(
    c: fmi3Instance,
    dx: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3GetContinuousStateDerivatives",
        Func::GetStatesAndDerivatives,
        |inst| ok(inst.get_derivatives(unsafe { slice_mut(dx, nx, "derivatives") }?)),
    )
}

/// fmi3GetContinuousStates.
pub unsafe fn get_continuous_states<M: Fmi3Model>(
    c: fmi3Instance,
    x: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3GetContinuousStates",
        Func::GetStatesAndDerivatives,
        |inst| ok(inst.get_states(unsafe { slice_mut(x, nx, "continuousStates") }?)),
    )
}

/// fmi3GetEventIndicators: there are none, so `ni` must be 0.
pub unsafe fn get_event_indicators<M: Fmi3Model>(c: fmi3Instance, ni: usize) -> fmi3Status {
    call::<M>(
        c,
        "fmi3GetEventIndicators",
        Func::GetStatesAndDerivatives,
        |_| {
            if ni != 0 {
                return Err(FmuError::out_of_range(
                    "nEventIndicators",
                    ni as f64,
                    "0 (there are none)",
                ));
            }
            Ok(Status::Ok)
        },
    )
}

/// fmi3GetNominalsOfContinuousStates: 1 for every state.
pub unsafe fn get_nominals<M: Fmi3Model>(
    c: fmi3Instance,
    nominals: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3GetNominalsOfContinuousStates",
        Func::GetNominalsOfContinuousStates,
        |_| {
            let x = unsafe { slice_mut(nominals, nx, "nominals") }?;
            if nx != M::STATES.len() {
                return Err(FmuError::out_of_range(
                    "nContinuousStates",
                    nx as f64,
                    format!("{}", M::STATES.len()),
                ));
            }
            x.fill(1.0);
            Ok(Status::Ok)
        },
    )
}

/// fmi3GetNumberOfContinuousStates (`event_indicators` false) and
/// fmi3GetNumberOfEventIndicators (true, always 0).
pub unsafe fn number_of<M: Fmi3Model>(
    c: fmi3Instance,
    event_indicators: bool,
    n: *mut usize,
) -> fmi3Status {
    let name = if event_indicators {
        "fmi3GetNumberOfEventIndicators"
    } else {
        "fmi3GetNumberOfContinuousStates"
    };
    call::<M>(c, name, Func::GetNumbers, |_| {
        *unsafe { out(n, "number") }? = if event_indicators { 0 } else { M::STATES.len() };
        Ok(Status::Ok)
    })
}
