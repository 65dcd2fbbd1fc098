//! BatWing3.fmu's C functions called in this process (the same code as the packed
//! library): FMU states saved, serialised and restored exactly, refused when tampered with;
//! directional derivatives against central differences and the adjoint against the
//! transposed Jacobian; variable dependencies; the call table, NULL pointers, wrong counts
//! and what is not provided, each refused with fmi3Error.

mod common;

use std::ffi::{c_void, CString};
use std::ptr;

use batwing_fmi::fmi3::xml::instantiation_token;
use batwing_fmu::Sim;
use batwing_fmu3::export::*;

use common::vr;

const OK: i32 = 0;
const ERROR: i32 = 3;

fn token() -> CString {
    CString::new(instantiation_token::<Sim>()).unwrap()
}

unsafe extern "C" fn quiet(_e: *mut c_void, _s: i32, _c: *const i8, _m: *const i8) {}

/// A new instance: Co-Simulation or Model Exchange.
fn instance(cs: bool) -> *mut c_void {
    let (name, token) = (CString::new("t").unwrap(), token());
    let c = unsafe {
        if cs {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                0,
                0,
                0,
                0,
                ptr::null(),
                0,
                ptr::null_mut(),
                Some(quiet),
                None,
            )
        } else {
            fmi3InstantiateModelExchange(
                name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                0,
                0,
                ptr::null_mut(),
                Some(quiet),
            )
        }
    };
    assert!(!c.is_null());
    c
}

fn init(c: *mut c_void) {
    unsafe {
        assert_eq!(fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi3ExitInitializationMode(c), OK);
    }
}

fn get(c: *mut c_void, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let mut v = vec![0.0; vrs.len()];
    assert_eq!(
        unsafe { fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) },
        OK
    );
    v
}

fn step(c: *mut c_void, t: f64, h: f64) -> i32 {
    let (mut a, mut b, mut e, mut last) = (0u8, 0u8, 0u8, 0.0);
    unsafe { fmi3DoStep(c, t, h, 0, &mut a, &mut b, &mut e, &mut last) }
}

const OUTPUTS: [&str; 6] = ["x", "z", "pitch", "vx", "lift", "power"];

#[test]
fn a_serialised_state_restores_exactly_and_a_tampered_one_is_refused() {
    let c = instance(true);
    init(c);
    for k in 0..50 {
        assert_eq!(step(c, k as f64 * 1e-3, 1e-3), OK);
    }
    let mut s: *mut c_void = ptr::null_mut();
    let mut bytes = Vec::new();
    unsafe {
        assert_eq!(fmi3GetFMUState(c, &mut s), OK);
        let mut n = 0;
        assert_eq!(fmi3SerializedFMUStateSize(c, s, &mut n), OK);
        bytes.resize(n, 0);
        assert_eq!(fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), n), OK);
        assert_eq!(
            fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), n - 1),
            ERROR
        );
        assert_eq!(fmi3FreeFMUState(c, &mut s), OK);
    }
    let saved = get(c, &OUTPUTS);
    let saved_time = get(c, &["time"])[0];
    for k in 50..80 {
        assert_eq!(step(c, k as f64 * 1e-3, 1e-3), OK);
    }
    let later = get(c, &OUTPUTS);
    unsafe {
        let mut r: *mut c_void = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut r),
            OK
        );
        assert_eq!(fmi3SetFMUState(c, r), OK);
        assert_eq!(get(c, &OUTPUTS), saved);
        for k in 50..80 {
            assert_eq!(step(c, k as f64 * 1e-3, 1e-3), OK);
        }
        assert_eq!(
            get(c, &OUTPUTS),
            later,
            "the restored run repeats the first bit for bit"
        );
        // A time that is not finite in the bytes: refused, nothing changes.
        let mut bad = bytes.clone();
        let t = saved_time.to_le_bytes();
        let at = bad
            .windows(8)
            .position(|w| w == t)
            .expect("the saved time in the bytes");
        bad[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        let mut q: *mut c_void = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(c, bad.as_ptr(), bad.len(), &mut q),
            ERROR
        );
        assert!(q.is_null());
        assert_eq!(fmi3DeserializeFMUState(c, bytes.as_ptr(), 5, &mut q), ERROR);
        // A state of a Co-Simulation instance is refused by a Model Exchange one.
        let me = instance(false);
        assert_eq!(
            fmi3DeserializeFMUState(me, bytes.as_ptr(), bytes.len(), &mut q),
            ERROR
        );
        fmi3FreeInstance(me);
        assert_eq!(fmi3FreeFMUState(c, &mut r), OK);
        fmi3FreeInstance(c);
    }
}

/// The ME instance's derivatives at state `x`.
fn derivatives_at(c: *mut c_void, x: &[f64; 8]) -> [f64; 8] {
    let mut dx = [0.0; 8];
    unsafe {
        assert_eq!(fmi3SetContinuousStates(c, x.as_ptr(), 8), OK);
        assert_eq!(fmi3GetContinuousStateDerivatives(c, dx.as_mut_ptr(), 8), OK);
    }
    dx
}

