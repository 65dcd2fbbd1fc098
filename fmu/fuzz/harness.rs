//! The FMI 2.0 API fuzz harness, shared by the cargo-fuzz target (`fuzz_targets/fmi_calls.rs`)
//! and the regression test that replays the kept corpus (`fmu/tests/fuzz_corpus.rs`).
//!
//! [`run`] reads the input as a program: a sequence of calls of the 44 FMI functions on up
//! to three instances (Model Exchange or Co-Simulation), with value references, values, step
//! sizes and FMU state bytes (saved, mutated or made up) taken from the input. After every
//! call it checks:
//! - no panic escapes and no call takes longer than [`CALL_TIME_BOUND`];
//! - the status is one FMI 2.0 defines, and never fmi2Fatal (this FMU reports fmi2Fatal only
//!   for a caught panic, which is a bug);
//! - a call the FMI 2.0 call sequence does not allow in the instance's state (this file's own
//!   table, [`allowed`], written from the standard's state machine and independent of the
//!   FMU's) returns fmi2Error and leaves the state unchanged;
//! - an allowed call moves the instance to the state the standard says, read back from the
//!   instance itself.
#![allow(clippy::missing_safety_doc, dead_code)]

use std::ffi::{c_void, CString};
use std::ptr;
use std::time::{Duration, Instant};

use batwing_fmi::fmi2::ffi::*;
use batwing_fmi::fmi2::Mode;
use batwing_fmi::Kind;
use batwing_fmu::export::*;
use batwing_fmu::variables::variables;
use batwing_fmu::Instance;

/// The longest any single call may take (a DoStep at the sub-step bound takes about a
/// second in a release build; instrumented fuzz builds are a few times slower).
pub const CALL_TIME_BOUND: Duration = Duration::from_secs(20);

/// Reads the input byte by byte; past its end every read is 0.
struct Input<'a> {
    data: &'a [u8],
    at: usize,
}

impl Input<'_> {
    fn done(&self) -> bool {
        self.at >= self.data.len()
    }
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn u64(&mut self) -> u64 {
        (self.u32() as u64) | ((self.u32() as u64) << 32)
    }
    /// A real: mostly from a palette of values that matter, sometimes any bit pattern.
    fn real(&mut self) -> f64 {
        const PALETTE: [f64; 24] = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e-300,
            2.9e-42,
            6e16,
            1e9,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            1e-3,
            1e-4,
            0.1,
            0.5,
            2.0,
            5.0,
            8.0,
            64.0,
            100.0,
            -1e9,
        ];
        match self.u8() {
            k @ 0..=143 => PALETTE[k as usize % PALETTE.len()],
            144..=199 => (self.u8() as f64 - 64.0) / 16.0,
            _ => f64::from_bits(self.u64()),
        }
    }
    /// A communication step size.
    fn step(&mut self) -> f64 {
        const STEPS: [f64; 12] = [
            1e-3, 1e-3, 1e-3, 2.5e-3, 1e-4, 0.01, 0.1, 1.0, 1e3, 1e9, -1e-3, 0.0,
        ];
        match self.u8() {
            k @ 0..=239 => STEPS[k as usize % STEPS.len()],
            _ => self.real(),
        }
    }
    /// A value reference: mostly a real one, sometimes none.
    fn vr(&mut self) -> u32 {
        let n = variables().len() as u32;
        match self.u8() {
            k @ 0..=239 => k as u32 % n,
            240..=247 => n + self.u8() as u32,
            _ => self.u32(),
        }
    }
}

/// One instance of the program and what the harness knows about it.
struct Slot {
    c: fmi2Component,
    kind: Kind,
    /// FMU states handed out by this instance and not freed, with the mode each was saved in.
    states: Vec<(fmi2FMUstate, Mode)>,
}

/// The calls the harness drives, one per FMI 2.0 function that takes an instance.
const CALLS: u8 = 42;

