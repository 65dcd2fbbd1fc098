//! The FMI 3.0 modelDescription.xml writer, from the same variable table as the FMI 2.0
//! one, plus the arrays and their structural parameter. The instantiation token is a hash
//! of the rest of the file, so any change of the interface changes it.

use std::any::TypeId;
use std::collections::HashMap;
use std::fmt::Write;
use std::sync::{Mutex, OnceLock};

use super::model::{array_vr, size_variable, time_vr, Fmi3Model};
use super::structure::{model_structure, Unknown3};
use super::values::{scalar_type, Type3};
use crate::fmi2::xml::{esc, real};
use crate::log_categories::LOG_CATEGORIES;
use crate::model::{by_name, start_value, ModelInfo, Var};
use crate::units::UNITS;
use crate::variable::Causality;

/// The interface types and what the framework provides of each.
fn capabilities(w: &mut String, id: &str, derivatives: bool) {
    let states = "canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\"";
    let d = format!("providesDirectionalDerivatives=\"{derivatives}\" providesAdjointDerivatives=\"{derivatives}\"");
    writeln!(w, "  <ModelExchange modelIdentifier=\"{id}\" {states} {d} needsCompletedIntegratorStep=\"true\"/>").unwrap();
    writeln!(w, "  <CoSimulation modelIdentifier=\"{id}\" {states} {d} canHandleVariableCommunicationStepSize=\"true\" maxOutputDerivativeOrder=\"0\" providesIntermediateUpdate=\"false\" mightReturnEarlyFromDoStep=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\" hasEventMode=\"false\"/>").unwrap();
}

/// UnitDefinitions: only the units the scalars and arrays use.
fn unit_definitions<M: Fmi3Model>(w: &mut String) {
    writeln!(w, "  <UnitDefinitions>").unwrap();
    for (name, [kg, m, s, rad], display) in UNITS {
        if *name == "1" || !unit_used::<M>(name) {
            continue;
        }
        let mut base = String::new();
        for (k, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if *e != 0 {
                write!(base, " {k}=\"{e}\"").unwrap();
            }
        }
        writeln!(
            w,
            "    <Unit name=\"{}\">\n      <BaseUnit{base}/>",
            esc(name)
        )
        .unwrap();
        for (d, f) in display.iter() {
            let (d, f) = (esc(d), real(*f));
            writeln!(w, "      <DisplayUnit name=\"{d}\" factor=\"{f}\"/>").unwrap();
        }
        writeln!(w, "    </Unit>").unwrap();
    }
    writeln!(w, "  </UnitDefinitions>").unwrap();
}

/// TypeDefinitions: one Float64Type per unit used, named as the unit, with its display unit
/// (`deg` for `rad`, `deg/s` for `rad/s`). The variables name their unit through
/// `declaredType`, which every FMI 3.0 importer reads (the `fmi` crate's schema 0.8 has no
/// `unit` attribute on a variable).
fn type_definitions<M: Fmi3Model>(w: &mut String) {
    writeln!(w, "  <TypeDefinitions>").unwrap();
    for (name, _, _) in UNITS {
        if *name == "1" || !unit_used::<M>(name) {
            continue;
        }
        let display = M::variables()
            .iter()
            .find(|v| v.unit == Some(name))
            .and_then(|v| v.display_unit);
        write!(w, "    <Float64Type name=\"{0}\" unit=\"{0}\"", esc(name)).unwrap();
        if let Some(d) = display {
            write!(w, " displayUnit=\"{}\"", esc(d)).unwrap();
        }
        writeln!(w, "/>").unwrap();
    }
    writeln!(w, "  </TypeDefinitions>").unwrap();
}

