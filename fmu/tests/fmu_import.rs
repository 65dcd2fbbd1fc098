//! The real BatWing.fmu through the `fmi` crate's importer: CS against the model's own
//! `advance`, ME, get/set/serialise state, two instances, bad calls.

mod common;

use std::f64::consts::TAU;

use batwing_fmu::config::Config;
use batwing_fmu::wingbeat::PHASE_TOLERANCE;
use batwing_model::integrate::substeps;
use batwing_model::{FlightState, Params, WingBody, WingCommand};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS, ModelExchange};
use fmi::traits::{FmiInstance, FmiStatus};

use common::{fmu, vr};

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu()).expect("import BatWing.fmu")
}

fn cmd() -> WingCommand {
    WingCommand {
        frequency_hz: 7.5,
        pitch_phase: 0.4,
        pitch_offset: 0.12,
        twist_ratio: 1.5,
        fold_amplitude: 0.6,
    }
}

fn set_inputs(inst: &mut impl Common, c: &WingCommand) {
    let vrs = [
        "frequency",
        "pitch_phase",
        "pitch_offset",
        "twist_ratio",
        "fold_amplitude",
    ]
    .map(vr);
    let vals = [
        c.frequency_hz,
        c.pitch_phase,
        c.pitch_offset,
        c.twist_ratio,
        c.fold_amplitude,
    ];
    inst.set_real(&vrs, &vals).expect("set inputs");
}

/// The FMU's continuous states, in state-vector order.
const STATE: [&str; 8] = batwing_fmu::sim::STATE_NAMES;

fn get_state(inst: &mut impl Common) -> [f64; 8] {
    let vrs = STATE.map(vr);
    let mut v = [0.0; 8];
    inst.get_real(&vrs, &mut v).expect("get state");
    v
}

fn started_cs(imp: &Fmi2Import, name: &str, c: &WingCommand) -> InstanceCS {
    let mut inst = imp
        .instantiate_cs(name, false, true)
        .expect("instantiate CS");
    set_inputs(&mut inst, c);
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    inst
}

/// True when two phases differ by a whole number of wingbeats, to `tol` rad.
fn same_phase(a: f64, b: f64, tol: f64) -> bool {
    let d = a - b;
    let turns = (d / std::f64::consts::TAU).round();
    (d - turns * std::f64::consts::TAU).abs() <= tol * b.abs().max(1.0)
}

fn rel_close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300) || a == b
}

#[test]
fn co_simulation_equals_the_models_own_advance() {
    let imp = import();
    let c = cmd();
    let mut inst = started_cs(&imp, "cs", &c);
    // Reference: the model's own simulation with the same step (1 ms, sub-step 1 ms default,
    // plus a step that needs several sub-steps).
    let model = WingBody::new(Params::default());
    // The FMU's default start (5 m/s, ψ = 0), which the instance runs from.
    let mut s = Config::default().initial_state();
    let mut t = 0.0;
    for k in 0..300 {
        let h = if k % 7 == 3 { 3.5e-3 } else { 1e-3 };
        inst.do_step(t, h, true).expect("do_step");
        // The model's own RK4 sub-steps, with ψ wrapped by a whole wingbeat when it
        // reaches 2π (as the FMU keeps it).
        let n = substeps(h, 1e-3);
        for _ in 0..n {
            s = model.integrate_steps(&c, &s, h / n as f64, 1);
            if s.wingbeat_phase >= TAU - PHASE_TOLERANCE {
                s.wingbeat_phase -= TAU;
            }
        }
        t += h;
        let got = get_state(&mut inst);
        let want = s.to_array();
        for i in 0..8 {
            assert!(
                rel_close(got[i], want[i], 1e-12),
                "step {k}, {}: {} vs {}",
                STATE[i],
                got[i],
                want[i]
            );
        }
    }
    // Outputs are finite and the lift is of order one weight.
    let mut out = [0.0; 3];
    inst.get_real(&[vr("lift"), vr("power"), vr("joint_torque")], &mut out)
        .unwrap();
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
    assert!(out[0].abs() < 50.0);
    // Wingbeats completed: the mean P+ is positive.
    let mut p = [0.0];
    inst.get_real(&[vr("mean_positive_power")], &mut p).unwrap();
    assert!(p[0] > 0.0, "{p:?}");
    FmiInstance::terminate(&mut inst).unwrap();
}

