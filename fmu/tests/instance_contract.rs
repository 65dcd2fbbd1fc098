//! One FMU instance through its Rust API, without the C layer: the FMI 2.0 state machine,
//! the log categories, the refusals of bad arguments (which change nothing), the state
//! snapshot and its byte form. The FMI-level tests (fmu_import, fmu_hardening) go through
//! the exported C functions; this pins what each call does to the instance.

use batwing_fmi::fmi2::{Logger, Mode};
use batwing_fmi::log_categories::LOG_CATEGORIES;
use batwing_fmi::variable::VarType;
use batwing_fmi::Kind;
use batwing_fmu::variables::by_name;
use batwing_fmu::{Instance, Snapshot, STATE_TAG as STATE_MAGIC, STATE_VERSION};

fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn instance(kind: Kind) -> Instance {
    Instance::new(kind, Logger::new(None, "test", false))
}

fn get(i: &mut Instance, name: &str) -> f64 {
    let ty = by_name(name).unwrap().ty;
    let mut out = [f64::NAN];
    i.get(ty, &[vr(name)], &mut out).unwrap();
    out[0]
}

#[test]
fn log_categories_follow_logging_on_and_set_debug_logging() {
    let names: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names,
        [
            "logEvents",
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusError",
            "logStatusFatal",
            "logCalls",
            "logAll"
        ]
    );
    // Without loggingOn only the warning, discard, error and fatal categories are on.
    let quiet = Logger::new(None, "q", false);
    let on: Vec<bool> = names[..6].iter().map(|n| quiet.enabled(n)).collect();
    assert_eq!(on, [false, true, true, true, true, false]);
    assert!(!quiet.calls_enabled());
    assert!(!quiet.enabled("noSuchCategory"));
    let mut l = Logger::new(None, "l", true);
    assert!(names[..6].iter().all(|n| l.enabled(n)) && l.calls_enabled());
    l.set(false, &[]).unwrap();
    assert!(
        names[..6].iter().all(|n| !l.enabled(n)),
        "no categories: all"
    );
    l.set(true, &["logCalls".into()]).unwrap();
    assert!(l.calls_enabled() && !l.enabled("logEvents"));
    l.set(true, &["logAll".into()]).unwrap();
    assert!(names[..6].iter().all(|n| l.enabled(n)));
    l.set(false, &["logStatusError".into()]).unwrap();
    assert!(!l.enabled("logStatusError") && l.enabled("logStatusFatal"));
    let e = l.set(true, &["logNothing".into()]).unwrap_err().to_string();
    assert!(e.contains("logNothing"), "{e}");
    // Logging without host callbacks is a no-op, not a crash.
    l.log(0, "logEvents", "nobody listens");
}

#[test]
fn the_state_machine_goes_through_the_fmi_modes() {
    for (kind, running) in [
        (Kind::CoSimulation, Mode::StepComplete),
        (Kind::ModelExchange, Mode::EventMode),
    ] {
        let mut i = instance(kind);
        assert_eq!(i.mode, Mode::Instantiated);
        i.setup_experiment(0.25, Some(2.0)).unwrap();
        assert_eq!((i.start_time, i.stop_time), (0.25, Some(2.0)));
        assert_eq!(i.sim.time, 0.25);
        i.enter_initialization().unwrap();
        assert_eq!(i.mode, Mode::InitializationMode);
        i.exit_initialization().unwrap();
        assert_eq!(i.mode, running, "{}", kind.name());
        i.terminate().unwrap();
        assert_eq!(i.mode, Mode::Terminated);
        i.reset();
        assert_eq!(i.mode, Mode::Instantiated);
        assert_eq!((i.start_time, i.stop_time), (0.0, None));
        assert_eq!(
            get(&mut i, "frequency"),
            8.0,
            "reset restores the start values"
        );
    }
    assert_eq!(Kind::CoSimulation.name(), "Co-Simulation");
    assert_eq!(Kind::ModelExchange.name(), "Model Exchange");
}

