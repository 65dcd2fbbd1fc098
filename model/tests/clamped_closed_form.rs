//! The clamped body (the rig's balance) with the air switched off (all force coefficients
//! zero), against the closed forms of a rigid row of point masses flapping about a fixed
//! shoulder (docs/model.md §2, §5): the armwing masses m_w/N at r_i = (i − ½)Δr move on circles,
//! so the balance feels minus their inertial force, the joint torque is I_φ φ̈ − g cos φ Σ m r,
//! and the power is that torque times φ̇.

use std::f64::consts::TAU;

use batwing_model::{BodyState, Params, WingBody, WingCommand, WingPose};

/// Σ m_k r_k and Σ m_k r_k² over the ten armwing point masses of both wings (Table I: m_w =
/// 0.006 kg in 10 masses of 0.6 g, at r = 9, 27, 45, 63, 81 mm on each wing).
fn mass_moments() -> (f64, f64) {
    let r: Vec<f64> = (0..5).map(|i| (i as f64 + 0.5) * 0.018).collect();
    let m = 0.0006;
    (
        2.0 * m * r.iter().sum::<f64>(),
        2.0 * m * r.iter().map(|r| r * r).sum::<f64>(),
    )
}

#[test]
fn without_air_the_balance_feels_the_wings_inertia_and_weight() {
    let params = Params {
        lift_coefficient: 0.0,
        drag_coefficient_0: 0.0,
        drag_coefficient_2: 0.0,
        shoulder_x: 0.01,
        ..Params::default()
    };
    let model = WingBody::new(params.clone());
    let cmd = WingCommand {
        frequency_hz: 9.0,
        pitch_phase: 0.3,
        pitch_offset: 0.1,
        twist_ratio: 2.0,
        fold_amplitude: 0.7,
    };
    let (m1, m2) = mass_moments();
    let g = 9.81;
    let held = BodyState::default(); // still, level
    for k in 0..12 {
        let psi = 0.2 + k as f64 * TAU / 12.0;
        let pose = WingPose::at_phase(&params, &cmd, psi, TAU * 9.0);
        let loads = model.clamped(&held, &pose);
        let (phi, dphi, ddphi) = (pose.flap, pose.flap_rate, pose.flap_accel);
        // z_k = −r_k sin φ (the wing moves in the body's y–z plane), so
        // Σ m z̈ = −m1 (cos φ φ̈ − sin φ φ̇²); the balance feels −Σ m z̈ (the weight tared).
        let sum_mz = -m1 * (phi.cos() * ddphi - phi.sin() * dphi * dphi);
        let scale = m1 * dphi * dphi + 1e-3;
        assert!(loads.aero_force.amax() == 0.0);
        assert!(loads.balance_force.x.abs() < 1e-15, "no X motion");
        assert!(
            (loads.balance_force.y + sum_mz).abs() < 1e-12 * scale,
            "ψ {psi}: Fz {} vs {}",
            loads.balance_force.y,
            -sum_mz
        );
        // Nose-up moment about the CoM of masses at x = shoulder_x: −x Σ m (z̈ + g).
        let moment = -0.01 * (sum_mz + 0.006 * g);
        assert!(
            (loads.balance_pitch_moment - moment).abs() < 1e-12 * scale,
            "ψ {psi}: M {} vs {moment}",
            loads.balance_pitch_moment
        );
        // τ_φ = I_φ φ̈ + ∂V/∂φ with V = −g m1 sin φ.
        let torque = m2 * ddphi - g * m1 * phi.cos();
        assert!(
            (loads.flap_torque - torque).abs() < 1e-12 * (m2 * ddphi.abs() + g * m1),
            "ψ {psi}: τ {} vs {torque}",
            loads.flap_torque
        );
        assert!((loads.power - torque * dphi).abs() < 1e-12 * (torque * dphi).abs().max(1e-3));
        assert_eq!(loads.fold_power, 0.0, "no air, no fold moment");
    }
}
