//! The FMI 3.0 FMU-state functions: the FMI 2.0 adapter's bodies (the same snapshots, the
//! same bytes, the same validation on restore) behind FMI 3.0's names and call table.
#![allow(clippy::missing_safety_doc)]

use super::calls::Func;
use super::ffi::*;
use super::guard::call;
use super::model::Fmi3Model;
use crate::fmi2::fmu_states as body;

/// fmi3GetFMUState.
pub unsafe fn get_fmu_state<M: Fmi3Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    call::<M>(c, "fmi3GetFMUState", Func::FmuState, |inst| unsafe {
        body::save_state(inst, state)
    })
}

/// fmi3SetFMUState.
pub unsafe fn set_fmu_state<M: Fmi3Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    call::<M>(c, "fmi3SetFMUState", Func::FmuState, |inst| {
        body::restore_state(inst, state)
    })
}

/// fmi3FreeFMUState.
pub unsafe fn free_fmu_state<M: Fmi3Model>(
    c: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    call::<M>(c, "fmi3FreeFMUState", Func::FmuState, |inst| unsafe {
        body::free_state(inst, state)
    })
}

/// fmi3SerializedFMUStateSize.
pub unsafe fn serialized_fmu_state_size<M: Fmi3Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3SerializedFMUStateSize",
        Func::FmuState,
        |inst| unsafe { body::state_size(inst, state, size) },
    )
}

/// fmi3SerializeFMUState.
pub unsafe fn serialize_fmu_state<M: Fmi3Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    serialized: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    call::<M>(c, "fmi3SerializeFMUState", Func::FmuState, |inst| unsafe {
        body::serialize_state(inst, state, serialized, size)
    })
}

/// fmi3DeserializeFMUState.
pub unsafe fn deserialize_fmu_state<M: Fmi3Model>(
    c: fmi3Instance,
    serialized: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3DeserializeFMUState",
        Func::FmuState,
        |inst| unsafe { body::deserialize_state(inst, serialized, size, state) },
    )
}