/// True when a scalar, an array or `time` (s) has unit `u`.
fn unit_used<M: Fmi3Model>(u: &str) -> bool {
    M::variables().iter().any(|v| v.unit == Some(u))
        || M::arrays().iter().any(|a| a.unit == Some(u))
        || u == "s"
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

/// One scalar of the table as an FMI 3.0 variable element.
fn scalar<M: Fmi3Model>(w: &mut String, v: &Var<M>) {
    let ty = scalar_type::<M>(v.vr).expect("a scalar");
    let causality = if ty == Type3::UInt64 {
        "structuralParameter"
    } else {
        v.causality.name()
    };
    let variability = match ty {
        Type3::Int32 | Type3::Boolean if v.causality != Causality::Parameter => "discrete",
        _ => v.variability.name(),
    };
    write!(
        w,
        "    <{} name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{causality}\" variability=\"{variability}\"",
        ty.name(),
        esc(v.name),
        v.vr,
        esc(v.description),
    )
    .unwrap();
    if let Some(i) = v.initial {
        write!(w, " initial=\"{}\"", i.name()).unwrap();
    }
    if ty == Type3::Float64 {
        if let Some(u) = v.unit {
            write!(w, " declaredType=\"{}\"", esc(u)).unwrap();
        }
    }
    let number = |x: f64| match ty {
        Type3::Float64 => real(x),
        _ => format!("{}", x as i64),
    };
    if ty != Type3::Boolean {
        for (attr, m) in [("min", v.min), ("max", v.max)] {
            if let Some(m) = m {
                write!(w, " {attr}=\"{}\"", number(m)).unwrap();
            }
        }
    }
    if let Some(s) = start_value::<M>(v) {
        let text = match ty {
            Type3::Boolean => (s != 0.0).to_string(),
            _ => number(s),
        };
        write!(w, " start=\"{text}\"").unwrap();
    }
    if let Some(of) = v.derivative_of {
        let vr = by_name::<M>(of).expect("state").vr;
        write!(w, " derivative=\"{vr}\"").unwrap();
    }
    writeln!(w, "/>").unwrap();
}

/// ModelVariables: every scalar of the table, then the arrays, each with one Dimension
/// sized by the structural parameter, then the independent variable `time`.
fn model_variables<M: Fmi3Model>(w: &mut String) {
    writeln!(w, "  <ModelVariables>").unwrap();
    for v in M::variables() {
        scalar::<M>(w, v);
    }
    let size = size_variable::<M>().vr;
    for (k, a) in M::arrays().iter().enumerate() {
        write!(
            w,
            "    <Float64 name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"output\" variability=\"continuous\" initial=\"calculated\"",
            esc(a.name),
            array_vr::<M>(k),
            esc(a.description)
        )
        .unwrap();
        if let Some(u) = a.unit {
            write!(w, " declaredType=\"{}\"", esc(u)).unwrap();
        }
        writeln!(
            w,
            ">\n      <Dimension valueReference=\"{size}\"/>\n    </Float64>"
        )
        .unwrap();
    }
    writeln!(
        w,
        "    <Float64 name=\"time\" valueReference=\"{}\" description=\"Simulated time\" causality=\"independent\" variability=\"continuous\" declaredType=\"s\"/>",
        time_vr::<M>()
    )
    .unwrap();
    writeln!(w, "  </ModelVariables>").unwrap();
}

/// Elements `<tag valueReference=… dependencies=… dependenciesKind=…/>`.
fn unknowns(w: &mut String, tag: &str, list: &[Unknown3]) {
    for u in list {
        write!(w, "    <{tag} valueReference=\"{}\"", u.vr).unwrap();
        if let Some(deps) = &u.dependencies {
            let vrs: Vec<String> = deps.iter().map(|(vr, _)| vr.to_string()).collect();
            write!(w, " dependencies=\"{}\"", vrs.join(" ")).unwrap();
            if !deps.is_empty() && deps.iter().all(|(_, k)| k.is_some()) {
                let kinds: Vec<&str> = deps
                    .iter()
                    .map(|(_, k)| k.map_or("", |k| k.name()))
                    .collect();
                write!(w, " dependenciesKind=\"{}\"", kinds.join(" ")).unwrap();
            }
        }
        writeln!(w, "/>").unwrap();
    }
}

/// Everything between the root element's start and end tags.
fn body<M: Fmi3Model>() -> String {
    let mut w = String::new();
    capabilities(
        &mut w,
        M::INFO3.identifier,
        M::PROVIDES_DIRECTIONAL_DERIVATIVE,
    );
    unit_definitions::<M>(&mut w);
    type_definitions::<M>(&mut w);
    log_categories_and_experiment(&mut w, &M::INFO3);
    model_variables::<M>(&mut w);
    let s = model_structure::<M>();
    writeln!(w, "  <ModelStructure>").unwrap();
    unknowns(&mut w, "Output", &s.outputs);
    unknowns(&mut w, "ContinuousStateDerivative", &s.derivatives);
    unknowns(&mut w, "InitialUnknown", &s.initial_unknowns);
    writeln!(w, "  </ModelStructure>").unwrap();
    w
}

/// The XML declaration and the root element's start tag, with `token`.
fn header(info: &ModelInfo, token: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{}\" instantiationToken=\"{token}\" description=\"{}\" author=\"{}\" version=\"{}\" generationTool=\"{}\" variableNamingConvention=\"flat\">\n",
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

/// The instantiation token of model `M`: a hash of its FMI 3.0 model description without
/// it, in GUID form (computed once per model and kept).
pub fn instantiation_token<M: Fmi3Model>() -> &'static str {
    static TOKENS: OnceLock<Mutex<HashMap<TypeId, &'static str>>> = OnceLock::new();
    let mut map = TOKENS
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    map.entry(TypeId::of::<M>()).or_insert_with(|| {
        let h = fnv128((header(&M::INFO3, "") + &body::<M>()).as_bytes());
        let s = format!("{h:032x}");
        let t = format!(
            "{{{}-{}-{}-{}-{}}}",
            &s[0..8],
            &s[8..12],
            &s[12..16],
            &s[16..20],
            &s[20..32]
        );
        Box::leak(t.into_boxed_str())
    })
}

/// The complete FMI 3.0 modelDescription.xml of model `M`.
pub fn model_description<M: Fmi3Model>() -> String {
    header(&M::INFO3, instantiation_token::<M>()) + &body::<M>() + "</fmiModelDescription>\n"
}
