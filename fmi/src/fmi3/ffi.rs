//! The C types of FMI 3.0 (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`), written out by
//! hand so that an FMU needs no bindgen. Enumerations cross the boundary as `c_int`, never
//! as Rust enums, so that a bad value from a host is an error and not undefined behaviour.
//! `fmi3Boolean` is C's `bool`, taken as a byte so that any bit pattern is defined.
#![allow(non_camel_case_types, non_snake_case)]

use std::os::raw::{c_char, c_int, c_void};

/// Opaque pointer to one FMU instance.
pub type fmi3Instance = *mut c_void;
/// Opaque pointer to the host's environment, passed back to its callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// Opaque pointer to a saved FMU state.
pub type fmi3FMUState = *mut c_void;
/// Value reference of a variable.
pub type fmi3ValueReference = u32;
/// 64-bit floating point.
pub type fmi3Float64 = f64;
/// 32-bit floating point.
pub type fmi3Float32 = f32;
/// Signed 32-bit integer.
pub type fmi3Int32 = i32;
/// Unsigned 64-bit integer.
pub type fmi3UInt64 = u64;
/// C `bool` as a byte (0 = false, anything else true).
pub type fmi3Boolean = u8;
/// Zero-terminated string.
pub type fmi3String = *const c_char;
/// Byte of a serialised state.
pub type fmi3Byte = u8;
/// Binary value: a pointer to bytes.
pub type fmi3Binary = *const u8;
/// Clock value (`bool`).
pub type fmi3Clock = u8;
/// fmi3Status as it crosses the boundary (the same numbers as fmi2Status).
pub type fmi3Status = c_int;
/// fmi3DependencyKind.
pub type fmi3DependencyKind = c_int;
/// fmi3IntervalQualifier.
pub type fmi3IntervalQualifier = c_int;

/// fmi3OK.
pub const FMI3_OK: fmi3Status = 0;
/// fmi3Error.
pub const FMI3_ERROR: fmi3Status = 3;
/// fmi3True.
pub const FMI3_TRUE: fmi3Boolean = 1;
/// fmi3False.
pub const FMI3_FALSE: fmi3Boolean = 0;

/// fmi3DependencyKind: fmi3Constant.
pub const FMI3_CONSTANT: fmi3DependencyKind = 1;
/// fmi3DependencyKind: fmi3Dependent.
pub const FMI3_DEPENDENT: fmi3DependencyKind = 5;

/// `fmi3LogMessageCallback`: `(instanceEnvironment, status, category, message)`.
pub type fmi3LogMessageCallback = Option<crate::fmi2::logger::Fmi3LogMessage>;

/// `fmi3IntermediateUpdateCallback` (never called: no intermediate update).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;

/// `fmi3ClockUpdateCallback` (Scheduled Execution, not provided).
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback` and `fmi3UnlockPreemptionCallback` (not provided).
pub type fmi3PreemptionCallback = Option<unsafe extern "C" fn()>;
