//! Physics checks of the wing–body model: conservation, work–energy, symmetry, signs.

use std::f64::consts::{PI, TAU};

use batwing_model::dynamics::{BodyState, SegmentLoad, WingBody};
use batwing_model::integrate::FlightState;
use batwing_model::kinematics::{WingCommand, WingPose};
use batwing_model::params::MAX_SEGMENTS;
use batwing_model::Params;

fn command(fold_deg: f64, twist: f64) -> WingCommand {
    WingCommand {
        frequency_hz: 7.0,
        pitch_phase: 0.4,
        pitch_offset: 0.15,
        twist_ratio: twist,
        fold_amplitude: fold_deg.to_radians(),
    }
}

fn start() -> FlightState {
    FlightState {
        body: BodyState {
            x: 0.0,
            z: 0.0,
            pitch: 0.2,
            vx: 4.0,
            vz: 0.3,
            pitch_rate: 1.0,
        },
        wingbeat_phase: 0.0,
        positive_work: 0.0,
    }
}

fn pose(model: &WingBody, cmd: &WingCommand, s: &FlightState) -> WingPose {
    WingPose::at_phase(
        model.params(),
        cmd,
        s.wingbeat_phase,
        TAU * cmd.frequency_hz,
    )
}

#[test]
fn momentum_is_conserved_without_air_and_gravity() {
    let model = WingBody::new(Params {
        air_density: 1e-300,
        gravity: 1e-300,
        shoulder_x: 0.01,
        shoulder_z: 0.005,
        ..Params::default()
    });
    let cmd = command(45.0, 2.0);
    let mut s = start();
    let p0 = model.linear_momentum(&s.body, &pose(&model, &cmd, &s));
    let h = 1.0 / (7.0 * 2000.0);
    for _ in 0..2000 {
        s = model.rk4_step(&cmd, &s, h);
        let pm = model.linear_momentum(&s.body, &pose(&model, &cmd, &s));
        assert!(
            (pm - p0).norm() <= 1e-12 * p0.norm(),
            "momentum drifted: {p0} → {pm}"
        );
    }
    // The body did move: the wings shook it.
    assert!((s.body.vz - 0.3).abs() > 1e-6 || (s.body.pitch_rate - 1.0).abs() > 1e-6);
}

#[test]
fn work_of_joint_and_air_equals_energy_change() {
    let model = WingBody::new(Params {
        shoulder_x: 0.01,
        shoulder_z: -0.004,
        ..Params::default()
    });
    let cmd = command(60.0, 2.5);
    let s0 = start();
    let e0 = model.energy(&s0.body, &pose(&model, &cmd, &s0));
    // Integrate the power of τ_w and of the aerodynamic forces alongside the state
    // (same RK4 stages), over one wingbeat.
    let steps = 4000;
    let h = 1.0 / (cmd.frequency_hz * steps as f64);
    let power = |s: &FlightState| {
        let ff = model.free_flight(&s.body, &pose(&model, &cmd, s));
        ff.power + ff.aero_power
    };
    let mut s = s0;
    let mut work = 0.0;
    for _ in 0..steps {
        // RK4 on the augmented system [state, work].
        let k1 = model.derivative(&cmd, &s);
        let w1 = power(&s);
        let add = |k: &[f64; 8], a: f64| {
            let mut y = s.to_array();
            for i in 0..8 {
                y[i] += a * k[i];
            }
            FlightState::from_array(y)
        };
        let s2 = add(&k1, 0.5 * h);
        let k2 = model.derivative(&cmd, &s2);
        let w2 = power(&s2);
        let s3 = add(&k2, 0.5 * h);
        let k3 = model.derivative(&cmd, &s3);
        let w3 = power(&s3);
        let s4 = add(&k3, h);
        let w4 = power(&s4);
        work += h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4);
        s = model.rk4_step(&cmd, &s, h);
    }
    let e1 = model.energy(&s.body, &pose(&model, &cmd, &s));
    let rel = ((e1 - e0) - work).abs() / work.abs().max((e1 - e0).abs());
    assert!(
        rel <= 1e-9,
        "ΔE = {}, W = {work}, relative error {rel:e}",
        e1 - e0
    );
}

#[test]
fn both_wings_give_twice_the_left_wing() {
    // The right wing mirrors the left: the body's X and Z forces are twice the sum of the
    // left wing's segment forces.
    let model = WingBody::new(Params::default());
    let cmd = command(30.0, 2.0);
    let s = start();
    let pz = pose(&model, &cmd, &s);
    let mut segs = [SegmentLoad::default(); MAX_SEGMENTS];
    let t = model.terms(&s.body, &pz, Some(&mut segs[..]));
    let n = model.params().segments;
    let fx: f64 = segs[..n].iter().map(|l| l.force.x).sum();
    let fz: f64 = segs[..n].iter().map(|l| l.force.z).sum();
    assert!((t.aero[0] - 2.0 * fx).abs() < 1e-12 && (t.aero[1] - 2.0 * fz).abs() < 1e-12);
}

