//! BatWingAutopilot's parts of its documentation page.

use batwing_fmi::Documentation;

/// What each refusal says and means.
pub const REFUSALS: &[(&str, &str)] = &[
    (
        "`X = v is out of range: …`",
        "A value given by fmi2Set*, or in a saved state, is NaN, infinite or outside the variable's declared min/max.",
    ),
    (
        "`the law has a non-finite number or a negative authority`",
        "At initialisation: a gain, trim value or rate is not finite, or an authority is negative.",
    ),
    (
        "`variable X (vr n) cannot be set …`",
        "A parameter after initialisation, or an output at any time.",
    ),
    (
        "`serialized FMU state refused: FIELD: …`",
        "A saved state with the wrong tag, version or length, or a field that fails the checks a host's values get.",
    ),
    (
        "`internal error (panic caught)`",
        "**fmi2Fatal**: a bug in the FMU; the instance accepts only `fmi2Reset` and `fmi2FreeInstance` afterwards.",
    ),
];

const INTRO: &str = "<p>The wingbeat-synchronous autopilot of BatWing.fmu, designed by <code>batwing autopilot design</code>: a periodic discrete-time LQR on the part-wingbeat maps of the reduced body state s = (θ<sub>b</sub>, Ẋ, Ż, θ̇<sub>b</sub>, Z) about a trimmed orbit, with the wingbeat split into M equal phase intervals (parameter <code>intervals</code>, at most 6) and the host's delay in the design. Its inputs are the plant's outputs (connect <code>pitch</code>, <code>vx</code>, <code>vz</code>, <code>pitch_rate</code>, <code>z</code> and the wingbeat phase); its outputs are the plant's inputs.</p>\n<p>When the phase has crossed an interval start ψ<sub>k</sub> = 2πk/M since the last sample, the autopilot takes the sample back to the crossing along the orbit's rate (s ≈ sample − ds*/dt · (ψ − ψ<sub>k</sub>)/(2πf)), sets u<sub>k</sub> = u* − K<sub>k</sub> (s − s*<sub>k</sub>) − H<sub>k</sub> (u<sub>k−1</sub> − u*) with each input kept within its authority of the trim, and holds it until the next interval start. u<sub>k−1</sub> is the command still in force: a host's plant sees the new command about 1.5 communication steps after the crossing, and the design (parameter <code>host_step</code> of the design, 1 ms by default) counts on that. Co-Simulation samples at each communication point (use the design's host step, 1 ms); Model Exchange samples at each <code>fmi2CompletedIntegratorStep</code> (no continuous states, no events).</p>\n";

/// The autopilot's parts of its documentation page.
pub fn documentation() -> Documentation {
    Documentation {
        intro_html: INTRO.into(),
        sections: Vec::new(),
        refusals: REFUSALS,
    }
}
