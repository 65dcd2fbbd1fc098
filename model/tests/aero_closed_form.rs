//! The blade-element force (docs/model.md §4) in the element's own basis, against the formulas
//! typed from docs/model.md: α = atan2(a, b), drag along ŵ = w⊥/U, lift along ŝ × ŵ, magnitudes
//! ½ρU²cΔr·C(α) with Table I's coefficients; and the two-lane form equals the scalar one.

use batwing_model::aero::{ElementConstants, ElementFrame};
use batwing_model::Params;
use nalgebra::Vector3;
use wide::f64x2;

/// (a, b) = (w⊥·n̂, −w⊥·ĉ) over every quadrant, m/s.
const WINDS: [(f64, f64); 10] = [
    (0.3, 4.0),
    (-1.2, 3.1),
    (2.5, -0.7),
    (-0.4, -5.2),
    (6.0, 0.0),
    (0.0, -2.0),
    (1e-3, 2e-3),
    (-7.5, 7.5),
    (3.3, 1.1),
    (-2.2, -0.9),
];

#[test]
fn element_forces_are_lift_and_drag_of_the_effective_angle_of_attack() {
    let k = ElementConstants::new(&Params::default());
    let q0 = 0.5 * 1.225 * 0.06 * 0.018; // ½ρcΔr
    for (a, b) in WINDS {
        let u = a.hypot(b);
        let alpha = a.atan2(b);
        let (cl, cd) = (
            1.6 * (2.0 * alpha).sin(),
            1.135 - 1.05 * (2.0 * alpha).cos(),
        );
        // In the (ĉ, n̂) basis: ŵ = (−b, a)/U, L̂ = ŝ × ŵ = (a, b)/U.
        let lift = q0 * u * u * cl;
        let drag = q0 * u * u * cd;
        let fc = (lift * a - drag * b) / u;
        let fn_ = (lift * b + drag * a) / u;
        let (gc, gn) = k.components(a, b);
        let tol = 1e-14 * q0 * u * u;
        assert!(
            (gc - fc).abs() < tol && (gn - fn_).abs() < tol,
            "a {a} b {b}: ({gc}, {gn}) vs ({fc}, {fn_})"
        );
        // Drag opposes nothing but the wind: F·ŵ = ΔD ≥ 0 is along the relative wind.
        let along_wind = (-gc * b + gn * a) / u;
        assert!((along_wind - drag).abs() < tol && drag > 0.0);
    }
    assert_eq!(
        k.components(0.0, 0.0),
        (0.0, 0.0),
        "still air: no force, no NaN"
    );
}

#[test]
fn the_two_lane_form_is_the_scalar_form_lane_by_lane() {
    let k = ElementConstants::new(&Params {
        lift_coefficient: 1.3,
        drag_coefficient_0: 0.9,
        drag_coefficient_2: 0.7,
        ..Params::default()
    });
    for pair in WINDS.chunks(2) {
        let (a, b) = (
            f64x2::new([pair[0].0, pair[1].0]),
            f64x2::new([pair[0].1, pair[1].1]),
        );
        let (fc, fn_) = k.components_x2(a, b);
        for (lane, &(a, b)) in pair.iter().enumerate() {
            let (sc, sn) = k.components(a, b);
            assert_eq!(
                (fc.to_array()[lane], fn_.to_array()[lane]),
                (sc, sn),
                "lane {lane}"
            );
        }
    }
}

#[test]
fn the_force_in_g_is_the_basis_force_and_reports_its_wind() {
    // An element pitched and turned arbitrarily: ĉ, ŝ orthonormal, n̂ = ĉ × ŝ.
    let chord = Vector3::new(0.8, 0.0, 0.6);
    let span = Vector3::new(0.0, 1.0, 0.0);
    let frame = ElementFrame {
        span,
        chord,
        normal: chord.cross(&span),
    };
    let k = ElementConstants::new(&Params::default());
    let v = Vector3::new(-4.0, 2.5, 1.0); // quarter-chord velocity in G
    let f = k.force(&v, &frame);
    let (a, b) = (-v.dot(&frame.normal), v.dot(&frame.chord));
    assert_eq!((f.normal_wind, f.chord_wind), (a, b));
    assert!((f.alpha() - a.atan2(b)).abs() < 1e-15);
    assert!((f.airspeed() - a.hypot(b)).abs() < 1e-15);
    let (gc, gn) = k.components(a, b);
    assert!((f.force - (chord * gc + frame.normal * gn)).amax() < 1e-15);
    assert!(f.force.dot(&span).abs() < 1e-15, "no spanwise force");
}
