//! Every output of BatWing.fmu equals `batwing-model`'s own value at the same state and time,
//! to 1e-12, in Co-Simulation and in Model Exchange (through the `fmi` importer). The
//! reference is computed here from the model's public API: the pose at the state's phase,
//! the blade-element terms of the state's body, the free-flight solve; the segment at a
//! fraction of the semispan is the one whose width covers it. Also pins the FMU's cost of
//! transport after one trimmed wingbeat.

mod common;

use std::f64::consts::TAU;

use batwing_model::dynamics::SegmentLoad;
use batwing_model::{BodyState, Disturbance, FlightState, Params, WingBody, WingCommand};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, ModelExchange};
use fmi::traits::FmiInstance;

use common::{fmu, vr};

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu()).expect("import BatWing.fmu")
}

/// The FMU's continuous states, in state-vector order.
const STATE: [&str; 8] = batwing_fmu::sim::STATE_NAMES;
const INPUTS: [&str; 5] = [
    "frequency",
    "pitch_phase",
    "pitch_offset",
    "twist_ratio",
    "fold_amplitude",
];

fn cmd() -> WingCommand {
    WingCommand {
        frequency_hz: 9.5,
        pitch_phase: 0.3,
        pitch_offset: 0.15,
        twist_ratio: 1.7,
        fold_amplitude: 0.7,
    }
}

fn inputs(c: &WingCommand) -> [f64; 5] {
    [
        c.frequency_hz,
        c.pitch_phase,
        c.pitch_offset,
        c.twist_ratio,
        c.fold_amplitude,
    ]
}

/// The index of the blade element whose width covers `fraction` of the semispan (N equal
/// elements from root to tip).
fn element_at(fraction: f64, n: usize) -> usize {
    (0..n)
        .find(|&k| (k as f64) / n as f64 <= fraction && fraction < (k + 1) as f64 / n as f64)
        .unwrap()
}

/// The model's value of every computed FMU variable at `state` under `c`, by name.
/// Under the disturbance `d` (none in most tests).
fn reference_disturbed(
    model: &WingBody,
    c: &WingCommand,
    d: &Disturbance,
    state: &FlightState,
) -> Vec<(&'static str, f64)> {
    let p = model.params();
    let weight = p.total_mass * p.gravity;
    let pose_terms = model.pose_terms_at(c, state.wingbeat_phase);
    let pose = pose_terms.geometry.pose;
    let mut segs = vec![SegmentLoad::default(); p.segments];
    let terms = model.terms_disturbed(&state.body, &pose_terms, d, Some(&mut segs));
    let ff = WingBody::solve_free(&terms, pose.flap_accel);
    let d = model.derivative_disturbed(c, d, state);
    let (q, tq) = (element_at(0.25, p.segments), element_at(0.75, p.segments));
    vec![
        ("lift", ff.aero_force[1] / weight),
        ("thrust", ff.aero_force[0] / weight),
        ("lift_quarter", segs[q].force.z / weight),
        ("thrust_quarter", segs[q].force.x / weight),
        ("aoa_quarter", segs[q].alpha()),
        ("lift_three_quarter", segs[tq].force.z / weight),
        ("thrust_three_quarter", segs[tq].force.x / weight),
        ("aoa_three_quarter", segs[tq].alpha()),
        ("flap_angle", pose.flap),
        ("pitch_angle", pose.pitch),
        ("fold_angle", pose.fold),
        ("joint_torque", ff.flap_torque),
        ("power", ff.power),
        ("fold_power", ff.fold_power),
        ("ax", d[3]),
        ("az", d[4]),
        ("pitch_accel", d[5]),
        ("phase_rate", TAU * c.frequency_hz),
        ("positive_power", ff.power.max(0.0)),
        ("wingbeat_phase", state.wingbeat_phase.rem_euclid(TAU)),
    ]
}

/// Checks every computed output the FMU declares against the reference; returns how many.
fn compare(inst: &mut impl Common, model: &WingBody, c: &WingCommand, what: &str) -> usize {
    compare_disturbed(inst, model, c, &Disturbance::NONE, what)
}

/// [`compare`] under the disturbance `d`.
fn compare_disturbed(
    inst: &mut impl Common,
    model: &WingBody,
    c: &WingCommand,
    d: &Disturbance,
    what: &str,
) -> usize {
    let mut s = [0.0; 8];
    inst.get_real(&STATE.map(vr), &mut s).unwrap();
    let state = FlightState::from_array(s);
    let want = reference_disturbed(model, c, d, &state);
    let mut n = 0;
    for v in batwing_fmu::variables::variables() {
        let computed = matches!(v.access, batwing_fmu::variables::Access::Computed(_));
        if !computed || ["mean_positive_power", "cost_of_transport"].contains(&v.name) {
            continue;
        }
        let (_, w) = *want
            .iter()
            .find(|(n, _)| *n == v.name)
            .unwrap_or_else(|| panic!("no model reference for the output {}", v.name));
        let mut got = [0.0];
        inst.get_real(&[v.vr], &mut got).unwrap();
        let tol = 1e-12 * w.abs().max(1e-3);
        assert!(
            (got[0] - w).abs() <= tol,
            "{what}: {} = {} from the FMU, {} from the model (|Δ| = {:.2e})",
            v.name,
            got[0],
            w,
            (got[0] - w).abs()
        );
        n += 1;
    }
    n
}

