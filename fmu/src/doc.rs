//! documentation/index.html and the README's variable table, from the variable table.

use std::fmt::Write;

use crate::variables::{variables, Variable};
use crate::xml::{guid, real};

fn cell(v: Option<f64>) -> String {
    v.map(real).unwrap_or_default()
}

fn rows(v: &Variable) -> [String; 9] {
    [
        v.name.to_string(),
        v.vr.to_string(),
        v.causality.name().to_string(),
        v.variability.name().to_string(),
        v.unit.unwrap_or("1").to_string(),
        cell(v.start()),
        cell(v.min),
        cell(v.max),
        v.description.to_string(),
    ]
}

const HEAD: [&str; 9] = [
    "name",
    "vr",
    "causality",
    "variability",
    "unit",
    "start",
    "min",
    "max",
    "description",
];

/// The variable table as Markdown (for the README).
pub fn markdown_table() -> String {
    let mut s = format!("| {} |\n|{}\n", HEAD.join(" | "), "---|".repeat(HEAD.len()));
    for v in variables() {
        writeln!(
            s,
            "| {} |",
            rows(v).map(|c| c.replace('|', "\\|")).join(" | ")
        )
        .unwrap();
    }
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// documentation/index.html.
pub fn index_html() -> String {
    let mut s = String::new();
    write!(s, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>BatWing FMU</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;font-size:90%}}</style></head><body>\n").unwrap();
    write!(
        s,
        "<h1>BatWing FMU (FMI 2.0, Co-Simulation and Model Exchange)</h1>\n<p>GUID {}</p>\n",
        guid()
    )
    .unwrap();
    s.push_str("<p>The wing–body model of a bat-scale flapping-wing robot with wing twist and fold: two wings with prescribed root flapping φ<sub>r</sub> = −Φ<sub>r</sub> cos ψ, root pitching θ<sub>r</sub> = −Θ<sub>r</sub> sin(ψ + Θ<sub>p</sub>) + Θ<sub>o</sub>, linear twist (tip/root ratio ξ) and handwing fold σ = ½Σ(1 − sin ψ); quasi-steady blade elements (C<sub>l</sub> = 1.6 sin 2α, C<sub>d</sub> = 1.135 − 1.05 cos 2α); the Lagrangian equations of motion of the free longitudinal body (X, Z, θ<sub>b</sub>), or the body clamped on a balance in a wind tunnel. The wingbeat phase is integrated, ψ' = 2πf, so the inputs can change at any communication point.</p>\n");
    s.push_str("<p>Continuous states (Model Exchange): [x, z, pitch, vx, vz, pitch_rate, phase, positive_work]; no events. Co-Simulation: fixed RK4 sub-steps no longer than <code>step_size</code>, landing exactly on each communication point; variable communication steps, get/set and serialisation of the FMU state.</p>\n");
    s.push_str("<p>With <code>start_on_trim</code> the FMU trims level flight at <code>trim_speed</code>, <code>trim_twist</code>, <code>trim_fold</code> (the minimum-frequency periodic orbit) at initialisation, sets the inputs to the trimmed f, Θ<sub>p</sub>, Θ<sub>o</sub>, ξ, Σ and starts the body on the orbit at ψ = 0, X = Z = 0.</p>\n");
    s.push_str("<p>SI units inside; angles are in rad with deg as display unit. Lift and thrust are the Z and X aerodynamic forces divided by the weight m g; segment values are one segment of one wing.</p>\n<h2>Variables</h2>\n<table>\n<tr>");
    for h in HEAD {
        write!(s, "<th>{h}</th>").unwrap();
    }
    s.push_str("</tr>\n");
    for v in variables() {
        s.push_str("<tr>");
        for c in rows(v) {
            write!(s, "<td>{}</td>", esc(&c)).unwrap();
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table>\n</body></html>\n");
    s
}
