//! fmi3Get… and fmi3Set… through the variable table. Scalars of the FMI 2.0 table keep
//! their value references: Reals are Float64, Integers Int32, Booleans Boolean, and the
//! structural parameter ([`Fmi3Model::SIZE_PARAMETER`]) is UInt64. The arrays are Float64
//! outputs of the structural length; `nValues` counts every element. The other base types
//! have no variables: any value reference of theirs is refused.
#![allow(clippy::missing_safety_doc)]

use super::calls::Func;
use super::ffi::*;
use super::guard::call;
use super::model::{array_by_vr, size_variable, time_vr, Fmi3Model};
use crate::error::FmuError;
use crate::fmi2::guard::{ok, slice, slice_mut};
use crate::fmi2::{Instance, Mode};
use crate::model::by_vr;
use crate::status::Status;
use crate::variable::{Access, VarType};

/// The FMI 3.0 types of the framework's variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type3 {
    /// Float64: the table's Reals and the arrays.
    Float64,
    /// Int32: the table's Integers but the structural parameter.
    Int32,
    /// UInt64: the structural parameter.
    UInt64,
    /// Boolean: the table's Booleans.
    Boolean,
}

impl Type3 {
    /// The XML element name.
    pub fn name(self) -> &'static str {
        match self {
            Type3::Float64 => "Float64",
            Type3::Int32 => "Int32",
            Type3::UInt64 => "UInt64",
            Type3::Boolean => "Boolean",
        }
    }
}

/// The FMI 3.0 type of the table's scalar with value reference `vr`.
pub fn scalar_type<M: Fmi3Model>(vr: u32) -> Option<Type3> {
    let v = by_vr::<M>(vr)?;
    Some(match v.ty {
        VarType::Real => Type3::Float64,
        VarType::Boolean => Type3::Boolean,
        VarType::Integer if v.name == M::SIZE_PARAMETER => Type3::UInt64,
        VarType::Integer => Type3::Int32,
    })
}

/// The number of elements of every array now (the structural parameter's value).
pub fn array_len<M: Fmi3Model>(inst: &Instance<M>) -> usize {
    match size_variable::<M>().access {
        Access::Param { get, .. } => get(&inst.config) as usize,
        _ => 0,
    }
}

/// Refuses `vr` unless it is a scalar of type `ty`; returns the table's type.
fn scalar_of<M: Fmi3Model>(vr: u32, ty: Type3) -> Result<VarType, FmuError> {
    match scalar_type::<M>(vr) {
        Some(t) if t == ty => Ok(by_vr::<M>(vr).expect("scalar").ty),
        _ => Err(FmuError::UnknownValueReference {
            vr,
            kind: ty.name(),
        }),
    }
}

/// The values of scalars `vrs` of type `ty`, as f64.
fn get_scalars<M: Fmi3Model>(
    inst: &mut Instance<M>,
    ty: Type3,
    vrs: &[u32],
) -> Result<Vec<f64>, FmuError> {
    let mut out = vec![0.0; vrs.len()];
    for (k, &vr) in vrs.iter().enumerate() {
        let t = scalar_of::<M>(vr, ty)?;
        inst.get(t, &[vr], &mut out[k..=k])?;
    }
    Ok(out)
}

/// Refuses `n_values` unless it is `want` (one per scalar).
fn check_count(n_values: usize, want: usize) -> Result<(), FmuError> {
    if n_values != want {
        return Err(FmuError::out_of_range(
            "nValues",
            n_values as f64,
            format!("{want} (the elements of the variables asked for)"),
        ));
    }
    Ok(())
}