#[test]
fn co_simulation_outputs_equal_the_models_at_the_same_state() {
    let imp = import();
    let c = cmd();
    let model = WingBody::new(Params::default());
    let mut inst = imp.instantiate_cs("outputs", false, true).unwrap();
    inst.set_real(&INPUTS.map(vr), &inputs(&c)).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut t = 0.0;
    let mut checked = 0;
    for k in 0..160 {
        let h = if k % 5 == 2 { 2.7e-3 } else { 1e-3 };
        inst.do_step(t, h, true).unwrap();
        t += h;
        if k % 8 == 0 {
            checked += compare(&mut inst, &model, &c, &format!("CS step {k}"));
        }
    }
    assert!(checked >= 20 * 20, "{checked} comparisons");
}

#[test]
fn model_exchange_outputs_equal_the_models_at_the_same_state() {
    let imp = import();
    let c = cmd();
    let model = WingBody::new(Params::default());
    let mut inst = imp.instantiate_me("outputs-me", false, true).unwrap();
    inst.set_real(&INPUTS.map(vr), &inputs(&c)).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut flags = fmi::EventFlags::default();
    ModelExchange::new_discrete_states(&mut inst, &mut flags).unwrap();
    ModelExchange::enter_continuous_time_mode(&mut inst).unwrap();
    // States the host sets, over a wingbeat and with the body climbing, pitching and sinking.
    for k in 0..40 {
        let a = k as f64 / 40.0;
        let body = BodyState {
            x: 0.3 * a,
            z: -0.05 * a,
            pitch: 0.2 * (a * TAU).sin(),
            vx: 4.0 + a,
            vz: 0.5 - a,
            pitch_rate: 2.0 * (a * TAU).cos(),
        };
        let s = FlightState {
            body,
            wingbeat_phase: TAU * a + 0.01,
            positive_work: a,
        };
        ModelExchange::set_time(&mut inst, a / 9.5).unwrap();
        ModelExchange::set_continuous_states(&mut inst, &s.to_array()).unwrap();
        let n = compare(&mut inst, &model, &c, &format!("ME state {k}"));
        assert_eq!(n, 20);
        // The derivatives of GetDerivatives are the model's too.
        let mut dx = [0.0; 8];
        ModelExchange::get_derivatives(&mut inst, &mut dx).unwrap();
        let want = model.derivative(&c, &s);
        for i in 0..8 {
            assert!(
                (dx[i] - want[i]).abs() <= 1e-12 * want[i].abs().max(1e-3),
                "ME state {k}, derivative {i}"
            );
        }
    }
}

/// The FMU's cost of transport after one trimmed wingbeat at 5 m/s, ξ = 1, Σ = 0, with the
/// trim and the FMU's step at 400 steps per wingbeat, against the independent
/// implementation's COT 1.16722 (RK4 at 400 steps for the orbit, DOP853 for the power).
#[test]
fn cost_of_transport_after_one_trimmed_wingbeat_is_the_independent_value() {
    let imp = import();
    let mut inst = imp.instantiate_cs("cot", false, true).unwrap();
    inst.set_boolean(&[vr("start_on_trim")], &[1]).unwrap();
    inst.set_integer(&[vr("steps_per_wingbeat")], &[400])
        .unwrap();
    inst.set_real(
        &[vr("trim_speed"), vr("trim_twist"), vr("trim_fold")],
        &[5.0, 1.0, 0.0],
    )
    .unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut f = [0.0];
    inst.get_real(&[vr("frequency")], &mut f).unwrap();
    // f at 400 steps per wingbeat, independent implementation: 9.119347172079 Hz.
    assert!(
        (f[0] - 9.119347172079).abs() <= 1e-9 * 9.12,
        "trimmed f = {} Hz",
        f[0]
    );
    let period = 1.0 / f[0];
    // The FMU's sub-step is the trim's own, T/400: communication steps of T/400 at the
    // default 1 ms step_size take one sub-step each.
    let mut t = 0.0;
    for k in 0..400 {
        let h = if k == 399 { period - t } else { period / 400.0 };
        inst.do_step(t, h, true).unwrap();
        t += h;
    }
    let mut m = [0.0; 2];
    inst.get_real(
        &[vr("cost_of_transport"), vr("mean_positive_power")],
        &mut m,
    )
    .unwrap();
    let cot = m[0];
    assert!(
        (cot - 1.16722).abs() <= 2e-5 * 1.16722,
        "COT after one trimmed wingbeat {cot} (independent 1.16722, relative {:.2e})",
        (cot - 1.16722).abs() / 1.16722
    );
}