#[test]
fn bad_experiment_and_step_arguments_are_refused_and_change_nothing() {
    let mut i = instance(Kind::CoSimulation);
    assert!(i.setup_experiment(f64::NAN, None).is_err());
    assert!(
        i.setup_experiment(1.0, Some(0.5)).is_err(),
        "stop before start"
    );
    assert!(i.setup_experiment(1.0, Some(f64::INFINITY)).is_err());
    i.setup_experiment(0.0, Some(0.01)).unwrap();
    i.enter_initialization().unwrap();
    i.exit_initialization().unwrap();
    for (current, h) in [
        (0.0, 0.0),
        (0.0, -1e-3),
        (0.0, f64::NAN),
        (0.1, 1e-3), // not the FMU's time
        (f64::NAN, 1e-3),
        (0.0, 0.02), // beyond the stop time
    ] {
        let before = i.snapshot();
        assert!(i.do_step(current, h).is_err(), "do_step({current}, {h})");
        assert_eq!(i.snapshot(), before);
    }
    // A step past the stop time names the end it would reach.
    let e = i.do_step(0.0, 0.03).unwrap_err().to_string();
    assert!(e.contains("= 0.03 ") && e.contains("stopTime 0.01"), "{e}");
    // A current time a rounding error off the FMU's time is its time; the stop time is
    // reached within rounding too.
    i.do_step(1e-12, 0.004).unwrap();
    i.do_step(0.004, 0.006 + 1e-12).unwrap();
    assert!((i.sim.time - 0.01).abs() < 1e-11);
    assert_eq!(i.mode, Mode::StepComplete);
}

#[test]
fn settings_inputs_and_outputs_are_set_only_when_allowed() {
    let mut i = instance(Kind::CoSimulation);
    let real = VarType::Real;
    // Before initialisation a parameter and an input are set.
    i.set(real, &[vr("total_mass"), vr("frequency")], &[0.04, 9.0])
        .unwrap();
    assert_eq!(get(&mut i, "total_mass"), 0.04);
    assert_eq!(get(&mut i, "frequency"), 9.0);
    // A refused value anywhere in the call changes nothing.
    assert!(i
        .set(real, &[vr("frequency"), vr("total_mass")], &[10.0, -1.0])
        .is_err());
    assert_eq!(get(&mut i, "frequency"), 9.0);
    // Outputs never; an unknown reference or the wrong type is refused.
    assert!(i.set(real, &[vr("lift")], &[1.0]).is_err());
    assert!(i.set(real, &[9999], &[1.0]).is_err());
    assert!(i
        .set(VarType::Integer, &[vr("total_mass")], &[1.0])
        .is_err());
    i.enter_initialization().unwrap();
    i.exit_initialization().unwrap();
    // After initialisation parameters are fixed, inputs still change the command.
    let e = i
        .set(real, &[vr("total_mass")], &[0.05])
        .unwrap_err()
        .to_string();
    assert!(e.contains("total_mass"), "{e}");
    i.set(real, &[vr("frequency")], &[11.0]).unwrap();
    assert_eq!(i.sim.inputs.command.frequency_hz, 11.0);
    assert_eq!(
        i.inputs.command.frequency_hz, 9.0,
        "the start value stays for a reset"
    );
    // An input that would make the command invalid is refused.
    assert!(i.set(real, &[vr("frequency")], &[150.0]).is_err());
    assert_eq!(i.sim.inputs.command.frequency_hz, 11.0);
}

#[test]
fn model_exchange_states_time_and_derivatives() {
    let mut i = instance(Kind::ModelExchange);
    i.enter_initialization().unwrap();
    i.exit_initialization().unwrap();
    let n = batwing_fmu::sim::STATE_NAMES.len();
    let x: Vec<f64> = (0..n).map(|k| 0.1 * k as f64).collect();
    i.set_states(&x).unwrap();
    let mut back = vec![0.0; n];
    i.get_states(&mut back).unwrap();
    assert_eq!(back, x);
    assert!(i.set_states(&x[..n - 1]).is_err(), "wrong length");
    let mut bad = x.clone();
    bad[2] = f64::NAN;
    assert!(i.set_states(&bad).is_err());
    i.get_states(&mut back).unwrap();
    assert_eq!(back, x, "a refused state changes nothing");
    i.set_time(0.5).unwrap();
    assert_eq!(i.sim.time, 0.5);
    assert!(i.set_time(f64::INFINITY).is_err());
    assert_eq!(i.sim.time, 0.5);
    let mut dx = vec![0.0; n];
    i.get_derivatives(&mut dx).unwrap();
    // dX/dt = Ẋ, dψ/dt = 2πf (state order X, Z, θ, Ẋ, Ż, θ̇, ψ, ∫P⁺).
    assert_eq!(dx[0], x[3]);
    assert!((dx[6] - std::f64::consts::TAU * 8.0).abs() < 1e-12);
    assert!(i.get_derivatives(&mut dx[..3]).is_err());
}

