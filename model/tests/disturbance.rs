//! The disturbance terms (docs/model.md §5): a gust is the air moving, so the body's
//! velocity through the air is what the wings and the body drag see; an external force and
//! moment enter the body rows of (9) beside the aerodynamic forces; and no disturbance
//! changes no result, bit for bit.

use batwing_model::clamped::Mount;
use batwing_model::integrate::{PoseCache, Surroundings};
use batwing_model::{BodyState, Disturbance, FlightState, Params, WingBody, WingCommand};
use nalgebra::Vector3;

fn model() -> WingBody {
    WingBody::new(Params {
        body_drag_area: 2e-3,
        shoulder_x: 0.01,
        ..Params::default()
    })
}

fn cmd() -> WingCommand {
    WingCommand {
        frequency_hz: 9.0,
        pitch_phase: 0.3,
        pitch_offset: 0.2,
        twist_ratio: 2.0,
        fold_amplitude: 0.8,
    }
}

fn state(k: usize) -> FlightState {
    let a = k as f64 / 12.0;
    FlightState {
        body: BodyState {
            x: 0.2,
            z: -0.1,
            pitch: 0.4 * (a * 6.0).sin(),
            vx: 4.0 + a,
            vz: 0.7 - a,
            pitch_rate: 3.0 * (a * 6.0).cos(),
        },
        wingbeat_phase: 6.0 * a,
        positive_work: 0.0,
    }
}

#[test]
fn a_gust_is_the_body_flying_through_still_air_at_its_relative_velocity() {
    let (m, c) = (model(), cmd());
    let gust = Disturbance {
        gust_vx: -2.0,
        gust_vz: 1.5,
        ..Disturbance::NONE
    };
    for k in 0..12 {
        let s = state(k);
        let mut relative = s;
        relative.body.vx -= gust.gust_vx;
        relative.body.vz -= gust.gust_vz;
        let gusty = m.derivative_disturbed(&c, &gust, &s);
        let still = m.derivative(&c, &relative);
        // The accelerations and the power are those of the relative flight…
        for i in 3..8 {
            assert!(
                (gusty[i] - still[i]).abs() <= 1e-12 * still[i].abs().max(1.0),
                "{k}: component {i}: {} vs {}",
                gusty[i],
                still[i]
            );
        }
        // …but the body still moves at its own velocity over the ground.
        assert_eq!(gusty[0], s.body.vx);
        assert_eq!(gusty[1], s.body.vz);
        // And the gust does change the flight.
        assert!((gusty[4] - m.derivative(&c, &s)[4]).abs() > 0.1);
    }
}

#[test]
fn an_external_load_accelerates_the_body_through_its_mass_matrix() {
    let (m, c) = (model(), cmd());
    let load = Disturbance {
        external_force_x: 0.03,
        external_force_z: -0.02,
        external_pitch_moment: 4e-4,
        ..Disturbance::NONE
    };
    for k in 0..12 {
        let s = state(k);
        let pushed = m.derivative_disturbed(&c, &load, &s);
        let calm = m.derivative(&c, &s);
        let da = Vector3::new(
            pushed[3] - calm[3],
            pushed[4] - calm[4],
            pushed[5] - calm[5],
        );
        let pose_terms = m.pose_terms_at(&c, s.wingbeat_phase);
        let t = m.terms_at(&s.body, &pose_terms, None);
        // D_bb Δa = the generalised external force (force on the centre of mass, moment on θ_b).
        let got = t.mass.fixed_view::<3, 3>(0, 0) * da;
        let want = Vector3::new(0.03, -0.02, 4e-4);
        assert!(
            (got - want).amax() < 1e-9 * want.amax(),
            "{k}: {got} vs {want}"
        );
        // The load does no work on the flapping joint's power bookkeeping of the wings'
        // aerodynamics: the aerodynamic force output is unchanged.
        let mut cache = PoseCache::default();
        let ff = cache.free_flight_disturbed(&m, &c, &load, &s, None);
        let ff0 = m.free_flight_at(&s.body, &pose_terms);
        assert_eq!(ff.aero_force, ff0.aero_force);
    }
}

#[test]
fn the_mount_takes_an_external_load_and_the_wings_see_the_gust() {
    let (m, c) = (model(), cmd());
    let mount = Mount {
        wind_speed: 5.0,
        pitch: 0.1,
    };
    let d = Disturbance {
        external_force_z: 0.05,
        ..Disturbance::NONE
    };
    let pose_terms = m.pose_terms_at(&c, 1.0);
    let flap_accel = pose_terms.geometry.pose.flap_accel;
    let calm = WingBody::solve_clamped(
        m.params(),
        &m.terms_at(&mount.body(), &pose_terms, None),
        flap_accel,
    );
    let loaded = WingBody::solve_clamped(
        m.params(),
        &m.terms_disturbed(&mount.body(), &pose_terms, &d, None),
        flap_accel,
    );
    assert!((loaded.balance_force[1] - calm.balance_force[1] - 0.05).abs() < 1e-15);
    assert_eq!(loaded.power, calm.power);
    // A head gust of 1 m/s is a tunnel 1 m/s faster.
    let gust = Disturbance {
        gust_vx: -1.0,
        ..Disturbance::NONE
    };
    let s = FlightState {
        body: mount.body(),
        wingbeat_phase: 1.0,
        positive_work: 0.0,
    };
    let faster = Mount {
        wind_speed: 6.0,
        ..mount
    };
    let a = m.held_derivative_disturbed(&c, &gust, &mount, &s);
    let b = m.held_derivative(&c, &faster, &s);
    assert!((a[7] - b[7]).abs() <= 1e-12 * b[7].abs().max(1.0));
}

#[test]
fn no_disturbance_changes_no_result_bit_for_bit() {
    let (m, c) = (model(), cmd());
    let s = state(3);
    let h = 1.0 / (9.0 * 120.0);
    let plain = m.integrate_steps(&c, &s, h, 240);
    let around = Surroundings {
        held: None,
        disturbance: &Disturbance::NONE,
    };
    let mut cache = PoseCache::default();
    let through = m.integrate_disturbed(&c, around, &s, h, 240, &mut cache);
    let bits = |f: &FlightState| f.to_array().map(f64::to_bits);
    assert_eq!(bits(&through), bits(&plain));
    // A disturbance does change it.
    let d = Disturbance {
        gust_vz: 0.5,
        ..Disturbance::NONE
    };
    let around = Surroundings {
        held: None,
        disturbance: &d,
    };
    let gusty = m.integrate_disturbed(&c, around, &s, h, 240, &mut PoseCache::default());
    assert!((gusty.body.z - plain.body.z).abs() > 1e-4);
}
