//! The FMU-state functions: get, set, free, serialise and deserialise. A state handed out is
//! a boxed [`Snapshot`] the instance keeps in its list until it is freed; a pointer not in
//! the list is refused. Each C function is the call prologue around a body that takes the
//! checked instance; the FMI 3.0 adapter runs the same bodies.
#![allow(clippy::missing_safety_doc)]

use std::os::raw::c_void;
use std::ptr;

use super::calls::Func;
use super::ffi::*;
use super::guard::{call, out, slice, slice_mut};
use super::instance::Instance;
use super::snapshot::Snapshot;
use crate::error::FmuError;
use crate::model::Model;
use crate::status::Status;

/// The live state `s` of this instance, or why not.
fn own_state<M: Model>(inst: &Instance<M>, s: *mut c_void) -> Result<*mut Snapshot<M>, FmuError> {
    let p = s as *mut Snapshot<M>;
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

/// fmi2GetFMUstate: a new state, or the given one overwritten when it is a live one.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2GetFMUstate", Func::FmuState, |inst| unsafe {
        save_state(inst, state)
    })
}

/// The body of fmi2GetFMUstate and fmi3GetFMUState on a checked instance.
///
/// # Safety
/// `state` NULL or valid for reads and writes.
pub unsafe fn save_state<M: Model>(
    inst: &mut Instance<M>,
    state: *mut *mut c_void,
) -> Result<Status, FmuError> {
    let state = unsafe { out(state, "FMUstate") }?;
    let snap = inst.snapshot();
    let existing = *state as *mut Snapshot<M>;
    if !existing.is_null() && inst.states.contains(&existing) {
        // SAFETY: one of ours, still alive.
        unsafe { *existing = snap };
    } else {
        let p = Box::into_raw(Box::new(snap));
        inst.states.push(p);
        *state = p as *mut c_void;
    }
    inst.event("state saved");
    Ok(Status::Ok)
}

/// fmi2SetFMUstate: restores a live state of this instance after checking it.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2SetFMUstate", Func::FmuState, |inst| {
        restore_state(inst, state)
    })
}

/// The body of fmi2SetFMUstate and fmi3SetFMUState: a live state of this instance, checked.
pub fn restore_state<M: Model>(
    inst: &mut Instance<M>,
    state: *mut c_void,
) -> Result<Status, FmuError> {
    let p = own_state(inst, state)?;
    // SAFETY: a live state of this instance.
    let snap = unsafe { (*p).clone() };
    inst.restore(&snap)?;
    inst.event("state restored");
    Ok(Status::Ok)
}

/// fmi2FreeFMUstate: frees a live state (a NULL state is nothing to free).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2FreeFMUstate", Func::FmuState, |inst| unsafe {
        free_state(inst, state)
    })
}

/// The body of fmi2FreeFMUstate and fmi3FreeFMUState.
///
/// # Safety
/// `state` NULL or valid for reads and writes.
pub unsafe fn free_state<M: Model>(
    inst: &mut Instance<M>,
    state: *mut *mut c_void,
) -> Result<Status, FmuError> {
    let state = unsafe { out(state, "FMUstate") }?;
    if state.is_null() {
        return Ok(Status::Ok);
    }
    let p = own_state(inst, *state)?;
    inst.states.retain(|&q| q != p);
    // SAFETY: made by Box::into_raw, removed from the list: freed once.
    drop(unsafe { Box::from_raw(p) });
    *state = ptr::null_mut();
    Ok(Status::Ok)
}

/// fmi2SerializedFMUstateSize.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call::<M>(
        c,
        "fmi2SerializedFMUstateSize",
        Func::FmuState,
        |inst| unsafe { state_size(inst, state, size) },
    )
}

/// The body of fmi2SerializedFMUstateSize and fmi3SerializedFMUStateSize.
///
/// # Safety
/// `size` NULL or valid for writes.
pub unsafe fn state_size<M: Model>(
    inst: &mut Instance<M>,
    state: *mut c_void,
    size: *mut usize,
) -> Result<Status, FmuError> {
    let p = own_state(inst, state)?;
    let size = unsafe { out(size, "size") }?;
    // SAFETY: a live state.
    *size = unsafe { (*p).to_bytes().len() };
    Ok(Status::Ok)
}

/// fmi2SerializeFMUstate: `size` must be the one fmi2SerializedFMUstateSize gave.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call::<M>(c, "fmi2SerializeFMUstate", Func::FmuState, |inst| unsafe {
        serialize_state(inst, state, serialized as *mut u8, size)
    })
}

/// The body of fmi2SerializeFMUstate and fmi3SerializeFMUState.
///
/// # Safety
/// `serialized` NULL or valid for `size` writes.
pub unsafe fn serialize_state<M: Model>(
    inst: &mut Instance<M>,
    state: *mut c_void,
    serialized: *mut u8,
    size: usize,
) -> Result<Status, FmuError> {
    let p = own_state(inst, state)?;
    // SAFETY: a live state.
    let bytes = unsafe { (*p).to_bytes() };
    if size != bytes.len() {
        return Err(FmuError::out_of_range(
            "size",
            size as f64,
            format!("{} (the serialized state size)", bytes.len()),
        ));
    }
    let out = unsafe { slice_mut(serialized, size, "serializedState") }?;
    out.copy_from_slice(&bytes);
    Ok(Status::Ok)
}

/// fmi2DeSerializeFMUstate: a new live state from checked bytes.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call::<M>(
        c,
        "fmi2DeSerializeFMUstate",
        Func::FmuState,
        |inst| unsafe { deserialize_state(inst, serialized as *const u8, size, state) },
    )
}

/// The body of fmi2DeSerializeFMUstate and fmi3DeserializeFMUState: the bytes decoded and
/// validated as fmi2SetFMUstate validates, then kept as a new live state.
///
/// # Safety
/// `serialized` NULL or valid for `size` reads; `state` NULL or valid for writes.
pub unsafe fn deserialize_state<M: Model>(
    inst: &mut Instance<M>,
    serialized: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Result<Status, FmuError> {
    let state = unsafe { out(state, "FMUstate") }?;
    let bytes = unsafe { slice(serialized, size, "serializedState") }?;
    let snap = Snapshot::<M>::from_bytes(bytes)?;
    snap.validate(inst.kind)?;
    let p = Box::into_raw(Box::new(snap));
    inst.states.push(p);
    *state = p as *mut c_void;
    Ok(Status::Ok)
}
