//! What a trim reports besides its orbit (docs/model.md §6): the runner-up is another flyable
//! minimum above the choice, the Floquet multipliers include the unstable body pitch mode,
//! the phases are reported in (−π, π], and the fast local trim takes a warm orbit as a start.

use std::f64::consts::{FRAC_PI_2, PI};

use batwing_model::atlas::{Atlas, WingbeatSummary};
use batwing_model::orbit::{wrap_phase, FlightCase};
use batwing_model::trim::{choose, default_starts, trim, trim_local, StopReason, TrimOptions};
use batwing_model::{Params, WingBody};

#[test]
fn the_runner_up_is_a_different_flyable_minimum_above_the_choice() {
    // At 8 m/s with ξ = 2 and Σ = 45° the atlas holds several flyable minima of different f.
    let r = trim(
        &Params::default(),
        &FlightCase::level(8.0, 2.0, 45f64.to_radians()),
    )
    .unwrap();
    assert!(r.converged);
    assert_eq!(r.stop_reason, StopReason::MinimumFound);
    let f = r.orbit.as_ref().unwrap().command.frequency_hz;
    assert!(
        r.branches >= 1 && r.minima >= 2,
        "{} branches, {} minima",
        r.branches,
        r.minima
    );
    let up = r.runner_up.expect("a second flyable minimum");
    assert!(up.flyable);
    assert!(
        up.frequency_hz > f,
        "runner-up {} Hz vs choice {f} Hz",
        up.frequency_hz
    );
    assert!(up.max_abs_body_pitch < FRAC_PI_2);
    if let Some(u) = r.lowest_unflyable {
        assert!(
            !u.flyable && u.frequency_hz < f,
            "reported only below the choice"
        );
    }
}

#[test]
fn the_body_pitch_mode_is_unstable() {
    // docs/model.md §6: no pitch stiffness, so |μ| > 1 for the pitch mode; four multipliers.
    let r = trim(&Params::default(), &FlightCase::level(5.0, 1.0, 0.0)).unwrap();
    let o = r.orbit.unwrap();
    assert_eq!(o.multipliers.len(), 4);
    let largest = o
        .multipliers
        .iter()
        .map(|m| m.modulus)
        .fold(0.0_f64, f64::max);
    assert!(largest > 1.0, "largest |μ| {largest}");
    assert_eq!(o.max_multiplier(), largest);
}

#[test]
fn phases_wrap_into_the_half_open_circle() {
    assert_eq!(wrap_phase(PI), PI, "π is inside (−π, π]");
    assert_eq!(wrap_phase(-PI), PI, "−π is not");
    assert!((wrap_phase(1.5 * PI) + 0.5 * PI).abs() < 1e-15);
    assert!((wrap_phase(-1.5 * PI) - 0.5 * PI).abs() < 1e-15);
    assert!((wrap_phase(7.0) - (7.0 - 2.0 * PI)).abs() < 1e-15);
    assert_eq!(wrap_phase(0.25), 0.25);
}

#[test]
fn the_local_trim_starts_from_a_warm_orbit_alone() {
    let model = WingBody::new(Params::default());
    let case = FlightCase::level(5.0, 1.0, 0.0);
    let full = trim(model.params(), &case).unwrap();
    let warm = full.orbit.unwrap();
    let opts = TrimOptions {
        starts: Vec::new(),
        ..TrimOptions::default()
    };
    let r = trim_local(&model, &case, &opts, std::slice::from_ref(&warm)).unwrap();
    assert_eq!(r.starts, 1);
    assert_eq!(r.starts_converged, 1);
    assert!(r.converged, "{:?}", r.stop_reason);
    let f = r.orbit.unwrap().command.frequency_hz;
    assert!(
        (f - warm.command.frequency_hz).abs() < 1e-6,
        "from the minimum itself: {f} vs {}",
        warm.command.frequency_hz
    );
    // No start at all: nothing converges, and the result says so.
    let none = trim_local(&model, &case, &opts, &[]).unwrap();
    assert!(!none.converged);
    assert_eq!(none.stop_reason, StopReason::NoStartConverged);
}

#[test]
fn an_atlas_without_orbits_says_why() {
    let empty = |starts_converged| Atlas {
        case: FlightCase::level(5.0, 1.0, 0.0),
        max_body_pitch: FRAC_PI_2,
        starts: 12,
        starts_converged,
        branches: Vec::new(),
        minima: Vec::new(),
        wingbeats: WingbeatSummary::default(),
    };
    let none = choose(&empty(0));
    assert!(!none.converged && none.orbit.is_none());
    assert_eq!(none.stop_reason, StopReason::NoStartConverged);
    assert_eq!((none.starts, none.starts_converged), (12, 0));
    let unlocated = choose(&empty(3));
    assert_eq!(unlocated.stop_reason, StopReason::NoFlyableMinimum);
    assert!(unlocated.runner_up.is_none() && unlocated.lowest_unflyable.is_none());
}

#[test]
fn a_case_outside_its_ranges_is_refused_and_names_the_field() {
    for (case, field) in [
        (FlightCase::level(0.0, 1.0, 0.0), "speed"),
        (FlightCase::level(-2.0, 1.0, 0.0), "speed"),
        (FlightCase::level(40.5, 1.0, 0.0), "speed"),
        (FlightCase::level(f64::NAN, 1.0, 0.0), "speed"),
        (
            FlightCase {
                climb_rate: 6.0,
                ..FlightCase::level(5.0, 1.0, 0.0)
            },
            "climb_rate",
        ),
        (FlightCase::level(5.0, -1.0, 0.0), "twist_ratio"),
        (FlightCase::level(5.0, 1.0, 3.5), "fold_amplitude"),
    ] {
        let e = case.validate().expect_err(field).to_string();
        assert!(e.contains(field), "{case:?}: {e}");
        let e = trim(&Params::default(), &case)
            .expect_err(field)
            .to_string();
        assert!(e.contains(field), "{case:?}: {e}");
    }
    FlightCase::level(40.0, 0.0, PI).validate().unwrap();
    FlightCase {
        climb_rate: -5.0,
        ..FlightCase::level(5.0, 1.0, 0.0)
    }
    .validate()
    .unwrap();
}

#[test]
fn the_local_trim_from_its_six_starts_finds_the_single_minimum_at_5_ms() {
    // 5 m/s, ξ = 1, Σ = 0 has one branch with one minimum (the atlas finds no other).
    let model = WingBody::new(Params::default());
    let case = FlightCase::level(5.0, 1.0, 0.0);
    let atlas_f = trim(model.params(), &case)
        .unwrap()
        .orbit
        .unwrap()
        .command
        .frequency_hz;
    assert_eq!(default_starts().len(), 6);
    let r = trim_local(&model, &case, &TrimOptions::default(), &[]).unwrap();
    assert_eq!(r.starts, 6);
    assert!(r.converged, "{:?}", r.stop_reason);
    let f = r.orbit.unwrap().command.frequency_hz;
    assert!(
        (f - atlas_f).abs() < 1e-6 * atlas_f,
        "local {f} Hz vs atlas {atlas_f} Hz"
    );
}
