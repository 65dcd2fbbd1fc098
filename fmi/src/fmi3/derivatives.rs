//! fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative over the scalars, and
//! fmi3GetVariableDependencies. The model's engine is forward mode: the adjoint (the
//! transposed Jacobian times the seed) is built from one forward pass per known, so it
//! costs `nKnowns` directional derivatives.
#![allow(clippy::missing_safety_doc)]

use super::calls::Func;
use super::ffi::*;
use super::guard::call;
use super::model::{array_by_vr, Fmi3Model};
use super::structure::dependencies_of;
use crate::error::FmuError;
use crate::fmi2::guard::{ok, out, slice, slice_mut};
use crate::fmi2::Instance;
use crate::status::Status;
use crate::variable::DependencyKind;

/// Refuses an array among `vrs` (derivatives are over scalars only).
fn scalars_only<M: Fmi3Model>(
    vrs: &[u32],
    part: &'static str,
    kind: &'static str,
) -> Result<(), FmuError> {
    match vrs
        .iter()
        .find_map(|&vr| array_by_vr::<M>(vr).map(|(_, a)| (vr, a)))
    {
        Some((vr, a)) => Err(FmuError::NotDifferentiable {
            name: a.name,
            vr,
            part,
            kind,
        }),
        None => Ok(()),
    }
}

/// Refuses a length `n` that is not `want`.
fn check_len(what: &str, n: usize, want: usize) -> Result<(), FmuError> {
    if n == want {
        Ok(())
    } else {
        Err(FmuError::out_of_range(what, n as f64, format!("{want}")))
    }
}

/// The adjoint on a checked instance: `out[j] = Σ_i seed[i] ∂unknowns[i]/∂knowns[j]`,
/// column by column from forward passes.
pub fn adjoint<M: Fmi3Model>(
    inst: &mut Instance<M>,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    out: &mut [f64],
) -> Result<(), FmuError> {
    if let Some(k) = seed.iter().position(|s| !s.is_finite()) {
        return Err(FmuError::out_of_range(
            format!("seed {k}"),
            seed[k],
            "finite",
        ));
    }
    let mut column = vec![0.0; unknowns.len()];
    let mut result = vec![0.0; knowns.len()];
    for (j, &known) in knowns.iter().enumerate() {
        inst.directional_derivative(unknowns, &[known], &[1.0], &mut column)?;
        result[j] = seed.iter().zip(&column).map(|(s, c)| s * c).sum();
    }
    out.copy_from_slice(&result);
    Ok(())
}

/// fmi3GetDirectionalDerivative (`nSeed` = `nKnowns`, `nSensitivity` = `nUnknowns`) and,
/// with `adjoint_mode`, fmi3GetAdjointDerivative (`nSeed` = `nUnknowns`, `nSensitivity` =
/// `nKnowns`).
#[allow(clippy::too_many_arguments, reason = "the C signature")]
pub unsafe fn derivative<M: Fmi3Model>(
    c: fmi3Instance,
    adjoint_mode: bool,
    (unknowns, n_unknowns): (*const fmi3ValueReference, usize),
    (knowns, n_knowns): (*const fmi3ValueReference, usize),
    (seed, n_seed): (*const fmi3Float64, usize),
    (sensitivity, n_sensitivity): (*mut fmi3Float64, usize),
) -> fmi3Status {
    let name = if adjoint_mode {
        "fmi3GetAdjointDerivative"
    } else {
        "fmi3GetDirectionalDerivative"
    };
    call::<M>(c, name, Func::Derivatives, |inst| {
        let u = unsafe { slice(unknowns, n_unknowns, "unknowns") }?;
        let k = unsafe { slice(knowns, n_knowns, "knowns") }?;
        let s = unsafe { slice(seed, n_seed, "seed") }?;
        let out = unsafe { slice_mut(sensitivity, n_sensitivity, "sensitivity") }?;
        let kind = inst.kind.name();
        scalars_only::<M>(u, "an unknown", kind)?;
        scalars_only::<M>(k, "a known", kind)?;
        let (seed_len, out_len) = if adjoint_mode {
            (u.len(), k.len())
        } else {
            (k.len(), u.len())
        };
        check_len("nSeed", s.len(), seed_len)?;
        check_len("nSensitivity", out.len(), out_len)?;
        if adjoint_mode {
            // Checks the lists (and the instance) with a zero seed before the passes.
            let mut probe = vec![0.0; u.len()];
            inst.directional_derivative(u, k, &vec![0.0; k.len()], &mut probe)?;
            ok(adjoint(inst, u, k, s, out))
        } else {
            ok(inst.directional_derivative(u, k, s, out))
        }
    })
}

/// The declared knowns of `dependent` (an output or a state derivative).
fn known_list<M: Fmi3Model>(
    dependent: u32,
) -> Result<Vec<(u32, Option<DependencyKind>)>, FmuError> {
    match dependencies_of::<M>(dependent) {
        Some(Some(list)) => Ok(list),
        _ => Err(FmuError::out_of_range(
            "dependent",
            dependent as f64,
            "the value reference of an output or a state derivative with declared dependencies",
        )),
    }
}

/// fmi3GetNumberOfVariableDependencies.
pub unsafe fn number_of_dependencies<M: Fmi3Model>(
    c: fmi3Instance,
    dependent: fmi3ValueReference,
    n: *mut usize,
) -> fmi3Status {
    call::<M>(
        c,
        "fmi3GetNumberOfVariableDependencies",
        Func::Dependencies,
        |_| {
            let n = unsafe { out(n, "nDependencies") }?;
            *n = known_list::<M>(dependent)?.len();
            Ok(Status::Ok)
        },
    )
}

/// fmi3GetVariableDependencies: whole variables (element index 0), as ModelStructure says.
#[allow(clippy::too_many_arguments, reason = "the C signature")]
pub unsafe fn variable_dependencies<M: Fmi3Model>(
    c: fmi3Instance,
    dependent: fmi3ValueReference,
    element_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_of_independents: *mut usize,
    kinds: *mut fmi3DependencyKind,
    n: usize,
) -> fmi3Status {
    call::<M>(c, "fmi3GetVariableDependencies", Func::Dependencies, |_| {
        let list = known_list::<M>(dependent)?;
        check_len("nDependencies", n, list.len())?;
        let e_dep = unsafe { slice_mut(element_of_dependent, n, "elementIndicesOfDependent") }?;
        let ind = unsafe { slice_mut(independents, n, "independents") }?;
        let e_ind = unsafe { slice_mut(element_of_independents, n, "elementIndicesIndependents") }?;
        let kind = unsafe { slice_mut(kinds, n, "dependencyKinds") }?;
        for (i, (vr, k)) in list.iter().enumerate() {
            e_dep[i] = 0;
            ind[i] = *vr;
            e_ind[i] = 0;
            kind[i] = match k {
                Some(DependencyKind::Constant) => FMI3_CONSTANT,
                _ => FMI3_DEPENDENT,
            };
        }
        Ok(Status::Ok)
    })
}