#[test]
#[allow(
    clippy::too_many_lines,
    reason = "one test: the Jacobian, its differences, the adjoint, the refusals"
)]
fn directional_derivatives_match_differences_and_the_adjoint_is_their_transpose() {
    let c = instance(false);
    init(c);
    let mut x = [0.0; 8];
    unsafe {
        let (mut f, mut t) = ([0u8; 5], 0.0);
        assert_eq!(
            fmi3UpdateDiscreteStates(
                c, &mut f[0], &mut f[1], &mut f[2], &mut f[3], &mut f[4], &mut t
            ),
            OK
        );
        assert_eq!(fmi3EnterContinuousTimeMode(c), OK);
        assert_eq!(fmi3GetContinuousStates(c, x.as_mut_ptr(), 8), OK);
    }
    // Mid-downstroke, away from the kink of P⁺ = max(P, 0) at the top of the stroke.
    x[6] = 1.3;
    derivatives_at(c, &x);
    let states = batwing_fmu::sim::STATE_NAMES.map(vr);
    let ders = batwing_fmu::sim::DERIVATIVE_NAMES.map(vr);
    let knowns: Vec<u32> = states
        .iter()
        .copied()
        .chain([vr("frequency"), vr("gust_vz")])
        .collect();
    // The Jacobian column by column.
    let mut jac = vec![[0.0; 8]; knowns.len()];
    for (j, col) in jac.iter_mut().enumerate() {
        let mut seed = vec![0.0; knowns.len()];
        seed[j] = 1.0;
        let r = unsafe {
            fmi3GetDirectionalDerivative(
                c,
                ders.as_ptr(),
                8,
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                seed.len(),
                col.as_mut_ptr(),
                8,
            )
        };
        assert_eq!(r, OK);
    }
    // Against central differences over the states.
    for (j, col) in jac.iter().enumerate().take(8) {
        let h = 1e-6 * x[j].abs().max(1.0);
        let (mut xp, mut xm) = (x, x);
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (derivatives_at(c, &xp), derivatives_at(c, &xm));
        for i in 0..8 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                (fd - col[i]).abs() <= 1e-5 * fd.abs().max(1.0),
                "d{i}/dx{j}: AD {} FD {fd}",
                col[i]
            );
        }
    }
    derivatives_at(c, &x);
    let seed: Vec<f64> = (0..8).map(|i| 0.3 + i as f64 * 0.17).collect();
    let mut adj = vec![0.0; knowns.len()];
    let r = unsafe {
        fmi3GetAdjointDerivative(
            c,
            ders.as_ptr(),
            8,
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            8,
            adj.as_mut_ptr(),
            adj.len(),
        )
    };
    assert_eq!(r, OK);
    for (j, col) in jac.iter().enumerate() {
        let want: f64 = (0..8).map(|i| seed[i] * col[i]).sum();
        assert!(
            (adj[j] - want).abs() <= 1e-12 * want.abs().max(1.0),
            "adjoint {j}: {} vs {want}",
            adj[j]
        );
    }
    // Seed and sensitivity counts are checked; an array is not differentiable.
    let arr = [vr("segment_lift")];
    unsafe {
        assert_eq!(
            fmi3GetAdjointDerivative(
                c,
                ders.as_ptr(),
                8,
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                7,
                adj.as_mut_ptr(),
                adj.len()
            ),
            ERROR
        );
        assert_eq!(
            fmi3GetDirectionalDerivative(
                c,
                arr.as_ptr(),
                1,
                knowns.as_ptr(),
                1,
                seed.as_ptr(),
                1,
                adj.as_mut_ptr(),
                1
            ),
            ERROR
        );
        fmi3FreeInstance(c);
    }
}

#[test]
fn variable_dependencies_are_the_model_structures() {
    let c = instance(true);
    let lift = vr("lift_quarter");
    let mut n = 0;
    unsafe {
        assert_eq!(fmi3GetNumberOfVariableDependencies(c, lift, &mut n), OK);
        assert!(n > 0);
        let (mut e, mut ind, mut ei, mut k) = (vec![9; n], vec![0u32; n], vec![9; n], vec![0; n]);
        assert_eq!(
            fmi3GetVariableDependencies(
                c,
                lift,
                e.as_mut_ptr(),
                ind.as_mut_ptr(),
                ei.as_mut_ptr(),
                k.as_mut_ptr(),
                n
            ),
            OK
        );
        assert!(ind.contains(&vr("frequency")) && !ind.contains(&vr("fold_amplitude")));
        assert!(e.iter().chain(&ei).all(|&i| i == 0));
        assert_eq!(
            fmi3GetNumberOfVariableDependencies(c, vr("span"), &mut n),
            ERROR
        );
        fmi3FreeInstance(c);
    }
}

