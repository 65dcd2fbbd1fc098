//! The modelDescription.xml writer, driven by the variable table. The GUID is a hash of the
//! rest of the file, so any change of the interface changes it.

use std::fmt::Write;
use std::sync::LazyLock;

use crate::instance::LOG_CATEGORIES;
use crate::variables::{
    by_name, variables, Causality, Initial, VarType, DERIVATIVE_NAMES, STATE_NAMES,
};

/// Model identifier: the name of the shared library in `binaries/<platform>/`.
pub const MODEL_IDENTIFIER: &str = "BatWing";

/// A unit: its name, exponents of kg, m, s, rad (offset-free), and its display units
/// (name, factor).
type UnitRow = (&'static str, [i32; 4], &'static [(&'static str, f64)]);

/// The units of the variables.
const UNITS: &[UnitRow] = &[
    ("1", [0, 0, 0, 0], &[]),
    ("m", [0, 1, 0, 0], &[]),
    ("m/s", [0, 1, -1, 0], &[]),
    ("m/s2", [0, 1, -2, 0], &[]),
    ("rad", [0, 0, 0, 1], &[("deg", 57.29577951308232)]),
    ("rad/s", [0, 0, -1, 1], &[("deg/s", 57.29577951308232)]),
    ("rad/s2", [0, 0, -2, 1], &[("deg/s2", 57.29577951308232)]),
    ("Hz", [0, 0, -1, 0], &[]),
    ("s", [0, 0, 1, 0], &[]),
    ("N", [1, 1, -2, 0], &[]),
    ("N.m", [1, 2, -2, 0], &[]),
    ("W", [1, 2, -3, 0], &[]),
    ("J", [1, 2, -2, 0], &[]),
    ("kg", [1, 0, 0, 0], &[]),
    ("kg.m2", [1, 2, 0, 0], &[]),
    ("kg/m3", [1, -3, 0, 0], &[]),
    ("m2", [0, 2, 0, 0], &[]),
];

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Formats a real so that it reads back exactly (Rust's shortest round-trip form).
pub fn real(v: f64) -> String {
    format!("{v:?}")
}

fn body() -> String {
    let mut x = String::new();
    let w = &mut x;
    let id = MODEL_IDENTIFIER;
    writeln!(w, "  <ModelExchange modelIdentifier=\"{id}\" completedIntegratorStepNotNeeded=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>").unwrap();
    writeln!(w, "  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>").unwrap();
    // Only the units the table uses.
    writeln!(w, "  <UnitDefinitions>").unwrap();
    for (name, [kg, m, s, rad], display) in UNITS {
        if *name == "1" || !variables().iter().any(|v| v.unit == Some(name)) {
            continue;
        }
        let mut base = String::new();
        for (k, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if *e != 0 {
                write!(base, " {k}=\"{e}\"").unwrap();
            }
        }
        if display.is_empty() {
            writeln!(
                w,
                "    <Unit name=\"{}\">\n      <BaseUnit{base}/>\n    </Unit>",
                esc(name)
            )
            .unwrap();
        } else {
            writeln!(
                w,
                "    <Unit name=\"{}\">\n      <BaseUnit{base}/>",
                esc(name)
            )
            .unwrap();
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
    }
    writeln!(w, "  </UnitDefinitions>").unwrap();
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
    writeln!(
        w,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"1.0\" stepSize=\"0.001\"/>"
    )
    .unwrap();
    writeln!(w, "  <ModelVariables>").unwrap();
    for v in variables() {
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
        if v.ty == VarType::Real {
            if let Some(u) = v.unit {
                write!(w, " unit=\"{}\"", esc(u)).unwrap();
            }
            if let Some(d) = v.display_unit {
                write!(w, " displayUnit=\"{}\"", esc(d)).unwrap();
            }
        }
        if v.ty != VarType::Boolean {
            let f = |x: f64| {
                if v.ty == VarType::Integer {
                    format!("{}", x as i64)
                } else {
                    real(x)
                }
            };
            if let Some(m) = v.min {
                write!(w, " min=\"{}\"", f(m)).unwrap();
            }
            if let Some(m) = v.max {
                write!(w, " max=\"{}\"", f(m)).unwrap();
            }
        }
        if let Some(s) = v.start() {
            let text = match v.ty {
                VarType::Real => real(s),
                VarType::Integer => format!("{}", s as i64),
                VarType::Boolean => (s != 0.0).to_string(),
            };
            write!(w, " start=\"{text}\"").unwrap();
        }
        if let Some(of) = v.derivative_of {
            write!(w, " derivative=\"{}\"", by_name(of).expect("state").index()).unwrap();
        }
        writeln!(w, "/>\n    </ScalarVariable>").unwrap();
    }
    writeln!(w, "  </ModelVariables>").unwrap();
    writeln!(w, "  <ModelStructure>").unwrap();
    writeln!(w, "    <Outputs>").unwrap();
    for v in variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        writeln!(w, "      <Unknown index=\"{}\"/>", v.index()).unwrap();
    }
    writeln!(w, "    </Outputs>").unwrap();
    writeln!(w, "    <Derivatives>").unwrap();
    for d in DERIVATIVE_NAMES {
        writeln!(
            w,
            "      <Unknown index=\"{}\"/>",
            by_name(d).expect("derivative").index()
        )
        .unwrap();
    }
    writeln!(w, "    </Derivatives>").unwrap();
    writeln!(w, "    <InitialUnknowns>").unwrap();
    let mut initial: Vec<usize> = variables()
        .iter()
        .filter(|v| {
            (v.causality == Causality::Output && v.initial == Some(Initial::Calculated))
                || STATE_NAMES.contains(&v.name) && v.initial == Some(Initial::Calculated)
                || DERIVATIVE_NAMES.contains(&v.name)
        })
        .map(|v| v.index())
        .collect();
    initial.sort_unstable();
    initial.dedup();
    for i in initial {
        writeln!(w, "      <Unknown index=\"{i}\"/>").unwrap();
    }
    writeln!(w, "    </InitialUnknowns>").unwrap();
    writeln!(w, "  </ModelStructure>").unwrap();
    x
}

fn header(guid: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"BatWing\" guid=\"{guid}\" description=\"Bat-scale flapping-wing robot with wing twist and fold: two prescribed wings (flap, pitch, linear twist, handwing fold), quasi-steady blade elements, free longitudinal body (or clamped in a wind tunnel)\" author=\"BatWing\" version=\"{}\" generationTool=\"batwing-fmu {}\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n",
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION")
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

static GUID: LazyLock<String> = LazyLock::new(|| {
    let h = fnv128((header("") + &body()).as_bytes());
    let s = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &s[0..8],
        &s[8..12],
        &s[12..16],
        &s[16..20],
        &s[20..32]
    )
});

/// The GUID of this FMU: a hash of the model description without it.
pub fn guid() -> &'static str {
    &GUID
}

/// The complete modelDescription.xml.
pub fn model_description() -> String {
    header(guid()) + &body() + "</fmiModelDescription>\n"
}
