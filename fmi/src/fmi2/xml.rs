//! The modelDescription.xml writer, driven by a model's variable table and [`ModelInfo`].
//! The GUID is a hash of the rest of the file, so any change of the interface changes it.

use std::any::TypeId;
use std::collections::HashMap;
use std::fmt::Write;
use std::sync::{Mutex, OnceLock};

use super::structure::{self, Known, Unknown};
use crate::log_categories::LOG_CATEGORIES;
use crate::model::{by_name, start_value, Kind, Model, ModelInfo, Var};
use crate::units::UNITS;
use crate::variable::VarType;

/// `s` with the XML special characters escaped.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Formats a real so that it reads back exactly (Rust's shortest round-trip form).
pub fn real(v: f64) -> String {
    format!("{v:?}")
}

/// The interface types `M` provides ([`Model::INTERFACES`]) and what the framework
/// provides of each.
fn capabilities<M: Model>(w: &mut String) {
    let id = M::INFO.identifier;
    let directional = M::PROVIDES_DIRECTIONAL_DERIVATIVE;
    if M::INTERFACES.contains(&Kind::ModelExchange) {
        writeln!(w, "  <ModelExchange modelIdentifier=\"{id}\" completedIntegratorStepNotNeeded=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"{directional}\"/>").unwrap();
    }
    if M::INTERFACES.contains(&Kind::CoSimulation) {
        writeln!(w, "  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"{directional}\"/>").unwrap();
    }
}

/// UnitDefinitions: only the units the table uses.
fn unit_definitions<M: Model>(w: &mut String) {
    writeln!(w, "  <UnitDefinitions>").unwrap();
    for (name, [kg, m, s, rad], display) in UNITS {
        if *name == "1" || !M::variables().iter().any(|v| v.unit == Some(name)) {
            continue;
        }
        let mut base = String::new();
        for (k, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if *e != 0 {
                write!(base, " {k}=\"{e}\"").unwrap();
            }
        }
        write!(
            w,
            "    <Unit name=\"{}\">\n      <BaseUnit{base}/>",
            esc(name)
        )
        .unwrap();
        if display.is_empty() {
            writeln!(w, "\n    </Unit>").unwrap();
            continue;
        }
        writeln!(w).unwrap();
        for (d, f) in display.iter() {
            writeln!(
                w,
                "      <DisplayUnit name=\"{}\" factor=\"{}\"/>",
                esc(d),
                real(*f)
            )
            .unwrap();
        }
        writeln!(w, "    </Unit>").unwrap();
    }
    writeln!(w, "  </UnitDefinitions>").unwrap();
}

/// LogCategories and DefaultExperiment.
fn log_categories_and_experiment(w: &mut String, info: &ModelInfo) {
    writeln!(w, "  <LogCategories>").unwrap();
    for (name, d) in LOG_CATEGORIES {
        writeln!(
            w,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            esc(d)
        )
        .unwrap();
    }
    writeln!(w, "  </LogCategories>").unwrap();
    let [start, stop, step] = info.default_experiment.map(real);
    writeln!(
        w,
        "  <DefaultExperiment startTime=\"{start}\" stopTime=\"{stop}\" stepSize=\"{step}\"/>"
    )
    .unwrap();
}

/// The type element's attributes of `v`: unit, display unit, min, max, start, derivative.
fn type_attributes<M: Model>(w: &mut String, v: &Var<M>) {
    if v.ty == VarType::Real {
        if let Some(u) = v.unit {
            write!(w, " unit=\"{}\"", esc(u)).unwrap();
        }
        if let Some(d) = v.display_unit {
            write!(w, " displayUnit=\"{}\"", esc(d)).unwrap();
        }
    }
    let number = |x: f64| match v.ty {
        VarType::Integer => format!("{}", x as i64),
        _ => real(x),
    };
    if v.ty != VarType::Boolean {
        if let Some(m) = v.min {
            write!(w, " min=\"{}\"", number(m)).unwrap();
        }
        if let Some(m) = v.max {
            write!(w, " max=\"{}\"", number(m)).unwrap();
        }
    }
    if let Some(s) = start_value::<M>(v) {
        let text = match v.ty {
            VarType::Boolean => (s != 0.0).to_string(),
            _ => number(s),
        };
        write!(w, " start=\"{text}\"").unwrap();
    }
    if let Some(of) = v.derivative_of {
        let index = by_name::<M>(of).expect("state").index();
        write!(w, " derivative=\"{index}\"").unwrap();
    }
}

