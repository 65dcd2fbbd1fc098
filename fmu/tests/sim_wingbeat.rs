//! The FMU's simulation core without FMI: the wingbeat averages (P̄, U, COT, period) on
//! motions whose averages are known in closed form, the wingbeat boundaries, the phase wrap,
//! the segment picked at 1/4 and 3/4 semispan, and a co-simulation step against the model's
//! own integrator with the same sub-steps.

use std::f64::consts::TAU;

use batwing_fmu::config::{BodyMode, Config};
use batwing_fmu::sim::{segment_at, Sim};
use batwing_fmu::wingbeat::{next_boundary, Wingbeat};
use batwing_model::{BodyState, FlightState, WingBody, WingCommand};

/// Table I weight m g, N.
const WEIGHT: f64 = 0.034 * 9.81;

/// The state of a uniform motion at time t: ψ = 2πf t + ψ0, X = U t, ∫P⁺dt = P t.
fn uniform(t: f64, f: f64, psi0: f64, u: f64, p: f64) -> FlightState {
    FlightState {
        body: BodyState {
            x: u * t,
            vx: u,
            ..BodyState::default()
        },
        wingbeat_phase: TAU * f * t + psi0,
        positive_work: p * t,
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn uniform_motion_gives_its_own_averages_in_small_steps() {
    let (f, u, p) = (8.0, 5.0, 0.7);
    let mut b = Wingbeat::new(0.0, &uniform(0.0, f, 0.0, u, p));
    assert_eq!(b.start, Some((0.0, 0.0, 0.0)), "ψ(0) = 0 starts a wingbeat");
    assert_eq!(
        (b.completed, b.mean_positive_power, b.cost_of_transport),
        (0, 0.0, 0.0)
    );
    let h = 1e-3;
    let steps = 437; // 3.496 wingbeats at 8 Hz
    for i in 0..steps {
        let (t0, t1) = (i as f64 * h, (i + 1) as f64 * h);
        b.observe(
            t0,
            &uniform(t0, f, 0.0, u, p),
            t1,
            &uniform(t1, f, 0.0, u, p),
            WEIGHT,
        );
    }
    assert_eq!(b.completed, 3);
    assert!(close(b.period, 1.0 / f, 1e-12), "period {}", b.period);
    assert!(close(b.mean_speed, u, 1e-12), "U {}", b.mean_speed);
    assert!(
        close(b.mean_positive_power, p, 1e-12),
        "P̄ {}",
        b.mean_positive_power
    );
    let cot = p / (WEIGHT * u);
    assert!(
        close(b.cost_of_transport, cot, 1e-12),
        "COT {} vs {cot}",
        b.cost_of_transport
    );
    // The current wingbeat started at the third boundary, t = 3/f.
    let (ts, xs, ws) = b.start.unwrap();
    assert!(close(ts, 3.0 / f, 1e-12) && close(xs, 3.0 * u / f, 1e-12));
    assert!(close(ws, 3.0 * p / f, 1e-12));
    assert_eq!(b.next, 4);
}

#[test]
fn one_long_move_counts_every_wingbeat_it_spans() {
    let (f, u, p) = (10.0, 3.0, 0.2);
    let mut b = Wingbeat::new(0.0, &uniform(0.0, f, 0.0, u, p));
    let t1 = 1.05; // 10.5 wingbeats in one move
    b.observe(
        0.0,
        &uniform(0.0, f, 0.0, u, p),
        t1,
        &uniform(t1, f, 0.0, u, p),
        WEIGHT,
    );
    assert_eq!(b.completed, 10);
    assert!(close(b.period, 0.1, 1e-12), "period {}", b.period);
    assert!(close(b.mean_speed, u, 1e-12));
    assert!(close(b.mean_positive_power, p, 1e-12));
    assert_eq!(b.next, 11);
    // The same motion from a start off the boundary (ψ0 = 1 rad): the first boundary only
    // starts a wingbeat, so one fewer completes.
    let mut b = Wingbeat::new(0.0, &uniform(0.0, f, 1.0, u, p));
    assert_eq!(b.start, None);
    b.observe(
        0.0,
        &uniform(0.0, f, 1.0, u, p),
        t1,
        &uniform(t1, f, 1.0, u, p),
        WEIGHT,
    );
    assert_eq!(
        b.completed, 9,
        "2π…20π lie in ψ ∈ (1, 1 + 21π): the first starts, nine close"
    );
    assert!(close(b.period, 0.1, 1e-12));
    let mut b = Wingbeat::new(0.0, &uniform(0.0, f, 1.0, u, p));
    let t = 0.25;
    b.observe(
        0.0,
        &uniform(0.0, f, 1.0, u, p),
        t,
        &uniform(t, f, 1.0, u, p),
        WEIGHT,
    );
    assert_eq!(
        b.completed, 1,
        "boundaries 2π and 4π: one wingbeat between them"
    );
}

#[test]
fn backward_still_and_nan_moves_count_nothing_and_reverse_flight_has_no_cot() {
    let (f, u, p) = (8.0, 5.0, 0.7);
    let s = |t| uniform(t, f, 0.0, u, p);
    let mut b = Wingbeat::new(0.0, &s(0.0));
    let before = b;
    b.observe(0.2, &s(0.2), 0.1, &s(0.1), WEIGHT);
    b.observe(0.2, &s(0.2), 0.3, &s(0.2), WEIGHT);
    let mut nan = s(0.3);
    nan.wingbeat_phase = f64::NAN;
    b.observe(0.0, &s(0.0), 0.3, &nan, WEIGHT);
    assert_eq!(b, before);
    // Flying backwards at 2 m/s: the speed is reported, the COT is 0.
    let r = |t| uniform(t, f, 0.0, -2.0, p);
    let mut b = Wingbeat::new(0.0, &r(0.0));
    b.observe(0.0, &r(0.0), 0.3, &r(0.3), WEIGHT);
    assert!(close(b.mean_speed, -2.0, 1e-12));
    assert!(close(b.mean_positive_power, p, 1e-12));
    assert_eq!(b.cost_of_transport, 0.0);
}

#[test]
fn boundaries_within_the_phase_tolerance_count_as_reached() {
    assert_eq!(next_boundary(0.0), 1);
    assert_eq!(next_boundary(0.5), 1);
    assert_eq!(
        next_boundary(TAU - 1e-12),
        2,
        "a rounding error short of 2π is on it"
    );
    assert_eq!(next_boundary(TAU - 1e-6), 1);
    assert_eq!(next_boundary(3.0 * TAU + 0.1), 4);
    assert_eq!(next_boundary(-0.5), 0);
    // A start a rounding error off 2π·k is on the boundary.
    let on = Wingbeat::new(2.0, &uniform(0.0, 1.0, 2.0 * TAU + 1e-12, 0.0, 0.0));
    assert_eq!(on.start.map(|s| s.0), Some(2.0));
    let off = Wingbeat::new(2.0, &uniform(0.0, 1.0, 2.0 * TAU + 1e-6, 0.0, 0.0));
    assert_eq!(off.start, None);
    assert_eq!(off.next, 3);
}

#[test]
fn wrapping_the_phase_keeps_the_averages() {
    let (f, u, p) = (8.0, 5.0, 0.7);
    let h = 1e-3;
    let mut wrapped = Wingbeat::new(0.0, &uniform(0.0, f, 0.0, u, p));
    let mut plain = wrapped;
    let mut shift = 0.0;
    for i in 0..500 {
        let (t0, t1) = (i as f64 * h, (i + 1) as f64 * h);
        let (s0, s1) = (uniform(t0, f, 0.0, u, p), uniform(t1, f, 0.0, u, p));
        plain.observe(t0, &s0, t1, &s1, WEIGHT);
        let (mut a, mut b) = (s0, s1);
        a.wingbeat_phase -= shift;
        b.wingbeat_phase -= shift;
        wrapped.observe(t0, &a, t1, &b, WEIGHT);
        let before = b.wingbeat_phase;
        wrapped.wrap(&mut b.wingbeat_phase);
        shift += before - b.wingbeat_phase;
        assert!(
            (0.0..TAU + 1e-9).contains(&b.wingbeat_phase),
            "ψ wrapped to {}",
            b.wingbeat_phase
        );
    }
    assert!(
        close(shift, TAU * 4.0, 1e-12),
        "4 whole wingbeats wrapped: {shift}"
    );
    assert_eq!(wrapped.completed, plain.completed);
    assert_eq!(wrapped.next, 1);
    assert!(close(
        wrapped.mean_positive_power,
        plain.mean_positive_power,
        1e-12
    ));
    assert!(close(wrapped.period, plain.period, 1e-9));
    // Nothing to wrap before the first boundary.
    let mut b = Wingbeat::new(0.0, &uniform(0.0, f, 0.0, u, p));
    let mut psi = 1.0;
    b.wrap(&mut psi);
    assert_eq!((psi, b.next), (1.0, 1));
}

#[test]
fn the_reported_segments_are_those_at_a_quarter_and_three_quarters_of_the_semispan() {
    // Segment i (0-based) covers [i, i+1)·R/N: the one covering 0.25 R and 0.75 R.
    for (n, q, tq) in [(2, 0, 1), (4, 1, 3), (10, 2, 7), (20, 5, 15), (64, 16, 48)] {
        assert_eq!(segment_at(0.25, n), q, "N = {n}");
        assert_eq!(segment_at(0.75, n), tq, "N = {n}");
    }
    assert_eq!(
        segment_at(1.0, 10),
        9,
        "the tip belongs to the last segment"
    );
    assert_eq!(segment_at(0.0, 10), 0);
}

fn command() -> WingCommand {
    WingCommand {
        frequency_hz: 9.0,
        pitch_phase: 0.4,
        pitch_offset: 0.1,
        twist_ratio: 1.5,
        fold_amplitude: 0.6,
    }
}

#[test]
fn a_step_is_the_models_integration_in_equal_substeps() {
    for mode in [BodyMode::Free, BodyMode::Clamped] {
        let config = Config {
            body_mode: mode,
            ..Config::default()
        };
        let mut sim = Sim::start(&config, command().into(), 0.5).unwrap();
        let s0 = sim.state;
        assert_eq!(s0, config.initial_state());
        // 10.5 ms at a 1 ms step size: 11 sub-steps of 10.5/11 ms.
        sim.do_step(0.0105).unwrap();
        assert_eq!(sim.time, 0.5 + 0.0105);
        assert_eq!(sim.last_successful_time, sim.time);
        let model = WingBody::new(config.params.clone());
        let held = (mode == BodyMode::Clamped).then_some(config.mount);
        let mut cache = Default::default();
        let expect = model.integrate_steps_held(
            &command(),
            held.as_ref(),
            &s0,
            0.0105 / 11.0,
            11,
            &mut cache,
        );
        let (a, b) = (sim.state, expect);
        for (x, y) in a.body.to_array().iter().zip(b.body.to_array()) {
            assert!((x - y).abs() < 1e-12, "{mode:?}: {a:?} vs {b:?}");
        }
        assert!((a.wingbeat_phase - b.wingbeat_phase).abs() < 1e-12);
        assert!((a.positive_work - b.positive_work).abs() < 1e-15);
        assert!(a.positive_work > 0.0);
        assert_eq!(sim.last_step, (sim.time, sim.state));
    }
}

#[test]
fn co_simulation_and_model_exchange_report_the_same_wingbeat() {
    let config = Config {
        body_mode: BodyMode::Clamped,
        ..Config::default()
    };
    let cmd = command();
    // Co-simulation: 30 steps of 5 ms (1.35 wingbeats at 9 Hz).
    let mut cs = Sim::start(&config, cmd.into(), 0.0).unwrap();
    for _ in 0..30 {
        cs.do_step(0.005).unwrap();
    }
    // Model exchange: the host integrates with the same 1 ms RK4 steps and reports each.
    let mut me = Sim::start(&config, cmd.into(), 0.0).unwrap();
    let model = WingBody::new(config.params.clone());
    let mut cache = Default::default();
    for k in 1..=150 {
        let s =
            model.integrate_steps_held(&cmd, Some(&config.mount), &me.state, 0.001, 1, &mut cache);
        me.time = 0.001 * k as f64;
        me.state = s;
        me.completed_integrator_step();
    }
    assert_eq!(cs.wingbeat.completed, 1);
    assert_eq!(me.wingbeat.completed, 1);
    assert!(
        close(cs.wingbeat.period, 1.0 / 9.0, 1e-9),
        "{}",
        cs.wingbeat.period
    );
    assert!(
        close(me.wingbeat.period, 1.0 / 9.0, 1e-9),
        "{}",
        me.wingbeat.period
    );
    // Clamped: the body moves at the wind speed, so U is the wind speed.
    assert!(close(cs.wingbeat.mean_speed, 5.0, 1e-9));
    assert!(close(me.wingbeat.mean_speed, 5.0, 1e-9));
    let rel = (cs.wingbeat.mean_positive_power - me.wingbeat.mean_positive_power).abs()
        / me.wingbeat.mean_positive_power;
    assert!(
        rel < 1e-9,
        "P̄ CS {} vs ME {}",
        cs.wingbeat.mean_positive_power,
        me.wingbeat.mean_positive_power
    );
    let cot = me.wingbeat.mean_positive_power / (WEIGHT * 5.0);
    assert!(close(me.wingbeat.cost_of_transport, cot, 1e-9));
}
