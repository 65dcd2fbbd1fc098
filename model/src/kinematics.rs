//! Prescribed wing kinematics (docs/model.md §3, the paper's (1)–(4)): root flapping,
//! root pitching, linear twist and handwing fold as functions of the wingbeat phase ψ, and
//! the wing's geometry in the body frame at one pose.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::params::Params;

/// The commanded wing motion: what the trim solves for and what a controller sets.
/// Angles in rad, frequency in Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WingCommand {
    /// Flapping frequency f, Hz (ψ̇ = 2πf).
    pub frequency_hz: f64,
    /// Pitch phase Θ_p in θ_r = −Θ_r sin(ψ + Θ_p) + Θ_o, rad.
    pub pitch_phase: f64,
    /// Pitch offset Θ_o, rad.
    pub pitch_offset: f64,
    /// Twist ratio ξ = tip/root pitch (1 = flat wing), dimensionless.
    pub twist_ratio: f64,
    /// Fold amplitude Σ, rad: σ = ½Σ(1 − sin ψ).
    pub fold_amplitude: f64,
}

impl WingCommand {
    /// Largest flapping frequency the model accepts, Hz.
    pub const MAX_FREQUENCY_HZ: f64 = 100.0;

    /// Checks that every field is finite and in range (f ≥ 0, ξ ≥ 0, 0 ≤ Σ ≤ π).
    pub fn validate(&self) -> Result<(), ModelError> {
        let f = self.frequency_hz;
        if !(f.is_finite() && (0.0..=Self::MAX_FREQUENCY_HZ).contains(&f)) {
            return Err(ModelError::invalid(
                "frequency_hz",
                f,
                "a finite frequency from 0 to 100 Hz",
            ));
        }
        if !self.pitch_phase.is_finite() {
            return Err(ModelError::invalid(
                "pitch_phase",
                self.pitch_phase,
                "a finite angle",
            ));
        }
        if !(self.pitch_offset.is_finite()
            && self.pitch_offset.abs() <= std::f64::consts::FRAC_PI_2)
        {
            return Err(ModelError::invalid(
                "pitch_offset",
                self.pitch_offset,
                "a finite angle within ±π/2 rad (±90°)",
            ));
        }
        validate_twist(self.twist_ratio)?;
        validate_fold(self.fold_amplitude)?;
        Ok(())
    }
}

/// Checks a twist ratio ξ: finite and ≥ 0.
pub fn validate_twist(twist_ratio: f64) -> Result<(), ModelError> {
    if !(twist_ratio.is_finite() && twist_ratio >= 0.0) {
        return Err(ModelError::invalid(
            "twist_ratio",
            twist_ratio,
            "a finite ratio ≥ 0 (1 = untwisted)",
        ));
    }
    Ok(())
}

/// Checks a fold amplitude Σ: finite and within 0…π rad (0…180°).
pub fn validate_fold(fold_amplitude: f64) -> Result<(), ModelError> {
    if !(fold_amplitude.is_finite() && (0.0..=std::f64::consts::PI).contains(&fold_amplitude)) {
        return Err(ModelError::invalid(
            "fold_amplitude",
            fold_amplitude,
            "an angle from 0 to π rad (0 to 180°)",
        ));
    }
    Ok(())
}

/// The wing's configuration and rates at one instant (left wing; the right one mirrors it).
/// Angles in rad, rates in rad/s, accelerations in rad/s².
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WingPose {
    /// Root flapping angle φ_r, rad (positive = wing down).
    pub flap: f64,
    /// φ̇_r, rad/s.
    pub flap_rate: f64,
    /// φ̈_r, rad/s².
    pub flap_accel: f64,
    /// Root pitch angle θ_r, rad (positive = leading edge up).
    pub pitch: f64,
    /// θ̇_r, rad/s.
    pub pitch_rate: f64,
    /// Fold angle σ of the handwing relative to the armwing, rad.
    pub fold: f64,
    /// σ̇, rad/s.
    pub fold_rate: f64,
    /// Twist ratio ξ (tip/root pitch).
    pub twist_ratio: f64,
}

impl WingPose {
    /// The pose at wingbeat phase `phase` (ψ, rad) moving at `phase_rate` (ψ̇, rad/s),
    /// with ψ̈ = 0, from the prescribed kinematics (1)–(4).
    pub fn at_phase(params: &Params, cmd: &WingCommand, phase: f64, phase_rate: f64) -> Self {
        let trig = PhaseTrig::at(phase, libm::sincos(cmd.pitch_phase));
        Self::from_trig(params, cmd, &trig, phase_rate)
    }

