//! The closed-loop system as data: its two components, the connections between them, the
//! disturbance inputs the system exposes, and the parameter set of the trimmed case. The
//! names come from the two FMUs' variable tables.

use batwing_autopilot::fmu::config::Config as AutopilotConfig;
use batwing_autopilot::Design;
use batwing_fmi::variable::{Access, Causality, VarType};
use batwing_fmu::config::Config as PlantConfig;

/// Name of the plant component (BatWing.fmu).
pub const PLANT: &str = "plant";
/// Name of the autopilot component (BatWingAutopilot.fmu).
pub const AUTOPILOT: &str = "autopilot";
/// Where the plant's FMU sits in the package.
pub const PLANT_SOURCE: &str = "resources/BatWing.fmu";
/// Where the autopilot's FMU sits in the package.
pub const AUTOPILOT_SOURCE: &str = "resources/BatWingAutopilot.fmu";
/// Where the parameter set sits in the package.
pub const PARAMETER_SET: &str = "resources/trim.ssv";

/// The plant's state the autopilot reads, by the same name on both sides.
pub const STATE: [&str; 5] = ["pitch", "vx", "vz", "pitch_rate", "z"];
/// The autopilot's outputs the plant takes, by the same name on both sides.
pub const COMMAND: [&str; 5] = [
    "frequency",
    "pitch_offset",
    "pitch_phase",
    "twist_ratio",
    "fold_amplitude",
];
/// The plant's disturbance inputs the system passes through from its own inputs, when the
/// plant has them.
pub const DISTURBANCES: [&str; 5] = [
    "gust_vx",
    "gust_vz",
    "external_force_x",
    "external_force_z",
    "external_pitch_moment",
];

/// The plant's variable that carries the wingbeat phase: its `wingbeat_phase` output,
/// else the `phase` state.
pub fn plant_phase() -> &'static str {
    if batwing_fmu::variables::by_name("wingbeat_phase").is_some() {
        "wingbeat_phase"
    } else {
        "phase"
    }
}

/// The disturbance inputs this BatWing.fmu has.
pub fn plant_disturbances() -> Vec<&'static str> {
    DISTURBANCES
        .into_iter()
        .filter(|n| batwing_fmu::variables::by_name(n).is_some())
        .collect()
}

/// One connector of a component: name, FMI causality as an SSP kind, type.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    /// The FMU variable's name.
    pub name: &'static str,
    /// SSP kind: input, output or parameter.
    pub kind: &'static str,
    /// FMI base type.
    pub ty: VarType,
}

/// A typed parameter value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A Real, SI.
    Real(f64),
    /// An Integer.
    Integer(i64),
    /// A Boolean.
    Boolean(bool),
}

impl Value {
    fn of(ty: VarType, v: f64) -> Self {
        match ty {
            VarType::Real => Value::Real(v),
            VarType::Integer => Value::Integer(v as i64),
            VarType::Boolean => Value::Boolean(v != 0.0),
        }
    }
}

/// The plant's settings of the design's case: start on the trim of its speed, twist and
/// fold with its model parameters.
fn plant_config(design: &Design) -> PlantConfig {
    PlantConfig {
        params: design.params.clone(),
        start_on_trim: true,
        trim_speed: design.case.speed,
        trim_twist: design.case.twist_ratio,
        trim_fold: design.case.fold_amplitude,
        ..PlantConfig::default()
    }
}

/// The autopilot's settings of the design.
pub fn autopilot_config(design: &Design) -> AutopilotConfig {
    AutopilotConfig {
        law: design.law,
        twist_ratio: design.case.twist_ratio,
        fold_amplitude: design.case.fold_amplitude,
    }
}

/// The plant's parameters that ask for the trim.
pub const TRIM_REQUEST: [&str; 4] = ["start_on_trim", "trim_speed", "trim_twist", "trim_fold"];

/// The plant's parameters the set gives: the trim request, and any model parameter the
/// design changed from BatWing.fmu's defaults, by name.
pub fn plant_parameters(design: &Design) -> Vec<(&'static str, VarType, Value)> {
    let config = plant_config(design);
    let default = PlantConfig::default();
    batwing_fmu::variables::variables()
        .iter()
        .filter_map(|v| match v.access {
            Access::Param { get, .. }
                if TRIM_REQUEST.contains(&v.name) || get(&config) != get(&default) =>
            {
                Some((v.name, v.ty, Value::of(v.ty, get(&config))))
            }
            _ => None,
        })
        .collect()
}

/// Every autopilot parameter, by name.
pub fn autopilot_parameters(design: &Design) -> Vec<(&'static str, VarType, Value)> {
    let config = autopilot_config(design);
    batwing_autopilot::fmu::variables::variables()
        .iter()
        .filter_map(|v| match v.access {
            Access::Param { get, .. } => Some((v.name, v.ty, Value::of(v.ty, get(&config)))),
            _ => None,
        })
        .collect()
}

/// The connectors of a component: the named variables of its table, with their causality.
fn connectors<C, I, S>(
    table: &[batwing_fmi::variable::Variable<C, I, S>],
    names: &[&str],
) -> Vec<Connector> {
    names
        .iter()
        .filter_map(|n| table.iter().find(|v| v.name == *n))
        .map(|v| Connector {
            name: v.name,
            kind: match v.causality {
                Causality::Input => "input",
                Causality::Parameter => "parameter",
                _ => "output",
            },
            ty: v.ty,
        })
        .collect()
}

/// The plant's connectors: its state, x and the phase (outputs), its command and
/// disturbance inputs, and the parameters the set binds.
pub fn plant_connectors(design: &Design) -> Vec<Connector> {
    let mut names: Vec<&str> = STATE.to_vec();
    names.extend(["x", plant_phase()]);
    names.extend(COMMAND);
    names.extend(plant_disturbances());
    names.extend(plant_parameters(design).iter().map(|p| p.0));
    connectors(batwing_fmu::variables::variables(), &names)
}

/// The autopilot's connectors: its inputs, its outputs and every parameter.
pub fn autopilot_connectors() -> Vec<Connector> {
    let table = batwing_autopilot::fmu::variables::variables();
    let names: Vec<&str> = table.iter().map(|v| v.name).collect();
    connectors(table, &names)
}

/// The connections (start element, start connector, end element, end connector); an
/// empty element is the system itself.
pub fn connections() -> Vec<(&'static str, &'static str, &'static str, &'static str)> {
    let mut c: Vec<_> = STATE.iter().map(|n| (PLANT, *n, AUTOPILOT, *n)).collect();
    c.push((PLANT, plant_phase(), AUTOPILOT, "wingbeat_phase"));
    c.extend(COMMAND.iter().map(|n| (AUTOPILOT, *n, PLANT, *n)));
    c.extend(plant_disturbances().into_iter().map(|n| ("", n, PLANT, n)));
    c
}