#[test]
fn pitch_moment_is_twice_the_left_wings_moment_about_the_centre_of_mass() {
    // The right wing mirrors the left, so its Y force cancels and its X, Z forces and
    // nose-up moment equal the left wing's: the generalised pitch force is
    // 2 Σ (x F_z − z F_x) over the left wing's segments (positions from the body centre of
    // mass in G; nose-up is a rotation about −Y). An offset shoulder and a pitched, moving
    // body make every term count.
    let model = WingBody::new(Params {
        shoulder_x: 0.012,
        shoulder_z: -0.006,
        ..Params::default()
    });
    for (fold_deg, twist, phase) in [(45.0, 1.0, 0.3), (80.0, 2.5, 2.0), (0.0, 3.0, 4.4)] {
        let cmd = command(fold_deg, twist);
        let mut s = start();
        s.wingbeat_phase = phase;
        let pz = pose(&model, &cmd, &s);
        let mut segs = [SegmentLoad::default(); MAX_SEGMENTS];
        let t = model.terms(&s.body, &pz, Some(&mut segs[..]));
        let n = model.params().segments;
        let moment: f64 = segs[..n]
            .iter()
            .map(|l| l.position.x * l.force.z - l.position.z * l.force.x)
            .sum();
        assert!(moment.abs() > 1e-6, "a moment to test: {moment}");
        assert!(
            (t.aero[2] - 2.0 * moment).abs() <= 1e-12 * moment.abs().max(1e-3),
            "pitch force {} vs 2 Σ (x F_z − z F_x) = {}",
            t.aero[2],
            2.0 * moment
        );
    }
}

/// Parameters with `segments` blade elements per wing and non-default masses when `heavy`.
fn params_with(segments: usize, heavy: bool) -> Params {
    let mut p = Params {
        segments,
        ..Params::default()
    };
    if heavy {
        p.total_mass = 0.05;
        p.wing_mass = 0.012;
        p.body_pitch_inertia = 1.1e-5;
    }
    p.validate().unwrap();
    p
}

const SEGMENT_COUNTS: [usize; 4] = [2, 4, 20, 64];

#[test]
fn force_sums_hold_for_every_segment_count_and_mass() {
    for heavy in [false, true] {
        for n in SEGMENT_COUNTS {
            let model = WingBody::new(params_with(n, heavy));
            let cmd = command(60.0, 2.0);
            let s = start();
            let pz = pose(&model, &cmd, &s);
            let mut segs = [SegmentLoad::default(); MAX_SEGMENTS];
            let t = model.terms(&s.body, &pz, Some(&mut segs[..]));
            let fx: f64 = segs[..n].iter().map(|l| l.force.x).sum();
            let fz: f64 = segs[..n].iter().map(|l| l.force.z).sum();
            assert!(
                (t.aero[0] - 2.0 * fx).abs() < 1e-12 && (t.aero[1] - 2.0 * fz).abs() < 1e-12,
                "N = {n}: body force {:?} vs twice the left wing ({fx}, {fz})",
                (t.aero[0], t.aero[1])
            );
            // Segments beyond N carry nothing.
            assert!(segs[n..].iter().all(|l| l.force.norm() == 0.0));
        }
    }
}

#[test]
fn mass_matrix_matches_its_closed_form_for_every_segment_count_and_mass() {
    // Shoulder at the centre of mass: the armwing point masses m_w/N (per wing, N/2 of
    // them) sit at r_i = (i − ½)Δr along the span ŝ = (0, cos φ, −sin φ) in B. Then
    // D_XX = D_ZZ = m, D_XZ = 0, D_φφ = 2 (m_w/N) Σ r_i², and with the body level
    // D_θθ = I_b + 2 (m_w/N) Σ r_i² sin²φ (distance from the pitch axis r |sin φ|).
    for heavy in [false, true] {
        for n in SEGMENT_COUNTS {
            let p = params_with(n, heavy);
            let model = WingBody::new(p.clone());
            let cmd = command(30.0, 1.5);
            let mut s = start();
            s.body.pitch = 0.0;
            s.wingbeat_phase = 0.9;
            let pz = pose(&model, &cmd, &s);
            let t = model.terms(&s.body, &pz, None);
            let d = t.mass;
            for i in 0..4 {
                for k in 0..4 {
                    assert!(
                        (d[(i, k)] - d[(k, i)]).abs() <= 1e-15 * d.amax(),
                        "N = {n}: D not symmetric at ({i}, {k})"
                    );
                }
            }
            assert!(d.cholesky().is_some(), "N = {n}: D not positive definite");
            let dr = p.semispan() / n as f64;
            let sum_r2: f64 = (0..n / 2).map(|i| ((i as f64 + 0.5) * dr).powi(2)).sum();
            let m_k = p.wing_mass / n as f64;
            let close = |a: f64, b: f64, what: &str| {
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1e-12),
                    "N = {n}, heavy {heavy}: {what} {a} vs closed form {b}"
                );
            };
            close(d[(0, 0)], p.total_mass, "D_XX");
            close(d[(1, 1)], p.total_mass, "D_ZZ");
            assert_eq!(d[(0, 1)], 0.0);
            close(d[(3, 3)], 2.0 * m_k * sum_r2, "D_φφ");
            close(
                d[(2, 2)],
                p.body_pitch_inertia + 2.0 * m_k * sum_r2 * pz.flap.sin().powi(2),
                "D_θθ",
            );
        }
    }
}

