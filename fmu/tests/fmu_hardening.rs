//! Hardening tests through the `fmi` importer: legal calls that must not hang BatWing.fmu
//! (a huge phase, a huge communication step, saved states with a zero or denormal step
//! size) and values it must refuse because it could not run them (segment counts in a
//! saved state, zeros where the model needs a positive value). Each call runs on a thread
//! with a time limit, so that a hang fails the test instead of stopping the run.

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS, ModelExchange};
use fmi::traits::FmiInstance;

use common::{fmu, vr, within};

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu()).expect("import BatWing.fmu")
}

fn started(imp: &Fmi2Import, name: &str, setup: impl FnOnce(&mut InstanceCS)) -> InstanceCS {
    let mut inst = imp
        .instantiate_cs(name, false, true)
        .expect("instantiate CS");
    setup(&mut inst);
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    inst
}

/// The FMU's continuous states, in state-vector order.
const STATE: [&str; 8] = batwing_fmu::sim::STATE_NAMES;

fn state(inst: &mut impl Common) -> [f64; 8] {
    let mut v = [0.0; 8];
    inst.get_real(&STATE.map(vr), &mut v).unwrap();
    v
}

#[test]
fn a_huge_initial_phase_is_refused_and_never_hangs_a_step() {
    within(60, "phase0 = 6e16, step_size = 0.1", || {
        let imp = import();
        let mut inst = imp.instantiate_cs("phase", false, true).unwrap();
        let set = inst.set_real(&[vr("phase0")], &[6e16]);
        inst.set_real(&[vr("step_size")], &[0.1]).unwrap();
        FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
        FmiInstance::exit_initialization_mode(&mut inst).unwrap();
        inst.do_step(0.0, 0.1, true).expect("a step");
        assert!(
            set.is_err(),
            "phase0 = 6e16 was accepted (declared max is 2π)"
        );
    });
}

#[test]
fn a_huge_phase_in_model_exchange_costs_one_step() {
    within(60, "ME: ψ = 6e16 and a completed step", || {
        let imp = import();
        let (mut inst, mut x) = common::started_me(&imp, "me", true);
        let (mut e, mut s) = (false, false);
        for (k, psi) in [6e16, 6e16 + 8.0, 6e16 + 16.0, 1e300]
            .into_iter()
            .enumerate()
        {
            x[6] = psi;
            ModelExchange::set_time(&mut inst, 1e-3 * (k + 1) as f64).unwrap();
            ModelExchange::set_continuous_states(&mut inst, &x).unwrap();
            ModelExchange::completed_integrator_step(&mut inst, true, &mut e, &mut s).unwrap();
        }
        let mut dx = [0.0; 8];
        ModelExchange::get_derivatives(&mut inst, &mut dx).unwrap();
        assert!(dx.iter().all(|v| v.is_finite()), "{dx:?}");
    });
}

#[test]
fn a_step_beyond_the_substep_bound_is_refused_and_the_instance_goes_on() {
    within(60, "DoStep(h = 1e9)", || {
        let imp = import();
        let mut inst = started(&imp, "huge", |_| {});
        let before = state(&mut inst);
        assert!(
            inst.do_step(0.0, 1e9, true).is_err(),
            "a step of 1e9 s at 1 ms was accepted"
        );
        assert_eq!(
            state(&mut inst),
            before,
            "the refused step changed the state"
        );
        // The instance steps on; a step of exactly the bound is taken, one sub-step more
        // is refused.
        inst.do_step(0.0, 1e-3, true)
            .expect("usable after the refusal");
        let max = batwing_fmu::sim::MAX_SUBSTEPS as f64;
        inst.do_step(1e-3, max * 1e-3, true)
            .expect("a step of MAX_SUBSTEPS sub-steps");
        let t = 1e-3 + max * 1e-3;
        assert!(inst.do_step(t, (max + 1.0) * 1e-3, true).is_err());
        inst.do_step(t, 1e-3, true).expect("usable");
    });
}

/// A serialised CS state whose `aspect_ratio` is the marker value, and where in it the
/// marker and the step size start.
fn marked_state(imp: &Fmi2Import) -> (InstanceCS, Vec<u8>, usize, usize) {
    const MARK: f64 = 6.123456789;
    const STEP: f64 = 0.000987654321;
    let mut inst = started(imp, "marked", |i| {
        i.set_real(&[vr("aspect_ratio"), vr("step_size")], &[MARK, STEP])
            .unwrap();
    });
    inst.do_step(0.0, 1e-3, true).unwrap();
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    let find = |v: f64| {
        let pat = v.to_le_bytes();
        let at: Vec<usize> = (0..bytes.len() - 8)
            .filter(|&k| bytes[k..k + 8] == pat)
            .collect();
        assert_eq!(at.len(), 1, "{v} once in the state");
        at[0]
    };
    let (mark, step) = (find(MARK), find(STEP));
    (inst, bytes, mark, step)
}

