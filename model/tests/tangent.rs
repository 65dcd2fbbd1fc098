//! The generic-scalar right-hand side (`batwing_model::tangent`): with `f64` it is the
//! model's own right-hand side and outputs; with dual numbers its derivatives equal central
//! differences to 1e-6 relative at 100 random points, along every known.

use batwing_model::clamped::Mount;
use batwing_model::dynamics::SegmentLoad;
use batwing_model::tangent::{evaluate, Evaluation, Knowns};
use batwing_model::{Disturbance, FlightState, Params, WingBody, WingCommand};
use num_dual::Dual64;

/// A small deterministic generator (xorshift), uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn model() -> WingBody {
    WingBody::new(Params {
        shoulder_x: 0.012,
        body_drag_area: 1e-3,
        ..Params::default()
    })
}

/// A random point of the flight envelope.
fn random_knowns(r: &mut Rng) -> Knowns<f64> {
    Knowns {
        command: [
            r.range(5.0, 14.0),
            r.range(-1.0, 1.0),
            r.range(-0.4, 0.4),
            r.range(0.5, 3.0),
            r.range(0.1, 1.5),
        ],
        disturbance: [
            r.range(-1.0, 1.0),
            r.range(-1.0, 1.0),
            r.range(-0.05, 0.05),
            r.range(-0.05, 0.05),
            r.range(-1e-3, 1e-3),
        ],
        state: [
            r.range(-1.0, 1.0),
            r.range(-1.0, 1.0),
            r.range(-0.5, 0.5),
            r.range(2.0, 8.0),
            r.range(-1.0, 1.0),
            r.range(-5.0, 5.0),
            r.range(0.0, std::f64::consts::TAU),
            r.range(0.0, 1.0),
        ],
    }
}

/// Every value of an evaluation, in one list.
fn flatten<D: Copy>(e: &Evaluation<D>) -> Vec<D> {
    let mut v: Vec<D> = e.derivative.to_vec();
    v.extend(e.aero_force);
    v.extend([e.flap_torque, e.power, e.fold_power]);
    v.extend(e.angles);
    for el in &e.elements {
        v.extend([el.force_x, el.force_z, el.alpha]);
    }
    v
}

/// The knowns as one list of 18 and back.
fn get(k: &Knowns<f64>, j: usize) -> f64 {
    match j {
        0..5 => k.command[j],
        5..10 => k.disturbance[j - 5],
        _ => k.state[j - 10],
    }
}
fn set(k: &mut Knowns<f64>, j: usize, v: f64) {
    match j {
        0..5 => k.command[j] = v,
        5..10 => k.disturbance[j - 5] = v,
        _ => k.state[j - 10] = v,
    }
}

/// The knowns as dual numbers, seeded along known `j`.
fn seeded(k: &Knowns<f64>, j: usize) -> Knowns<Dual64> {
    let mut n = 0;
    let mut d = |v: f64| {
        let x = Dual64::new(v, if n == j { 1.0 } else { 0.0 });
        n += 1;
        x
    };
    Knowns {
        command: k.command.map(&mut d),
        disturbance: k.disturbance.map(&mut d),
        state: k.state.map(&mut d),
    }
}

