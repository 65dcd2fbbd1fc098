//! Quasi-steady blade-element aerodynamics (docs/model.md §4, the paper's (5)–(8)).

use nalgebra::Vector3;
use wide::f64x2;

use crate::params::Params;

/// Lift coefficient C_l(α) = k_l sin 2α (5); α in rad.
pub fn lift_coefficient(params: &Params, alpha: f64) -> f64 {
    params.lift_coefficient * (2.0 * alpha).sin()
}

/// Drag coefficient C_d(α) = d0 − d2 cos 2α (6); α in rad.
pub fn drag_coefficient(params: &Params, alpha: f64) -> f64 {
    params.drag_coefficient_0 - params.drag_coefficient_2 * (2.0 * alpha).cos()
}

/// Orthonormal frame of one blade element in the global frame G.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementFrame {
    /// Outboard span direction ŝ.
    pub span: Vector3<f64>,
    /// Chord direction ĉ (trailing edge to leading edge).
    pub chord: Vector3<f64>,
    /// Upper-surface normal n̂ = ĉ × ŝ.
    pub normal: Vector3<f64>,
}

/// The aerodynamic load on one blade element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementForce {
    /// Force on the element in G, N (lift + drag).
    pub force: Vector3<f64>,
    /// Component of the chordwise relative wind along the upper-surface normal, a = w⊥·n̂, m/s.
    pub normal_wind: f64,
    /// Component of the chordwise relative wind from the leading edge, b = −w⊥·ĉ, m/s.
    pub chord_wind: f64,
}

impl ElementForce {
    /// Effective angle of attack α = atan2(a, b) ∈ (−π, π], rad (0 in still air).
    pub fn alpha(&self) -> f64 {
        self.normal_wind.atan2(self.chord_wind)
    }
    /// Chordwise airspeed U_G = |w⊥|, m/s.
    pub fn airspeed(&self) -> f64 {
        self.normal_wind.hypot(self.chord_wind)
    }
}

/// Constant factors of the blade-element force of one segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementConstants {
    /// ½ ρ c Δr, kg/m.
    pub half_rho_area: f64,
    /// Lift slope k_l.
    pub lift: f64,
    /// Drag constant d0.
    pub drag_0: f64,
    /// Drag cosine term d2.
    pub drag_2: f64,
}

impl ElementConstants {
    /// The constants of one segment of the wing described by `params`.
    pub fn new(params: &Params) -> Self {
        Self {
            half_rho_area: 0.5 * params.air_density * params.chord() * params.segment_width(),
            lift: params.lift_coefficient,
            drag_0: params.drag_coefficient_0,
            drag_2: params.drag_coefficient_2,
        }
    }

    /// Force on an element whose quarter-chord point moves at `velocity` (G, m/s)
    /// through still air, with orientation `frame` (docs/model.md §4 steps 1–4).
    ///
    /// Written in the element's (ĉ, n̂) basis (see [`ElementConstants::components`]).
    #[inline]
    pub fn force(&self, velocity: &Vector3<f64>, frame: &ElementFrame) -> ElementForce {
        // w = −v; components of w⊥ along n̂ and −ĉ (the spanwise part drops out).
        let a = -velocity.dot(&frame.normal);
        let b = velocity.dot(&frame.chord);
        let (along_chord, along_normal) = self.components(a, b);
        ElementForce {
            force: frame.chord * along_chord + frame.normal * along_normal,
            normal_wind: a,
            chord_wind: b,
        }
    }

    /// The force of one element in its own (ĉ, n̂) basis, N, from the chordwise relative
    /// wind components a = w⊥·n̂ and b = −w⊥·ĉ (m/s): returns (F·ĉ, F·n̂); zero in still air.
    ///
    /// With U² sin 2α = 2ab and U² cos 2α = b² − a², lift along ŝ × ŵ = (a ĉ + b n̂)/U and
    /// drag along ŵ = (−b ĉ + a n̂)/U, the force needs no trigonometry.
    ///
    /// In still air (a = b = 0) every product vanishes; the smallest normal number is
    /// added to U² only so that the 1/U factor stays finite there (it changes U² only
    /// below 1e-292 m²/s², and costs one addition where a NaN-aware max costs five).
    #[inline(always)]
    pub fn components(&self, a: f64, b: f64) -> (f64, f64) {
        let u2 = a * a + b * b;
        let lift_u2 = self.lift * 2.0 * a * b; // U² C_l
        let drag_u2 = self.drag_0 * u2 - self.drag_2 * (b * b - a * a); // U² C_d
        let scale = self.half_rho_area / (u2 + f64::MIN_POSITIVE).sqrt();
        (
            scale * (lift_u2 * a - drag_u2 * b),
            scale * (lift_u2 * b + drag_u2 * a),
        )
    }

