//! BatWingRig.fmu's table of variables: BatWing.fmu's kinematic inputs, the rig's measured
//! channels as outputs (BatWing.fmu's names where the quantity is the same), the link's
//! settings as parameters; then the text settings as String parameters. A variable's value
//! reference is its position in [`variables`]; the String parameters' follow.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::LazyLock;

use batwing_fmi::variable::{table, Row, StringParam, VarType};

use crate::config::Config;
use crate::inputs::Inputs;
use crate::sim::Sim;

/// A variable of BatWingRig.fmu.
pub type Variable = batwing_fmi::Var<Sim>;

/// A row of the table under construction.
type R = Row<Config, Inputs, Sim>;

/// What each output depends on at an instant: nothing. A measurement reaches the outputs
/// only at the end of a step; an input set now acts on the rig from the next step.
const NO_FEEDTHROUGH: &[&[batwing_fmi::variable::Dependency]] = &[];

/// A measured output: no direct feedthrough.
fn output(name: &'static str, d: &'static str, f: fn(&mut Sim) -> f64) -> R {
    R::output(name, d, f).depends(NO_FEEDTHROUGH)
}

/// Balance channel `K` of the measurement.
fn balance<const K: usize>(s: &mut Sim) -> f64 {
    s.measured.balance[K]
}