/// The FMI 2.0 call sequence (FMI 2.0.4, §3.2.3 for Model Exchange and §4.2.4 for
/// Co-Simulation): may function number `f` be called on an instance of `kind` in `mode`?
/// Written from the standard, independently of the FMU's own table.
fn allowed(f: u8, kind: Kind, mode: Mode) -> bool {
    use Mode::*;
    let me = kind == Kind::ModelExchange;
    let cs = !me;
    if mode == Fatal {
        return f == 5; // fmi2Reset
    }
    match f {
        // fmi2SetDebugLogging, fmi2Get/Set/Free/Serialize/DeSerialize FMU state
        0 | 15 | 16 | 17..=22 | 38 => true,
        1 | 2 => mode == Instantiated, // SetupExperiment, EnterInitializationMode
        3 => mode == InitializationMode,
        4 => matches!(
            mode,
            StepComplete | StepFailed | EventMode | ContinuousTimeMode
        ),
        5 => true,
        // fmi2GetReal/Integer/Boolean/String
        6..=9 => !matches!(mode, Instantiated),
        // fmi2SetReal/Integer/Boolean/String
        10..=13 => matches!(
            mode,
            Instantiated | InitializationMode | StepComplete | EventMode | ContinuousTimeMode
        ),
        // fmi2GetDirectionalDerivative
        14 => !matches!(mode, Instantiated),
        // Model Exchange
        23 => me && matches!(mode, EventMode | ContinuousTimeMode), // EnterEventMode
        24 | 25 => me && mode == EventMode, // NewDiscreteStates, EnterContinuousTimeMode
        26 | 28 => me && mode == ContinuousTimeMode, // CompletedIntegratorStep, SetContinuousStates
        27 => me && matches!(mode, EventMode | ContinuousTimeMode), // SetTime
        // GetDerivatives, GetEventIndicators, GetContinuousStates
        29..=31 => {
            me && matches!(
                mode,
                InitializationMode | EventMode | ContinuousTimeMode | Terminated
            )
        }
        32 => {
            me && matches!(
                mode,
                Instantiated | EventMode | ContinuousTimeMode | Terminated
            )
        }
        // Co-Simulation
        33 => cs && matches!(mode, Instantiated | InitializationMode | StepComplete),
        34 => cs && matches!(mode, StepComplete | StepFailed | Terminated),
        35 | 36 => cs && mode == StepComplete, // DoStep, CancelStep
        37 | 39..=41 => cs && matches!(mode, StepComplete | StepFailed | Terminated),
        _ => false,
    }
}

fn mode_of(c: fmi2Component) -> Mode {
    // SAFETY: a live instance of this FMU (white-box: the harness reads its state).
    unsafe { (*(c as *const Instance)).mode }
}

extern "C" fn alloc(n: usize, size: usize) -> *mut c_void {
    // SAFETY: plain calloc.
    unsafe { libc_calloc(n, size) }
}
extern "C" fn free(p: *mut c_void) {
    // SAFETY: plain free of what `alloc` gave.
    unsafe { libc_free(p) }
}
extern "C" {
    #[link_name = "calloc"]
    fn libc_calloc(n: usize, size: usize) -> *mut c_void;
    #[link_name = "free"]
    fn libc_free(p: *mut c_void);
}

/// Runs one program; panics on a finding.
pub fn run(data: &[u8]) {
    let mut input = Input { data, at: 0 };
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: Some(alloc),
        freeMemory: Some(free),
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    let mut slots: Vec<Slot> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = Vec::new();
    let mut calls = 0;
    while !input.done() && calls < 64 {
        calls += 1;
        let op = input.u8();
        // 0..=9: instantiate / free; otherwise a call on an instance.
        if op < 6 || slots.is_empty() {
            if slots.len() < 3 {
                slots.push(instantiate(op, &callbacks));
            }
            continue;
        }
        if op < 10 {
            let k = input.u8() as usize % slots.len();
            let s = slots.swap_remove(k);
            unsafe { fmi2FreeInstance(s.c) };
            continue;
        }
        let k = input.u8() as usize % slots.len();
        let f = input.u8() % CALLS;
        let before = mode_of(slots[k].c);
        let kind = slots[k].kind;
        let started = Instant::now();
        let (status, saved_mode) = call(f, &mut slots[k], &mut blobs, &mut input);
        let took = started.elapsed();
        let after = mode_of(slots[k].c);
        let what = format!("call {calls}: function {f} on a {kind:?} instance in {before:?} -> status {status}, now {after:?}");
        check_call(&what, f, kind, (before, after), status, saved_mode, took);
    }
    for s in slots {
        unsafe { fmi2FreeInstance(s.c) };
    }
}

/// A new instance of the kind `op` picks (Co-Simulation for even `op`), logging on for
/// `op` a multiple of 3.
fn instantiate(op: u8, callbacks: &fmi2CallbackFunctions) -> Slot {
    let guid = CString::new(batwing_fmu::guid()).unwrap();
    let name = CString::new("fuzz").unwrap();
    let kind_code = if op % 2 == 0 {
        FMI2_CO_SIMULATION
    } else {
        FMI2_MODEL_EXCHANGE
    };
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            kind_code,
            guid.as_ptr(),
            ptr::null(),
            callbacks,
            FMI2_FALSE,
            (op % 3 == 0) as fmi2Boolean,
        )
    };
    assert!(!c.is_null(), "fmi2Instantiate refused a valid call");
    assert_eq!(mode_of(c), Mode::Instantiated);
    let kind = if kind_code == FMI2_CO_SIMULATION {
        Kind::CoSimulation
    } else {
        Kind::ModelExchange
    };
    Slot {
        c,
        kind,
        states: Vec::new(),
    }
}