#[test]
fn state_get_set_and_serialise_round_trip_exactly() {
    let imp = import();
    let c = cmd();
    let mut inst = started_cs(&imp, "states", &c);
    for k in 0..50 {
        inst.do_step(k as f64 * 1e-3, 1e-3, true).unwrap();
    }
    let t0 = 50.0 * 1e-3;
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    let at_save = get_state(&mut inst);
    let run = |inst: &mut InstanceCS| {
        let mut t = t0;
        for _ in 0..40 {
            inst.do_step(t, 1e-3, true).unwrap();
            t += 1e-3;
        }
        let mut m = [0.0; 2];
        inst.get_real(
            &[vr("mean_positive_power"), vr("cost_of_transport")],
            &mut m,
        )
        .unwrap();
        (get_state(inst), m)
    };
    let first = run(&mut inst);
    // Set state: back to the save point, the same future bit for bit.
    assert!(!inst.set_fmu_state(&saved).is_error());
    assert_eq!(get_state(&mut inst), at_save);
    let second = run(&mut inst);
    assert_eq!(first, second);
    // Deserialised into another instance: the same again.
    let mut other = started_cs(
        &imp,
        "other",
        &WingCommand {
            frequency_hz: 3.0,
            ..c
        },
    );
    let restored = other.deserialize_fmu_state(&bytes).unwrap();
    assert!(!other.set_fmu_state(&restored).is_error());
    assert_eq!(get_state(&mut other), at_save);
    // Re-serialising the restored instance gives the same bytes.
    let again = other.get_fmu_state().unwrap();
    assert_eq!(other.serialize_fmu_state(&again).unwrap(), bytes);
    assert_eq!(run(&mut other), first);
    // A wrong tag, version or length is refused and the instance stays usable.
    let mut bad = bytes.clone();
    bad[0] ^= 0xff;
    assert!(other.deserialize_fmu_state(&bad).is_err());
    let mut bad = bytes.clone();
    bad[8] = 99;
    assert!(other.deserialize_fmu_state(&bad).is_err());
    assert!(other
        .deserialize_fmu_state(&bytes[..bytes.len() - 1])
        .is_err());
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(other.deserialize_fmu_state(&longer).is_err());
    assert!(other.deserialize_fmu_state(&bytes[..5]).is_err());
    let t = t0 + 40e-3;
    other.do_step(t, 1e-3, true).expect("still usable");
}

#[test]
fn two_instances_do_not_disturb_each_other() {
    let imp = import();
    let a_cmd = cmd();
    let b_cmd = WingCommand {
        frequency_hz: 11.0,
        fold_amplitude: 0.0,
        ..cmd()
    };
    let mut a = started_cs(&imp, "a", &a_cmd);
    let mut b = started_cs(&imp, "b", &b_cmd);
    let mut alone = started_cs(&imp, "alone", &a_cmd);
    let mut t = 0.0;
    for _ in 0..100 {
        a.do_step(t, 1e-3, true).unwrap();
        b.do_step(t, 1e-3, true).unwrap();
        t += 1e-3;
    }
    let mut t = 0.0;
    for _ in 0..100 {
        alone.do_step(t, 1e-3, true).unwrap();
        t += 1e-3;
    }
    assert_eq!(get_state(&mut a), get_state(&mut alone));
    assert_ne!(get_state(&mut a), get_state(&mut b));
    let mut f = [0.0];
    b.get_real(&[vr("frequency")], &mut f).unwrap();
    assert_eq!(f[0], 11.0);
}

