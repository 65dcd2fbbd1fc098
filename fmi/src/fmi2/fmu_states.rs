//! The FMU-state functions: get, set, free, serialise and deserialise. A state handed out is
//! a boxed [`Snapshot`] the instance keeps in its list until it is freed; a pointer not in
//! the list is refused.
#![allow(clippy::missing_safety_doc)]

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
fn own_state<M: Model>(inst: &Instance<M>, s: fmi2FMUstate) -> Result<*mut Snapshot<M>, FmuError> {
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
    call::<M>(c, "fmi2GetFMUstate", Func::FmuState, |inst| {
        let state = out(state, "FMUstate")?;
        let snap = inst.snapshot();
        let existing = *state as *mut Snapshot<M>;
        if !existing.is_null() && inst.states.contains(&existing) {
            // SAFETY: one of ours, still alive.
            unsafe { *existing = snap };
        } else {
            let p = Box::into_raw(Box::new(snap));
            inst.states.push(p);
            *state = p as fmi2FMUstate;
        }
        inst.event("state saved");
        Ok(Status::Ok)
    })
}

/// fmi2SetFMUstate: restores a live state of this instance after checking it.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2SetFMUstate", Func::FmuState, |inst| {
        let p = own_state(inst, state)?;
        // SAFETY: a live state of this instance.
        let snap = unsafe { (*p).clone() };
        inst.restore(&snap)?;
        inst.event("state restored");
        Ok(Status::Ok)
    })
}

/// fmi2FreeFMUstate: frees a live state (a NULL state is nothing to free).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2FreeFMUstate", Func::FmuState, |inst| {
        let state = out(state, "FMUstate")?;
        if state.is_null() {
            return Ok(Status::Ok);
        }
        let p = own_state(inst, *state)?;
        inst.states.retain(|&q| q != p);
        // SAFETY: made by Box::into_raw, removed from the list: freed once.
        drop(unsafe { Box::from_raw(p) });
        *state = ptr::null_mut();
        Ok(Status::Ok)
    })
}

/// fmi2SerializedFMUstateSize.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call::<M>(c, "fmi2SerializedFMUstateSize", Func::FmuState, |inst| {
        let p = own_state(inst, state)?;
        let size = out(size, "size")?;
        // SAFETY: a live state.
        *size = unsafe { (*p).to_bytes().len() };
        Ok(Status::Ok)
    })
}

/// fmi2SerializeFMUstate: `size` must be the one fmi2SerializedFMUstateSize gave.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call::<M>(c, "fmi2SerializeFMUstate", Func::FmuState, |inst| {
        let p = own_state(inst, state)?;
        // SAFETY: a live state.
        let bytes = unsafe { (*p).to_bytes() };
        if size != bytes.len() {
            return Err(FmuError::out_of_range(
                "size",
                size as f64,
                format!("{} (fmi2SerializedFMUstateSize)", bytes.len()),
            ));
        }
        let out = slice_mut(serialized as *mut u8, size, "serializedState")?;
        out.copy_from_slice(&bytes);
        Ok(Status::Ok)
    })
}

/// fmi2DeSerializeFMUstate: a new live state from checked bytes.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call::<M>(c, "fmi2DeSerializeFMUstate", Func::FmuState, |inst| {
        let state = out(state, "FMUstate")?;
        let bytes = slice(serialized as *const u8, size, "serializedState")?;
        let snap = Snapshot::<M>::from_bytes(bytes)?;
        snap.validate(inst.kind)?;
        let p = Box::into_raw(Box::new(snap));
        inst.states.push(p);
        *state = p as fmi2FMUstate;
        Ok(Status::Ok)
    })
}
