//! The prologue of every FMI 3.0 function that takes an instance: the FMI 2.0 adapter's
//! (instance lookup, panic catching, refusal logging, status mapping) with FMI 3.0's call
//! table.

use super::calls::Func;
use super::ffi::{fmi3Instance, fmi3Status};
use crate::error::FmuError;
use crate::fmi2::guard::call_allowed;
use crate::fmi2::Instance;
use crate::model::Model;
use crate::status::Status;

/// Runs `f` on the instance behind `c` when [`Func::allowed`] admits the call: NULL or
/// foreign pointers and refused calls give fmi3Error (fmi3Fatal in the Fatal state), a
/// panic gives fmi3Fatal and the Fatal state, an [`FmuError`] its status and a message.
///
/// # Safety
/// A non-NULL `c` must be a pointer this FMU returned from an fmi3Instantiate… function and
/// not freed.
pub unsafe fn call<M: Model>(
    c: fmi3Instance,
    name: &'static str,
    func: Func,
    f: impl FnOnce(&mut Instance<M>) -> Result<Status, FmuError>,
) -> fmi3Status {
    // SAFETY: the caller's contract.
    unsafe { call_allowed(c, name, func.allowed(), f) }
}
