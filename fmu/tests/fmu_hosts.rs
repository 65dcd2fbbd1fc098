//! BatWing.fmu under hosts that bend the rules, through the `fmi` importer: a Model Exchange
//! host that never calls fmi2CompletedIntegratorStep still reads the wingbeat averages; a
//! serialised state whose times disagree is refused with a message naming the time; and
//! every single-bit flip of a real CS and ME state is refused or restores a state within
//! every declared range, with consistent times and no hang.

mod common;

use std::sync::{Mutex, Once};

use batwing_fmi::fmi2::Mode;
use batwing_fmi::variable::VarType;
use batwing_fmu::variables::variables;
use batwing_fmu::Snapshot;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{
    CoSimulation, Common, Instance as Host, InstanceCS, InstanceME, ModelExchange,
};
use fmi::fmi2::Fmi2Error;
use fmi::traits::{FmiInstance, FmiStatus, InstanceTag};

use common::{fmu, vr, within};

/// Communication and integration step of every run here, s.
const H: f64 = 1e-3;

/// Flapping frequency of the averaging runs, Hz: its wingbeats end inside the 1 ms steps.
const FREQUENCY: f64 = 7.3;

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu()).expect("import BatWing.fmu")
}

/// The messages the FMU logged, as (instance name, message), caught from the importer's
/// logger (which forwards them to the `log` crate).
static MESSAGES: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata<'_>) -> bool {
        true
    }
    fn log(&self, record: &log::Record<'_>) {
        if record.module_path() == Some("logger") {
            let m = (record.target().to_string(), record.args().to_string());
            MESSAGES.lock().unwrap().push(m);
        }
    }
    fn flush(&self) {}
}

/// The last message the instance `name` logged.
fn last_message(name: &str) -> String {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        log::set_logger(&Capture).expect("one logger");
        log::set_max_level(log::LevelFilter::Trace);
    });
    let all = MESSAGES.lock().unwrap();
    all.iter()
        .rev()
        .find(|(n, _)| n == name)
        .map(|(_, m)| m.clone())
        .unwrap_or_default()
}

fn started_cs(imp: &Fmi2Import, name: &str, stop: Option<f64>) -> InstanceCS {
    last_message(name);
    let mut inst = imp.instantiate_cs(name, false, false).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, stop).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    inst
}

fn started_me(imp: &Fmi2Import, name: &str) -> (InstanceME, [f64; 8]) {
    last_message(name);
    common::started_me(imp, name, false)
}

fn derivatives(inst: &mut InstanceME, t: f64, x: &[f64; 8]) -> [f64; 8] {
    ModelExchange::set_time(inst, t).unwrap();
    ModelExchange::set_continuous_states(inst, x).unwrap();
    let mut dx = [0.0; 8];
    ModelExchange::get_derivatives(inst, &mut dx).unwrap();
    dx
}

