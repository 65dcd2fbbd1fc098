//! Trim checks: residual, periodicity of a free re-simulation, step refinement, and the
//! trends the paper reports that this model reproduces.

use batwing_model::orbit::FlightCase;
use batwing_model::sweep::solve_case;
use batwing_model::trim::{trim, TrimOptions};
use batwing_model::{Params, WingBody};

fn cot(u: f64, xi: f64, fold_deg: f64) -> f64 {
    let model = WingBody::new(Params::default());
    let r = solve_case(
        &model,
        &FlightCase::level(u, xi, fold_deg.to_radians()),
        &TrimOptions::default(),
        &[],
    )
    .unwrap();
    assert!(
        r.trim.converged,
        "{u} m/s ξ {xi} Σ {fold_deg}: {:?}",
        r.trim.stop_reason
    );
    r.metrics.unwrap().cost_of_transport
}

#[test]
fn trim_converges_and_a_free_wingbeat_returns_to_the_start() {
    let p = Params::default();
    let r = trim(&p, &FlightCase::level(5.0, 1.0, 0.0)).unwrap();
    assert!(r.converged, "{:?}", r.stop_reason);
    let o = r.orbit.unwrap();
    assert!(o.residual <= 1e-9, "residual {}", o.residual);
    // The locator stops when the bracket is shorter than 1e-7 in the continuation's
    // weighted metric; the f-component of the unit tangent there is small (f is then
    // within ~1e-11 Hz of its minimum along the family).
    assert!(
        o.frequency_tangent.abs() < 1e-4,
        "not at the minimum: {}",
        o.frequency_tangent
    );
    let model = WingBody::new(p.clone());
    let s0 = o.initial_state();
    let h = 1.0 / (o.command.frequency_hz * p.steps_per_wingbeat as f64);
    let s1 = model.integrate_steps(&o.command, &s0, h, p.steps_per_wingbeat);
    let b0 = s0.body;
    let b1 = s1.body;
    for (a, b) in [
        (b0.pitch, b1.pitch),
        (b0.vx, b1.vx),
        (b0.vz, b1.vz),
        (b0.pitch_rate, b1.pitch_rate),
    ] {
        assert!((a - b).abs() < 1e-8, "{a} vs {b}");
    }
    let mean_speed = b1.x * o.command.frequency_hz;
    assert!((mean_speed - 5.0).abs() < 1e-8, "mean speed {mean_speed}");
    assert!(b1.z.abs() < 1e-8);
}

#[test]
fn minimum_frequency_is_stable_under_step_halving() {
    for &(u, xi, fold) in &[(5.0, 1.0, 0.0), (5.0, 2.0, 45.0), (2.0, 3.0, 45.0)] {
        let mut p = Params::default();
        let f1 = trim(&p, &FlightCase::level(u, xi, f64::to_radians(fold)))
            .unwrap()
            .command()
            .unwrap()
            .frequency_hz;
        p.steps_per_wingbeat *= 2;
        let f2 = trim(&p, &FlightCase::level(u, xi, f64::to_radians(fold)))
            .unwrap()
            .command()
            .unwrap()
            .frequency_hz;
        let rel = (f1 - f2).abs() / f2;
        assert!(
            rel < 1e-6,
            "{u} m/s ξ {xi} Σ {fold}: f {f1} vs {f2} (rel {rel:e})"
        );
    }
}

#[test]
fn fold_45_lowers_cot_at_every_speed() {
    for u in [2.0, 5.0, 8.0] {
        let (flat, fold) = (cot(u, 1.0, 0.0), cot(u, 1.0, 45.0));
        assert!(fold < flat, "{u} m/s: COT Σ=0 {flat}, Σ=45° {fold}");
    }
}

#[test]
fn fold_cuts_the_peak_power_at_5_ms() {
    let model = WingBody::new(Params::default());
    let peak = |fold_deg: f64| {
        let r = solve_case(
            &model,
            &FlightCase::level(5.0, 1.0, fold_deg.to_radians()),
            &TrimOptions::default(),
            &[],
        )
        .unwrap();
        assert!(r.trim.converged);
        r.metrics.unwrap().peak_power
    };
    let (flat, fold) = (peak(0.0), peak(45.0));
    assert!(fold < flat, "peak power Σ=0 {flat} W, Σ=45° {fold} W");
}
