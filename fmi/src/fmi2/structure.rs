//! The ModelStructure of an FMI 2.0 model description, from the variable table: the
//! outputs, the state derivatives in state order and the initial unknowns, each with the
//! knowns it depends on where the table declares them (FMI 2.0 §2.2.8). The XML writer
//! and the directional derivatives read this one computation.

use crate::model::{by_name, Model, Var};
use crate::variable::{Access, Causality, DependencyKind, Initial};

/// A known of an unknown: its 1-based ModelVariables index and how it enters (none in the
/// initial unknowns).
pub type Known = (usize, Option<DependencyKind>);

/// One `<Unknown>`: its ModelVariables index and, when declared, the indices of the knowns
/// it depends on (ascending) with how each enters (`None` for the initial unknowns, whose
/// kinds are not given).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unknown {
    /// 1-based ModelVariables index of the unknown.
    pub index: usize,
    /// The knowns' indices and kinds, ascending by index; `None` when the table declares
    /// nothing (every known).
    pub dependencies: Option<Vec<Known>>,
}

/// The three lists of the ModelStructure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelStructure {
    /// Every output, in table order.
    pub outputs: Vec<Unknown>,
    /// The state derivatives, in state order.
    pub derivatives: Vec<Unknown>,
    /// What initialisation computes: calculated outputs and states, the derivatives.
    pub initial_unknowns: Vec<Unknown>,
}

/// True when `v` is one of the continuous states of `M`.
fn is_state<M: Model>(v: &Var<M>) -> bool {
    matches!(v.access, Access::State(_))
}

/// The declared knowns of `v` as (index, kind), ascending; unknown names are left out
/// (the table check, [`check`], reports them).
fn declared<M: Model>(v: &Var<M>) -> Option<Vec<Known>> {
    let deps = v.dependencies?;
    let mut list: Vec<_> = deps
        .iter()
        .filter_map(|d| by_name::<M>(d.known).map(|k| (k.index(), Some(d.kind))))
        .collect();
    list.sort_unstable_by_key(|(i, _)| *i);
    Some(list)
}

/// The knowns an initial unknown `v` depends on: every parameter, String parameters too
/// (initialisation may read any of them), the inputs it depends on directly, and, when it is a state or depends on
/// one, the inputs the states start from ([`Model::STATES_START_FROM_INPUTS`]). `None` when
/// the table declares no dependencies at all.
fn initial_dependencies<M: Model>(v: &Var<M>) -> Option<Vec<Known>> {
    let vars = M::variables();
    if !vars.iter().any(|w| w.dependencies.is_some()) {
        return None;
    }
    let direct = declared::<M>(v).unwrap_or_default();
    let on_states = is_state::<M>(v) || direct.iter().any(|(i, _)| is_state::<M>(&vars[i - 1]));
    let mut list: Vec<Known> = vars
        .iter()
        .filter(|k| match k.causality {
            Causality::Parameter => k.initial == Some(Initial::Exact),
            Causality::Input => {
                (on_states && M::STATES_START_FROM_INPUTS)
                    || direct.iter().any(|(i, _)| *i == k.index())
            }
            _ => false,
        })
        .map(|k| (k.index(), None))
        .collect();
    // The String parameters (all initial exact) follow the table.
    list.extend((0..M::string_parameters().len()).map(|k| (vars.len() + k + 1, None)));
    list.sort_unstable_by_key(|(i, _)| *i);
    Some(list)
}

/// The ModelStructure of `M`.
pub fn model_structure<M: Model>() -> ModelStructure {
    let vars = M::variables();
    let unknown = |v: &Var<M>| Unknown {
        index: v.index(),
        dependencies: declared::<M>(v),
    };
    let outputs = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(unknown)
        .collect();
    let derivatives = M::DERIVATIVES
        .iter()
        .filter_map(|d| by_name::<M>(d))
        .map(unknown)
        .collect();
    let calculated = |v: &Var<M>| v.initial == Some(Initial::Calculated);
    let initial_unknowns = vars
        .iter()
        .filter(|v| {
            (v.causality == Causality::Output && calculated(v))
                || M::STATES.contains(&v.name) && calculated(v)
                || M::DERIVATIVES.contains(&v.name)
        })
        .map(|v| Unknown {
            index: v.index(),
            dependencies: initial_dependencies::<M>(v),
        })
        .collect();
    ModelStructure {
        outputs,
        derivatives,
        initial_unknowns,
    }
}

/// Checks the table's dependencies: only outputs and derivatives declare them, and each
/// names an input or a continuous state of `M`. The error names the variable.
pub fn check<M: Model>() -> Result<(), String> {
    for v in M::variables() {
        let Some(deps) = v.dependencies else {
            continue;
        };
        if v.causality != Causality::Output && !M::DERIVATIVES.contains(&v.name) {
            return Err(format!(
                "{}: only outputs and derivatives have dependencies",
                v.name
            ));
        }
        for d in deps {
            match by_name::<M>(d.known) {
                Some(k) if k.causality == Causality::Input || is_state::<M>(k) => {}
                _ => {
                    return Err(format!(
                        "{}: the known {} is not an input or a state",
                        v.name, d.known
                    ))
                }
            }
        }
    }
    Ok(())
}
