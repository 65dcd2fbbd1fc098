//! documentation/index.html and the tables of docs/fmu.md: the variables (from the variable
//! table), the refusals, the platforms and the sub-step bound.

use std::fmt::Write;

use crate::package::GLIBC_FLOOR;
use crate::sim::MAX_SUBSTEPS;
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

/// What each refusal says and means: (message, meaning), Markdown inline code in backticks
/// and **bold**; rendered into documentation/index.html and docs/fmu.md.
pub const REFUSALS: &[(&str, &str)] = &[
    (
        "`not allowed in state S (FMI 2.0 call sequence)`",
        "The call is not allowed in the instance's state S (table `batwing_fmu::calls::Func::allowed`, from FMI 2.0 §3.2.3 and §4.2.4), e.g. `fmi2DoStep` before initialisation or after `fmi2Terminate`.",
    ),
    (
        "`not a function of a Co-Simulation instance` (or Model Exchange)",
        "A Model Exchange call on a Co-Simulation instance, or the reverse.",
    ),
    (
        "`X = v is out of range: finite, from a to b`",
        "A value given by fmi2Set*, or a setting in a saved state, is NaN, infinite or outside the variable's declared min/max (the ranges in modelDescription.xml are exactly the ones checked); or an Integer variable got a fractional value. Nothing of a refused multi-value call is written.",
    ),
    (
        "`invalid model input: …`",
        "At initialisation (or for an input after it), values that each lie in range but together are not a valid model: wing mass not below total mass, a shoulder offset larger than the span, an odd segment count, `shooting_intervals` not dividing `steps_per_wingbeat`, a trim case the trim refuses.",
    ),
    (
        "`variable X (vr n) cannot be set …`",
        "A parameter after initialisation, or an output or calculated variable at any time.",
    ),
    (
        "`unknown value reference n for a T variable`",
        "No variable of that type has this value reference (the FMU has no String variables).",
    ),
    (
        "`start_on_trim: no periodic orbit …`",
        "The trim asked for found no orbit; `fmi2ExitInitializationMode` (or a `fmi2Get*` in initialisation mode) fails and the instance stays in initialisation mode.",
    ),
    (
        "`a step of h s needs n sub-steps …; one fmi2DoStep takes at most 100000`",
        "The sub-step bound above.",
    ),
    (
        "`currentCommunicationPoint = t is out of range`",
        "`fmi2DoStep` not at the FMU's own time, or past the stop time given to `fmi2SetupExperiment`.",
    ),
    (
        "`the state became non-finite at t = … s`",
        "**fmi2Discard**: the simulation left the finite numbers during a step (the state keeps the last finite sub-step; the instance goes to StepFailed, from which the host can restore a saved FMU state, read outputs or terminate); in ME, `fmi2GetDerivatives` found non-finite derivatives.",
    ),
    (
        "`serialized FMU state refused: FIELD: …`",
        "`fmi2DeSerializeFMUstate` or `fmi2SetFMUstate` got a state that is not valid: the wrong tag (`not a BatWing state`), version or length (too short, trailing bytes, undecodable), or a field that fails the same checks a host's values get (`config: step_size = 0 is out of range`, `config: segments = 3 …`), a non-finite time or state, a Co-Simulation phase beyond a wingbeat, an inconsistent wingbeat tracker, a state saved in Fatal or by an instance of the other interface type. The message names the field.",
    ),
    (
        "`… is NULL`",
        "A pointer argument the call needs was NULL.",
    ),
    (
        "`… is not supported by this FMU`",
        "`fmi2GetDirectionalDerivative`, `fmi2SetRealInputDerivatives`, `fmi2GetRealOutputDerivatives`, `fmi2CancelStep` (declared as not provided in modelDescription.xml).",
    ),
    (
        "`internal error (panic caught)`",
        "**fmi2Fatal**: a bug in the FMU; the instance accepts only `fmi2Reset` and `fmi2FreeInstance` afterwards. The fuzzer treats any fmi2Fatal as a finding.",
    ),
];

/// The refusals as a Markdown table (for docs/fmu.md).
pub fn markdown_refusals() -> String {
    let mut s = String::from("| message (shortened) | meaning |\n|---|---|\n");
    for (m, meaning) in REFUSALS {
        writeln!(s, "| {m} | {meaning} |").unwrap();
    }
    s
}

/// Where the FMU runs, one sentence (HTML-free).
pub fn platforms() -> String {
    format!(
        "Linux x86-64 with glibc {GLIBC_FLOOR} or newer (the manylinux2014 floor: Debian 8+, Ubuntu 14.04+, RHEL/CentOS/Rocky/Alma 7, 8 and 9 and current distributions); the FMU has binaries/linux64 only (no Windows, macOS, musl or other CPUs)."
    )
}

/// The sub-step bound, one sentence (HTML-free).
pub fn substep_bound() -> String {
    format!(
        "One fmi2DoStep takes at most {MAX_SUBSTEPS} RK4 sub-steps of at most step_size (about 0.05 s of work in a release build); a longer step is refused with fmi2Error and a message, and the instance stays as it was."
    )
}

/// Markdown `code` and **bold** as HTML, the rest escaped.
fn inline_html(s: &str) -> String {
    let mut out = String::new();
    for (k, part) in esc(s).split('`').enumerate() {
        if k % 2 == 1 {
            write!(out, "<code>{part}</code>").unwrap();
        } else {
            let mut bold = false;
            for (j, p) in part.split("**").enumerate() {
                if j > 0 {
                    out.push_str(if bold { "</b>" } else { "<b>" });
                    bold = !bold;
                }
                out.push_str(p);
            }
        }
    }
    out
}

/// The variable table as Markdown (for docs/fmu.md).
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
    s.push_str("<p>SI units inside; angles are in rad with deg as display unit. Lift and thrust are the Z and X aerodynamic forces divided by the weight m g; segment values are one segment of one wing.</p>\n");
    write!(s, "<h2>Platforms</h2>\n<p>{}</p>\n", esc(&platforms())).unwrap();
    write!(s, "<h2>Sub-step bound</h2>\n<p>{} In Co-Simulation the wingbeat phase ψ is kept within a wingbeat of [0, 2π) (the <code>phase</code> variable reads the wrapped value) and whole wingbeats are counted in integers, so the phase keeps its precision at any time.</p>\n", esc(&substep_bound())).unwrap();
    s.push_str("<h2>Refusals</h2>\n<p>Each refusal returns fmi2Error (fmi2Discard or fmi2Fatal where noted) with a message through the host's logger under logStatusError; the instance is left as it was.</p>\n<table>\n<tr><th>message</th><th>meaning</th></tr>\n");
    for (m, meaning) in REFUSALS {
        writeln!(
            s,
            "<tr><td>{}</td><td>{}</td></tr>",
            inline_html(m),
            inline_html(meaning)
        )
        .unwrap();
    }
    s.push_str("</table>\n<h2>Variables</h2>\n<table>\n<tr>");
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