#[allow(
    clippy::too_many_lines,
    reason = "the variable table, one row per variable"
)]
fn build() -> Vec<Variable> {
    let i = VarType::Integer;
    let rows: Vec<R> = vec![
        // Inputs: BatWing.fmu's wing command.
        R::input("frequency", "Flapping frequency f: the crank frequency the motor is commanded to (at the rig's steepest accepted ramp)", |c| c.frequency, |c, v| c.frequency = v)
            .unit("Hz").min(0.0).max(20.0),
        R::input("pitch_phase", "Pitch phase Θp in θr = −Θr sin(ψ + Θp) + Θo (the servo wave)", |c| c.pitch_phase, |c, v| c.pitch_phase = v)
            .unit("rad").min(-TAU).max(TAU),
        R::input("pitch_offset", "Pitch offset Θo of the root pitch (the servo wave)", |c| c.pitch_offset, |c, v| c.pitch_offset = v)
            .unit("rad").min(-FRAC_PI_2).max(FRAC_PI_2),
        R::input("twist_ratio", "Twist ratio ξ = tip/root pitch (1 = flat wing)", |c| c.twist_ratio, |c, v| c.twist_ratio = v)
            .min(0.0).max(10.0),
        R::input("fold_amplitude", "Fold amplitude Σ: taken and not sent, the rig's fold is passive (rig_fold_amplitude)", |c| c.fold_amplitude, |c, v| c.fold_amplitude = v)
            .unit("rad").min(0.0).max(PI),
        // Outputs: the measurement at the step's end.
        output("balance_force_x", "Balance force Fx (forward: thrust), interpolated at the step's end", balance::<0>).unit("N"),
        output("balance_force_y", "Balance force Fy (left)", balance::<1>).unit("N"),
        output("balance_force_z", "Balance force Fz (up: lift)", balance::<2>).unit("N"),
        output("balance_moment_x", "Balance moment Mx (roll)", balance::<3>).unit("N.m"),
        output("balance_moment_y", "Balance moment My (pitch, nose-up positive)", balance::<4>).unit("N.m"),
        output("balance_moment_z", "Balance moment Mz (yaw)", balance::<5>).unit("N.m"),
        output("wingbeat_phase", "Wingbeat phase ψ = the crank angle, in [0, 2π), 0 at the top of the stroke", |s| s.measured.wingbeat_phase).unit("rad"),
        output("crank_rate", "Crank rate dψ/dt", |s| s.measured.crank_rate).unit("rad/s"),
        output("flap_angle", "Root flapping angle φr from the linkage (positive = wing down)", |s| s.measured.flap_angle).unit("rad"),
        output("pitch_angle", "Root pitch angle θr from the servo (positive = leading edge up)", |s| s.measured.pitch_angle).unit("rad"),
        output("crank_torque", "Crank torque = motor current × the rig's crank torque per amp", |s| s.measured.crank_torque).unit("N.m"),
        output("power", "Shaft power = crank torque × crank rate (the wings' power and the drive train's friction)", |s| s.measured.power).unit("W"),
        output("motor_current", "Motor current, A", |s| s.measured.motor_current),
        output("bus_voltage", "Bus voltage at the drive, V", |s| s.measured.bus_voltage),
        output("rig_time", "Rig time of the measurement, since the rig started", |s| s.measured.rig_time).unit("s"),
        output("rig_lag", "How far the newest telemetry was ahead of the step's end when the step returned (rig time)", |s| s.lag).unit("s"),
        // Codes and counts as Reals: the framework declares no discrete variability.
        output("rig_state", "Rig state from the telemetry flags: 0 Disarmed, 1 Armed, 2 Running, 3 EStopped", |s| f64::from(s.measured.state_code())),
        output("rig_flags", "Telemetry flags (bits: 0 armed, 1 running, 2 e-stop latched, 3 watchdog tripped, 4 ramping, 5 servo saturated, 6 command echo, 7 current limit)", |s| f64::from(s.measured.flags)),
        output("rig_fault", "The fault that failed a step, latched: 0 none, 1 setup, 2 lost, 3 e-stopped, 4 foreign-commanded, 5 disarmed", |s| f64::from(s.fault)),
        output("telemetry_gaps", "Telemetry samples missed since initialisation (sequence gaps)", |s| s.gaps as f64),
        output("rig_fold_amplitude", "The rig's passive fold amplitude Σ (from its status)", |s| s.rig_fold_amplitude).unit("rad"),
        output("rig_wind_speed", "The rig's tunnel wind speed (from its status)", |s| s.rig_wind_speed).unit("m/s"),
        // Parameters: the link.
        R::param("rig_port", "TCP port on 127.0.0.1 where the rig listens (the loopback default; a zenoh_config file replaces it)", |c| f64::from(c.rig_port), |c, v| c.rig_port = v as u16)
            .ty(i).min(1.0).max(65535.0),
        R::param("watchdog_period", "How long a step may wait past its end for the rig's telemetry before the rig is lost; heartbeats every quarter of it", |c| c.watchdog_period, |c, v| c.watchdog_period = v)
            .unit("s").min(0.01).max(10.0),
        R::param("real_time_factor", "FMU seconds per rig second: 1 = wall clock, 0.1 gives the host 10 rig seconds per FMU second (the rig cannot run faster than wall clock)", |c| c.real_time_factor, |c, v| c.real_time_factor = v)
            .min(0.01).max(1.0),
        R::param("pitch_amplitude", "Root pitching amplitude Θr of the servo wave", |c| c.pitch_amplitude, |c, v| c.pitch_amplitude = v)
            .unit("rad").min(0.0).max(FRAC_PI_2),
        R::param("connect_timeout", "How long initialisation waits for the rig to appear, arm and spin up to the first frequency", |c| c.connect_timeout, |c, v| c.connect_timeout = v)
            .unit("s").min(0.1).max(600.0),
    ];
    table(rows)
}

static VARIABLES: LazyLock<Vec<Variable>> = LazyLock::new(build);

/// Every variable, in value-reference order.
pub fn variables() -> &'static [Variable] {
    &VARIABLES
}

fn rig_id(c: &Config) -> &str {
    &c.rig_id
}

fn zenoh_config(c: &Config) -> &str {
    &c.zenoh_config
}

fn rig_key(c: &Config) -> &str {
    &c.rig_key
}

/// The String parameters, value references after [`variables`].
pub static STRING_PARAMETERS: [StringParam<Config>; 3] = [
    StringParam {
        name: "rig_id",
        description: "The rig's id: its key expressions are batwing/rig/<id>/…",
        get: rig_id,
        set: |c, v| c.rig_id = v,
    },
    StringParam {
        name: "zenoh_config",
        description: "A Zenoh configuration file (JSON5) for the session; empty: the loopback default on 127.0.0.1:rig_port",
        get: zenoh_config,
        set: |c, v| c.zenoh_config = v,
    },
    StringParam {
        name: "rig_key",
        description: "This controller's signing key file (one key, mode 0600); empty: the user's default key, <config dir>/batwing/key",
        get: rig_key,
        set: |c, v| c.rig_key = v,
    },
];
