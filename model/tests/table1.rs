//! Every default of the model is the paper's Table I value as docs/model.md §2 states it (typed
//! here from that table, not from the code), and the derived quantities follow from it.

use batwing_model::aero::{drag_coefficient, lift_coefficient, ElementConstants};
use batwing_model::Params;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-15 * b.abs().max(1.0)
}

#[test]
fn every_default_is_the_table_one_value() {
    let p = Params::default();
    let deg = std::f64::consts::PI / 180.0;
    // Table I.
    assert_eq!(p.total_mass, 0.034, "total mass m, kg");
    assert_eq!(p.wing_mass, 0.006, "wing mass m_w (both wings), kg");
    assert_eq!(p.body_pitch_inertia, 6e-6, "body pitch inertia I_b, kg m²");
    assert_eq!(p.span, 0.36, "span b, m");
    assert_eq!(p.aspect_ratio, 6.0, "aspect ratio AR");
    assert_eq!(p.segments, 10, "segments per wing N");
    assert!(close(p.flap_amplitude, 45.0 * deg), "Φ_r = 45°");
    assert!(close(p.pitch_amplitude, 15.0 * deg), "Θ_r = 15°");
    assert_eq!(
        (p.shoulder_x, p.shoulder_z),
        (0.0, 0.0),
        "shoulder at the CoM"
    );
    assert_eq!(p.lift_coefficient, 1.6, "C_l = 1.6 sin 2α");
    assert_eq!(p.drag_coefficient_0, 1.135, "C_d = 1.135 − 1.05 cos 2α");
    assert_eq!(p.drag_coefficient_2, 1.05, "C_d = 1.135 − 1.05 cos 2α");
    assert_eq!(p.body_drag_area, 0.0, "no body parasite drag");
    // §1: still air at sea level, g along −Z.
    assert_eq!(p.air_density, 1.225, "ρ, kg/m³");
    assert_eq!(p.gravity, 9.81, "g, m/s²");
    p.validate().unwrap();
}

#[test]
fn derived_geometry_and_masses_follow_from_table_one() {
    let p = Params::default();
    assert!(close(p.body_mass(), 0.028), "m_b = m − m_w");
    assert!(close(p.semispan(), 0.18), "R = b/2");
    assert!(close(p.chord(), 0.06), "c = b/AR");
    assert!(close(p.segment_width(), 0.018), "Δr = R/N");
    assert_eq!(
        p.armwing_segments(),
        5,
        "wrist at R/2: segments 1…N/2 are armwing"
    );
    assert!(close(p.weight(), 0.034 * 9.81), "m g");
    // m_w/N per point mass: N/2 per wing, so the two armwings carry m_w.
    assert!(close(p.point_mass(), 0.0006));
    assert!(close(2.0 * 5.0 * p.point_mass(), 0.006));
    // r_i = (i − ½)Δr for i = 1…N (0-based here).
    for i in 0..10 {
        let r = (i as f64 + 0.5) * 0.018;
        assert!(
            close(p.station(i), r),
            "station {i}: {} vs {r}",
            p.station(i)
        );
    }
    assert!(
        close(p.station(9) + 0.5 * 0.018, 0.18),
        "the last element ends at the tip"
    );
}

#[test]
fn coefficients_and_element_constants_are_the_papers() {
    let p = Params::default();
    for alpha in [-2.5, -0.7, 0.0, 0.3, 0.785, 1.2, 3.0_f64] {
        let cl = 1.6 * (2.0 * alpha).sin();
        let cd = 1.135 - 1.05 * (2.0 * alpha).cos();
        assert!(
            (lift_coefficient(&p, alpha) - cl).abs() < 1e-15,
            "C_l({alpha})"
        );
        assert!(
            (drag_coefficient(&p, alpha) - cd).abs() < 1e-15,
            "C_d({alpha})"
        );
    }
    let k = ElementConstants::new(&p);
    assert!(close(k.half_rho_area, 0.5 * 1.225 * 0.06 * 0.018), "½ρcΔr");
    assert_eq!((k.lift, k.drag_0, k.drag_2), (1.6, 1.135, 1.05));
}

#[test]
fn an_empty_parameter_file_is_table_one() {
    assert_eq!(Params::from_toml_str("").unwrap(), Params::default());
}
