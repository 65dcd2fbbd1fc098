//! The fold-hinge power −M_σ σ̇ (docs/model.md §7), pinned without the model's own
//! Jacobian: a hand sum over the handwing segments of each segment's aerodynamic force
//! times its fold velocity, the velocity taken as a central difference of the segment's
//! position in the fold angle σ. Its sign at every sample of a trimmed wingbeat, and its
//! mean positive part at 5 m/s, ξ 1, Σ 45° from a wingbeat integrated four times finer.

use std::f64::consts::TAU;

use batwing_model::dynamics::SegmentLoad;
use batwing_model::orbit::{FlightCase, Orbit};
use batwing_model::params::MAX_SEGMENTS;
use batwing_model::power::wingbeat_metrics;
use batwing_model::trim::{trim_with, TrimOptions};
use batwing_model::wingbeat::wingbeat;
use batwing_model::{BodyState, FlightState, Params, WingBody, WingPose};

/// The trimmed orbit at 5 m/s, ξ 1, Σ 45°, and its model.
fn trimmed() -> (WingBody, Orbit) {
    let model = WingBody::new(Params::default());
    let case = FlightCase::level(5.0, 1.0, 45f64.to_radians());
    let r = trim_with(&model, &case, &TrimOptions::default(), &[]).unwrap();
    assert!(r.converged, "{:?}", r.stop_reason);
    (model, r.orbit.unwrap())
}

/// Positions (in G, m) of the left wing's segments at `pose`.
fn positions(model: &WingBody, body: &BodyState, pose: &WingPose) -> Vec<[f64; 3]> {
    let mut segs = [SegmentLoad::default(); MAX_SEGMENTS];
    model.terms(body, pose, Some(&mut segs[..]));
    segs[..model.params().segments]
        .iter()
        .map(|s| [s.position.x, s.position.y, s.position.z])
        .collect()
}

/// The hinge power of both wings by hand, W: −2 σ̇ Σ_i F_i · ∂r_i/∂σ over the segments of
/// the left wing, ∂r_i/∂σ a central difference (σ ± 1e-6 rad at the same flap angle).
/// Returns it with the largest |F_i · ∂r_i/∂σ| found on an armwing segment (which the
/// fold does not move), N m.
fn hand_sum(model: &WingBody, body: &BodyState, pose: &WingPose) -> (f64, f64) {
    let n = model.params().segments;
    let mut segs = [SegmentLoad::default(); MAX_SEGMENTS];
    model.terms(body, pose, Some(&mut segs[..]));
    let eps = 1e-6;
    let shifted = |d: f64| {
        let mut p = *pose;
        p.fold += d;
        positions(model, body, &p)
    };
    let (plus, minus) = (shifted(eps), shifted(-eps));
    let mut moment = 0.0;
    let mut armwing = 0.0f64;
    for i in 0..n {
        let f = segs[i].force;
        let dr: Vec<f64> = (0..3)
            .map(|k| (plus[i][k] - minus[i][k]) / (2.0 * eps))
            .collect();
        let work = f.x * dr[0] + f.y * dr[1] + f.z * dr[2];
        if i < n / 2 {
            armwing = armwing.max(work.abs());
        } else {
            moment += work;
        }
    }
    (-2.0 * moment * pose.fold_rate, armwing)
}

#[test]
fn fold_power_equals_the_hand_sum_over_the_handwing_at_every_sample() {
    let (model, orbit) = trimmed();
    let samples = wingbeat(&model, &orbit);
    let cmd = &orbit.command;
    let mut scale = 0.0f64;
    let mut worst = 0.0f64;
    let (mut positive, mut negative) = (0, 0);
    for s in &samples {
        let pose = WingPose::at_phase(
            model.params(),
            cmd,
            s.state.wingbeat_phase,
            TAU * cmd.frequency_hz,
        );
        let (hand, armwing) = hand_sum(&model, &s.state.body, &pose);
        assert!(
            armwing < 1e-12,
            "the fold moves an armwing segment: {armwing}"
        );
        scale = scale.max(hand.abs());
        worst = worst.max((s.fold_power - hand).abs());
        if hand > 1e-3 * scale {
            positive += 1;
        } else if hand < -1e-3 * scale {
            negative += 1;
        }
    }
    assert!(scale > 0.01, "fold power too small to test: {scale} W");
    // A central difference of 1e-6 rad: agreement to 1e-6 of the peak.
    assert!(
        worst <= 1e-6 * scale,
        "fold power differs from the hand sum by {worst} W (peak {scale} W)"
    );
    // The hinge both drives and brakes the handwing over a wingbeat, so a sign flip moves
    // every sample of one kind onto the other.
    assert!(
        positive > 5 && negative > 5,
        "{positive} driving, {negative} braking samples"
    );
}

/// The mean of max(hand sum, 0) over a wingbeat integrated with `refine` RK4 sub-steps per
/// model step, each shooting interval from its own node, W; and the mean of |hand sum|.
fn refined_means(model: &WingBody, orbit: &Orbit, refine: usize) -> (f64, f64) {
    let m = orbit.nodes.len();
    let steps = model.params().steps_per_wingbeat / m * refine;
    let cmd = &orbit.command;
    let h = 1.0 / (cmd.frequency_hz * (steps * m) as f64);
    let (mut positive, mut absolute) = (0.0, 0.0);
    for (j, node) in orbit.nodes.iter().enumerate() {
        let mut s = FlightState {
            body: BodyState::from_reduced(node, 0.0, 0.0),
            wingbeat_phase: TAU * j as f64 / m as f64,
            positive_work: 0.0,
        };
        for _ in 0..steps {
            let pose = WingPose::at_phase(
                model.params(),
                cmd,
                s.wingbeat_phase,
                TAU * cmd.frequency_hz,
            );
            let (p, _) = hand_sum(model, &s.body, &pose);
            positive += p.max(0.0);
            absolute += p.abs();
            s = model.rk4_step(cmd, &s, h);
        }
    }
    let n = (steps * m) as f64;
    (positive / n, absolute / n)
}

#[test]
fn mean_fold_power_at_5_ms_twist_1_fold_45_matches_a_four_times_finer_hand_sum() {
    let (model, orbit) = trimmed();
    let samples = wingbeat(&model, &orbit);
    let metrics = wingbeat_metrics(model.params(), &samples, orbit.command.frequency_hz);
    let (reference, absolute) = refined_means(&model, &orbit, 4);
    // The rectangle rule on 120 vs 480 samples of a periodic function with kinks where the
    // power changes sign, and RK4 at h vs h/4: agreement to 0.5 %.
    assert!(
        (metrics.fold_power - reference).abs() <= 5e-3 * reference,
        "mean positive fold power {} W vs {reference} W by the finer hand sum",
        metrics.fold_power
    );
    // The braking part is large enough that |P| for max(P, 0) cannot pass the line above.
    assert!(
        absolute > 1.2 * reference,
        "mean |P| {absolute} W vs mean max(P, 0) {reference} W"
    );
    // It is a real share of the wing power, not noise.
    assert!(
        metrics.fold_power > 0.02 * metrics.mean_positive_power,
        "fold power {} W of P̄ {} W",
        metrics.fold_power,
        metrics.mean_positive_power
    );
}