#[test]
fn model_exchange_derivatives_are_the_models() {
    let imp = import();
    let c = cmd();
    let mut inst = imp
        .instantiate_me("me", false, true)
        .expect("instantiate ME");
    set_inputs(&mut inst, &c);
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut flags = fmi::EventFlags::default();
    ModelExchange::new_discrete_states(&mut inst, &mut flags).unwrap();
    ModelExchange::enter_continuous_time_mode(&mut inst).unwrap();
    let model = WingBody::new(Params::default());
    let mut x = [0.0; 8];
    ModelExchange::get_continuous_states(&mut inst, &mut x).unwrap();
    // Explicit Euler by the host at 0.1 ms for 0.2 s against the model's own derivative.
    let mut reference = FlightState::from_array(x);
    let x_start = x;
    let h = 1e-4;
    let mut t = 0.0;
    for _ in 0..2000 {
        let mut dx = [0.0; 8];
        ModelExchange::get_derivatives(&mut inst, &mut dx).unwrap();
        let want = model.derivative(&c, &reference);
        for i in 0..8 {
            // The same code compiled into two binaries may differ in the last bit.
            assert!(
                rel_close(dx[i], want[i], 1e-12),
                "{i}: {} vs {}",
                dx[i],
                want[i]
            );
        }
        for i in 0..8 {
            x[i] += h * dx[i];
        }
        let mut r = reference.to_array();
        for i in 0..8 {
            r[i] += h * want[i];
        }
        reference = FlightState::from_array(r);
        t += h;
        ModelExchange::set_time(&mut inst, t).unwrap();
        ModelExchange::set_continuous_states(&mut inst, &x).unwrap();
        let (mut e, mut s) = (false, false);
        ModelExchange::completed_integrator_step(&mut inst, true, &mut e, &mut s).unwrap();
        assert!(!e && !s);
    }
    let r = reference.to_array();
    for i in 0..8 {
        assert!(rel_close(x[i], r[i], 1e-9), "{i}: {} vs {}", x[i], r[i]);
    }
    assert!(x[0] > x_start[0] + 0.5, "the body flew forward: {x:?}");
    // The state variables read through GetReal are the continuous states.
    assert_eq!(get_state(&mut inst), x);
    // The derivative variables read through GetReal equal GetDerivatives.
    let mut dx = [0.0; 8];
    ModelExchange::get_derivatives(&mut inst, &mut dx).unwrap();
    let dvrs = batwing_fmu::variables::derivative_vrs();
    let mut dv = [0.0; 8];
    inst.get_real(&dvrs, &mut dv).unwrap();
    assert_eq!(dx, dv);
    // The nominals of the states.
    let mut nominal = [0.0; 8];
    ModelExchange::get_nominals_of_continuous_states(&mut inst, &mut nominal).unwrap();
    assert_eq!(nominal, [1.0; 8]);
    FmiInstance::terminate(&mut inst).unwrap();
}

