//! BatWing's parts of its documentation: the paragraphs of documentation/index.html, the
//! sub-step bound, and the refusals (also a table of docs/fmu.md). The framework writes the
//! page and the tables around them.

use batwing_fmi::doc::{esc, markdown_refusals, markdown_variables};
use batwing_fmi::Documentation;

use crate::sim::{Sim, MAX_SUBSTEPS};

/// What each refusal says and means: (message, meaning), Markdown inline code in backticks
/// and **bold**; rendered into documentation/index.html and docs/fmu.md.
pub const REFUSALS: &[(&str, &str)] = &[
    (
        "`not allowed in state S (FMI call sequence)`",
        "The call is not allowed in the instance's state S (table `batwing_fmi::fmi2::calls::Func::allowed`, from FMI 2.0 §3.2.3 and §4.2.4), e.g. `fmi2DoStep` before initialisation or after `fmi2Terminate`.",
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
        "`time = t is out of range`",
        "`fmi2SetTime` with a time that is not finite, before the start time, or so large that a sub-step of `step_size` no longer advances it (t + h = t); a saved state's times get the same check.",
    ),
    (
        "`the state became non-finite at t = … s`",
        "**fmi2Discard**: the simulation left the finite numbers during a step (the state keeps the last finite sub-step; the instance goes to StepFailed, from which the host can restore a saved FMU state, read outputs or terminate); in ME, `fmi2GetDerivatives` found non-finite derivatives.",
    ),
    (
        "`serialized FMU state refused: FIELD: …`",
        "`fmi2DeSerializeFMUstate` or `fmi2SetFMUstate` got a state that is not valid: the wrong tag (`not a BatWing state`), version or length (too short, trailing bytes, undecodable), or a field that fails the same checks a host's values get (`config: step_size = 0 is out of range`, `config: segments = 3 …`), a non-finite state, a time the instance could not hold (`time = t is out of range`: not finite, before the start time, or so large that a sub-step no longer advances it), times that disagree (before initialisation a time or last successful time other than the start time; in Co-Simulation a time past the stop time, or a last successful time or last step other than the time: every step ends with all three equal), a Co-Simulation phase beyond a wingbeat, an inconsistent wingbeat tracker, a state saved in Fatal or by an instance of the other interface type. The message names the field.",
    ),
    (
        "`… is NULL`",
        "A pointer argument the call needs was NULL.",
    ),
    (
        "`… is not supported by this FMU`",
        "`fmi2SetRealInputDerivatives`, `fmi2GetRealOutputDerivatives`, `fmi2CancelStep` (declared as not provided in modelDescription.xml).",
    ),
    (
        "`NAME (vr N) cannot be an unknown / a known of a directional derivative …`",
        "`fmi2GetDirectionalDerivative` was given an unknown that is not an output, a state or a state derivative, or a known that is not an input or (Model Exchange only) a state; a non-finite seed is refused as out of range, an unknown value reference as unknown. Nothing is written.",
    ),
    (
        "`internal error (panic caught)`",
        "**fmi2Fatal**: a bug in the FMU; the instance accepts only `fmi2Reset` and `fmi2FreeInstance` afterwards. The fuzzer treats any fmi2Fatal as a finding.",
    ),
];

/// The sub-step bound, one sentence (HTML-free).
pub fn substep_bound() -> String {
    format!(
        "One fmi2DoStep takes at most {MAX_SUBSTEPS} RK4 sub-steps of at most step_size (about 0.05 s of work in a release build); a longer step is refused with fmi2Error and a message, and the instance stays as it was."
    )
}

/// The paragraphs after the title of documentation/index.html (HTML).
const INTRO: [&str; 4] = [
    "<p>The wing–body model of a bat-scale flapping-wing robot with wing twist and fold: two wings with prescribed root flapping φ<sub>r</sub> = −Φ<sub>r</sub> cos ψ, root pitching θ<sub>r</sub> = −Θ<sub>r</sub> sin(ψ + Θ<sub>p</sub>) + Θ<sub>o</sub>, linear twist (tip/root ratio ξ) and handwing fold σ = ½Σ(1 − sin ψ); quasi-steady blade elements (C<sub>l</sub> = 1.6 sin 2α, C<sub>d</sub> = 1.135 − 1.05 cos 2α); the Lagrangian equations of motion of the free longitudinal body (X, Z, θ<sub>b</sub>), or the body clamped on a balance in a wind tunnel. The wingbeat phase is integrated, ψ' = 2πf, so the inputs can change at any communication point.</p>\n",
    "<p>Continuous states (Model Exchange): [x, z, pitch, vx, vz, pitch_rate, phase, positive_work]; no events. Co-Simulation: fixed RK4 sub-steps no longer than <code>step_size</code>, landing exactly on each communication point; variable communication steps, get/set and serialisation of the FMU state.</p>\n",
    "<p>With <code>start_on_trim</code> the FMU trims level flight at <code>trim_speed</code>, <code>trim_twist</code>, <code>trim_fold</code> (the minimum-frequency periodic orbit) at initialisation, sets the inputs to the trimmed f, Θ<sub>p</sub>, Θ<sub>o</sub>, ξ, Σ and starts the body on the orbit at ψ = 0, X = Z = 0.</p>\n",
    "<p>SI units inside; angles are in rad with deg as display unit. Lift and thrust are the Z and X aerodynamic forces divided by the weight m g; segment values are one segment of one wing.</p>\n",
];

/// BatWing's parts of its documentation page.
pub fn documentation() -> Documentation {
    let sub_step = format!(
        "<p>{} In Co-Simulation the wingbeat phase ψ is kept within a wingbeat of [0, 2π) (the <code>phase</code> variable reads the wrapped value) and whole wingbeats are counted in integers, so the phase keeps its precision at any time.</p>\n",
        esc(&substep_bound())
    );
    Documentation {
        intro_html: INTRO.concat(),
        sections: vec![("Sub-step bound".into(), sub_step)],
        refusals: REFUSALS,
    }
}

/// The variable table as Markdown (for docs/fmu.md).
pub fn markdown_table() -> String {
    markdown_variables::<Sim>()
}

/// The refusals as a Markdown table (for docs/fmu.md).
pub fn markdown_refusals_table() -> String {
    markdown_refusals(REFUSALS)
}
