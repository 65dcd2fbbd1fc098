//! The ModelStructure of an FMI 3.0 model description: the FMI 2.0 adapter's lists from
//! the variable table (value reference = index − 1), plus the arrays as outputs and initial
//! unknowns. The XML writer and fmi3GetVariableDependencies read this one computation.

use super::model::{array_vr, Fmi3Model};
use crate::fmi2::structure::{self as fmi2_structure, Unknown};
use crate::model::by_name;
use crate::variable::{Access, Causality, DependencyKind, Initial};

/// A known: its value reference and how it enters (none in the initial unknowns).
pub type Known3 = (u32, Option<DependencyKind>);

/// One unknown: its value reference and the knowns it depends on, ascending (`None`: not
/// declared, every known).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unknown3 {
    /// Value reference.
    pub vr: u32,
    /// The knowns, ascending by value reference.
    pub dependencies: Option<Vec<Known3>>,
}

/// The three lists of an FMI 3.0 ModelStructure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelStructure3 {
    /// `<Output>`: every output, scalars then arrays.
    pub outputs: Vec<Unknown3>,
    /// `<ContinuousStateDerivative>`, in state order.
    pub derivatives: Vec<Unknown3>,
    /// `<InitialUnknown>`.
    pub initial_unknowns: Vec<Unknown3>,
}

fn from_fmi2(u: &Unknown) -> Unknown3 {
    Unknown3 {
        vr: u.index as u32 - 1,
        dependencies: u
            .dependencies
            .as_ref()
            .map(|d| d.iter().map(|(i, k)| (*i as u32 - 1, *k)).collect()),
    }
}

/// What initialisation reads for an array: every exact parameter, the inputs it depends on
/// directly, and (its knowns include states) the inputs the states start from.
fn array_initial<M: Fmi3Model>(direct: &[Known3]) -> Vec<Known3> {
    let vars = M::variables();
    let on_states = direct
        .iter()
        .any(|(vr, _)| matches!(vars[*vr as usize].access, Access::State(_)));
    let mut list: Vec<Known3> = vars
        .iter()
        .filter(|k| match k.causality {
            Causality::Parameter => k.initial == Some(Initial::Exact),
            Causality::Input => {
                (on_states && M::STATES_START_FROM_INPUTS)
                    || direct.iter().any(|(vr, _)| *vr == k.vr)
            }
            _ => false,
        })
        .map(|k| (k.vr, None))
        .collect();
    list.sort_unstable_by_key(|(vr, _)| *vr);
    list
}

/// The ModelStructure of `M` in FMI 3.0.
pub fn model_structure<M: Fmi3Model>() -> ModelStructure3 {
    let s = fmi2_structure::model_structure::<M>();
    let mut outputs: Vec<Unknown3> = s.outputs.iter().map(from_fmi2).collect();
    let mut initial_unknowns: Vec<Unknown3> = s.initial_unknowns.iter().map(from_fmi2).collect();
    for (k, a) in M::arrays().iter().enumerate() {
        let mut direct: Vec<Known3> = a
            .dependencies
            .iter()
            .filter_map(|d| by_name::<M>(d.known).map(|v| (v.vr, Some(d.kind))))
            .collect();
        direct.sort_unstable_by_key(|(vr, _)| *vr);
        let vr = array_vr::<M>(k);
        initial_unknowns.push(Unknown3 {
            vr,
            dependencies: Some(array_initial::<M>(&direct)),
        });
        outputs.push(Unknown3 {
            vr,
            dependencies: Some(direct),
        });
    }
    ModelStructure3 {
        outputs,
        derivatives: s.derivatives.iter().map(from_fmi2).collect(),
        initial_unknowns,
    }
}

/// The declared dependencies of the output or state derivative `vr` (fmi3GetVariable
/// Dependencies), or None when `vr` is neither.
pub fn dependencies_of<M: Fmi3Model>(vr: u32) -> Option<Option<Vec<Known3>>> {
    let s = model_structure::<M>();
    s.outputs
        .iter()
        .chain(&s.derivatives)
        .find(|u| u.vr == vr)
        .map(|u| u.dependencies.clone())
}
