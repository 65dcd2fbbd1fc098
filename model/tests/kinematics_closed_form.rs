//! The prescribed kinematics (docs/model.md §3, the paper's (1)–(4)) against their formulas typed
//! from docs/model.md: the pose and its rates at any phase, the linear twist, the wing geometry
//! in the body frame, and the ranges a wing command is refused outside.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use batwing_model::kinematics::{
    add_angles, span_direction, validate_fold, validate_twist, PhaseTrig, WingGeometry,
};
use batwing_model::{Params, WingCommand, WingPose};
use nalgebra::Vector3;

fn command() -> WingCommand {
    WingCommand {
        frequency_hz: 7.5,
        pitch_phase: 0.7,
        pitch_offset: 0.12,
        twist_ratio: 2.5,
        fold_amplitude: 0.9,
    }
}

#[test]
fn the_pose_is_the_papers_kinematics_at_every_phase() {
    let p = Params::default();
    let c = command();
    let (flap_amp, pitch_amp) = (45f64.to_radians(), 15f64.to_radians());
    let rate = TAU * c.frequency_hz;
    for k in 0..24 {
        let psi = 0.3 + k as f64 * TAU / 24.0;
        let pose = WingPose::at_phase(&p, &c, psi, rate);
        let tol = 1e-14;
        assert!(
            (pose.flap - (-flap_amp * psi.cos())).abs() < tol,
            "φ at {psi}"
        );
        assert!((pose.flap_rate - flap_amp * psi.sin() * rate).abs() < 1e-12);
        assert!((pose.flap_accel - flap_amp * psi.cos() * rate * rate).abs() < 1e-9);
        let theta = -pitch_amp * (psi + c.pitch_phase).sin() + c.pitch_offset;
        assert!((pose.pitch - theta).abs() < tol, "θ_r at {psi}");
        let theta_rate = -pitch_amp * (psi + c.pitch_phase).cos() * rate;
        assert!((pose.pitch_rate - theta_rate).abs() < 1e-12);
        let sigma = -0.5 * c.fold_amplitude * psi.sin() + 0.5 * c.fold_amplitude;
        assert!((pose.fold - sigma).abs() < tol, "σ at {psi}");
        let sigma_rate = -0.5 * c.fold_amplitude * psi.cos() * rate;
        assert!((pose.fold_rate - sigma_rate).abs() < 1e-12);
        assert_eq!(pose.twist_ratio, c.twist_ratio);
        // The same pose from the precomputed sines and cosines.
        let trig = PhaseTrig::at(psi, c.pitch_phase.sin_cos());
        let again = WingPose::from_trig(&p, &c, &trig, rate);
        assert!((again.pitch - pose.pitch).abs() < 1e-15);
        assert!((again.fold - pose.fold).abs() < 1e-15);
    }
}

#[test]
fn twist_is_linear_from_root_to_tip() {
    // θ_i = θ_r ((i−1)/(N−1)(ξ − 1) + 1), i = 1…N (0-based below).
    let p = Params::default();
    let pose = WingPose::at_phase(&p, &command(), 1.3, 40.0);
    for n in [2usize, 4, 10, 64] {
        for i in 0..n {
            let factor = i as f64 / (n - 1) as f64 * (2.5 - 1.0) + 1.0;
            assert!(
                (pose.twist_factor(i, n) - factor).abs() < 1e-15,
                "N {n} i {i}"
            );
            assert!((pose.segment_pitch(i, n) - pose.pitch * factor).abs() < 1e-15);
        }
    }
}

#[test]
fn phase_advances_are_angle_additions() {
    let (a, b) = (0.4_f64, 2.9_f64);
    let (s, c) = add_angles(a.sin_cos(), b.sin_cos());
    assert!((s - (a + b).sin()).abs() < 1e-15 && (c - (a + b).cos()).abs() < 1e-15);
    let trig = PhaseTrig::at(a, 0.6_f64.sin_cos());
    let later = trig.advanced(b.sin_cos());
    assert!((later.phase.0 - (a + b).sin()).abs() < 1e-15);
    assert!((later.phase.1 - (a + b).cos()).abs() < 1e-15);
    assert!((later.pitch.0 - (a + b + 0.6).sin()).abs() < 1e-15);
    assert!((later.pitch.1 - (a + b + 0.6).cos()).abs() < 1e-15);
}

