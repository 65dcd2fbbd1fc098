//! The C types of FMI 2.0 (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), written out by hand
//! so that an FMU needs no bindgen. Enumerations cross the boundary as `c_int`, never as
//! Rust enums, so that a bad value from a host is an error and not undefined behaviour.
#![allow(non_camel_case_types, non_snake_case)]

use std::os::raw::{c_char, c_int, c_uint, c_void};

/// Opaque pointer to one FMU instance.
pub type fmi2Component = *mut c_void;
/// Opaque pointer to the host's environment, passed back to the logger.
pub type fmi2ComponentEnvironment = *mut c_void;
/// Opaque pointer to a saved FMU state.
pub type fmi2FMUstate = *mut c_void;
/// Value reference of a variable.
pub type fmi2ValueReference = c_uint;
/// Real number (`double`).
pub type fmi2Real = f64;
/// Integer (`int`).
pub type fmi2Integer = c_int;
/// Boolean (`int`, 0 = false).
pub type fmi2Boolean = c_int;
/// Character.
pub type fmi2Char = c_char;
/// Zero-terminated string.
pub type fmi2String = *const fmi2Char;
/// Byte of a serialised state.
pub type fmi2Byte = c_char;
/// fmi2Status as it crosses the boundary.
pub type fmi2Status = c_int;

/// fmi2OK.
pub const FMI2_OK: fmi2Status = 0;
/// fmi2Warning.
pub const FMI2_WARNING: fmi2Status = 1;
/// fmi2Discard.
pub const FMI2_DISCARD: fmi2Status = 2;
/// fmi2Error.
pub const FMI2_ERROR: fmi2Status = 3;
/// fmi2Fatal.
pub const FMI2_FATAL: fmi2Status = 4;
/// fmi2Pending.
pub const FMI2_PENDING: fmi2Status = 5;

/// fmi2True.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// fmi2False.
pub const FMI2_FALSE: fmi2Boolean = 0;

/// fmi2Type: fmi2ModelExchange.
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// fmi2Type: fmi2CoSimulation.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// fmi2StatusKind: fmi2DoStepStatus.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
/// fmi2StatusKind: fmi2PendingStatus.
pub const FMI2_PENDING_STATUS: c_int = 1;
/// fmi2StatusKind: fmi2LastSuccessfulTime.
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
/// fmi2StatusKind: fmi2Terminated.
pub const FMI2_TERMINATED: c_int = 3;

/// The host's logger: `(env, instanceName, status, category, message, ...)`, printf-style.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
/// The host's `calloc`.
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// The host's `free`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// Asynchronous step finished (not used: this FMU never returns fmi2Pending).
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Logger.
    pub logger: fmi2CallbackLogger,
    /// Allocator.
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// Deallocator.
    pub freeMemory: fmi2CallbackFreeMemory,
    /// Step-finished notification.
    pub stepFinished: fmi2StepFinished,
    /// Environment pointer handed back to the logger.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// `fmi2EventInfo`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2EventInfo {
    /// Another event iteration is needed.
    pub newDiscreteStatesNeeded: fmi2Boolean,
    /// The model asks to stop.
    pub terminateSimulation: fmi2Boolean,
    /// Nominal values of the states changed.
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    /// Values of the states changed.
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    /// `nextEventTime` is meaningful.
    pub nextEventTimeDefined: fmi2Boolean,
    /// Time of the next time event, s.
    pub nextEventTime: fmi2Real,
}

/// The fmi2Status of a [`crate::Status`] (the same numbers).
pub const fn fmi2_status(status: crate::status::Status) -> fmi2Status {
    status as fmi2Status
}
