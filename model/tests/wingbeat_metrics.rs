//! The wingbeat figures of docs/model.md §7 (P̄, mean and peak P_tot, COT, mean speed, body pitch)
//! at one trimmed orbit, against numbers that do not come from `power.rs`: the independent
//! implementation's f and COT of issue #15 (5 m/s, ξ = 1, Σ = 0 at 400 steps per wingbeat),
//! the trim's own constraint (mean speed = U_x), Table I's weight, and the energy balance of
//! a periodic orbit (the joint's work and the air's work over one wingbeat cancel).

use std::f64::consts::TAU;

use batwing_model::orbit::{FlightCase, Orbit};
use batwing_model::power::{wingbeat_metrics, WingbeatMetrics};
use batwing_model::trim::trim;
use batwing_model::wingbeat::{wingbeat, WingbeatSample};
use batwing_model::{Params, WingBody, WingPose};

/// Table I: total mass 0.034 kg, g = 9.81 m/s² (docs/model.md §2).
const WEIGHT: f64 = 0.034 * 9.81;
/// The independent implementation's minimum frequency at 5 m/s, ξ = 1, Σ = 0, 400 steps.
const F_REF: f64 = 9.119347172079;
/// Its cost of transport there (power integrated with DOP853).
const COT_REF: f64 = 1.16722;

struct Flight {
    model: WingBody,
    orbit: Orbit,
    samples: Vec<WingbeatSample>,
    metrics: WingbeatMetrics,
}

fn flight() -> Flight {
    let params = Params {
        steps_per_wingbeat: 400,
        ..Params::default()
    };
    let r = trim(&params, &FlightCase::level(5.0, 1.0, 0.0)).unwrap();
    assert!(r.converged, "{:?}", r.stop_reason);
    let orbit = r.orbit.unwrap();
    let model = WingBody::new(params);
    let samples = wingbeat(&model, &orbit);
    let metrics = wingbeat_metrics(model.params(), &samples, orbit.command.frequency_hz);
    Flight {
        model,
        orbit,
        samples,
        metrics,
    }
}

#[test]
fn frequency_and_cost_of_transport_match_the_independent_implementation() {
    let f = flight();
    let freq = f.orbit.command.frequency_hz;
    // f to 1e-9 (the two implementations agree to 1e-13 at 400 steps); COT to 2e-5 (RK4's
    // running integral of P⁺ against DOP853's at 400 steps per wingbeat).
    assert!((freq - F_REF).abs() < 1e-9, "f {freq} Hz vs {F_REF} Hz");
    let cot = f.metrics.cost_of_transport;
    assert!((cot - COT_REF).abs() < 2e-5, "COT {cot} vs {COT_REF}");
    // COT = P̄ / (m g U_x) with Table I's total mass and the commanded 5 m/s.
    let p_bar = f.metrics.mean_positive_power;
    assert!(
        (p_bar - COT_REF * WEIGHT * 5.0).abs() < 2e-5 * WEIGHT * 5.0,
        "P̄ {p_bar} W"
    );
    assert!((cot - p_bar / (WEIGHT * 5.0)).abs() < 1e-12 * cot);
}

#[test]
fn the_mean_speed_is_the_commanded_speed() {
    let f = flight();
    assert!(
        (f.metrics.mean_speed - 5.0).abs() < 1e-8,
        "{}",
        f.metrics.mean_speed
    );
}

#[test]
fn mean_joint_power_cancels_the_mean_power_of_the_air() {
    // Over a periodic orbit the energy of body and wings returns to its start, so
    // ∫P_tot dt = −∫f_aero·q̇ dt (docs/model.md §5, §7; no body drag, massless handwing).
    let f = flight();
    let p = f.model.params();
    let cmd = &f.orbit.command;
    let body = &f.samples[..f.samples.len() - 1];
    let aero_mean = body
        .iter()
        .map(|s| {
            let pose = WingPose::at_phase(p, cmd, s.state.wingbeat_phase, TAU * cmd.frequency_hz);
            f.model.free_flight(&s.state.body, &pose).aero_power
        })
        .sum::<f64>()
        / body.len() as f64;
    let m = &f.metrics;
    let scale = m.mean_positive_power;
    assert!(
        (m.mean_power + aero_mean).abs() < 1e-6 * scale,
        "mean P_tot {} W, mean air power {aero_mean} W",
        m.mean_power
    );
    // The clamp only removes negative power: mean P_tot ≤ P̄ ≤ peak.
    assert!(m.mean_power <= m.mean_positive_power);
    assert!(m.mean_positive_power < m.peak_power);
}

#[test]
fn peak_and_body_pitch_figures_are_those_of_the_samples() {
    let f = flight();
    let body = &f.samples[..f.samples.len() - 1];
    let power = body.iter().map(|s| s.power);
    let peak = power.clone().fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(f.metrics.peak_power, peak);
    let pitch: Vec<f64> = body.iter().map(|s| s.state.body.pitch).collect();
    let max = pitch.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = pitch.iter().cloned().fold(f64::INFINITY, f64::min);
    let range = f.metrics.body_pitch_range;
    assert!(
        (range - (max - min)).abs() < 1e-15,
        "{range} vs {}",
        max - min
    );
    assert!(range > 0.0);
    let mean = pitch.iter().sum::<f64>() / pitch.len() as f64;
    assert!((f.metrics.body_pitch_mean - mean).abs() < 1e-15);
    // The fold hinge does nothing on a wing that does not fold.
    assert_eq!(f.metrics.fold_power, 0.0);
}

#[test]
fn the_figures_do_not_depend_on_where_the_running_integrals_start() {
    // P̄ and the mean speed are differences of the running ∫P⁺dt and of X over the
    // wingbeat: a wingbeat that starts at X = 2 m with 3 J already done gives the same.
    let f = flight();
    let shifted: Vec<WingbeatSample> = f
        .samples
        .iter()
        .map(|s| {
            let mut s = *s;
            s.state.body.x += 2.0;
            s.state.positive_work += 3.0;
            s
        })
        .collect();
    let m = wingbeat_metrics(f.model.params(), &shifted, f.orbit.command.frequency_hz);
    let m0 = &f.metrics;
    assert!((m.mean_speed - m0.mean_speed).abs() < 1e-9 * m0.mean_speed);
    assert!((m.mean_positive_power - m0.mean_positive_power).abs() < 1e-9 * m0.mean_positive_power);
    assert!((m.cost_of_transport - m0.cost_of_transport).abs() < 1e-9 * m0.cost_of_transport);
}
