//! The prologue every C function shares: find the instance behind the pointer, check the
//! call sequence ([`Func::allowed`], checked here and nowhere else), catch panics, log a
//! refusal through the host's logger and map [`FmuError`] to a status. Also the checked
//! conversions of C arrays and out-pointers.

use std::panic::{catch_unwind, AssertUnwindSafe};

use super::calls::{Func, Kinds, Modes};
use super::ffi::{fmi2Component, fmi2Status, fmi2_status, FMI2_ERROR, FMI2_FATAL, FMI2_OK};
use super::instance::{Instance, INSTANCE_MAGIC};
use super::mode::Mode;
use crate::error::FmuError;
use crate::model::Model;
use crate::status::Status;

/// The text of a caught panic.
fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The live instance behind `c`, or None for NULL or a foreign pointer.
///
/// # Safety
/// A non-NULL `c` must be a pointer this FMU returned from fmi2Instantiate and not freed
/// (the magic number catches some misuse).
pub unsafe fn instance<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: see the function's contract.
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    (inst.magic == INSTANCE_MAGIC).then_some(inst)
}

/// Refuses a call the call sequence does not allow in the instance's interface type or
/// state: fmi2Error, or fmi2Fatal in the Fatal state, with a log message.
fn refuse_sequence<M: Model>(
    inst: &Instance<M>,
    name: &str,
    (kinds, modes): (Kinds, Modes),
) -> Option<fmi2Status> {
    if !modes.contains(inst.mode) {
        if inst.mode == Mode::Fatal {
            inst.logger.log(
                FMI2_FATAL,
                "logStatusFatal",
                &format!("{name}: the instance is in the Fatal state"),
            );
            return Some(FMI2_FATAL);
        }
        let e = FmuError::IllegalCall {
            state: inst.mode.name(),
        };
        inst.logger
            .log(FMI2_ERROR, "logStatusError", &format!("{name}: {e}"));
        return Some(FMI2_ERROR);
    }
    if !kinds.contains(inst.kind) {
        let e = FmuError::WrongInterface {
            kind: inst.kind.name(),
        };
        inst.logger
            .log(FMI2_ERROR, "logStatusError", &format!("{name}: {e}"));
        return Some(FMI2_ERROR);
    }
    None
}

/// Runs `f` on the instance behind `c`: NULL or foreign pointers give fmi2Error; a call
/// the FMI 2.0 call sequence does not allow gives fmi2Error and changes nothing (fmi2Fatal
/// in the Fatal state); a panic gives fmi2Fatal (and the Fatal state), an [`FmuError`] its
/// status and a log message.
///
/// # Safety
/// As [`instance`].
pub unsafe fn call<M: Model>(
    c: fmi2Component,
    name: &'static str,
    func: Func,
    f: impl FnOnce(&mut Instance<M>) -> Result<Status, FmuError>,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { call_allowed(c, name, func.allowed(), f) }
}

/// [`call`] with the call sequence given as the interface types and states the function
/// may be called in (the FMI 3.0 adapter passes its own table's entry).
///
/// # Safety
/// As [`instance`].
pub unsafe fn call_allowed<M: Model>(
    c: fmi2Component,
    name: &str,
    allowed: (Kinds, Modes),
    f: impl FnOnce(&mut Instance<M>) -> Result<Status, FmuError>,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return FMI2_ERROR;
    };
    if inst.logger.calls_enabled() {
        inst.logger.log(FMI2_OK, "logCalls", name);
    }
    if let Some(status) = refuse_sequence(inst, name, allowed) {
        return status;
    }
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(Ok(status)) => fmi2_status(status),
        Ok(Err(e)) => {
            let status = e.status();
            inst.logger.log(
                fmi2_status(status),
                status.log_category(),
                &format!("{name}: {e}"),
            );
            fmi2_status(status)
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

/// `Ok` for a call that returns nothing else.
pub fn ok(r: Result<(), FmuError>) -> Result<Status, FmuError> {
    r.map(|()| Status::Ok)
}

/// A slice from a C array, NULL allowed only when `n` is 0.
///
/// # Safety
/// A non-NULL `p` must point to `n` valid elements.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &'static str) -> Result<&'a [T], FmuError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(FmuError::NullPointer(what));
    }
    // SAFETY: the host passes `n` valid elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice from a C array, NULL allowed only when `n` is 0.
///
/// # Safety
/// A non-NULL `p` must point to `n` writable elements.
pub unsafe fn slice_mut<'a, T>(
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

/// The target of an out-pointer, refusing NULL.
///
/// # Safety
/// A non-NULL `p` must be valid for writes.
pub unsafe fn out<'a, T>(p: *mut T, what: &'static str) -> Result<&'a mut T, FmuError> {
    // SAFETY: the caller's contract.
    unsafe { p.as_mut() }.ok_or(FmuError::NullPointer(what))
}