/// One classic RK4 step of the host from (t, x): leaves the FMU at the step's end.
fn rk4_step(inst: &mut InstanceME, t: f64, x: &mut [f64; 8]) {
    let at = |x: &[f64; 8], k: &[f64; 8], c: f64| std::array::from_fn(|i| x[i] + c * k[i]);
    let k1 = derivatives(inst, t, x);
    let k2 = derivatives(inst, t + H / 2.0, &at(x, &k1, H / 2.0));
    let k3 = derivatives(inst, t + H / 2.0, &at(x, &k2, H / 2.0));
    let k4 = derivatives(inst, t + H, &at(x, &k3, H));
    for i in 0..8 {
        x[i] += H / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    ModelExchange::set_time(inst, t + H).unwrap();
    ModelExchange::set_continuous_states(inst, x).unwrap();
}

/// How an ME host of [`me_averages`] treats the FMU.
#[derive(Clone, Copy, PartialEq)]
enum MeHost {
    /// Calls fmi2CompletedIntegratorStep after every step.
    Completes,
    /// Calls it, and also reads the averages at a trial point inside every step.
    CompletesAndReadsTrials,
    /// Never calls it.
    Never,
}

/// [mean_positive_power, cost_of_transport] read every `read_every` steps of an ME run of
/// 400 RK4 steps by a host that treats the FMU as `host` says.
fn me_averages(imp: &Fmi2Import, name: &str, host: MeHost, read_every: usize) -> Vec<[f64; 2]> {
    let (mut inst, mut x) = started_me(imp, name);
    inst.set_real(&[vr("frequency")], &[FREQUENCY]).unwrap();
    let vrs = [vr("mean_positive_power"), vr("cost_of_transport")];
    let mut reads = Vec::new();
    for k in 0..400 {
        let t = k as f64 * H;
        if host == MeHost::CompletesAndReadsTrials {
            let dx = derivatives(&mut inst, t, &x);
            let trial: [f64; 8] = std::array::from_fn(|i| x[i] + 0.7 * H * dx[i]);
            ModelExchange::set_time(&mut inst, t + 0.7 * H).unwrap();
            ModelExchange::set_continuous_states(&mut inst, &trial).unwrap();
            inst.get_real(&vrs, &mut [0.0; 2]).unwrap();
        }
        rk4_step(&mut inst, t, &mut x);
        if host != MeHost::Never {
            let (mut e, mut s) = (false, false);
            ModelExchange::completed_integrator_step(&mut inst, true, &mut e, &mut s).unwrap();
        }
        if (k + 1) % read_every == 0 {
            let mut v = [0.0; 2];
            inst.get_real(&vrs, &mut v).unwrap();
            reads.push(v);
        }
    }
    reads
}

#[test]
fn model_exchange_averages_do_not_need_completed_integrator_step() {
    let imp = import();
    // 0.4 s at 7.3 Hz: two complete wingbeats.
    let with = me_averages(&imp, "me-cis", MeHost::Completes, 1);
    let without = me_averages(&imp, "me-no-cis", MeHost::Never, 1);
    let last = *with.last().unwrap();
    assert!(
        last[0] > 0.0 && last[1] > 0.0,
        "averages after 2 wingbeats: {last:?}"
    );
    // Read after every step, the host that never calls it reads what the one that does reads.
    assert!(
        without == with,
        "averages without fmi2CompletedIntegratorStep: {:?}, with: {last:?}",
        without.last().unwrap()
    );
    // A host that calls it reads its completed steps' averages, whatever else it reads.
    let trials = me_averages(&imp, "me-trials", MeHost::CompletesAndReadsTrials, 1);
    assert!(trials == with, "reads at trial points changed the averages");
    // Read every 5 ms (an output grid coarser than the steps): the wingbeat boundaries are
    // found between the reads, so the averages agree to the interpolation error.
    let sparse = *me_averages(&imp, "me-sparse", MeHost::Never, 5)
        .last()
        .unwrap();
    for i in 0..2 {
        let rel = (sparse[i] - last[i]).abs() / last[i];
        assert!(rel < 1e-2, "read every 5 ms: {sparse:?} vs {last:?}");
    }
    // The CS run of the same RK4 steps reads the same averages.
    let mut cs = started_cs(&imp, "cs-averages", None);
    cs.set_real(&[vr("frequency")], &[FREQUENCY]).unwrap();
    for k in 0..400 {
        cs.do_step(k as f64 * H, H, true).unwrap();
    }
    let mut v = [0.0; 2];
    cs.get_real(
        &[vr("mean_positive_power"), vr("cost_of_transport")],
        &mut v,
    )
    .unwrap();
    for i in 0..2 {
        assert!(
            (v[i] - last[i]).abs() <= 1e-9 * last[i],
            "CS {v:?} vs ME {last:?}"
        );
    }
}

/// A serialised CS state after ten 1 ms steps and where its three copies of the time
/// 0.010000000000000002 s start: the time, the last step's time, the last successful time.
fn ten_steps(imp: &Fmi2Import, name: &str, stop: Option<f64>) -> (InstanceCS, Vec<u8>, [usize; 3]) {
    let mut inst = started_cs(imp, name, stop);
    let mut t = 0.0;
    for _ in 0..10 {
        inst.do_step(t, H, true).unwrap();
        t += H;
    }
    assert_eq!(t, 0.010000000000000002);
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    let pat = t.to_le_bytes();
    let at: Vec<usize> = (0..=bytes.len() - 8)
        .filter(|&k| bytes[k..k + 8] == pat)
        .collect();
    assert_eq!(at.len(), 3, "time, last_step.0, last_successful_time");
    (inst, bytes, [at[0], at[1], at[2]])
}

/// `bytes` with bit `bit` of the f64 at `at` flipped, and that f64's new value.
fn flipped(bytes: &[u8], at: usize, bit: u32) -> (Vec<u8>, f64) {
    let mut b = bytes.to_vec();
    let v = f64::from_le_bytes(b[at..at + 8].try_into().unwrap());
    let v = f64::from_bits(v.to_bits() ^ (1 << bit));
    b[at..at + 8].copy_from_slice(&v.to_le_bytes());
    (b, v)
}

/// Checks that fmi2DeSerializeFMUstate refuses `bytes` with a message containing each of
/// `says`, and that fmi2SetFMUstate's check (`Instance::restore`) refuses it too.
fn refused(inst: &mut InstanceCS, name: &str, bytes: &[u8], says: &[&str]) {
    let r = inst.deserialize_fmu_state(bytes);
    assert!(
        matches!(r, Err(Fmi2Error::Error)),
        "accepted or not an fmi2Error: {says:?}"
    );
    let m = last_message(name);
    for s in says {
        assert!(m.contains(s), "the message {m:?} does not say {s:?}");
    }
    let snap = Snapshot::from_bytes(bytes).expect("decodes");
    let mut other = batwing_fmu::Instance::new(
        batwing_fmi::Kind::CoSimulation,
        batwing_fmi::fmi2::Logger::new(None, "restore", false),
    );
    let e = other.restore(&snap).expect_err("restore").to_string();
    assert_eq!(
        format!("{e}"),
        m.trim_start_matches("fmi2DeSerializeFMUstate: ")
    );
}

#[test]
fn restored_states_whose_times_disagree_are_refused() {
    let imp = import();
    let name = "times";
    let (mut inst, bytes, [time, last_step, last]) = ten_steps(&imp, name, None);
    // A negative time (the sign bit).
    let (b, v) = flipped(&bytes, time, 63);
    assert_eq!(v, -0.010000000000000002);
    refused(
        &mut inst,
        name,
        &b,
        &["time = -0.01", "not before the start time 0 s"],
    );
    // A time no step can advance (the top exponent bit: 1.8e306 s).
    let (b, v) = flipped(&bytes, time, 62);
    assert!(v > 1e306);
    refused(
        &mut inst,
        name,
        &b,
        &[
            "time = 1.7976931348623163e306",
            "a step of 0.001 s advances it",
        ],
    );
    // A time 2^-29 s short of the last successful time: the host resuming at the last
    // successful time would have its next DoStep refused.
    let (b, v) = flipped(&bytes, time, 30);
    assert_eq!(v, 0.009999998137354853);
    refused(&mut inst, name, &b, &["last_successful_time: 0.010000000000000002 s differs from the time 0.009999998137354853 s"]);
    // The last successful time flipped instead: one ulp off, or beyond any step.
    let (b, _) = flipped(&bytes, last, 0);
    refused(
        &mut inst,
        name,
        &b,
        &["last_successful_time: 0.010000000000000004 s differs"],
    );
    let (b, _) = flipped(&bytes, last, 62);
    refused(
        &mut inst,
        name,
        &b,
        &[
            "last_successful_time = 1.7976931348623163e306",
            "advances it",
        ],
    );
    // The time of the last step.
    let (b, _) = flipped(&bytes, last_step, 0);
    refused(
        &mut inst,
        name,
        &b,
        &["last_step: at 0.010000000000000004 s differs from the time"],
    );
    // Past the stop time (the time 0.04 s with a stop time of 0.02 s).
    let name = "times-stop";
    let (mut inst, bytes, [time, _, _]) = ten_steps(&imp, name, Some(0.02));
    let (b, _) = flipped(&bytes, time, 53);
    refused(&mut inst, name, &b, &["past the stop time 0.02 s"]);
    // Not finite: a state at 1 s (exponent 0x3ff) whose top exponent bit makes it +inf.
    let name = "times-inf";
    let mut inst = started_cs(&imp, name, None);
    inst.do_step(0.0, 1.0, true).unwrap();
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    // Where the time is: the one place that changes when the time does.
    let mut marked = Snapshot::from_bytes(&bytes).unwrap();
    assert_eq!(marked.sim.time, 1.0);
    marked.sim.time = 1.2345;
    let other = marked.to_bytes();
    let at = (0..bytes.len()).find(|&k| bytes[k] != other[k]).unwrap();
    assert_eq!(bytes[at..at + 8], 1.0f64.to_le_bytes());
    let (b, v) = flipped(&bytes, at, 62);
    assert_eq!(v, f64::INFINITY);
    refused(&mut inst, name, &b, &["time = inf is out of range: finite"]);
    // The unflipped state is taken, and the host resumes at the last successful time.
    let s = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&s).ok().unwrap();
    let t = inst.last_successful_time().unwrap();
    inst.do_step(t, H, true)
        .expect("a step from the last successful time");
}