#[test]
#[allow(clippy::too_many_lines, reason = "a table of refusals, one line each")]
fn calls_out_of_sequence_bad_pointers_and_what_is_not_provided_are_refused() {
    let cs = instance(true);
    let me = instance(false);
    let v = [vr("x")];
    let mut out = [0.0; 4];
    let mut n = 0usize;
    unsafe {
        assert_eq!(step(cs, 0.0, 1e-3), ERROR, "DoStep before initialisation");
        assert_eq!(
            fmi3SetTime(cs, 0.0),
            ERROR,
            "a Model Exchange function on Co-Simulation"
        );
        assert_eq!(
            fmi3GetFloat64(cs, v.as_ptr(), 1, out.as_mut_ptr(), 1),
            ERROR,
            "get before initialisation"
        );
        init(cs);
        init(me);
        assert_eq!(step(me, 0.0, 1e-3), ERROR, "DoStep on Model Exchange");
        assert_eq!(
            fmi3GetFloat64(cs, v.as_ptr(), 1, out.as_mut_ptr(), 2),
            ERROR,
            "nValues"
        );
        assert_eq!(
            fmi3GetFloat64(cs, ptr::null(), 1, out.as_mut_ptr(), 1),
            ERROR,
            "NULL vr"
        );
        assert_eq!(
            fmi3GetFloat64(cs, [u32::MAX].as_ptr(), 1, out.as_mut_ptr(), 1),
            ERROR,
            "unknown vr"
        );
        assert_eq!(
            fmi3GetInt32(cs, [vr("segments")].as_ptr(), 1, [0i32].as_mut_ptr(), 1),
            ERROR,
            "segments is UInt64"
        );
        assert_eq!(
            fmi3SetUInt64(cs, [vr("segments")].as_ptr(), 1, [12u64].as_ptr(), 1),
            ERROR,
            "a fixed parameter after initialisation"
        );
        assert_eq!(
            fmi3SetFloat64(cs, [vr("segment_lift")].as_ptr(), 1, out.as_ptr(), 1),
            ERROR,
            "an array output"
        );
        let (mut a, mut b, mut e) = (0u8, 0u8, 0u8);
        assert_eq!(
            fmi3DoStep(cs, 0.0, 1e-3, 0, &mut a, &mut b, &mut e, ptr::null_mut()),
            ERROR,
            "NULL lastSuccessfulTime"
        );
        assert_eq!(
            fmi3DoStep(cs, 0.0, f64::NAN, 0, &mut a, &mut b, &mut e, &mut out[0]),
            ERROR,
            "NaN step"
        );
        assert_eq!(
            fmi3GetFloat32(cs, v.as_ptr(), 1, ptr::null_mut(), 0),
            ERROR,
            "no Float32 variables"
        );
        assert_eq!(fmi3EnterConfigurationMode(cs), ERROR);
        assert_eq!(
            fmi3GetIntervalDecimal(cs, v.as_ptr(), 1, out.as_mut_ptr(), ptr::null_mut()),
            ERROR
        );
        assert_eq!(fmi3ActivateModelPartition(cs, 0, 0.0), ERROR);
        assert_eq!(
            fmi3EnterStepMode(cs),
            ERROR,
            "no event mode in Co-Simulation"
        );
        assert_eq!(fmi3GetNumberOfContinuousStates(me, &mut n), OK);
        assert_eq!(n, 8);
        assert_eq!(
            fmi3GetEventIndicators(me, out.as_mut_ptr(), 1),
            ERROR,
            "there are none"
        );
        assert_eq!(
            step(cs, 0.0, 1e-3),
            OK,
            "after the refusals the instance still steps"
        );
        fmi3FreeInstance(cs);
        fmi3FreeInstance(me);
        let (name, bad) = (CString::new("t").unwrap(), CString::new("{wrong}").unwrap());
        let t = token();
        assert!(fmi3InstantiateModelExchange(
            name.as_ptr(),
            bad.as_ptr(),
            ptr::null(),
            0,
            0,
            ptr::null_mut(),
            Some(quiet)
        )
        .is_null());
        assert!(
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                t.as_ptr(),
                ptr::null(),
                0,
                0,
                1,
                0,
                ptr::null(),
                0,
                ptr::null_mut(),
                Some(quiet),
                None
            )
            .is_null(),
            "event mode"
        );
        assert!(fmi3InstantiateScheduledExecution(
            name.as_ptr(),
            t.as_ptr(),
            ptr::null(),
            0,
            0,
            ptr::null_mut(),
            Some(quiet),
            None,
            None,
            None
        )
        .is_null());
        assert_eq!(
            fmi3DoStep(
                ptr::null_mut(),
                0.0,
                1e-3,
                0,
                &mut a,
                &mut b,
                &mut e,
                &mut out[0]
            ),
            ERROR,
            "NULL instance"
        );
    }
}

#[test]
fn the_built_library_exports_every_fmi3_function() {
    // fmi3Functions.h declares 75 functions; the library exports each under its C name.
    assert_eq!(batwing_fmi::fmi3::EXPORTED.len(), 75);
    let lib = common::library3();
    // SAFETY: loading this build's own library; its initialisers do nothing.
    let lib = unsafe { libloading::Library::new(&lib) }.expect("load libbatwing_fmu3");
    for name in batwing_fmi::fmi3::EXPORTED {
        // SAFETY: only the symbol's address is looked up.
        let f = unsafe { lib.get::<*const c_void>(name.as_bytes()) };
        assert!(f.is_ok(), "{name} is not exported");
    }
}
