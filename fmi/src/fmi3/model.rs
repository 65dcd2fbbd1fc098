//! What a model adds to [`Model`] to become an FMI 3.0 FMU: its FMI 3.0 identity, the
//! Integer parameter that is the structural parameter sizing its arrays, and its 1-D array
//! outputs. Every scalar of the FMI 2.0 variable table is kept, with its name and unit; the
//! arrays' value references follow the table's.

use crate::model::{by_name, Model, ModelInfo, Var};
use crate::variable::Dependency;

/// One 1-D array output of an FMI 3.0 model, as long as the structural parameter says.
pub struct ArrayVar<S> {
    /// Name (flat naming convention).
    pub name: &'static str,
    /// What it is, one sentence.
    pub description: &'static str,
    /// SI unit, as declared in UnitDefinitions; `None` for 1.
    pub unit: Option<&'static str>,
    /// The inputs and continuous states its elements depend on directly (ModelStructure
    /// `dependencies`).
    pub dependencies: &'static [Dependency],
    /// Writes the elements at the current time into a slice of the structural length.
    pub get: fn(&mut S, &mut [f64]),
}

/// A model run as an FMI 3.0 FMU.
pub trait Fmi3Model: Model {
    /// What modelDescription.xml says of the FMI 3.0 FMU (its own identifier and name; the
    /// state tag and version as the FMI 2.0 FMU's, whose saved states it shares).
    const INFO3: ModelInfo;
    /// The Integer parameter of the variable table that sizes every array: in FMI 3.0 a
    /// `UInt64` structural parameter.
    const SIZE_PARAMETER: &'static str;
    /// The arrays, in value-reference order after the scalars.
    fn arrays() -> &'static [ArrayVar<Self>];
}

/// The structural parameter's row in the variable table.
pub fn size_variable<M: Fmi3Model>() -> &'static Var<M> {
    by_name::<M>(M::SIZE_PARAMETER).expect("the structural parameter is in the table")
}

/// The value reference of array `k` (after the scalars).
pub fn array_vr<M: Fmi3Model>(k: usize) -> u32 {
    (M::variables().len() + k) as u32
}

/// The value reference of the independent variable `time` (s), after the arrays.
pub fn time_vr<M: Fmi3Model>() -> u32 {
    (M::variables().len() + M::arrays().len()) as u32
}

/// The array with value reference `vr`, and its position.
pub fn array_by_vr<M: Fmi3Model>(vr: u32) -> Option<(usize, &'static ArrayVar<M>)> {
    let k = (vr as usize).checked_sub(M::variables().len())?;
    M::arrays().get(k).map(|a| (k, a))
}

/// The array named `name`.
pub fn array_by_name<M: Fmi3Model>(name: &str) -> Option<&'static ArrayVar<M>> {
    M::arrays().iter().find(|a| a.name == name)
}
