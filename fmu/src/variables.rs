//! BatWing's table of variables. Through the framework it drives `fmi2Get*`/`fmi2Set*`,
//! the range checks, modelDescription.xml, documentation/index.html and the table of
//! docs/fmu.md. A variable's value reference is its position in [`variables`]; its
//! ModelVariables index is that plus one.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::LazyLock;

use batwing_fmi::variable::{constant, dependent, table, Causality, Dependency, Row, VarType};
use batwing_model::integrate::STATE_LEN;
use batwing_model::{Disturbance, WingCommand};

use crate::config::{BodyMode, Config};
use crate::inputs::Inputs;
use crate::sim::{Sim, DERIVATIVE_NAMES};

/// A variable of BatWing.fmu.
pub type Variable = batwing_fmi::Var<Sim>;

/// How a variable of BatWing.fmu is read and written.
pub type Access = batwing_fmi::variable::Access<Config, Inputs, Sim>;

/// A row of the table under construction.
type R = Row<Config, Inputs, Sim>;

fn param(
    name: &'static str,
    d: &'static str,
    get: fn(&Config) -> f64,
    set: fn(&mut Config, f64),
) -> R {
    Row::param(name, d, get, set)
}
fn input(
    name: &'static str,
    d: &'static str,
    get: fn(&Inputs) -> f64,
    set: fn(&mut Inputs, f64),
) -> R {
    Row::input(name, d, get, set)
}
fn state(name: &'static str, causality: Causality, d: &'static str, i: usize) -> R {
    Row::state(name, causality, d, i)
}
fn output(name: &'static str, d: &'static str, f: fn(&mut Sim) -> f64) -> R {
    Row::output(name, d, f)
}
fn local(name: &'static str, d: &'static str, f: fn(&mut Sim) -> f64) -> R {
    Row::local(name, d, f)
}

/// Smallest total mass the FMU accepts, kg (the model needs m > 0).
pub const MIN_MASS: f64 = 1e-4;
/// Smallest mass of both wings, kg (the model needs m_w > 0).
pub const MIN_WING_MASS: f64 = 1e-6;
/// Smallest body pitch inertia, kg m² (the model needs I_b > 0).
pub const MIN_INERTIA: f64 = 1e-10;
/// Smallest span, m.
pub const MIN_SPAN: f64 = 1e-3;
/// Smallest aspect ratio.
pub const MIN_ASPECT_RATIO: f64 = 0.1;
/// Smallest flapping amplitude, rad (the model needs Φ_r > 0).
pub const MIN_FLAP_AMPLITUDE: f64 = 1e-3;
/// Largest flapping and pitching amplitude, rad: 89°, short of the model's limit π/2.
pub const MAX_STROKE_AMPLITUDE: f64 = 1.5533430342749532;
/// Smallest air density, kg/m³.
pub const MIN_AIR_DENSITY: f64 = 1e-3;
/// Smallest gravitational acceleration, m/s².
pub const MIN_GRAVITY: f64 = 1e-3;
/// Smallest internal step, s.
pub const MIN_STEP_SIZE: f64 = 1e-7;
/// Largest internal step, s.
pub const MAX_STEP_SIZE: f64 = 0.1;
/// Smallest trim speed, m/s (the trim needs U > 0).
pub const MIN_TRIM_SPEED: f64 = 0.1;
/// Largest number of RK4 steps per wingbeat the trim may take in the FMU: bounds the work
/// of the initialisation that `start_on_trim` asks for (a trim at 2000 steps takes 2–3 s
/// in a release build; the model itself allows up to 1e6).
pub const MAX_STEPS_PER_WINGBEAT: f64 = 2_000.0;

/// What the armwing's blade elements depend on directly: the command but the fold, the
/// gust, the phase and the body's attitude and velocities (not its position, not the
/// external load).
const ARMWING: &[Dependency] = &[
    dependent("frequency"),
    dependent("pitch_phase"),
    dependent("pitch_offset"),
    dependent("twist_ratio"),
    dependent("gust_vx"),
    dependent("gust_vz"),
    dependent("pitch"),
    dependent("vx"),
    dependent("vz"),
    dependent("pitch_rate"),
    dependent("phase"),
];

/// The handwing's elements (and so both wings) depend on the fold amplitude too.
const FOLD: &[Dependency] = &[dependent("fold_amplitude")];

