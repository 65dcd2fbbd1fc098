//! BatWingRig's parts of its documentation page: what it is, how a step is timed, and
//! what each refusal and fault says.

use batwing_fmi::Documentation;

/// What each refusal says and means.
pub const REFUSALS: &[(&str, &str)] = &[
    (
        "`rig setup: …`",
        "At initialisation: the Zenoh session, the key file, the rig id, finding the rig, arming it or spinning it up to the first frequency failed within `connect_timeout`; or a step after fmi2Terminate closed the session.",
    ),
    (
        "`rig lost: …`",
        "**fmi2Error** from a step: no telemetry covered the step's end within `watchdog_period` after it was due, the rig's liveliness token went, or it was silent for 0.5 s.",
    ),
    (
        "`rig e-stopped: …`",
        "**fmi2Error** from a step: the rig's e-stop latched (someone pressed it); reset it with `batwing bridge estop --reset`.",
    ),
    (
        "`rig foreign-commanded: …`",
        "**fmi2Error** from a step: another controller owns the rig, or the rig handled commands this instance did not send.",
    ),
    (
        "`rig disarmed: …`",
        "**fmi2Error** from a step: the rig's watchdog tripped (no heartbeat reached it in time) or someone disarmed it.",
    ),
    (
        "`variable X (vr n) cannot be set after initialisation (variability fixed)`",
        "fmi2Set* of a parameter (the String parameters too) after fmi2ExitInitializationMode.",
    ),
    (
        "`unknown value reference n for a String variable`",
        "fmi2GetString or fmi2SetString with the value reference of a numeric variable, or none at all; fmi2SetReal on a String parameter's says `Real`.",
    ),
    (
        "`X = v is out of range: …`",
        "A value given by fmi2Set* is NaN, infinite or outside the variable's declared min/max.",
    ),
    (
        "`restoring an FMU state (the rig cannot go back in time) is not supported by this FMU`",
        "fmi2SetFMUstate or fmi2DeSerializeFMUstate: a rig cannot be put back into an earlier state.",
    ),
    (
        "`internal error (panic caught)`",
        "**fmi2Fatal**: a bug in the FMU; the instance accepts only `fmi2Reset` and `fmi2FreeInstance` afterwards.",
    ),
];

const INTRO: &str = "<p>The BatWing wind-tunnel rig (a real one, or <code>batwing rig sim</code>) behind an FMI 2.0 Co-Simulation interface (Co-Simulation only: in Model Exchange nothing would pace the rig). Its inputs are BatWing.fmu's kinematic inputs; its outputs are the clamped body's measured balance, crank and power, named as BatWing.fmu names the same quantities, so that one host script flies either.</p>\n<p>Initialisation (fmi2ExitInitializationMode) opens the Zenoh session (<code>rig_port</code> on 127.0.0.1, or the file named by the String parameter <code>zenoh_config</code>), finds the rig <code>rig_id</code> (default <code>rig1</code>), arms it as its owner with the key file <code>rig_key</code> (empty: the user's default key), starts the heartbeats and brings the crank to the first <code>frequency</code>. Each fmi2DoStep(t, h) sends what changed of the inputs, waits until the rig's telemetry covers t + h (rig time = start + (t + h − t<sub>0</sub>) / <code>real_time_factor</code>) and returns the measurement interpolated there. A step returns fmi2Error, naming what happened, when the rig is lost, e-stopped, disarmed or commanded by someone else; it never waits past the step's due time plus <code>watchdog_period</code>. fmi2Terminate stops the motor and disarms the rig (fmi2FreeInstance does, without a Terminate before it).</p>\n";

/// The rig FMU's parts of its documentation page.
pub fn documentation() -> Documentation {
    Documentation {
        intro_html: INTRO.into(),
        sections: Vec::new(),
        refusals: REFUSALS,
    }
}