#[test]
fn energy_changes_by_the_joint_work_without_air_for_every_segment_count_and_mass() {
    // No air (ρ → 0): the only work on the system is the flapping joint's, so
    // E(t) − E(0) = ∫ P_tot dt, integrated with the same RK4 stages as the state. Over a
    // third of a wingbeat (over a whole one both sides are near zero).
    for heavy in [false, true] {
        for n in SEGMENT_COUNTS {
            let mut p = params_with(n, heavy);
            p.air_density = 1e-300;
            p.shoulder_x = 0.008;
            p.shoulder_z = 0.003;
            let model = WingBody::new(p);
            let cmd = command(50.0, 2.0);
            let s0 = start();
            let e0 = model.energy(&s0.body, &pose(&model, &cmd, &s0));
            let steps = 333;
            let h = 1.0 / (cmd.frequency_hz * 1000.0);
            let power = |s: &FlightState| model.free_flight(&s.body, &pose(&model, &cmd, s)).power;
            let mut s = s0;
            let mut work = 0.0;
            for _ in 0..steps {
                let k1 = model.derivative(&cmd, &s);
                let add = |k: &[f64; 8], a: f64| {
                    let mut y = s.to_array();
                    for i in 0..8 {
                        y[i] += a * k[i];
                    }
                    FlightState::from_array(y)
                };
                let s2 = add(&k1, 0.5 * h);
                let k2 = model.derivative(&cmd, &s2);
                let s3 = add(&k2, 0.5 * h);
                let k3 = model.derivative(&cmd, &s3);
                let s4 = add(&k3, h);
                work += h / 6.0 * (power(&s) + 2.0 * power(&s2) + 2.0 * power(&s3) + power(&s4));
                s = model.rk4_step(&cmd, &s, h);
            }
            let e1 = model.energy(&s.body, &pose(&model, &cmd, &s));
            let scale = work.abs().max((e1 - e0).abs());
            assert!(scale > 1e-6, "N = {n}: something to compare ({scale})");
            let rel = ((e1 - e0) - work).abs() / scale;
            assert!(
                rel <= 1e-8,
                "N = {n}, heavy {heavy}: ΔE = {}, W = {work}, relative error {rel:e}",
                e1 - e0
            );
        }
    }
}

#[test]
fn fold_signs() {
    let p = Params::default();
    let c = command(80.0, 1.0);
    let top = WingPose::at_phase(&p, &c, 0.0, 1.0);
    assert!(
        (top.fold - 40f64.to_radians()).abs() < 1e-14,
        "σ = ½Σ at the top of the stroke"
    );
    let up = WingPose::at_phase(&p, &c, 1.5 * PI, 1.0);
    assert!(
        (up.fold - 80f64.to_radians()).abs() < 1e-14,
        "σ = Σ at mid-upstroke"
    );
    // Positive fold moves the handwing tip ventrally (down) with the wing level.
    let model = WingBody::new(p.clone());
    let mut segs = [SegmentLoad::default(); MAX_SEGMENTS];
    let level = WingPose {
        fold: 0.5,
        twist_ratio: 1.0,
        ..WingPose::default()
    };
    model.terms(&BodyState::default(), &level, Some(&mut segs[..]));
    assert!(
        segs[p.segments - 1].position.z < 0.0,
        "handwing tip below the wrist for σ > 0"
    );
    assert!(segs[0].position.z.abs() < 1e-15, "armwing level at φ = 0");
}

#[test]
fn downstroke_makes_lift_in_still_air() {
    // Hovering body, flat wing at zero pitch: mid-downstroke relative wind comes from
    // below, so the lift on the wing points up and drag opposes the motion (up as well).
    let model = WingBody::new(Params::default());
    let cmd = WingCommand {
        frequency_hz: 8.0,
        pitch_phase: 0.0,
        pitch_offset: 0.0,
        twist_ratio: 1.0,
        fold_amplitude: 0.0,
    };
    let mut p = model.params().clone();
    p.pitch_amplitude = 0.0;
    let model = WingBody::new(p);
    let pose = WingPose::at_phase(model.params(), &cmd, 0.5 * PI, TAU * 8.0);
    let ff = model.free_flight(&BodyState::default(), &pose);
    assert!(
        ff.aero_force[1] > 0.0,
        "downstroke force is upward: {}",
        ff.aero_force[1]
    );
    assert!(
        ff.power > 0.0,
        "the joint does work against the air: {}",
        ff.power
    );
}
