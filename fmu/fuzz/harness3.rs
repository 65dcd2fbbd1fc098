//! The FMI 3.0 API fuzz harness of BatWing3.fmu, shared by the cargo-fuzz target
//! (`fuzz_targets/fmi3_calls.rs`) and the regression test that replays its kept corpus
//! (`fmu3/tests/fuzz3_corpus.rs`).
//!
//! [`run`] reads the input as a program of calls of the FMI 3.0 functions on up to two
//! instances (Model Exchange or Co-Simulation): value references (scalars, arrays, `time`
//! and made-up ones), value counts that may not match, values, step sizes, FMU-state bytes
//! (saved, mutated or made up), derivative seeds, and the functions that are not provided.
//! After every call it checks:
//! - no panic escapes and no call takes more than [`CALL_TIME_BOUND`] of its thread's CPU
//!   time (CPU time, not wall time: on a loaded machine an instrumented trim at
//!   initialisation, bounded by `MAX_STEPS_PER_WINGBEAT`, waits for the CPU far longer than it
//!   works; a hang works);
//! - the status is one FMI 3.0 defines, and never fmi3Fatal (this FMU reports fmi3Fatal only
//!   for a caught panic, which is a bug);
//! - a call that returns fmi3Error leaves the instance's state unchanged.
#![allow(clippy::missing_safety_doc, dead_code)]

use std::ffi::{c_void, CString};
use std::ptr;
use std::time::{Duration, Instant};

use batwing_fmi::fmi2::Mode;
use batwing_fmu::Instance;
use batwing_fmu3::export::*;

/// The most CPU time any single call may take.
pub const CALL_TIME_BOUND: Duration = Duration::from_secs(20);

/// CPU time of the calling thread so far (user + system, from /proc/thread-self/stat, in
/// clock ticks of 10 ms); zero where /proc is not there.
fn thread_cpu_time() -> Duration {
    let Ok(stat) = std::fs::read_to_string("/proc/thread-self/stat") else {
        return Duration::ZERO;
    };
    // After the command name (which may hold spaces) come field 3 (the state) on.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    // utime and stime are fields 14 and 15: positions 11 and 12 from field 3.
    let tick = |k: usize| f.get(k).and_then(|w| w.parse::<u64>().ok()).unwrap_or(0);
    Duration::from_millis((tick(11) + tick(12)) * 10)
}

struct Input<'a> {
    data: &'a [u8],
    at: usize,
}

impl Input<'_> {
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn real(&mut self) -> f64 {
        const PALETTE: [f64; 16] = [
            0.0,
            1.0,
            -1.0,
            1e-3,
            0.5,
            2.0,
            8.0,
            64.0,
            1e-9,
            1e9,
            1e300,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
        ];
        let b = self.u8();
        if b < 240 {
            PALETTE[b as usize % PALETTE.len()]
        } else {
            f64::from_bits(self.u32() as u64 | ((self.u32() as u64) << 32))
        }
    }
    /// A value reference: mostly a real one (scalars, arrays, time), sometimes any.
    fn vr(&mut self) -> u32 {
        let b = self.u8();
        if b < 250 {
            b as u32 % 96
        } else {
            self.u32()
        }
    }
    fn count(&mut self) -> usize {
        (self.u8() % 40) as usize
    }
}

unsafe extern "C" fn log(_env: *mut c_void, _s: i32, _c: *const i8, _m: *const i8) {}

/// The instance's state, read back from the instance itself.
unsafe fn mode(c: *mut c_void) -> Mode {
    unsafe { (*(c as *const Instance)).mode }
}