#[test]
fn bad_calls_are_refused_and_the_instance_stays_usable() {
    let imp = import();
    let mut inst = imp.instantiate_cs("bad", false, true).unwrap();
    // Out of order: a step before initialisation, a get before initialisation.
    assert!(inst.do_step(0.0, 1e-3, true).is_err());
    let mut v = [0.0];
    assert!(inst.get_real(&[vr("x")], &mut v).is_err());
    // NaN and out-of-range values, unknown value references, setting an output.
    assert!(inst.set_real(&[vr("frequency")], &[f64::NAN]).is_err());
    assert!(inst.set_real(&[vr("frequency")], &[1000.0]).is_err());
    assert!(inst.set_real(&[vr("span")], &[-1.0]).is_err());
    assert!(inst.set_real(&[9999], &[1.0]).is_err());
    assert!(inst.set_real(&[vr("lift")], &[1.0]).is_err());
    assert!(
        inst.set_real(&[vr("segments")], &[4.0]).is_err(),
        "Integer through SetReal"
    );
    assert!(inst.set_integer(&[vr("segments")], &[1000]).is_err());
    // A refused multi-value call changes nothing.
    assert!(inst
        .set_real(&[vr("frequency"), vr("fold_amplitude")], &[6.0, -1.0])
        .is_err());
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    inst.get_real(&[vr("frequency")], &mut v).unwrap();
    assert_eq!(v[0], 8.0, "the refused call left the input alone");
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    // After initialisation: parameters are fixed, inputs can move, range checks hold.
    assert!(inst.set_real(&[vr("span")], &[0.4]).is_err());
    inst.set_real(&[vr("frequency")], &[6.0]).unwrap();
    assert!(inst.set_real(&[vr("pitch_offset")], &[2.0]).is_err());
    assert!(inst.get_real(&[12345], &mut v).is_err());
    // Wrong communication point, non-positive step.
    assert!(inst.do_step(0.5, 1e-3, true).is_err());
    assert!(inst.do_step(0.0, -1e-3, true).is_err());
    assert!(inst.do_step(0.0, f64::NAN, true).is_err());
    // An unknown log category.
    assert!(FmiInstance::set_debug_logging(&mut inst, true, &["noSuchCategory"]).is_err());
    FmiInstance::set_debug_logging(&mut inst, true, &["logEvents", "logStatusError"]).unwrap();
    // Still usable.
    inst.do_step(0.0, 1e-3, true)
        .expect("usable after refusals");
    inst.get_real(&[vr("x")], &mut v).unwrap();
    assert!(v[0] > 0.0);
    // Directional derivatives: a state has none along an input at one instant; a state
    // is no known in Co-Simulation, a parameter no unknown.
    let mut dv = [1.0];
    Common::get_directional_derivative(&inst, &[vr("x")], &[vr("frequency")], &[1.0], &mut dv)
        .unwrap();
    assert_eq!(dv, [0.0]);
    for (unknown, known) in [("lift", "x"), ("span", "frequency"), ("lift", "lift")] {
        let r = Common::get_directional_derivative(
            &inst,
            &[vr(unknown)],
            &[vr(known)],
            &[1.0],
            &mut [0.0],
        );
        assert!(r.is_err(), "{unknown} along {known}");
    }
    // Terminate, then no more steps; Reset brings back the defaults.
    FmiInstance::terminate(&mut inst).unwrap();
    assert!(inst.do_step(1e-3, 1e-3, true).is_err());
    FmiInstance::reset(&mut inst).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    inst.get_real(&[vr("x"), vr("frequency")], &mut [0.0; 2])
        .unwrap();
    let mut fx = [0.0; 2];
    inst.get_real(&[vr("x"), vr("frequency")], &mut fx).unwrap();
    assert_eq!(fx, [0.0, 8.0]);
    inst.do_step(0.0, 1e-3, true).unwrap();
}

#[test]
fn clamped_body_stays_on_the_mount() {
    let imp = import();
    let mut inst = imp.instantiate_cs("clamped", false, true).unwrap();
    inst.set_integer(&[vr("body_mode")], &[1]).unwrap();
    inst.set_real(&[vr("wind_speed"), vr("mount_pitch")], &[4.0, 0.1])
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut t = 0.0;
    for _ in 0..250 {
        inst.do_step(t, 1e-3, true).unwrap();
        t += 1e-3;
    }
    let s = get_state(&mut inst);
    assert!(
        (s[0] - 4.0 * t).abs() < 1e-12,
        "x moves at the wind speed: {s:?}"
    );
    assert_eq!(&s[1..6], &[0.0, 0.1, 4.0, 0.0, 0.0]);
    assert!(same_phase(s[6], std::f64::consts::TAU * 8.0 * t, 1e-9));
    assert!(
        (0.0..std::f64::consts::TAU).contains(&s[6]),
        "ψ is wrapped: {}",
        s[6]
    );
    let mut p = [0.0; 2];
    inst.get_real(
        &[vr("mean_positive_power"), vr("cost_of_transport")],
        &mut p,
    )
    .unwrap();
    assert!(p[0] > 0.0 && p[1] > 0.0, "{p:?}");
}

