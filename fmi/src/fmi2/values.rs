//! fmi2Get* and fmi2Set* of Real, Integer, Boolean and String variables, by value reference
//! through the model's variable table. One prologue for all: [`get_as`] and [`set_as`]
//! convert the C arrays and the values (an Integer or Boolean travels as f64 inside);
//! Strings go through the String parameters' own table.
#![allow(clippy::missing_safety_doc)]

use std::ffi::CStr;

use super::calls::Func;
use super::ffi::*;
use super::guard::{call, ok, slice, slice_mut};
use crate::error::FmuError;
use crate::model::Model;
use crate::status::Status;
use crate::variable::VarType;

/// Reads `nvr` variables of type `ty` into `value`, each converted by `conv`.
pub unsafe fn get_as<M: Model, T: Copy>(
    c: fmi2Component,
    func: &'static str,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    conv: fn(f64) -> T,
) -> fmi2Status {
    call::<M>(c, func, Func::GetValues, |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        let mut tmp = vec![0.0; nvr];
        inst.get(ty, vrs, &mut tmp)?;
        for (o, v) in out.iter_mut().zip(tmp) {
            *o = conv(v);
        }
        Ok(Status::Ok)
    })
}

/// Writes `nvr` variables of type `ty` from `value`, each converted by `conv`.
pub unsafe fn set_as<M: Model, T: Copy>(
    c: fmi2Component,
    func: &'static str,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    conv: fn(T) -> f64,
) -> fmi2Status {
    call::<M>(c, func, Func::SetValues, |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let vals: Vec<f64> = slice(value, nvr, "value")?
            .iter()
            .map(|&v| conv(v))
            .collect();
        ok(inst.set(ty, vrs, &vals))
    })
}

/// fmi2GetString: the String parameters' values, as pointers that stay valid until the
/// next fmi2GetString of the instance.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    call::<M>(c, "fmi2GetString", Func::GetValues, |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        let texts = inst.get_strings(vrs)?;
        out.copy_from_slice(&texts);
        Ok(Status::Ok)
    })
}

/// fmi2SetString: every value reference must name a String parameter and every value be
/// a non-NULL UTF-8 string, or nothing is set.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    call::<M>(c, "fmi2SetString", Func::SetValues, |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let ptrs = slice(value, nvr, "value")?;
        let mut texts = Vec::with_capacity(nvr);
        for (&v, &p) in vrs.iter().zip(ptrs) {
            let name = inst.string_variable(v)?.name;
            if p.is_null() {
                return Err(FmuError::NullPointer(name));
            }
            // SAFETY: the host passes zero-terminated strings.
            let text = unsafe { CStr::from_ptr(p) }.to_str().map_err(|e| {
                FmuError::Model(format!(
                    "the value of String parameter {name} (vr {v}) is not UTF-8 ({e})"
                ))
            })?;
            texts.push(text.to_owned());
        }
        ok(inst.set_strings(vrs, texts))
    })
}

/// fmi2GetReal (written straight into the host's array).
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(c, "fmi2GetReal", Func::GetValues, |inst| {
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        ok(inst.get(VarType::Real, vrs, out))
    })
}

/// fmi2GetInteger.
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_as::<M, _>(c, "fmi2GetInteger", VarType::Integer, vr, nvr, value, |v| {
        v as fmi2Integer
    })
}

/// fmi2GetBoolean.
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_as::<M, _>(c, "fmi2GetBoolean", VarType::Boolean, vr, nvr, value, |v| {
        (v != 0.0) as fmi2Boolean
    })
}

/// fmi2SetReal.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set_as::<M, _>(c, "fmi2SetReal", VarType::Real, vr, nvr, value, |v| v)
}

/// fmi2SetInteger.
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set_as::<M, _>(c, "fmi2SetInteger", VarType::Integer, vr, nvr, value, |v| {
        v as f64
    })
}

/// fmi2SetBoolean.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set_as::<M, _>(c, "fmi2SetBoolean", VarType::Boolean, vr, nvr, value, |v| {
        (v != 0) as i32 as f64
    })
}