#[test]
fn the_wing_geometry_is_the_one_of_model_md() {
    let p = Params {
        shoulder_x: 0.01,
        shoulder_z: -0.004,
        ..Params::default()
    };
    let c = command();
    let pose = WingPose::at_phase(&p, &c, 2.2, 50.0);
    let g = WingGeometry::new(&p, &pose);
    let (phi, sigma) = (pose.flap, pose.fold);
    let v = |a: Vector3<f64>, b: Vector3<f64>| (a - b).amax() < 1e-15;
    // ŝ_a = (0, cos φ, −sin φ), ŝ_h = (0, cos(φ+σ), −sin(φ+σ)), and their derivatives.
    let s_a = Vector3::new(0.0, phi.cos(), -phi.sin());
    let s_h = Vector3::new(0.0, (phi + sigma).cos(), -(phi + sigma).sin());
    assert!(v(g.arm.span, s_a) && v(g.hand.span, s_h));
    assert!(v(g.arm.dspan, Vector3::new(0.0, -phi.sin(), -phi.cos())));
    let ds_h = Vector3::new(0.0, -(phi + sigma).sin(), -(phi + sigma).cos());
    assert!(v(g.hand.dspan, ds_h));
    // n̂0 = x̂ × ŝ.
    let x = Vector3::new(1.0, 0.0, 0.0);
    assert!(v(g.arm.normal0, x.cross(&s_a)) && v(g.hand.normal0, x.cross(&s_h)));
    // Armwing from the shoulder, handwing from the wrist at R/2 along ŝ_a.
    let shoulder = Vector3::new(0.01, 0.0, -0.004);
    assert!(v(g.arm.origin, shoulder));
    assert!(v(g.hand.origin, shoulder + s_a * 0.09));
    assert!(v(g.arm.flap_origin, Vector3::zeros()));
    assert!(v(g.hand.flap_origin, g.arm.dspan * 0.09));
    assert!(!g.arm.folds && g.hand.folds);
    assert_eq!((g.arm.elements, g.hand.elements), (5, 5));
    // Segment pitch: θ_1 = θ_r at the root, θ_6 at the handwing's first element, and the
    // step δ = θ_r (ξ − 1)/(N − 1).
    let theta = |i: usize| pose.segment_pitch(i, 10);
    let sc = |a: f64| (a.sin(), a.cos());
    let near =
        |(a, b): (f64, f64), (c, d): (f64, f64)| (a - c).abs() < 1e-14 && (b - d).abs() < 1e-14;
    assert!(near(g.arm.first_pitch, sc(theta(0))));
    assert!(near(g.hand.first_pitch, sc(theta(5))));
    assert!(near(g.pitch_step, sc(pose.pitch * 1.5 / 9.0)));
    let (s, c0) = span_direction(0.3);
    assert!(v(s, Vector3::new(0.0, 0.3f64.cos(), -0.3f64.sin())));
    assert!(v(c0, Vector3::new(0.0, -0.3f64.sin(), -0.3f64.cos())));
}

#[test]
fn commands_outside_their_ranges_are_refused_and_name_the_field() {
    let ok = command();
    ok.validate().unwrap();
    // Edges of the ranges are accepted.
    for c in [
        WingCommand {
            frequency_hz: 0.0,
            ..ok
        },
        WingCommand {
            frequency_hz: 100.0,
            ..ok
        },
        WingCommand {
            pitch_offset: FRAC_PI_2,
            ..ok
        },
        WingCommand {
            pitch_offset: -FRAC_PI_2,
            ..ok
        },
        WingCommand {
            twist_ratio: 0.0,
            ..ok
        },
        WingCommand {
            fold_amplitude: 0.0,
            ..ok
        },
        WingCommand {
            fold_amplitude: PI,
            ..ok
        },
        WingCommand {
            pitch_phase: -40.0,
            ..ok
        },
    ] {
        c.validate().unwrap_or_else(|e| panic!("{c:?}: {e}"));
    }
    for (c, field) in [
        (
            WingCommand {
                frequency_hz: -0.1,
                ..ok
            },
            "frequency_hz",
        ),
        (
            WingCommand {
                frequency_hz: 100.5,
                ..ok
            },
            "frequency_hz",
        ),
        (
            WingCommand {
                frequency_hz: f64::NAN,
                ..ok
            },
            "frequency_hz",
        ),
        (
            WingCommand {
                pitch_phase: f64::INFINITY,
                ..ok
            },
            "pitch_phase",
        ),
        (
            WingCommand {
                pitch_offset: 1.6,
                ..ok
            },
            "pitch_offset",
        ),
        (
            WingCommand {
                pitch_offset: -1.6,
                ..ok
            },
            "pitch_offset",
        ),
        (
            WingCommand {
                pitch_offset: f64::NAN,
                ..ok
            },
            "pitch_offset",
        ),
        (
            WingCommand {
                twist_ratio: -0.01,
                ..ok
            },
            "twist_ratio",
        ),
        (
            WingCommand {
                twist_ratio: f64::INFINITY,
                ..ok
            },
            "twist_ratio",
        ),
        (
            WingCommand {
                fold_amplitude: -0.01,
                ..ok
            },
            "fold_amplitude",
        ),
        (
            WingCommand {
                fold_amplitude: 3.2,
                ..ok
            },
            "fold_amplitude",
        ),
        (
            WingCommand {
                fold_amplitude: f64::NAN,
                ..ok
            },
            "fold_amplitude",
        ),
    ] {
        let e = c.validate().expect_err(field).to_string();
        assert!(e.contains(field), "{c:?}: {e}");
    }
    assert!(validate_twist(1.0).is_ok() && validate_twist(-1.0).is_err());
    assert!(validate_fold(1.0).is_ok() && validate_fold(4.0).is_err());
}