/// The external load reaches the body accelerations (and through them the joint torque).
const LOAD: &[Dependency] = &[
    dependent("external_force_x"),
    dependent("external_force_z"),
    dependent("external_pitch_moment"),
];

/// The whole right-hand side: both wings and the external load.
const WHOLE: &[&[Dependency]] = &[ARMWING, FOLD, LOAD];

/// Both wings' aerodynamics (and the body drag).
const WINGS: &[&[Dependency]] = &[ARMWING, FOLD];

#[allow(
    clippy::too_many_lines,
    reason = "the variable table: one row per variable"
)]
fn build() -> Vec<Variable> {
    use Causality::{Local, Output};
    let i = VarType::Integer;
    let rows: Vec<R> = vec![
        // Inputs: the wing command.
        input("frequency", "Flapping frequency f; the wingbeat phase integrates ψ' = 2πf", |c| c.command.frequency_hz, |c, v| c.command.frequency_hz = v)
            .unit("Hz").min(0.0).max(WingCommand::MAX_FREQUENCY_HZ),
        input("pitch_phase", "Pitch phase Θp in θr = −Θr sin(ψ + Θp) + Θo", |c| c.command.pitch_phase, |c, v| c.command.pitch_phase = v)
            .unit("rad").min(-TAU).max(TAU),
        input("pitch_offset", "Pitch offset Θo of the root pitch", |c| c.command.pitch_offset, |c, v| c.command.pitch_offset = v)
            .unit("rad").min(-FRAC_PI_2).max(FRAC_PI_2),
        input("twist_ratio", "Twist ratio ξ = tip/root pitch (1 = flat wing)", |c| c.command.twist_ratio, |c, v| c.command.twist_ratio = v)
            .min(0.0).max(10.0),
        input("fold_amplitude", "Fold amplitude Σ: σ = ½Σ(1 − sin ψ)", |c| c.command.fold_amplitude, |c, v| c.command.fold_amplitude = v)
            .unit("rad").min(0.0).max(PI),
        // Inputs: the disturbance (docs/model.md §5), zero by default.
        input("gust_vx", "Gust: velocity of the air along X in G; the blade elements and the body drag see the air relative to it", |c| c.disturbance.gust_vx, |c, v| c.disturbance.gust_vx = v)
            .unit("m/s").min(-Disturbance::MAX_GUST).max(Disturbance::MAX_GUST),
        input("gust_vz", "Gust: velocity of the air along Z (up) in G", |c| c.disturbance.gust_vz, |c, v| c.disturbance.gust_vz = v)
            .unit("m/s").min(-Disturbance::MAX_GUST).max(Disturbance::MAX_GUST),
        input("external_force_x", "External force on the body centre of mass along X in G", |c| c.disturbance.external_force_x, |c, v| c.disturbance.external_force_x = v)
            .unit("N").min(-Disturbance::MAX_FORCE).max(Disturbance::MAX_FORCE),
        input("external_force_z", "External force on the body centre of mass along Z (up) in G", |c| c.disturbance.external_force_z, |c, v| c.disturbance.external_force_z = v)
            .unit("N").min(-Disturbance::MAX_FORCE).max(Disturbance::MAX_FORCE),
        input("external_pitch_moment", "External pitch moment on the body, nose-up positive", |c| c.disturbance.external_pitch_moment, |c, v| c.disturbance.external_pitch_moment = v)
            .unit("N.m").min(-Disturbance::MAX_MOMENT).max(Disturbance::MAX_MOMENT),
        // Body state (states and outputs).
        state("x", Output, "Body forward position X_b (global frame G)", 0).unit("m").depends(&[&[constant("x")]]),
        state("z", Output, "Body height Z_b (up)", 1).unit("m").depends(&[&[constant("z")]]),
        state("pitch", Output, "Body pitch θ_b, nose-up positive", 2).unit("rad").depends(&[&[constant("pitch")]]),
        state("vx", Output, "Body forward velocity dX_b/dt", 3).unit("m/s").der("x").depends(&[&[constant("vx")]]),
        state("vz", Output, "Body vertical velocity dZ_b/dt", 4).unit("m/s").der("z").depends(&[&[constant("vz")]]),
        state("pitch_rate", Output, "Body pitch rate dθ_b/dt", 5).unit("rad/s").der("pitch").depends(&[&[constant("pitch_rate")]]),
        // Loads, kinematics and power.
        output("lift", "Total aerodynamic Z force of both wings / weight m g", |s| s.outputs().lift).depends(WINGS),
        output("thrust", "Total aerodynamic X force of both wings / weight m g", |s| s.outputs().thrust).depends(WINGS),
        output("lift_quarter", "Z force of the segment at 1/4 semispan (one segment, one wing) / weight", |s| s.outputs().lift_quarter).depends(&[ARMWING]),
        output("thrust_quarter", "X force of the segment at 1/4 semispan (one segment, one wing) / weight", |s| s.outputs().thrust_quarter).depends(&[ARMWING]),
        output("aoa_quarter", "Effective angle of attack of the segment at 1/4 semispan", |s| s.outputs().aoa_quarter).unit("rad").depends(&[ARMWING]),
        output("lift_three_quarter", "Z force of the segment at 3/4 semispan (one segment, one wing) / weight", |s| s.outputs().lift_three_quarter).depends(WINGS),
        output("thrust_three_quarter", "X force of the segment at 3/4 semispan (one segment, one wing) / weight", |s| s.outputs().thrust_three_quarter).depends(WINGS),
        output("aoa_three_quarter", "Effective angle of attack of the segment at 3/4 semispan", |s| s.outputs().aoa_three_quarter).unit("rad").depends(WINGS),
        output("flap_angle", "Root flapping angle φr = −Φr cos ψ (positive = wing down)", |s| s.outputs().flap).unit("rad").depends(&[&[dependent("phase")]]),
        output("pitch_angle", "Root pitch angle θr (positive = leading edge up)", |s| s.outputs().pitch).unit("rad").depends(&[&[dependent("phase"), dependent("pitch_phase"), constant("pitch_offset")]]),
        output("fold_angle", "Handwing fold angle σ relative to the armwing", |s| s.outputs().fold).unit("rad").depends(&[&[dependent("phase"), dependent("fold_amplitude")]]),
        output("joint_torque", "Flapping joint torque τφ of both wings", |s| s.outputs().flap_torque).unit("N.m").depends(WHOLE),
        output("power", "Instantaneous wing power P_tot = τ·q'", |s| s.outputs().power).unit("W").depends(WHOLE),
        output("mean_positive_power", "Mean of P+ = max(P_tot, 0) over the last complete wingbeat (0 before the first)", |s| s.averages().mean_positive_power).unit("W").depends(&[&[dependent("phase"), dependent("positive_work")]]),
        output("cost_of_transport", "COT = mean P+ / (m g U) over the last complete wingbeat, U its mean forward speed (0 before the first or if U ≤ 0)", |s| s.averages().cost_of_transport).depends(&[&[dependent("x"), dependent("phase"), dependent("positive_work")]]),
        output("fold_power", "Power the fold hinges would need (not part of P_tot)", |s| s.outputs().fold_power).unit("W").depends(WINGS),
        output("wingbeat_phase", "Wingbeat phase ψ wrapped to [0, 2π), 0 at the top of the stroke (the state phase, wrapped)", |s| s.state.wrapped_phase()).unit("rad").depends(&[&[dependent("phase")]]),
        // Internal states and the derivatives.
        state("phase", Local, "Wingbeat phase ψ (integrated, ψ' = 2πf)", 6).unit("rad"),
        state("positive_work", Local, "Running integral of P+ = max(P_tot, 0)", 7).unit("J"),
        local("ax", "Body forward acceleration", |s| s.outputs().body_accel[0]).unit("m/s2").der("vx").depends(WHOLE),
        local("az", "Body vertical acceleration", |s| s.outputs().body_accel[1]).unit("m/s2").der("vz").depends(WHOLE),
        local("pitch_accel", "Body pitch acceleration", |s| s.outputs().body_accel[2]).unit("rad/s2").der("pitch_rate").depends(WHOLE),
        local("phase_rate", "Wingbeat phase rate ψ' = 2πf", |s| TAU * s.inputs.command.frequency_hz).unit("rad/s").der("phase").depends(&[&[constant("frequency")]]),
        local("positive_power", "P+ = max(P_tot, 0)", |s| s.outputs().power.max(0.0)).unit("W").der("positive_work").depends(WHOLE),
        // Parameters: morphology and aerodynamics (docs/model.md §2, Table I).
        param("total_mass", "Total mass m (body and both wings)", |c| c.params.total_mass, |c, v| c.params.total_mass = v).unit("kg").min(MIN_MASS),
        param("wing_mass", "Mass of both wings m_w, carried by the armwing", |c| c.params.wing_mass, |c, v| c.params.wing_mass = v).unit("kg").min(MIN_WING_MASS),
        param("body_pitch_inertia", "Body pitch inertia I_b about the body centre of mass", |c| c.params.body_pitch_inertia, |c, v| c.params.body_pitch_inertia = v).unit("kg.m2").min(MIN_INERTIA),
        param("span", "Wing span b, tip to tip", |c| c.params.span, |c, v| c.params.span = v).unit("m").min(MIN_SPAN),
        param("aspect_ratio", "Aspect ratio AR (chord c = b/AR)", |c| c.params.aspect_ratio, |c, v| c.params.aspect_ratio = v).min(MIN_ASPECT_RATIO),
        param("segments", "Blade elements per wing N (even, 2…64)", |c| c.params.segments as f64, |c, v| c.params.segments = v as usize).ty(i).min(2.0).max(64.0),
        param("flap_amplitude", "Root flapping amplitude Φr", |c| c.params.flap_amplitude, |c, v| c.params.flap_amplitude = v).unit("rad").min(MIN_FLAP_AMPLITUDE).max(MAX_STROKE_AMPLITUDE),
        param("pitch_amplitude", "Root pitching amplitude Θr", |c| c.params.pitch_amplitude, |c, v| c.params.pitch_amplitude = v).unit("rad").min(0.0).max(MAX_STROKE_AMPLITUDE),
        param("shoulder_x", "Shoulder (wing root) position in the body frame, x towards the head", |c| c.params.shoulder_x, |c, v| c.params.shoulder_x = v).unit("m"),
        param("shoulder_z", "Shoulder position in the body frame, z dorsal", |c| c.params.shoulder_z, |c, v| c.params.shoulder_z = v).unit("m"),
        param("air_density", "Air density ρ", |c| c.params.air_density, |c, v| c.params.air_density = v).unit("kg/m3").min(MIN_AIR_DENSITY),
        param("gravity", "Gravitational acceleration g (along −Z)", |c| c.params.gravity, |c, v| c.params.gravity = v).unit("m/s2").min(MIN_GRAVITY),
        param("lift_coefficient", "k_l in C_l = k_l sin 2α", |c| c.params.lift_coefficient, |c, v| c.params.lift_coefficient = v).min(0.0),
        param("drag_coefficient_0", "d0 in C_d = d0 − d2 cos 2α", |c| c.params.drag_coefficient_0, |c, v| c.params.drag_coefficient_0 = v).min(0.0),
        param("drag_coefficient_2", "d2 in C_d = d0 − d2 cos 2α", |c| c.params.drag_coefficient_2, |c, v| c.params.drag_coefficient_2 = v).min(0.0),
        param("body_drag_area", "Body parasite drag area C_D S", |c| c.params.body_drag_area, |c, v| c.params.body_drag_area = v).unit("m2").min(0.0),
        param("steps_per_wingbeat", "RK4 steps per wingbeat used by the trim", |c| c.params.steps_per_wingbeat as f64, |c, v| c.params.steps_per_wingbeat = v as usize).ty(i).min(8.0).max(MAX_STEPS_PER_WINGBEAT),
        param("shooting_intervals", "Multiple-shooting intervals per wingbeat in the trim (divides steps_per_wingbeat)", |c| c.params.shooting_intervals as f64, |c, v| c.params.shooting_intervals = v as usize).ty(i).min(2.0).max(64.0),
        // Initial body state (free flight, start_on_trim false).
        param("x0", "Initial X_b", |c| c.initial_body.x, |c, v| c.initial_body.x = v).unit("m"),
        param("z0", "Initial Z_b", |c| c.initial_body.z, |c, v| c.initial_body.z = v).unit("m"),
        param("pitch0", "Initial body pitch θ_b", |c| c.initial_body.pitch, |c, v| c.initial_body.pitch = v).unit("rad"),
        param("vx0", "Initial forward velocity", |c| c.initial_body.vx, |c, v| c.initial_body.vx = v).unit("m/s"),
        param("vz0", "Initial vertical velocity", |c| c.initial_body.vz, |c, v| c.initial_body.vz = v).unit("m/s"),
        param("pitch_rate0", "Initial body pitch rate", |c| c.initial_body.pitch_rate, |c, v| c.initial_body.pitch_rate = v).unit("rad/s"),
        param("phase0", "Initial wingbeat phase ψ (0 = top of the stroke)", |c| c.initial_wingbeat_phase, |c, v| c.initial_wingbeat_phase = v).unit("rad").min(-TAU).max(TAU),
        // Numerics and body mode.
        param("step_size", "Largest internal RK4 sub-step of a co-simulation step (a DoStep may take at most MAX_SUBSTEPS = 100000 of them)", |c| c.step_size, |c, v| c.step_size = v).unit("s").min(MIN_STEP_SIZE).max(MAX_STEP_SIZE),
        param("body_mode", "Body mode: 0 = free flight, 1 = clamped on a balance in a wind tunnel", |c| c.body_mode as i32 as f64, |c, v| c.body_mode = if v == 1.0 { BodyMode::Clamped } else { BodyMode::Free }).ty(i).min(0.0).max(1.0),
        param("wind_speed", "Clamped mode: wind speed U (the body moves at U through still air)", |c| c.mount.wind_speed, |c, v| c.mount.wind_speed = v).unit("m/s").min(0.0).max(40.0),
        param("mount_pitch", "Clamped mode: body pitch on the mount", |c| c.mount.pitch, |c, v| c.mount.pitch = v).unit("rad").min(-FRAC_PI_2).max(FRAC_PI_2),
        // Start on the trimmed periodic orbit.
        param("start_on_trim", "At initialisation, trim level flight (minimum frequency) and start on the periodic orbit; the trimmed f, Θp, Θo, ξ, Σ replace the inputs", |c| c.start_on_trim as i32 as f64, |c, v| c.start_on_trim = v != 0.0).ty(VarType::Boolean),
        param("trim_speed", "Trim: mean forward speed U_x", |c| c.trim_speed, |c, v| c.trim_speed = v).unit("m/s").min(MIN_TRIM_SPEED).max(40.0),
        param("trim_twist", "Trim: twist ratio ξ", |c| c.trim_twist, |c, v| c.trim_twist = v).min(0.0).max(10.0),
        param("trim_fold", "Trim: fold amplitude Σ", |c| c.trim_fold, |c, v| c.trim_fold = v).unit("rad").min(0.0).max(PI),
    ];
    table(rows)
}