/// The checks after call `f` on an instance of `kind` that went from mode `before` to
/// `after` with `status` in `took`; `what` describes the call.
fn check_call(
    what: &str,
    f: u8,
    kind: Kind,
    (before, after): (Mode, Mode),
    status: fmi2Status,
    saved_mode: Option<Mode>,
    took: Duration,
) {
    assert!(took <= CALL_TIME_BOUND, "{what}: took {took:?}");
    assert!(
        (FMI2_OK..=FMI2_FATAL).contains(&status),
        "{what}: not an FMI status"
    );
    if before == Mode::Fatal {
        assert!(f == 5 || status == FMI2_FATAL, "{what}");
        return;
    }
    assert_ne!(status, FMI2_FATAL, "{what}: fmi2Fatal (a caught panic)");
    assert_ne!(after, Mode::Fatal, "{what}");
    if !allowed(f, kind, before) {
        assert_eq!(status, FMI2_ERROR, "{what}: not allowed in this state");
        assert_eq!(after, before, "{what}: a refused call changed the state");
        return;
    }
    let expected = match (f, status) {
        (_, FMI2_ERROR) => before,
        (2, FMI2_OK) => Mode::InitializationMode,
        (3, FMI2_OK) => match kind {
            Kind::CoSimulation => Mode::StepComplete,
            Kind::ModelExchange => Mode::EventMode,
        },
        (4, FMI2_OK) => Mode::Terminated,
        (5, FMI2_OK) => Mode::Instantiated,
        (23, FMI2_OK) => Mode::EventMode,
        (25, FMI2_OK) => Mode::ContinuousTimeMode,
        (35, FMI2_OK) => Mode::StepComplete,
        (35, FMI2_DISCARD) => Mode::StepFailed,
        (18, FMI2_OK) => saved_mode.unwrap_or(after),
        _ => before,
    };
    assert_eq!(after, expected, "{what}: expected {expected:?}");
    if status == FMI2_ERROR && f == 35 {
        assert_eq!(after, before, "{what}");
    }
}