/// What is wrong with a restored state, if anything: a parameter or input outside its
/// declared min/max (read back through fmi2GetReal and fmi2GetInteger), or times that
/// disagree (read from the decoded bytes): not finite, before the start time, too large for
/// a sub-step to advance, before initialisation other than the start time, in
/// Co-Simulation a last successful time or last step other than the time, or past the stop
/// time.
fn fault(inst: &mut impl Common, bytes: &[u8], cs: bool) -> Option<String> {
    for v in variables()
        .iter()
        .filter(|v| v.min.is_some() || v.max.is_some())
    {
        let value = match v.ty {
            VarType::Real => {
                let mut x = [0.0];
                inst.get_real(&[v.vr], &mut x).ok()?;
                x[0]
            }
            VarType::Integer => {
                let mut x = [0];
                inst.get_integer(&[v.vr], &mut x).ok()?;
                f64::from(x[0])
            }
            VarType::Boolean => continue,
        };
        let (lo, hi) = (v.min.unwrap_or(f64::MIN), v.max.unwrap_or(f64::MAX));
        if !(lo..=hi).contains(&value) {
            return Some(format!("{} = {value} outside [{lo}, {hi}]", v.name));
        }
    }
    let snap = Snapshot::from_bytes(bytes).expect("an accepted state decodes");
    let (s, start) = (&snap.sim, snap.start_time);
    let (t, last) = (s.time, s.last_successful_time);
    let h = snap.config.step_size;
    let ok = |x: f64| x.is_finite() && x >= start && x + h > x;
    let before = matches!(snap.mode, Mode::Instantiated | Mode::InitializationMode);
    let past_stop = snap
        .stop_time
        .is_some_and(|stop| t > stop + 1e-9 * stop.abs().max(1.0));
    let bad = !ok(t)
        || !ok(last)
        || (before && (t != start || last != start))
        || (cs && (last != t || s.last_step.0 != t || past_stop));
    bad.then(|| {
        format!(
            "times: {t} s, last successful {last} s, last step {} s, start {start} s, stop {:?}",
            s.last_step.0, snap.stop_time
        )
    })
}