/// A disturbance of every kind at once (gust, force, moment), as a host sets it.
fn disturbance() -> Disturbance {
    Disturbance {
        gust_vx: -1.5,
        gust_vz: 1.0,
        external_force_x: 0.02,
        external_force_z: -0.05,
        external_pitch_moment: 3e-4,
    }
}

const DISTURBANCE: [&str; 5] = [
    "gust_vx",
    "gust_vz",
    "external_force_x",
    "external_force_z",
    "external_pitch_moment",
];

fn disturbance_values(d: &Disturbance) -> [f64; 5] {
    [
        d.gust_vx,
        d.gust_vz,
        d.external_force_x,
        d.external_force_z,
        d.external_pitch_moment,
    ]
}

#[test]
fn outputs_and_derivatives_under_a_disturbance_are_the_models() {
    let imp = import();
    let (c, d) = (cmd(), disturbance());
    let model = WingBody::new(Params::default());
    // Co-Simulation: the disturbance set after the start, then stepped through.
    let mut cs = imp.instantiate_cs("disturbed", false, true).unwrap();
    cs.set_real(&INPUTS.map(vr), &inputs(&c)).unwrap();
    FmiInstance::enter_initialization_mode(&mut cs, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut cs).unwrap();
    cs.set_real(&DISTURBANCE.map(vr), &disturbance_values(&d))
        .unwrap();
    let mut t = 0.0;
    for k in 0..60 {
        cs.do_step(t, 1e-3, true).unwrap();
        t += 1e-3;
        if k % 6 == 0 {
            assert_eq!(compare_disturbed(&mut cs, &model, &c, &d, "CS"), 20);
        }
    }
    // The disturbance moves the flight: the same run without it ends elsewhere.
    let mut z = [0.0];
    cs.get_real(&[vr("vz")], &mut z).unwrap();
    let mut calm = imp.instantiate_cs("calm", false, true).unwrap();
    calm.set_real(&INPUTS.map(vr), &inputs(&c)).unwrap();
    FmiInstance::enter_initialization_mode(&mut calm, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut calm).unwrap();
    for k in 0..60 {
        calm.do_step(k as f64 * 1e-3, 1e-3, true).unwrap();
    }
    let mut z_calm = [0.0];
    calm.get_real(&[vr("vz")], &mut z_calm).unwrap();
    assert!((z[0] - z_calm[0]).abs() > 1e-3, "{} vs {}", z[0], z_calm[0]);
    // Model Exchange: the derivatives at states the host sets.
    let mut me = imp.instantiate_me("disturbed-me", false, true).unwrap();
    me.set_real(&INPUTS.map(vr), &inputs(&c)).unwrap();
    me.set_real(&DISTURBANCE.map(vr), &disturbance_values(&d))
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut me, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut me).unwrap();
    let mut flags = fmi::EventFlags::default();
    ModelExchange::new_discrete_states(&mut me, &mut flags).unwrap();
    ModelExchange::enter_continuous_time_mode(&mut me).unwrap();
    for k in 0..10 {
        let a = k as f64 / 10.0;
        let mut s = FlightState::default();
        s.body.vx = 3.0 + a;
        s.body.pitch = 0.3 * a;
        s.wingbeat_phase = TAU * a - 3.0;
        ModelExchange::set_continuous_states(&mut me, &s.to_array()).unwrap();
        assert_eq!(compare_disturbed(&mut me, &model, &c, &d, "ME"), 20);
        let mut dx = [0.0; 8];
        ModelExchange::get_derivatives(&mut me, &mut dx).unwrap();
        let want = model.derivative_disturbed(&c, &d, &s);
        let calm = model.derivative(&c, &s);
        for i in 0..8 {
            assert!((dx[i] - want[i]).abs() <= 1e-12 * want[i].abs().max(1e-3));
        }
        assert!((want[3] - calm[3]).abs() > 1e-3 && (want[5] - calm[5]).abs() > 1e-3);
        // The phase output is ψ wrapped to [0, 2π).
        let mut psi = [0.0];
        me.get_real(&[vr("wingbeat_phase")], &mut psi).unwrap();
        assert!((0.0..TAU).contains(&psi[0]), "{}", psi[0]);
        assert!((psi[0] - s.wingbeat_phase.rem_euclid(TAU)).abs() < 1e-15);
    }
}

#[test]
fn a_disturbance_out_of_range_is_refused_and_changes_nothing() {
    let imp = import();
    let mut cs = imp.instantiate_cs("bad-disturbance", false, true).unwrap();
    FmiInstance::enter_initialization_mode(&mut cs, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut cs).unwrap();
    for (name, bad) in [
        ("gust_vx", f64::NAN),
        ("gust_vz", 41.0),
        ("external_force_x", f64::INFINITY),
        ("external_force_z", -101.0),
        ("external_pitch_moment", 11.0),
    ] {
        assert!(cs.set_real(&[vr(name)], &[bad]).is_err(), "{name} = {bad}");
        let mut v = [1.0];
        cs.get_real(&[vr(name)], &mut v).unwrap();
        assert_eq!(v[0], 0.0, "{name} kept its value");
    }
}