/// Makes call `f` on `slot` with arguments from `input`; returns its status and, for
/// fmi2SetFMUstate of a state this harness saw saved, the mode it was saved in.
#[allow(
    clippy::too_many_lines,
    reason = "a dispatch table: one arm per FMI function"
)]
fn call(
    f: u8,
    slot: &mut Slot,
    blobs: &mut Vec<Vec<u8>>,
    input: &mut Input,
) -> (fmi2Status, Option<Mode>) {
    let c = slot.c;
    let n = (input.u8() % 6) as usize;
    let vrs: Vec<u32> = (0..n).map(|_| input.vr()).collect();
    let mut saved = None;
    let status = unsafe {
        match f {
            0 => {
                let cats = [
                    c"logEvents".as_ptr(),
                    c"logCalls".as_ptr(),
                    c"noSuchCategory".as_ptr(),
                ];
                let m = input.u8() as usize % 4;
                fmi2SetDebugLogging(c, (input.u8() % 2) as fmi2Boolean, m.min(3), cats.as_ptr())
            }
            1 => {
                let (start, stop) = (input.real(), input.real());
                fmi2SetupExperiment(
                    c,
                    FMI2_FALSE,
                    0.0,
                    start,
                    (input.u8() % 2) as fmi2Boolean,
                    stop,
                )
            }
            2 => fmi2EnterInitializationMode(c),
            3 => fmi2ExitInitializationMode(c),
            4 => fmi2Terminate(c),
            5 => fmi2Reset(c),
            6 => {
                let mut out = vec![0.0; n];
                fmi2GetReal(c, vrs.as_ptr(), n, out.as_mut_ptr())
            }
            7 => {
                let mut out = vec![0; n];
                fmi2GetInteger(c, vrs.as_ptr(), n, out.as_mut_ptr())
            }
            8 => {
                let mut out = vec![0; n];
                fmi2GetBoolean(c, vrs.as_ptr(), n, out.as_mut_ptr())
            }
            9 => {
                let mut out: Vec<fmi2String> = vec![ptr::null(); n];
                fmi2GetString(c, vrs.as_ptr(), n, out.as_mut_ptr())
            }
            10 => {
                let vals: Vec<f64> = (0..n).map(|_| input.real()).collect();
                fmi2SetReal(c, vrs.as_ptr(), n, vals.as_ptr())
            }
            11 => {
                let vals: Vec<i32> = (0..n).map(|_| input.u32() as i32 % 130).collect();
                fmi2SetInteger(c, vrs.as_ptr(), n, vals.as_ptr())
            }
            12 => {
                let vals: Vec<i32> = (0..n).map(|_| input.u8() as i32 - 1).collect();
                fmi2SetBoolean(c, vrs.as_ptr(), n, vals.as_ptr())
            }
            13 => {
                let vals: Vec<fmi2String> = (0..n).map(|_| c"x".as_ptr()).collect();
                fmi2SetString(c, vrs.as_ptr(), n, vals.as_ptr())
            }
            14 => {
                let mut out = vec![0.0; n];
                let dv = vec![1.0; n];
                fmi2GetDirectionalDerivative(
                    c,
                    vrs.as_ptr(),
                    n,
                    vrs.as_ptr(),
                    n,
                    dv.as_ptr(),
                    out.as_mut_ptr(),
                )
            }
            // 15, 16: type platform and version (no instance).
            15 => {
                assert!(!fmi2GetTypesPlatform().is_null());
                FMI2_OK
            }
            16 => {
                assert!(!fmi2GetVersion().is_null());
                FMI2_OK
            }
            17 => {
                let mut st: fmi2FMUstate = ptr::null_mut();
                let reuse = input.u8() % 3 == 0 && !slot.states.is_empty();
                if reuse {
                    st = slot.states[0].0;
                }
                let mode = mode_of(c);
                let r = fmi2GetFMUstate(c, &mut st);
                if r == FMI2_OK {
                    if reuse {
                        slot.states[0].1 = mode;
                    } else {
                        slot.states.push((st, mode));
                    }
                }
                r
            }
            18 => {
                if slot.states.is_empty() || input.u8() % 8 == 0 {
                    let mut bogus = 0u64;
                    fmi2SetFMUstate(c, &mut bogus as *mut u64 as fmi2FMUstate)
                } else {
                    let (st, mode) = slot.states[input.u8() as usize % slot.states.len()];
                    saved = Some(mode);
                    fmi2SetFMUstate(c, st)
                }
            }
            19 => {
                if slot.states.is_empty() {
                    let mut st: fmi2FMUstate = ptr::null_mut();
                    fmi2FreeFMUstate(c, &mut st)
                } else {
                    let j = input.u8() as usize % slot.states.len();
                    let mut st = slot.states[j].0;
                    let r = fmi2FreeFMUstate(c, &mut st);
                    if r == FMI2_OK {
                        slot.states.swap_remove(j);
                    }
                    r
                }
            }
            20 | 21 => {
                if slot.states.is_empty() {
                    let mut size = 0usize;
                    fmi2SerializedFMUstateSize(c, ptr::null_mut(), &mut size)
                } else {
                    let st = slot.states[input.u8() as usize % slot.states.len()].0;
                    let mut size = 0usize;
                    let r = fmi2SerializedFMUstateSize(c, st, &mut size);
                    if r != FMI2_OK || f == 20 {
                        r
                    } else {
                        let wrong = input.u8() % 16 == 0;
                        let n = if wrong { size + 1 } else { size };
                        let mut buf = vec![0u8; n];
                        let r = fmi2SerializeFMUstate(c, st, buf.as_mut_ptr() as *mut fmi2Byte, n);
                        if r == FMI2_OK && blobs.len() < 8 {
                            blobs.push(buf);
                        }
                        r
                    }
                }
            }
            22 => {
                let bytes = state_bytes(blobs, input);
                let mut st: fmi2FMUstate = ptr::null_mut();
                let r = fmi2DeSerializeFMUstate(
                    c,
                    bytes.as_ptr() as *const fmi2Byte,
                    bytes.len(),
                    &mut st,
                );
                if r == FMI2_OK {
                    slot.states.push((st, mode_of_bytes(&bytes)));
                }
                r
            }
            23 => fmi2EnterEventMode(c),
            24 => {
                let mut info = std::mem::zeroed::<fmi2EventInfo>();
                fmi2NewDiscreteStates(c, &mut info)
            }
            25 => fmi2EnterContinuousTimeMode(c),
            26 => {
                let (mut e, mut t) = (0, 0);
                fmi2CompletedIntegratorStep(c, FMI2_TRUE, &mut e, &mut t)
            }
            27 => fmi2SetTime(c, input.real()),
            28 => {
                let nx = if input.u8() % 8 == 0 { n } else { 8 };
                let x: Vec<f64> = (0..nx).map(|_| input.real()).collect();
                fmi2SetContinuousStates(c, x.as_ptr(), nx)
            }
            29 | 31 => {
                let nx = if input.u8() % 8 == 0 { n } else { 8 };
                let mut x = vec![0.0; nx];
                if f == 29 {
                    fmi2GetDerivatives(c, x.as_mut_ptr(), nx)
                } else {
                    fmi2GetContinuousStates(c, x.as_mut_ptr(), nx)
                }
            }
            30 => {
                let mut x = vec![0.0; n];
                fmi2GetEventIndicators(c, x.as_mut_ptr(), n)
            }
            32 => {
                let mut x = vec![0.0; 8];
                fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), 8)
            }
            33 => {
                let order = vec![1; n];
                let v = vec![0.0; n];
                fmi2SetRealInputDerivatives(c, vrs.as_ptr(), n, order.as_ptr(), v.as_ptr())
            }
            34 => {
                let order = vec![1; n];
                let mut v = vec![0.0; n];
                fmi2GetRealOutputDerivatives(c, vrs.as_ptr(), n, order.as_ptr(), v.as_mut_ptr())
            }
            35 => {
                // Mostly at the FMU's own time, which the host knows from its steps.
                let inst = &*(c as *const Instance);
                let t = if input.u8() % 8 == 0 {
                    input.real()
                } else {
                    inst.sim.time
                };
                fmi2DoStep(c, t, input.step(), FMI2_TRUE)
            }
            36 => fmi2CancelStep(c),
            37 => {
                let mut v = 0;
                fmi2GetStatus(c, FMI2_DO_STEP_STATUS, &mut v)
            }
            38 => {
                // Unowned states are refused wherever they come from.
                let mut junk = [0u8; 64];
                let mut st = junk.as_mut_ptr() as fmi2FMUstate;
                fmi2FreeFMUstate(c, &mut st)
            }
            39 => {
                let mut v = 0.0;
                fmi2GetRealStatus(c, (input.u8() % 5) as i32, &mut v)
            }
            40 => {
                let mut v = 0;
                fmi2GetIntegerStatus(c, (input.u8() % 5) as i32, &mut v)
            }
            _ => {
                let mut v = 0;
                fmi2GetBooleanStatus(c, (input.u8() % 5) as i32, &mut v)
            }
        }
    };
    (status, saved)
}