/// A serialised CS state after 150 ms (past the first wingbeat boundary), stop time 1 s.
fn cs_state(imp: &Fmi2Import, name: &str) -> (InstanceCS, Vec<u8>) {
    let mut inst = started_cs(imp, name, Some(1.0));
    for k in 0..150 {
        inst.do_step(k as f64 * H, H, true).unwrap();
    }
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    (inst, bytes)
}

/// A serialised ME state after 150 RK4 steps of 1 ms with completed steps.
fn me_state(imp: &Fmi2Import, name: &str) -> (InstanceME, Vec<u8>) {
    let (mut inst, mut x) = started_me(imp, name);
    for k in 0..150 {
        rk4_step(&mut inst, k as f64 * H, &mut x);
        let (mut e, mut s) = (false, false);
        ModelExchange::completed_integrator_step(&mut inst, true, &mut e, &mut s).unwrap();
    }
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    (inst, bytes)
}

/// Flips every bit of the state `bytes` of `inst` (a CS state when `cs`) whose index is
/// `part` modulo `parts`: each flipped state is refused with fmi2Error, or it restores, has
/// no [`fault`], and `go_on` goes on from it. Returns (flips, refused).
fn flip_bits<Tag: InstanceTag>(
    inst: &mut Host<Tag>,
    bytes: &[u8],
    cs: bool,
    (part, parts): (usize, usize),
    go_on: impl Fn(&mut Host<Tag>, &Snapshot) -> Result<(), String>,
) -> (usize, usize)
where
    Host<Tag>: Common,
{
    let base = inst
        .deserialize_fmu_state(bytes)
        .expect("the unflipped state");
    let (mut flips, mut refusals) = (0, 0);
    let what = if cs { "CS" } else { "ME" };
    for bit in (0..bytes.len() * 8).filter(|b| b % parts == part) {
        let mut b = bytes.to_vec();
        b[bit / 8] ^= 1 << (bit % 8);
        flips += 1;
        match inst.deserialize_fmu_state(&b) {
            Err(Fmi2Error::Error) => refusals += 1,
            Err(e) => panic!("{what} bit {bit}: {e:?}"),
            Ok(s) => {
                inst.set_fmu_state(&s)
                    .ok()
                    .unwrap_or_else(|e| panic!("{what} bit {bit}: set {e:?}"));
                if let Some(f) = fault(inst, &b, cs) {
                    panic!("{what} bit {bit} accepted: {f}");
                }
                let snap = Snapshot::from_bytes(&b).unwrap();
                go_on(inst, &snap).unwrap_or_else(|e| panic!("{what} bit {bit}: {e}"));
                inst.set_fmu_state(&base)
                    .ok()
                    .expect("back to the unflipped state");
            }
        }
    }
    (flips, refusals)
}

