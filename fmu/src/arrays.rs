//! BatWing as an FMI 3.0 model (`impl Fmi3Model for Sim`): the FMI 3.0 identity of
//! BatWing3.fmu and its per-element arrays (lift, thrust, eAoA and spanwise station of
//! each blade element of the left wing), sized by the structural parameter `segments`.
//! The scalars, the step, the derivatives and the saved states are BatWing.fmu's.

use std::sync::LazyLock;

use batwing_fmi::fmi3::{ArrayVar, Fmi3Model};
use batwing_fmi::model::by_name;
use batwing_fmi::{Model, ModelInfo};

use crate::sim::Sim;

/// Model identifier of BatWing3.fmu: the name of its shared library.
pub const MODEL_IDENTIFIER_3: &str = "BatWing3";

/// Name of the cargo package that builds BatWing3.fmu's cdylib (`batwing-fmu3`, which
/// checks it), so that the packer names it without linking its exports.
pub const PACKAGE_3: &str = "batwing-fmu3";

/// Name of that cdylib's crate (`libbatwing_fmu3.so` on Linux).
pub const LIB_NAME_3: &str = "batwing_fmu3";

/// Writes `f` of each blade element of the left wing into `out` (root to tip).
fn per_element(sim: &mut Sim, out: &mut [f64], f: impl Fn(&Sim, usize) -> f64) {
    let n = sim.segment_loads().len();
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = if i < n { f(sim, i) } else { f64::NAN };
    }
}

/// The arrays, built once. Their elements depend on what the 3/4-semispan element
/// depends on (the handwing's knowns include the armwing's), the stations on nothing.
static ARRAYS: LazyLock<Vec<ArrayVar<Sim>>> = LazyLock::new(|| {
    let wings = by_name::<Sim>("lift_three_quarter")
        .and_then(|v| v.dependencies)
        .unwrap_or(&[]);
    vec![
        ArrayVar {
            name: "segment_lift",
            description: "Z force of each blade element of one wing, root to tip / weight m g",
            unit: None,
            dependencies: wings,
            get: |s, out| {
                per_element(s, out, |s, i| {
                    s.segment_load(i).force.z / s.model.params().weight()
                })
            },
        },
        ArrayVar {
            name: "segment_thrust",
            description: "X force of each blade element of one wing, root to tip / weight m g",
            unit: None,
            dependencies: wings,
            get: |s, out| {
                per_element(s, out, |s, i| {
                    s.segment_load(i).force.x / s.model.params().weight()
                })
            },
        },
        ArrayVar {
            name: "segment_aoa",
            description: "Effective angle of attack of each blade element of one wing, root to tip",
            unit: Some("rad"),
            dependencies: wings,
            get: |s, out| per_element(s, out, |s, i| s.segment_load(i).alpha()),
        },
        ArrayVar {
            name: "segment_station",
            description:
                "Spanwise station r_i = (i − 1/2) R/N of each blade element from the wing root",
            unit: Some("m"),
            dependencies: &[],
            get: |s, out| per_element(s, out, |s, i| s.model.params().station(i)),
        },
    ]
});

impl Fmi3Model for Sim {
    const INFO3: ModelInfo = ModelInfo {
        identifier: MODEL_IDENTIFIER_3,
        name: "BatWing3",
        ..<Sim as Model>::INFO
    };
    const SIZE_PARAMETER: &'static str = "segments";

    fn arrays() -> &'static [ArrayVar<Sim>] {
        &ARRAYS
    }
}