    /// [`WingPose::at_phase`] from the sines and cosines of the phase.
    #[inline]
    pub fn from_trig(
        params: &Params,
        cmd: &WingCommand,
        trig: &PhaseTrig,
        phase_rate: f64,
    ) -> Self {
        let (sin_psi, cos_psi) = trig.phase;
        let (sin_p, cos_p) = trig.pitch;
        let flap_amp = params.flap_amplitude;
        let pitch_amp = params.pitch_amplitude;
        let half_fold = 0.5 * cmd.fold_amplitude;
        Self {
            flap: -flap_amp * cos_psi,
            flap_rate: flap_amp * sin_psi * phase_rate,
            flap_accel: flap_amp * cos_psi * phase_rate * phase_rate,
            pitch: -pitch_amp * sin_p + cmd.pitch_offset,
            pitch_rate: -pitch_amp * cos_p * phase_rate,
            fold: half_fold - half_fold * sin_psi,
            fold_rate: -half_fold * cos_psi * phase_rate,
            twist_ratio: cmd.twist_ratio,
        }
    }

    /// Pitch factor of segment `i` (0-based) in the linear twist (3):
    /// θ_i = θ_r (i/(N−1)(ξ − 1) + 1).
    pub fn twist_factor(&self, i: usize, segments: usize) -> f64 {
        (i as f64) / ((segments - 1) as f64) * (self.twist_ratio - 1.0) + 1.0
    }

    /// Pitch θ_i of segment `i` (0-based), rad.
    pub fn segment_pitch(&self, i: usize, segments: usize) -> f64 {
        self.pitch * self.twist_factor(i, segments)
    }
}

/// The sines and cosines the prescribed kinematics need at one phase: (sin ψ, cos ψ) and
/// (sin(ψ + Θ_p), cos(ψ + Θ_p)). Kept apart from the pose so that an RK4 step can reach
/// its middle phase by rotating its start (no trigonometry of the large angle ψ).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PhaseTrig {
    /// (sin ψ, cos ψ).
    pub phase: (f64, f64),
    /// (sin(ψ + Θ_p), cos(ψ + Θ_p)).
    pub pitch: (f64, f64),
}

impl PhaseTrig {
    /// At phase ψ = `phase` (rad), with `pitch_phase` = (sin Θ_p, cos Θ_p).
    #[inline]
    pub fn at(phase: f64, pitch_phase: (f64, f64)) -> Self {
        let phase = libm::sincos(phase);
        Self {
            phase,
            pitch: add_angles(phase, pitch_phase),
        }
    }

    /// The phase advanced by the angle whose (sin, cos) is `by`.
    #[inline]
    pub fn advanced(&self, by: (f64, f64)) -> Self {
        Self {
            phase: add_angles(self.phase, by),
            pitch: add_angles(self.pitch, by),
        }
    }
}

/// (sin(a + b), cos(a + b)) from (sin a, cos a) and (sin b, cos b).
#[inline]
pub fn add_angles((sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> (f64, f64) {
    (sa * cb + ca * sb, ca * cb - sa * sb)
}

/// One wing part (armwing or handwing) of the left wing in the body frame B. Along the
/// part every point is linear in the spanwise coordinate ρ measured from the part's root:
/// position p(ρ) = `origin` + ρ ŝ, ∂p/∂φ = `flap_origin` + ρ ŝ', and for the handwing
/// ∂p/∂σ = ρ ŝ'.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WingPart {
    /// Root of the part relative to the body CoM in B, m (the shoulder or the wrist).
    pub origin: Vector3<f64>,
    /// ∂(origin)/∂φ in B, m/rad.
    pub flap_origin: Vector3<f64>,
    /// Span direction ŝ in B.
    pub span: Vector3<f64>,
    /// ŝ' = ∂ŝ/∂(part angle) in B, 1/rad.
    pub dspan: Vector3<f64>,
    /// Zero-pitch upper-surface normal n̂0 = x̂ × ŝ in B.
    pub normal0: Vector3<f64>,
    /// Whether the part turns with the fold angle σ (the handwing).
    pub folds: bool,
    /// Number of blade elements on the part (N/2).
    pub elements: usize,
    /// (sin θ, cos θ) of the pitch of the part's innermost element (linear twist (3));
    /// each element further out is pitched by the geometry's `pitch_step` more.
    pub first_pitch: (f64, f64),
}

/// Span direction (0, cos a, −sin a) in B and its derivative (0, −sin a, −cos a).
#[inline]
pub fn span_direction(angle: f64) -> (Vector3<f64>, Vector3<f64>) {
    let (s, c) = libm::sincos(angle);
    (Vector3::new(0.0, c, -s), Vector3::new(0.0, -s, -c))
}

/// The left wing's geometry in the body frame at one pose (docs/model.md §3): the two wing
/// parts and the segment pitch angles. It depends on the pose only, not on the body
/// state, so one evaluation serves every body state at the same phase (the two middle
/// stages of an RK4 step).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WingGeometry {
    /// The pose it was built from.
    pub pose: WingPose,
    /// The armwing, from the shoulder to the wrist.
    pub arm: WingPart,
    /// The handwing, from the wrist to the tip.
    pub hand: WingPart,
    /// (sin δ, cos δ) of the pitch increment δ = θ_r (ξ − 1)/(N − 1) from one element to
    /// the next (θ_i = θ_r + i δ).
    pub pitch_step: (f64, f64),
}