/// The C functions of the built library, for calls the typed importer cannot make (a
/// Co-Simulation call on a Model Exchange instance and the reverse).
mod raw {
    use std::ffi::{c_char, c_int, c_void};

    pub type Instantiate = unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const batwing_fmi::fmi2::ffi::fmi2CallbackFunctions,
        c_int,
        c_int,
    ) -> *mut c_void;
    pub type NoArg = unsafe extern "C" fn(*mut c_void) -> c_int;
    pub type DoStep = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
    pub type SetTime = unsafe extern "C" fn(*mut c_void, f64) -> c_int;
    pub type Vector = unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int;
    pub type Free = unsafe extern "C" fn(*mut c_void);
}

#[test]
fn calls_of_the_other_interface_type_are_refused() {
    use batwing_fmi::fmi2::ffi::{
        fmi2CallbackFunctions, FMI2_CO_SIMULATION, FMI2_ERROR, FMI2_MODEL_EXCHANGE, FMI2_OK,
    };
    let lib = unsafe { libloading::Library::new(common::library()) }.expect("load the library");
    let sym = |name: &[u8]| unsafe { *lib.get::<*const ()>(name).expect("symbol") };
    unsafe {
        let instantiate: raw::Instantiate = std::mem::transmute(sym(b"fmi2Instantiate"));
        let enter: raw::NoArg = std::mem::transmute(sym(b"fmi2EnterInitializationMode"));
        let exit: raw::NoArg = std::mem::transmute(sym(b"fmi2ExitInitializationMode"));
        let do_step: raw::DoStep = std::mem::transmute(sym(b"fmi2DoStep"));
        let set_time: raw::SetTime = std::mem::transmute(sym(b"fmi2SetTime"));
        let derivatives: raw::Vector = std::mem::transmute(sym(b"fmi2GetDerivatives"));
        let states: raw::Vector = std::mem::transmute(sym(b"fmi2GetContinuousStates"));
        let enter_event: raw::NoArg = std::mem::transmute(sym(b"fmi2EnterEventMode"));
        let free: raw::Free = std::mem::transmute(sym(b"fmi2FreeInstance"));
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let guid = std::ffi::CString::new(batwing_fmu::guid()).unwrap();
        let make = |kind| {
            let c = instantiate(
                c"raw".as_ptr(),
                kind,
                guid.as_ptr(),
                c"".as_ptr(),
                &cb,
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(enter(c), FMI2_OK);
            assert_eq!(exit(c), FMI2_OK);
            c
        };
        let me = make(FMI2_MODEL_EXCHANGE);
        let cs = make(FMI2_CO_SIMULATION);
        let mut x = [0.0; 8];
        // A Co-Simulation call on a Model Exchange instance.
        assert_eq!(do_step(me, 0.0, 1e-3, 1), FMI2_ERROR);
        // Model Exchange calls on a Co-Simulation instance.
        assert_eq!(set_time(cs, 0.0), FMI2_ERROR);
        assert_eq!(derivatives(cs, x.as_mut_ptr(), 8), FMI2_ERROR);
        assert_eq!(states(cs, x.as_mut_ptr(), 8), FMI2_ERROR);
        assert_eq!(enter_event(cs), FMI2_ERROR);
        // Both stay usable for their own calls.
        assert_eq!(do_step(cs, 0.0, 1e-3, 1), FMI2_OK);
        assert_eq!(set_time(me, 1e-3), FMI2_OK);
        assert_eq!(derivatives(me, x.as_mut_ptr(), 8), FMI2_OK);
        free(me);
        free(cs);
    }
}