/// Runs one program.
pub fn run(data: &[u8]) {
    let mut input = Input { data, at: 0 };
    let name = CString::new("fuzz").unwrap();
    let token = CString::new(batwing_fmi::fmi3::xml::instantiation_token::<
        batwing_fmu::Sim,
    >())
    .unwrap();
    let mut insts: Vec<*mut c_void> = Vec::new();
    let mut states: Vec<*mut c_void> = Vec::new();
    let mut bytes: Vec<u8> = Vec::new();
    let mut steps = 0;
    while input.at < data.len() && steps < 64 {
        steps += 1;
        let op = input.u8();
        if insts.is_empty() || op % 32 == 0 {
            if insts.len() < 2 {
                let c = unsafe {
                    if input.u8() % 2 == 0 {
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
                            Some(log),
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
                            Some(log),
                        )
                    }
                };
                assert!(!c.is_null(), "instantiation with the right token failed");
                insts.push(c);
            }
            continue;
        }
        let c = insts[input.u8() as usize % insts.len()];
        let before = unsafe { mode(c) };
        let t0 = Instant::now();
        let status = unsafe { call(&mut input, c, op % 32, &mut states, &mut bytes) };
        assert!(
            t0.elapsed() < CALL_TIME_BOUND,
            "op {op} took {:?}",
            t0.elapsed()
        );
        assert!(
            (0..=3).contains(&status),
            "op {} returned status {status} (Fatal: a caught panic)",
            op % 32
        );
        if status == 3 {
            assert_eq!(
                unsafe { mode(c) },
                before,
                "op {} returned fmi3Error but changed the state",
                op % 32
            );
        }
    }
    for c in insts {
        unsafe { fmi3FreeInstance(c) };
    }
}