static TABLE: LazyLock<Vec<Variable>> = LazyLock::new(build);

/// Every variable, in value-reference order.
pub fn variables() -> &'static [Variable] {
    &TABLE
}

/// The variable named `name`.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

/// Value references of the state derivatives, in state order.
pub fn derivative_vrs() -> [u32; STATE_LEN] {
    DERIVATIVE_NAMES.map(|n| by_name(n).expect("derivative in table").vr)
}

#[cfg(test)]
mod tests {
    use batwing_fmi::model::start_value;

    use super::*;
    use crate::sim::STATE_NAMES;

    #[test]
    fn names_are_unique_and_derivatives_resolve() {
        let vars = variables();
        for (k, v) in vars.iter().enumerate() {
            assert_eq!(v.vr as usize, k);
            assert_eq!(
                vars.iter().filter(|w| w.name == v.name).count(),
                1,
                "{}",
                v.name
            );
            if let Some(of) = v.derivative_of {
                assert!(by_name(of).is_some(), "{of}");
            }
        }
        for (k, n) in STATE_NAMES.iter().enumerate() {
            let v = by_name(n).unwrap();
            assert!(matches!(v.access, Access::State(j) if j == k), "{n}");
            let d = by_name(DERIVATIVE_NAMES[k]).unwrap();
            assert_eq!(d.derivative_of, Some(*n));
        }
    }

    #[test]
    fn start_values_are_in_range() {
        for v in variables() {
            if let Some(s) = start_value::<Sim>(v) {
                v.check(s)
                    .unwrap_or_else(|e| panic!("{} start {s}: {e}", v.name));
            }
        }
    }
}