impl WingGeometry {
    /// The geometry of the wing described by `params` at `pose`.
    #[inline]
    pub fn new(params: &Params, pose: &WingPose) -> Self {
        let n = params.segments;
        let wrist = 0.5 * params.semispan();
        let shoulder = Vector3::new(params.shoulder_x, 0.0, params.shoulder_z);
        let (span_arm, dspan_arm) = span_direction(pose.flap);
        let (span_hand, dspan_hand) = span_direction(pose.flap + pose.fold);
        let normal0 = |s: &Vector3<f64>| Vector3::new(0.0, -s.z, s.y);
        // θ_i = θ_r + i δ with δ = θ_r (ξ − 1)/(N − 1); the handwing's first element is
        // reached by the angle-addition recurrence.
        let step = if n > 1 {
            pose.pitch * (pose.twist_ratio - 1.0) / (n - 1) as f64
        } else {
            0.0
        };
        let (sin_step, cos_step) = libm::sincos(step);
        let arm_elements = params.armwing_segments();
        let arm_pitch = libm::sincos(pose.pitch);
        let hand_pitch =
            (0..arm_elements).fold(arm_pitch, |p, _| add_angles(p, (sin_step, cos_step)));
        Self {
            pose: *pose,
            arm: WingPart {
                origin: shoulder,
                flap_origin: Vector3::zeros(),
                span: span_arm,
                dspan: dspan_arm,
                normal0: normal0(&span_arm),
                folds: false,
                elements: arm_elements,
                first_pitch: arm_pitch,
            },
            hand: WingPart {
                origin: shoulder + span_arm * wrist,
                flap_origin: dspan_arm * wrist,
                span: span_hand,
                dspan: dspan_hand,
                normal0: normal0(&span_hand),
                folds: true,
                elements: n - arm_elements,
                first_pitch: hand_pitch,
            },
            pitch_step: (sin_step, cos_step),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn cmd(fold_deg: f64) -> WingCommand {
        WingCommand {
            frequency_hz: 5.0,
            pitch_phase: 0.3,
            pitch_offset: 0.1,
            twist_ratio: 2.0,
            fold_amplitude: fold_deg.to_radians(),
        }
    }

    #[test]
    fn fold_is_half_at_top_and_full_at_mid_upstroke() {
        let p = Params::default();
        let c = cmd(60.0);
        let top = WingPose::at_phase(&p, &c, 0.0, 2.0 * PI * 5.0);
        assert!((top.fold - 0.5 * c.fold_amplitude).abs() < 1e-15);
        let mid_down = WingPose::at_phase(&p, &c, 0.5 * PI, 2.0 * PI * 5.0);
        assert!(mid_down.fold.abs() < 1e-15);
        let mid_up = WingPose::at_phase(&p, &c, 1.5 * PI, 2.0 * PI * 5.0);
        assert!((mid_up.fold - c.fold_amplitude).abs() < 1e-15);
    }

    #[test]
    fn top_of_stroke_is_wing_up_and_downstroke_moves_down() {
        let p = Params::default();
        let top = WingPose::at_phase(&p, &cmd(0.0), 0.0, 10.0);
        assert!((top.flap + p.flap_amplitude).abs() < 1e-15);
        let mid = WingPose::at_phase(&p, &cmd(0.0), 0.5 * PI, 10.0);
        assert!(
            mid.flap_rate > 0.0,
            "downstroke: φ grows (wing moves ventrally)"
        );
    }

    #[test]
    fn twist_scales_the_whole_root_pitch() {
        let p = Params::default();
        let pose = WingPose::at_phase(&p, &cmd(0.0), 1.0, 10.0);
        assert!((pose.segment_pitch(0, 10) - pose.pitch).abs() < 1e-15);
        assert!((pose.segment_pitch(9, 10) - 2.0 * pose.pitch).abs() < 1e-15);
    }

    #[test]
    fn rates_are_derivatives_of_angles() {
        let p = Params::default();
        let c = cmd(45.0);
        let rate = 2.0 * PI * c.frequency_hz;
        let h = 1e-6;
        for &psi in &[0.1, 1.0, 2.5, 4.0] {
            let a = WingPose::at_phase(&p, &c, psi - h * rate, rate);
            let b = WingPose::at_phase(&p, &c, psi + h * rate, rate);
            let m = WingPose::at_phase(&p, &c, psi, rate);
            assert!(((b.flap - a.flap) / (2.0 * h) - m.flap_rate).abs() < 1e-5);
            assert!(((b.flap_rate - a.flap_rate) / (2.0 * h) - m.flap_accel).abs() < 1e-3);
            assert!(((b.pitch - a.pitch) / (2.0 * h) - m.pitch_rate).abs() < 1e-5);
            assert!(((b.fold - a.fold) / (2.0 * h) - m.fold_rate).abs() < 1e-5);
        }
    }
}