#[test]
fn saved_states_with_a_bad_step_size_are_refused() {
    within(60, "states with step_size 0, 1e-300, 2.9e-42", || {
        let imp = import();
        let (mut inst, bytes, _, step) = marked_state(&imp);
        let before = state(&mut inst);
        for bad in [0.0, 1e-300, 2.9e-42, f64::NAN, -1e-3, 1.0] {
            let mut b = bytes.clone();
            b[step..step + 8].copy_from_slice(&bad.to_le_bytes());
            let r = inst.deserialize_fmu_state(&b);
            if let Ok(s) = &r {
                // The old FMU took it: show what follows (a step that never returns).
                let _ = inst.set_fmu_state(s);
                let _ = inst.do_step(1e-3, 1e-3, true);
            }
            assert!(r.is_err(), "a state with step_size = {bad} was accepted");
        }
        assert_eq!(
            state(&mut inst),
            before,
            "refused states changed the instance"
        );
        inst.do_step(1e-3, 1e-3, true)
            .expect("usable after the refusals");
    });
}

#[test]
fn saved_states_with_a_bad_segment_count_are_refused() {
    within(60, "states with segments 0, 1, 3, 66, 200, 2^40", || {
        let imp = import();
        let (mut inst, bytes, mark, _) = marked_state(&imp);
        let before = state(&mut inst);
        // `segments` follows `aspect_ratio` in the state, as a postcard varint (10 = 0x0a).
        let at = mark + 8;
        assert_eq!(
            bytes[at], 10,
            "the default 10 segments after the aspect ratio"
        );
        let varint = |mut v: u64| {
            let mut out = Vec::new();
            loop {
                let b = (v & 0x7f) as u8;
                v >>= 7;
                if v == 0 {
                    out.push(b);
                    return out;
                }
                out.push(b | 0x80);
            }
        };
        for bad in [0u64, 1, 3, 66, 200, 1 << 40] {
            let mut b = bytes[..at].to_vec();
            b.extend(varint(bad));
            b.extend_from_slice(&bytes[at + 1..]);
            let r = inst.deserialize_fmu_state(&b);
            assert!(r.is_err(), "a state with segments = {bad} was accepted");
        }
        // A valid other count (a state this FMU could have saved) is taken.
        let mut b = bytes[..at].to_vec();
        b.push(4);
        b.extend_from_slice(&bytes[at + 1..]);
        assert!(
            inst.deserialize_fmu_state(&b).is_ok(),
            "segments = 4 is a valid state"
        );
        assert_eq!(state(&mut inst), before);
        inst.do_step(1e-3, 1e-3, true)
            .expect("usable after the refusals");
    });
}

#[test]
fn zeros_the_model_refuses_are_refused_when_set() {
    within(60, "SetReal of zero masses and lengths", || {
        let imp = import();
        let mut inst = imp.instantiate_cs("zeros", false, true).unwrap();
        let names = [
            "total_mass",
            "wing_mass",
            "span",
            "aspect_ratio",
            "body_pitch_inertia",
            "gravity",
            "air_density",
            "flap_amplitude",
        ];
        for n in names {
            assert!(
                inst.set_real(&[vr(n)], &[0.0]).is_err(),
                "{n} = 0 was accepted"
            );
            let v = batwing_fmu::variables::by_name(n).unwrap();
            assert!(
                v.min.is_some_and(|m| m > 0.0),
                "{n}: declared min {:?}",
                v.min
            );
        }
        let p = batwing_fmu::variables::by_name("phase0").unwrap();
        assert!(p.max.is_some(), "phase0 declares a max");
        // Every declared min and max is accepted, so the ranges are honest both ways.
        for v in batwing_fmu::variables::variables() {
            if !matches!(v.access, batwing_fmu::variables::Access::Param { .. })
                || v.ty != batwing_fmi::variable::VarType::Real
            {
                continue;
            }
            for bound in [v.min, v.max].into_iter().flatten() {
                assert!(
                    inst.set_real(&[v.vr], &[bound]).is_ok(),
                    "{} = {bound}",
                    v.name
                );
            }
        }
    });
}