#[test]
fn a_snapshot_restores_exactly_and_its_bytes_are_checked() {
    let mut i = instance(Kind::CoSimulation);
    i.enter_initialization().unwrap();
    i.exit_initialization().unwrap();
    for _ in 0..5 {
        let t = i.sim.time;
        i.do_step(t, 0.01).unwrap();
    }
    let snap = i.snapshot();
    let bytes = snap.to_bytes();
    assert_eq!(&bytes[..8], STATE_MAGIC);
    assert_eq!(bytes[8..12], STATE_VERSION.to_le_bytes());
    assert_eq!(Snapshot::from_bytes(&bytes).unwrap(), snap);
    let t = i.sim.time;
    i.do_step(t, 0.01).unwrap();
    let after = i.snapshot();
    i.restore(&snap).unwrap();
    assert_eq!(i.snapshot(), snap);
    let t = i.sim.time;
    i.do_step(t, 0.01).unwrap();
    assert_eq!(
        i.snapshot(),
        after,
        "a restored instance steps as the original did"
    );
    // Byte forms that are not a state of this version are refused with the reason.
    let refuse = |b: &[u8], why: &str| {
        let e = Snapshot::from_bytes(b).unwrap_err().to_string();
        assert!(e.contains(why), "{why}: {e}");
    };
    refuse(&bytes[..11], "too short");
    let mut tag = bytes.clone();
    tag[0] = b'X';
    refuse(&tag, "tag");
    let mut version = bytes.clone();
    version[8] = 9;
    refuse(&version, "version 9");
    let mut long = bytes.clone();
    long.push(0);
    refuse(&long, "1 bytes too many");
    refuse(&bytes[..bytes.len() - 3], "decode");
    // A Co-Simulation state is refused by a Model Exchange instance.
    let mut me = instance(Kind::ModelExchange);
    let e = me.restore(&snap).unwrap_err().to_string();
    assert!(e.contains("mode"), "{e}");
    assert_eq!(me.mode, Mode::Instantiated);
}

fn refusal(edit: impl FnOnce(&mut Snapshot)) -> String {
    let mut inst = instance(Kind::CoSimulation);
    inst.mode = Mode::InitializationMode;
    inst.exit_initialization().unwrap();
    let mut snap = inst.snapshot();
    snap.validate(Kind::CoSimulation)
        .expect("a state the FMU saved is valid");
    edit(&mut snap);
    let bytes = snap.to_bytes();
    let back = Snapshot::from_bytes(&bytes).unwrap();
    let before = inst.snapshot();
    let e = inst.restore(&back).unwrap_err().to_string();
    assert_eq!(
        inst.snapshot(),
        before,
        "a refused state changed the instance"
    );
    e
}

#[test]
fn a_refused_state_names_the_field() {
    for bad in [0.0, 1e-300, 2.9e-42] {
        let e = refusal(|s| s.config.step_size = bad);
        assert!(e.contains("config") && e.contains("step_size"), "{e}");
    }
    for bad in [0, 1, 3, 66, 200, 1 << 40] {
        let e = refusal(|s| s.config.params.segments = bad);
        assert!(e.contains("segments"), "{e}");
    }
    let e = refusal(|s| s.sim.state.body.vx = f64::NAN);
    assert!(e.contains("state.vx"), "{e}");
    let e = refusal(|s| s.sim.inputs.command.frequency_hz = 1e3);
    assert!(e.contains("inputs.frequency"), "{e}");
    let e = refusal(|s| s.sim.inputs.disturbance.gust_vz = f64::NAN);
    assert!(e.contains("inputs.gust_vz"), "{e}");
    let e = refusal(|s| s.sim.inputs.disturbance.external_pitch_moment = 1e3);
    assert!(e.contains("inputs.external_pitch_moment"), "{e}");
    let e = refusal(|s| s.sim.wingbeat.next = 1 << 50);
    assert!(e.contains("wingbeat.next"), "{e}");
    let e = refusal(|s| s.sim.state.wingbeat_phase = 6e16);
    assert!(e.contains("state.phase"), "{e}");
    let e = refusal(|s| s.mode = Mode::EventMode);
    assert!(e.contains("mode"), "{e}");
    let e = refusal(|s| s.sim.time = f64::INFINITY);
    assert!(e.contains("time"), "{e}");
}