/// CS: a DoStep of up to 1 ms from the last successful time is taken (or discarded when
/// the flipped state diverges), never refused.
fn cs_goes_on(inst: &mut InstanceCS, snap: &Snapshot) -> Result<(), String> {
    if snap.mode != Mode::StepComplete {
        return Ok(());
    }
    let t = inst.last_successful_time().map_err(|e| format!("{e:?}"))?;
    let h = snap.stop_time.map_or(H, |stop| H.min(stop - t));
    if h <= 0.0 {
        return Ok(());
    }
    match inst.do_step(t, h, true) {
        Ok(_) | Err(Fmi2Error::Discard) => Ok(()),
        Err(e) => Err(format!("DoStep({t}, {h}): {e:?}")),
    }
}

/// ME: fmi2SetTime at the state's own time is taken; the derivatives are finite or
/// discarded.
fn me_goes_on(inst: &mut InstanceME, snap: &Snapshot) -> Result<(), String> {
    if !matches!(snap.mode, Mode::EventMode | Mode::ContinuousTimeMode) {
        return Ok(());
    }
    ModelExchange::set_time(inst, snap.sim.time).map_err(|e| format!("SetTime: {e:?}"))?;
    let mut dx = [0.0; 8];
    match ModelExchange::get_derivatives(inst, &mut dx) {
        Ok(_) | Err(Fmi2Error::Discard) => Ok(()),
        Err(e) => Err(format!("GetDerivatives: {e:?}")),
    }
}

#[test]
fn every_single_bit_flip_of_a_state_is_refused_or_consistent() {
    let t0 = std::time::Instant::now();
    let counts = within(60, "every bit of a CS and an ME state", || {
        // Two threads, each with its own import and instances, take every other bit.
        let threads: Vec<_> = (0..2)
            .map(|part| {
                std::thread::spawn(move || {
                    let imp = import();
                    let (mut cs, bytes) = cs_state(&imp, &format!("flips-cs-{part}"));
                    let c = flip_bits(&mut cs, &bytes, true, (part, 2), cs_goes_on);
                    let (mut me, bytes) = me_state(&imp, &format!("flips-me-{part}"));
                    let m = flip_bits(&mut me, &bytes, false, (part, 2), me_goes_on);
                    [c, m]
                })
            })
            .collect();
        let mut total = [(0, 0); 2];
        for t in threads {
            for (sum, (f, r)) in total.iter_mut().zip(t.join().expect("no panic")) {
                sum.0 += f;
                sum.1 += r;
            }
        }
        total
    });
    println!(
        "CS: {} flips, {} refused; ME: {} flips, {} refused; {:.1} s",
        counts[0].0,
        counts[0].1,
        counts[1].0,
        counts[1].1,
        t0.elapsed().as_secs_f64()
    );
    assert!(counts.iter().all(|&(f, r)| f > 4000 && r > 0));
}

#[test]
fn set_time_refuses_a_time_the_instance_could_not_hold() {
    let imp = import();
    let name = "set-time";
    let (mut inst, _) = started_me(&imp, name);
    for (t, says) in [
        (
            -1e-3,
            "time = -0.001 is out of range: not before the start time 0 s",
        ),
        (
            1e300,
            "time = 1e300 is out of range: small enough that a step of 0.001 s advances it",
        ),
        (f64::NAN, "time = NaN is out of range: finite"),
    ] {
        assert!(
            ModelExchange::set_time(&mut inst, t).is_err(),
            "fmi2SetTime({t})"
        );
        let m = last_message(name);
        assert!(m.contains(says), "{m:?} does not say {says:?}");
    }
    ModelExchange::set_time(&mut inst, 1e6).expect("a time far ahead that a step advances");
}
