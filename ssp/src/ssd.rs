//! SystemStructure.ssd and the parameter set (.ssv), written to SSP 1.0 with only the
//! standard's own elements: two FMU components with typed connectors, their connections,
//! the system's disturbance inputs, one parameter binding on the system with hierarchical
//! names (`plant.trim_speed`, `autopilot.gain_frequency_pitch`), a default experiment.

use std::fmt::Write;

use batwing_autopilot::Design;
use batwing_fmi::fmi2::xml::{esc, real};
use batwing_fmi::variable::VarType;

use crate::system::{
    autopilot_connectors, autopilot_parameters, connections, plant_connectors, plant_disturbances,
    plant_parameters, Connector, Value, AUTOPILOT, AUTOPILOT_SOURCE, PARAMETER_SET, PLANT,
    PLANT_SOURCE,
};

/// Name of the system.
pub const SYSTEM: &str = "BatWingClosedLoop";

const NAMESPACES: &str = "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"";

/// The SSP type element of an FMI type.
fn type_element(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "<ssc:Real/>",
        VarType::Integer => "<ssc:Integer/>",
        VarType::Boolean => "<ssc:Boolean/>",
    }
}

fn write_connectors(w: &mut String, indent: &str, connectors: &[Connector]) {
    writeln!(w, "{indent}<ssd:Connectors>").unwrap();
    for c in connectors {
        writeln!(
            w,
            "{indent}  <ssd:Connector name=\"{}\" kind=\"{}\">{}</ssd:Connector>",
            esc(c.name),
            c.kind,
            type_element(c.ty)
        )
        .unwrap();
    }
    writeln!(w, "{indent}</ssd:Connectors>").unwrap();
}

fn write_component(w: &mut String, name: &str, source: &str, connectors: &[Connector]) {
    writeln!(
        w,
        "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"{source}\">"
    )
    .unwrap();
    write_connectors(w, "        ", connectors);
    writeln!(w, "      </ssd:Component>").unwrap();
}

/// SystemStructure.ssd of the closed loop about `design`, flown for `stop_time` s.
pub fn system_structure(design: &Design, stop_time: f64) -> String {
    let mut w = String::new();
    writeln!(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>").unwrap();
    writeln!(
        w,
        "<ssd:SystemStructureDescription {NAMESPACES} version=\"1.0\" name=\"{SYSTEM}\" generationTool=\"{} {}\">",
        env!("CARGO_PKG_NAME"),
        env!("CARGO_PKG_VERSION")
    )
    .unwrap();
    writeln!(
        w,
        "  <ssd:System name=\"closed_loop\" description=\"BatWing.fmu flown by BatWingAutopilot.fmu about the trim at {} m/s, twist {}, fold {} rad\">",
        real(design.case.speed),
        real(design.case.twist_ratio),
        real(design.case.fold_amplitude)
    )
    .unwrap();
    let inputs: Vec<Connector> = plant_disturbances()
        .into_iter()
        .map(|name| Connector {
            name,
            kind: "input",
            ty: VarType::Real,
        })
        .collect();
    if !inputs.is_empty() {
        write_connectors(&mut w, "    ", &inputs);
    }
    writeln!(w, "    <ssd:ParameterBindings>").unwrap();
    writeln!(
        w,
        "      <ssd:ParameterBinding type=\"application/x-ssp-parameter-set\" source=\"{PARAMETER_SET}\"/>"
    )
    .unwrap();
    writeln!(w, "    </ssd:ParameterBindings>").unwrap();
    writeln!(w, "    <ssd:Elements>").unwrap();
    write_component(&mut w, PLANT, PLANT_SOURCE, &plant_connectors(design));
    write_component(&mut w, AUTOPILOT, AUTOPILOT_SOURCE, &autopilot_connectors());
    writeln!(w, "    </ssd:Elements>").unwrap();
    writeln!(w, "    <ssd:Connections>").unwrap();
    for (se, sc, ee, ec) in connections() {
        let start = if se.is_empty() {
            String::new()
        } else {
            format!("startElement=\"{se}\" ")
        };
        writeln!(
            w,
            "      <ssd:Connection {start}startConnector=\"{sc}\" endElement=\"{ee}\" endConnector=\"{ec}\"/>"
        )
        .unwrap();
    }
    writeln!(w, "    </ssd:Connections>").unwrap();
    writeln!(w, "  </ssd:System>").unwrap();
    writeln!(
        w,
        "  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"{}\"/>",
        real(stop_time)
    )
    .unwrap();
    writeln!(w, "</ssd:SystemStructureDescription>").unwrap();
    w
}

fn value_element(v: Value) -> String {
    match v {
        Value::Real(x) => format!("<ssv:Real value=\"{}\"/>", real(x)),
        Value::Integer(i) => format!("<ssv:Integer value=\"{i}\"/>"),
        Value::Boolean(b) => format!("<ssv:Boolean value=\"{b}\"/>"),
    }
}

/// The parameter set of the trimmed case: the plant's trim request (and changed model
/// parameters) and every autopilot parameter, by hierarchical name.
pub fn parameter_set(design: &Design) -> String {
    let mut w = String::new();
    writeln!(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>").unwrap();
    writeln!(
        w,
        "<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"trim\">"
    )
    .unwrap();
    writeln!(w, "  <ssv:Parameters>").unwrap();
    let all = plant_parameters(design)
        .into_iter()
        .map(|p| (PLANT, p))
        .chain(
            autopilot_parameters(design)
                .into_iter()
                .map(|p| (AUTOPILOT, p)),
        );
    for (element, (name, _, value)) in all {
        writeln!(
            w,
            "    <ssv:Parameter name=\"{element}.{}\">{}</ssv:Parameter>",
            esc(name),
            value_element(value)
        )
        .unwrap();
    }
    writeln!(w, "  </ssv:Parameters>").unwrap();
    writeln!(w, "</ssv:ParameterSet>").unwrap();
    w
}