#[test]
fn with_f64_it_is_the_models_right_hand_side() {
    let m = model();
    let mut r = Rng(0x9e3779b97f4a7c15);
    for _ in 0..50 {
        let k = random_knowns(&mut r);
        let e = evaluate(&m, None, &k);
        let [f, pp, po, xi, fold] = k.command;
        let cmd = WingCommand {
            frequency_hz: f,
            pitch_phase: pp,
            pitch_offset: po,
            twist_ratio: xi,
            fold_amplitude: fold,
        };
        let [gust_vx, gust_vz, external_force_x, external_force_z, external_pitch_moment] =
            k.disturbance;
        let d = Disturbance {
            gust_vx,
            gust_vz,
            external_force_x,
            external_force_z,
            external_pitch_moment,
        };
        let s = FlightState::from_array(k.state);
        let want = m.derivative_disturbed(&cmd, &d, &s);
        for (i, (a, b)) in e.derivative.iter().zip(want).enumerate() {
            assert!((a - b).abs() <= 1e-11 * b.abs().max(1.0), "{i}");
        }
        let pt = m.pose_terms_at(&cmd, s.wingbeat_phase);
        let mut segs = vec![SegmentLoad::default(); m.params().segments];
        let t = m.terms_disturbed(&s.body, &pt, &d, Some(&mut segs));
        let ff = WingBody::solve_free(&t, pt.geometry.pose.flap_accel);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-11 * b.abs().max(1e-3);
        assert!(close(e.flap_torque, ff.flap_torque) && close(e.power, ff.power));
        assert!(close(e.fold_power, ff.fold_power));
        assert!(
            close(e.aero_force[0], ff.aero_force[0]) && close(e.aero_force[1], ff.aero_force[1])
        );
        for (a, b) in e.elements.iter().zip(&segs) {
            assert!(close(a.force_x, b.force.x) && close(a.force_z, b.force.z));
            assert!(close(a.alpha, b.alpha()));
        }
        // The clamped mode too.
        let mount = Mount {
            wind_speed: s.body.vx,
            pitch: s.body.pitch,
        };
        let held = evaluate(&m, Some(&mount), &k);
        let want = m.held_derivative_disturbed(&cmd, &d, &mount, &s);
        for (a, b) in held.derivative.iter().zip(want) {
            assert!((a - b).abs() <= 1e-11 * b.abs().max(1.0));
        }
    }
}

/// Central difference of every value along known `j` at `k`, step `h`.
fn central(m: &WingBody, held: Option<&Mount>, k: &Knowns<f64>, j: usize, h: f64) -> Vec<f64> {
    let (mut a, mut b) = (*k, *k);
    set(&mut a, j, get(k, j) + h);
    set(&mut b, j, get(k, j) - h);
    let (fa, fb) = (
        flatten(&evaluate(m, held, &a)),
        flatten(&evaluate(m, held, &b)),
    );
    fa.iter()
        .zip(&fb)
        .map(|(x, y)| (x - y) / (2.0 * h))
        .collect()
}

/// Checks the dual derivatives against central differences (Richardson-extrapolated, so
/// that the comparison is limited by rounding, not by the step) at 100 random points.
fn check_against_central_differences(held: Option<&Mount>) {
    let m = model();
    let mut r = Rng(0x2545f4914f6cdd1d);
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for _ in 0..100 {
        let k = random_knowns(&mut r);
        // P⁺ = max(P, 0) has no derivative at P = 0: stay away from it.
        let base = evaluate(&m, held, &k);
        if base.power.abs() < 1e-4 {
            continue;
        }
        for j in 0..18 {
            let dual = flatten(&evaluate(&m, held, &seeded(&k, j)));
            let h = 1e-4 * get(&k, j).abs().max(1e-2);
            let (c1, c2) = (
                central(&m, held, &k, j, h),
                central(&m, held, &k, j, 0.5 * h),
            );
            for (i, d) in dual.iter().enumerate() {
                let fd = (4.0 * c2[i] - c1[i]) / 3.0;
                let scale = d.eps.abs().max(fd.abs()).max(1e-6 * base_scale(&base, i));
                let rel = (d.eps - fd).abs() / scale;
                worst = worst.max(rel);
                assert!(
                    rel <= 1e-6,
                    "value {i} along known {j}: dual {} vs central {fd}",
                    d.eps
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 90 * 18 * 40, "{checked}");
    eprintln!("worst relative difference {worst:.2e} over {checked} derivatives");
}

/// The size of value `i`, so that a derivative that is zero in exact arithmetic is compared
/// against the rounding of the value it is a derivative of.
fn base_scale(e: &Evaluation<f64>, i: usize) -> f64 {
    flatten(e)[i].abs().max(1.0)
}

#[test]
fn dual_derivatives_equal_central_differences_in_free_flight() {
    check_against_central_differences(None);
}

#[test]
fn dual_derivatives_equal_central_differences_when_clamped() {
    let mount = Mount {
        wind_speed: 5.0,
        pitch: 0.1,
    };
    check_against_central_differences(Some(&mount));
}