/// The mode a serialised state claims (its first field after the header), for the
/// harness's expectation of fmi2SetFMUstate.
fn mode_of_bytes(bytes: &[u8]) -> Mode {
    use Mode::*;
    match bytes.get(12) {
        Some(0) => Instantiated,
        Some(1) => InitializationMode,
        Some(2) => StepComplete,
        Some(3) => StepFailed,
        Some(4) => EventMode,
        Some(5) => ContinuousTimeMode,
        Some(6) => Terminated,
        _ => Fatal,
    }
}

/// State bytes for fmi2DeSerializeFMUstate: a saved state as it is, mutated (bits flipped,
/// bytes set, cut or extended), or made up behind a valid header.
fn state_bytes(blobs: &[Vec<u8>], input: &mut Input) -> Vec<u8> {
    let how = input.u8();
    let mut b = if blobs.is_empty() || how % 4 == 0 {
        let mut b = b"BATWING\0".to_vec();
        b.extend_from_slice(&1u32.to_le_bytes());
        let n = input.u8() as usize * 2;
        b.extend((0..n).map(|_| input.u8()));
        b
    } else {
        blobs[input.u8() as usize % blobs.len()].clone()
    };
    let edits = input.u8() % 4;
    for _ in 0..edits {
        if b.is_empty() {
            break;
        }
        let at = input.u32() as usize % b.len();
        match input.u8() % 5 {
            0 => b[at] ^= 1 << (input.u8() % 8),
            1 => b[at] = input.u8(),
            2 => b.truncate(at),
            3 => b.push(input.u8()),
            _ => {
                // Overwrite 8 bytes with a real (a field of the state).
                let v = input.real().to_le_bytes();
                for (j, x) in v.iter().enumerate() {
                    if let Some(y) = b.get_mut(at + j) {
                        *y = *x;
                    }
                }
            }
        }
    }
    b
}

/// An input that makes `calls` in order on one new instance of `kind` (for hand-written
/// regression programs).
pub fn program(kind: Kind, calls: &[&[u8]]) -> Vec<u8> {
    let mut p = vec![if kind == Kind::CoSimulation { 0 } else { 1 }];
    for c in calls {
        p.push(10);
        p.push(0);
        p.extend_from_slice(c);
    }
    p
}
