//! The Model Exchange functions. The framework's models have continuous states only: no
//! event indicators and no time events.
#![allow(clippy::missing_safety_doc)]

use super::calls::Func;
use super::ffi::*;
use super::guard::{call, ok, out, slice, slice_mut};
use super::mode::Mode;
use crate::error::FmuError;
use crate::model::Model;
use crate::status::Status;

/// fmi2EnterEventMode.
pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2EnterEventMode", Func::EnterEventMode, |inst| {
        inst.mode = Mode::EventMode;
        Ok(Status::Ok)
    })
}

/// fmi2NewDiscreteStates: nothing to update, no event ahead.
pub unsafe fn new_discrete_states<M: Model>(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    call::<M>(c, "fmi2NewDiscreteStates", Func::NewDiscreteStates, |_| {
        *out(info, "fmi2EventInfo")? = fmi2EventInfo {
            newDiscreteStatesNeeded: FMI2_FALSE,
            terminateSimulation: FMI2_FALSE,
            nominalsOfContinuousStatesChanged: FMI2_FALSE,
            valuesOfContinuousStatesChanged: FMI2_FALSE,
            nextEventTimeDefined: FMI2_FALSE,
            nextEventTime: 0.0,
        };
        Ok(Status::Ok)
    })
}

/// fmi2EnterContinuousTimeMode.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(
        c,
        "fmi2EnterContinuousTimeMode",
        Func::EnterContinuousTimeMode,
        |inst| {
            inst.mode = Mode::ContinuousTimeMode;
            Ok(Status::Ok)
        },
    )
}

/// fmi2CompletedIntegratorStep: tells the model; never asks for an event or a stop.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(
        c,
        "fmi2CompletedIntegratorStep",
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
                *enter_event_mode = FMI2_FALSE;
                *terminate_simulation = FMI2_FALSE;
            }
            Ok(Status::Ok)
        },
    )
}

/// fmi2SetTime.
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    call::<M>(c, "fmi2SetTime", Func::SetTime, |inst| {
        ok(inst.set_time(time))
    })
}

/// fmi2SetContinuousStates.
pub unsafe fn set_continuous_states<M: Model>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    call::<M>(
        c,
        "fmi2SetContinuousStates",
        Func::SetContinuousStates,
        |inst| ok(inst.set_states(slice(x, nx, "x")?)),
    )
}

/// fmi2GetDerivatives.
pub unsafe fn get_derivatives<M: Model>(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    call::<M>(
        c,
        "fmi2GetDerivatives",
        Func::GetStatesAndDerivatives,
        |inst| ok(inst.get_derivatives(slice_mut(derivatives, nx, "derivatives")?)),
    )
}

/// fmi2GetEventIndicators: there are none, so `ni` must be 0.
pub unsafe fn get_event_indicators<M: Model>(c: fmi2Component, ni: usize) -> fmi2Status {
    call::<M>(
        c,
        "fmi2GetEventIndicators",
        Func::GetStatesAndDerivatives,
        |_| {
            if ni != 0 {
                return Err(FmuError::out_of_range(
                    "ni",
                    ni as f64,
                    "0 (numberOfEventIndicators=\"0\")",
                ));
            }
            Ok(Status::Ok)
        },
    )
}

/// fmi2GetContinuousStates.
pub unsafe fn get_continuous_states<M: Model>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    call::<M>(
        c,
        "fmi2GetContinuousStates",
        Func::GetStatesAndDerivatives,
        |inst| ok(inst.get_states(slice_mut(x, nx, "x")?)),
    )
}

/// fmi2GetNominalsOfContinuousStates: 1 for every state.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    call::<M>(
        c,
        "fmi2GetNominalsOfContinuousStates",
        Func::GetNominalsOfContinuousStates,
        |_| {
            let x = slice_mut(x_nominal, nx, "x_nominal")?;
            if nx != M::STATES.len() {
                return Err(FmuError::out_of_range(
                    "nx",
                    nx as f64,
                    format!("{}", M::STATES.len()),
                ));
            }
            x.fill(1.0);
            Ok(Status::Ok)
        },
    )
}