    /// [`ElementConstants::components`] for two elements at once, with the same
    /// operations in the same order (so the same results, lane by lane).
    #[inline(always)]
    pub fn components_x2(&self, a: f64x2, b: f64x2) -> (f64x2, f64x2) {
        let u2 = a * a + b * b;
        let lift_u2 = f64x2::splat(self.lift) * f64x2::splat(2.0) * a * b;
        let drag_u2 = f64x2::splat(self.drag_0) * u2 - f64x2::splat(self.drag_2) * (b * b - a * a);
        let scale =
            f64x2::splat(self.half_rho_area) / (u2 + f64x2::splat(f64::MIN_POSITIVE)).sqrt();
        (
            scale * (lift_u2 * a - drag_u2 * b),
            scale * (lift_u2 * b + drag_u2 * a),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A level element: span along +Y, chord along +X, normal +Z, moving forward at 1 m/s
    /// with its chord pitched by `alpha` (so the relative wind meets it at α).
    fn element_at(alpha: f64) -> (ElementFrame, Vector3<f64>) {
        let chord = Vector3::new(alpha.cos(), 0.0, alpha.sin());
        let span = Vector3::new(0.0, 1.0, 0.0);
        let normal = chord.cross(&span);
        (
            ElementFrame {
                span,
                chord,
                normal,
            },
            Vector3::new(1.0, 0.0, 0.0),
        )
    }

    #[test]
    fn angle_of_attack_and_force_directions() {
        let p = Params::default();
        let k = ElementConstants::new(&p);
        let q = k.half_rho_area; // U = 1
                                 // α = 45°: C_l = 1.6 (up), C_d = 1.135 (backwards).
        let (frame, v) = element_at(45f64.to_radians());
        let f = k.force(&v, &frame);
        assert!((f.alpha() - 45f64.to_radians()).abs() < 1e-14);
        assert!((f.force.z - 1.6 * q).abs() < 1e-15 && f.force.z > 0.0);
        assert!((f.force.x + 1.135 * q).abs() < 1e-15);
        // α = −45°: lift down, same drag.
        let (frame, v) = element_at(-45f64.to_radians());
        let f = k.force(&v, &frame);
        assert!((f.alpha() + 45f64.to_radians()).abs() < 1e-14);
        assert!((f.force.z + 1.6 * q).abs() < 1e-15);
        assert!((f.force.x + 1.135 * q).abs() < 1e-15);
        // α = 135° (flying backwards-first): sin 2α = −1, lift along ŝ × ŵ is down, drag back.
        let (frame, v) = element_at(135f64.to_radians());
        let f = k.force(&v, &frame);
        assert!((f.alpha() - 135f64.to_radians()).abs() < 1e-14);
        assert!((f.force.z - (-1.6) * q).abs() < 1e-15);
        assert!((f.force.x + 1.135 * q).abs() < 1e-15);
    }

    #[test]
    fn matches_coefficient_formulas() {
        let p = Params::default();
        let k = ElementConstants::new(&p);
        for &alpha in &[-2.9, -1.2, -0.3, 0.0, 0.2, 0.9, 1.7, 3.0] {
            let (frame, v) = element_at(alpha);
            let speed = 3.7;
            let f = k.force(&(v * speed), &frame);
            let q = k.half_rho_area * speed * speed;
            // Lift ⟂ wind: vertical; drag along −X.
            assert!((f.force.z - q * lift_coefficient(&p, alpha)).abs() < 1e-13);
            assert!((f.force.x + q * drag_coefficient(&p, alpha)).abs() < 1e-13);
            assert!((f.airspeed() - speed).abs() < 1e-13);
        }
    }

    #[test]
    fn spanwise_wind_does_nothing_and_still_air_gives_zero() {
        let p = Params::default();
        let k = ElementConstants::new(&p);
        let (frame, _) = element_at(0.3);
        let f = k.force(&Vector3::new(0.0, 5.0, 0.0), &frame);
        assert_eq!(f.force, Vector3::zeros());
        let f = k.force(&Vector3::zeros(), &frame);
        assert_eq!(f.force, Vector3::zeros());
        assert!(!f.alpha().is_nan());
    }
}