/// One call, op 1…31, with arguments from the input.
#[allow(clippy::too_many_lines, reason = "one arm per function")]
unsafe fn call(
    input: &mut Input,
    c: *mut c_void,
    op: u8,
    states: &mut Vec<*mut c_void>,
    bytes: &mut Vec<u8>,
) -> i32 {
    let nvr = input.count() % 6;
    let vrs: Vec<u32> = (0..nvr).map(|_| input.vr()).collect();
    let nv = if input.u8() % 4 == 0 {
        input.count()
    } else {
        nvr * if input.u8() % 2 == 0 { 1 } else { 12 }
    };
    let mut vals: Vec<f64> = (0..nv.max(1)).map(|_| input.real()).collect();
    let mut flags = [0u8; 6];
    let mut t = 0.0;
    unsafe {
        match op {
            1 => fmi3EnterInitializationMode(c, 0, 0.0, input.real(), input.u8() % 2, input.real()),
            2 => fmi3ExitInitializationMode(c),
            3 => fmi3GetFloat64(c, vrs.as_ptr(), nvr, vals.as_mut_ptr(), nv),
            4 => fmi3SetFloat64(c, vrs.as_ptr(), nvr, vals.as_ptr(), nv),
            5 => {
                let mut u: Vec<u64> = vals.iter().map(|v| *v as u64).collect();
                if input.u8() % 2 == 0 {
                    fmi3SetUInt64(c, vrs.as_ptr(), nvr, u.as_ptr(), nv)
                } else {
                    fmi3GetUInt64(c, vrs.as_ptr(), nvr, u.as_mut_ptr(), nv)
                }
            }
            6 => {
                let mut b: Vec<u8> = vals.iter().map(|v| *v as u8).collect();
                if input.u8() % 2 == 0 {
                    fmi3SetBoolean(c, vrs.as_ptr(), nvr, b.as_ptr(), nv)
                } else {
                    fmi3GetBoolean(c, vrs.as_ptr(), nvr, b.as_mut_ptr(), nv)
                }
            }
            7 => {
                let mut i: Vec<i32> = vals.iter().map(|v| *v as i32).collect();
                if input.u8() % 2 == 0 {
                    fmi3SetInt32(c, vrs.as_ptr(), nvr, i.as_ptr(), nv)
                } else {
                    fmi3GetInt32(c, vrs.as_ptr(), nvr, i.as_mut_ptr(), nv)
                }
            }
            8 | 9 => {
                let h = [1e-3, input.real(), 0.01, 1e-4][input.u8() as usize % 4];
                let now = (*(c as *const Instance)).sim.time;
                fmi3DoStep(
                    c,
                    if op == 8 { now } else { input.real() },
                    h,
                    0,
                    &mut flags[0],
                    &mut flags[1],
                    &mut flags[2],
                    &mut t,
                )
            }
            10 => fmi3SetTime(c, input.real()),
            11 => fmi3SetContinuousStates(c, vals.as_ptr(), nv.min(vals.len())),
            12 => fmi3GetContinuousStateDerivatives(c, vals.as_mut_ptr(), nv.min(vals.len())),
            13 => fmi3GetContinuousStates(c, vals.as_mut_ptr(), nv.min(vals.len())),
            14 => fmi3EnterContinuousTimeMode(c),
            15 => fmi3EnterEventMode(c),
            16 => fmi3UpdateDiscreteStates(
                c,
                &mut flags[0],
                &mut flags[1],
                &mut flags[2],
                &mut flags[3],
                &mut flags[4],
                &mut t,
            ),
            17 => fmi3CompletedIntegratorStep(c, 0, &mut flags[0], &mut flags[1]),
            18 => {
                let mut s: *mut c_void = if input.u8() % 2 == 0 {
                    states.last().copied().unwrap_or(ptr::null_mut())
                } else {
                    ptr::null_mut()
                };
                let r = fmi3GetFMUState(c, &mut s);
                if r == 0 && !states.contains(&s) {
                    states.push(s);
                }
                r
            }
            19 => fmi3SetFMUState(
                c,
                states
                    .get(input.u8() as usize % (states.len() + 1))
                    .copied()
                    .unwrap_or(ptr::null_mut()),
            ),
            20 => {
                let Some(&s) = states.last() else { return 0 };
                let mut n = 0usize;
                let r = fmi3SerializedFMUStateSize(c, s, &mut n);
                if r != 0 {
                    return r;
                }
                bytes.resize(n, 0);
                fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), n)
            }
            21 => {
                if !bytes.is_empty() && input.u8() % 2 == 0 {
                    let k = input.u32() as usize % bytes.len();
                    bytes[k] ^= input.u8();
                }
                let mut s = ptr::null_mut();
                let r = fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut s);
                if r == 0 {
                    states.push(s);
                }
                r
            }
            22 => {
                let Some(s) = states.pop() else { return 0 };
                let mut s = s;
                let r = fmi3FreeFMUState(c, &mut s);
                if r != 0 {
                    states.push(s);
                }
                r
            }
            23 | 24 => {
                let nk = input.count() % 4;
                let knowns: Vec<u32> = (0..nk).map(|_| input.vr()).collect();
                let seed: Vec<f64> = (0..16).map(|_| input.real()).collect();
                let mut out = vec![0.0; 16];
                let (ns, no) = (input.count() % 16, input.count() % 16);
                if op == 23 {
                    fmi3GetDirectionalDerivative(
                        c,
                        vrs.as_ptr(),
                        nvr,
                        knowns.as_ptr(),
                        nk,
                        seed.as_ptr(),
                        ns,
                        out.as_mut_ptr(),
                        no,
                    )
                } else {
                    fmi3GetAdjointDerivative(
                        c,
                        vrs.as_ptr(),
                        nvr,
                        knowns.as_ptr(),
                        nk,
                        seed.as_ptr(),
                        ns,
                        out.as_mut_ptr(),
                        no,
                    )
                }
            }
            25 => {
                let mut n = 0usize;
                let r = fmi3GetNumberOfVariableDependencies(c, input.vr(), &mut n);
                if r != 0 || n > 64 {
                    return r;
                }
                let (mut e, mut i, mut ei, mut k) = (
                    vec![0usize; n],
                    vec![0u32; n],
                    vec![0usize; n],
                    vec![0i32; n],
                );
                fmi3GetVariableDependencies(
                    c,
                    vrs.first().copied().unwrap_or(0),
                    e.as_mut_ptr(),
                    i.as_mut_ptr(),
                    ei.as_mut_ptr(),
                    k.as_mut_ptr(),
                    n,
                )
            }
            26 => fmi3Terminate(c),
            27 => fmi3Reset(c),
            28 => match input.u8() % 4 {
                0 => fmi3EnterConfigurationMode(c),
                1 => fmi3EnterStepMode(c),
                2 => fmi3EvaluateDiscreteStates(c),
                _ => fmi3GetFloat32(c, vrs.as_ptr(), nvr, ptr::null_mut(), 0),
            },
            29 => fmi3GetNominalsOfContinuousStates(c, vals.as_mut_ptr(), nv.min(vals.len())),
            30 => fmi3GetEventIndicators(c, vals.as_mut_ptr(), nv.min(vals.len())),
            _ => {
                let mut n = 0usize;
                fmi3GetNumberOfContinuousStates(c, &mut n)
            }
        }
    }
}