/// fmi3GetFloat64 on a checked instance: scalars and arrays, `out` holding every element.
pub fn get_float64_values<M: Fmi3Model>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    out: &mut [f64],
) -> Result<(), FmuError> {
    if inst.mode == Mode::InitializationMode {
        inst.ensure_started()?;
    }
    let n = array_len(inst);
    let want: usize = vrs
        .iter()
        .map(|&vr| array_by_vr::<M>(vr).map_or(1, |_| n))
        .sum();
    check_count(out.len(), want)?;
    let mut at = 0;
    for &vr in vrs {
        if let Some((_, a)) = array_by_vr::<M>(vr) {
            (a.get)(&mut inst.sim, &mut out[at..at + n]);
            at += n;
        } else if vr == time_vr::<M>() {
            out[at] = inst.sim.time();
            at += 1;
        } else {
            scalar_of::<M>(vr, Type3::Float64)?;
            inst.get(VarType::Real, &[vr], &mut out[at..=at])?;
            at += 1;
        }
    }
    Ok(())
}

/// fmi3GetFloat64.
pub unsafe fn get_float64<M: Fmi3Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    call::<M>(c, "fmi3GetFloat64", Func::GetValues, |inst| {
        let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
        let out = unsafe { slice_mut(values, n_values, "values") }?;
        ok(get_float64_values(inst, vrs, out))
    })
}

/// The body of the fmi3Set… functions: scalars `vrs` of type `ty` set to `values`, checked
/// first (an array is an output and never settable).
fn set_scalars<M: Fmi3Model>(
    inst: &mut Instance<M>,
    ty: Type3,
    vrs: &[u32],
    values: &[f64],
) -> Result<Status, FmuError> {
    check_count(values.len(), vrs.len())?;
    let mut t = VarType::Real;
    for &vr in vrs {
        if let Some((_, a)) = array_by_vr::<M>(vr) {
            return Err(FmuError::NotSettable {
                name: a.name,
                vr,
                when: "ever (an output)",
            });
        }
        if vr == time_vr::<M>() {
            return Err(FmuError::NotSettable {
                name: "time",
                vr,
                when: "ever (the independent variable)",
            });
        }
        t = scalar_of::<M>(vr, ty)?;
    }
    if vrs.is_empty() {
        return Ok(Status::Ok);
    }
    ok(inst.set(t, vrs, values))
}

/// fmi3SetFloat64.
pub unsafe fn set_float64<M: Fmi3Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    call::<M>(c, "fmi3SetFloat64", Func::SetValues, |inst| {
        let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
        let v = unsafe { slice(values, n_values, "values") }?;
        set_scalars(inst, Type3::Float64, vrs, v)
    })
}

/// The fmi3Get… function of scalar type `ty` with C value type `T`.
pub unsafe fn get_as<M: Fmi3Model, T>(
    c: fmi3Instance,
    name: &'static str,
    ty: Type3,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*mut T, usize),
    conv: impl Fn(f64) -> T,
) -> fmi3Status {
    call::<M>(c, name, Func::GetValues, |inst| {
        let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
        let out = unsafe { slice_mut(values, n_values, "values") }?;
        check_count(n_values, nvr)?;
        if inst.mode == Mode::InitializationMode {
            inst.ensure_started()?;
        }
        let got = get_scalars(inst, ty, vrs)?;
        for (slot, v) in out.iter_mut().zip(got) {
            *slot = conv(v);
        }
        Ok(Status::Ok)
    })
}

/// The fmi3Set… function of scalar type `ty` with C value type `T`.
pub unsafe fn set_as<M: Fmi3Model, T: Copy>(
    c: fmi3Instance,
    name: &'static str,
    ty: Type3,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*const T, usize),
    conv: impl Fn(T) -> f64,
) -> fmi3Status {
    call::<M>(c, name, Func::SetValues, |inst| {
        let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
        let v: Vec<f64> = unsafe { slice(values, n_values, "values") }?
            .iter()
            .map(|&x| conv(x))
            .collect();
        set_scalars(inst, ty, vrs, &v)
    })
}

/// An fmi3Get… or fmi3Set… of a base type without variables (Float32, the other integer
/// types, String, Binary, Clock): any value reference is refused, none is a no-op.
pub unsafe fn none_of<M: Fmi3Model>(
    c: fmi3Instance,
    name: &'static str,
    func: Func,
    kind: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    call::<M>(c, name, func, |_| {
        let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
        match vrs.first() {
            Some(&vr) => Err(FmuError::UnknownValueReference { vr, kind }),
            None => Ok(Status::Ok),
        }
    })
}