/// ModelVariables: one ScalarVariable per row of the table, then one per String
/// parameter.
fn model_variables<M: Model>(w: &mut String) {
    writeln!(w, "  <ModelVariables>").unwrap();
    for v in M::variables() {
        write!(
            w,
            "    <!-- {} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
            v.index(),
            esc(v.name),
            v.vr,
            esc(v.description),
            v.causality.name(),
            v.variability.name()
        )
        .unwrap();
        if let Some(i) = v.initial {
            write!(w, " initial=\"{}\"", i.name()).unwrap();
        }
        write!(w, ">\n      <{}", v.ty.name()).unwrap();
        type_attributes::<M>(w, v);
        writeln!(w, "/>\n    </ScalarVariable>").unwrap();
    }
    let defaults = M::Config::default();
    for (k, p) in M::string_parameters().iter().enumerate() {
        let vr = M::variables().len() + k;
        writeln!(
            w,
            "    <!-- {} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{vr}\" description=\"{}\" causality=\"parameter\" variability=\"fixed\" initial=\"exact\">\n      <String start=\"{}\"/>\n    </ScalarVariable>",
            vr + 1,
            esc(p.name),
            esc(p.description),
            esc((p.get)(&defaults)),
        )
        .unwrap();
    }
    writeln!(w, "  </ModelVariables>").unwrap();
}

/// A list of `<Unknown index=… dependencies=… dependenciesKind=…/>` under `tag`; nothing
/// for an empty list (the schema wants at least one Unknown in each list it has: a model
/// without states has no `<Derivatives>`).
fn unknowns(w: &mut String, tag: &str, list: &[Unknown]) {
    if list.is_empty() {
        return;
    }
    writeln!(w, "    <{tag}>").unwrap();
    for u in list {
        write!(w, "      <Unknown index=\"{}\"", u.index).unwrap();
        if let Some(deps) = &u.dependencies {
            let join =
                |f: &dyn Fn(&Known) -> String| deps.iter().map(f).collect::<Vec<_>>().join(" ");
            write!(w, " dependencies=\"{}\"", join(&|(i, _)| i.to_string())).unwrap();
            if deps.iter().all(|(_, k)| k.is_some()) && !deps.is_empty() {
                let kinds = join(&|(_, k)| k.map_or("", |k| k.name()).to_string());
                write!(w, " dependenciesKind=\"{kinds}\"").unwrap();
            }
        }
        writeln!(w, "/>").unwrap();
    }
    writeln!(w, "    </{tag}>").unwrap();
}

/// ModelStructure: the outputs, the derivatives in state order, the initial unknowns.
fn model_structure<M: Model>(w: &mut String) {
    let s = structure::model_structure::<M>();
    writeln!(w, "  <ModelStructure>").unwrap();
    unknowns(w, "Outputs", &s.outputs);
    unknowns(w, "Derivatives", &s.derivatives);
    unknowns(w, "InitialUnknowns", &s.initial_unknowns);
    writeln!(w, "  </ModelStructure>").unwrap();
}

/// Everything between the root element's start and end tags.
fn body<M: Model>() -> String {
    let mut w = String::new();
    capabilities::<M>(&mut w);
    unit_definitions::<M>(&mut w);
    log_categories_and_experiment(&mut w, &M::INFO);
    model_variables::<M>(&mut w);
    model_structure::<M>(&mut w);
    w
}

/// The XML declaration and the root element's start tag, with `guid`.
fn header(info: &ModelInfo, guid: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{guid}\" description=\"{}\" author=\"{}\" version=\"{}\" generationTool=\"{}\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n",
        esc(info.name),
        esc(info.description),
        esc(info.author),
        esc(info.version),
        esc(info.generation_tool),
    )
}

/// FNV-1a, 128 bits.
fn fnv128(bytes: &[u8]) -> u128 {
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for &b in bytes {
        h ^= b as u128;
        h = h.wrapping_mul(0x0000000001000000000000000000013B);
    }
    h
}

/// The GUID of `M`'s model description, computed: a hash of it without the GUID.
fn compute_guid<M: Model>() -> String {
    let h = fnv128((header(&M::INFO, "") + &body::<M>()).as_bytes());
    let s = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &s[0..8],
        &s[8..12],
        &s[12..16],
        &s[16..20],
        &s[20..32]
    )
}

/// The GUID of model `M`: a hash of the model description without it (computed once per
/// model and kept).
pub fn guid<M: Model>() -> &'static str {
    static GUIDS: OnceLock<Mutex<HashMap<TypeId, &'static str>>> = OnceLock::new();
    let mut map = GUIDS
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    map.entry(TypeId::of::<M>())
        .or_insert_with(|| Box::leak(compute_guid::<M>().into_boxed_str()))
}

/// The complete modelDescription.xml of model `M`.
pub fn model_description<M: Model>() -> String {
    header(&M::INFO, guid::<M>()) + &body::<M>() + "</fmiModelDescription>\n"
}
