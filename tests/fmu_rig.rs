//! BatWingRig.fmu against a real `batwing rig sim` process over real Zenoh on loopback, driven
//! by FMPy from the workspace's .venv through examples/rig_fmu.py, each flight naming its rig
//! by the String parameter `rig_id`: it flies 10 s at 1 ms and 5 ms steps at the commanded
//! crank frequency; a wrong rig id fails initialisation naming the id, and a String set on a
//! Real's value reference is refused; a killed rig fails the next step within the watchdog
//! period plus one step, naming the loss once; an e-stop and another sender's command fail
//! the next step, naming each (another key's refused command does not); fmi2Terminate
//! disarms the rig and the later FreeInstance does not repeat it; an instance freed
//! mid-flight leaves the rig disarmed and free; `fmpy validate` finds nothing in the
//! Co-Simulation-only description; and side by side with the clamped BatWing.fmu over one
//! schedule the two agree within the bands tests/bridge_options.rs holds the bridge's
//! measured wingbeat to against the model.
//!
//! The virtual rig runs on the wall clock only (its loop ticks at wall time; it has no time
//! scale), so these runs take their simulated time in wall time.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use batwing_fmu_pack::{pack_files, FmuFiles};
use batwing_model::{trim::trim, FlightCase, Params};
use batwing_protocol::{
    encode_signed, keys, EStopAction, MotorCommand, OwnerId, RigState, MAX_MESSAGE_LEN,
};
use batwing_session::signing::stamp_now;
use batwing_session::{RigKeys, Role, ZenohArgs};
use zenoh::Wait;

mod harness;
use harness::{serial, spawn_rig, RELAXED_WATCHDOG, WAIT};

/// The FMU's watchdog_period in these tests, s (the rig's is RELAXED_WATCHDOG, 500 ms).
const WATCHDOG: f64 = 0.5;

/// This file's loopback ports.
fn port(test: u16) -> u16 {
    harness::port(41_000, test)
}

fn python() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    let ok = Command::new(&p)
        .args(["-c", "import fmpy"])
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(ok, "{} has no FMPy: run scripts/setup.sh", p.display());
    p
}

/// target/release of this build.
fn profile_dir() -> PathBuf {
    let exe = PathBuf::from(harness::EXE);
    exe.parent().expect("target/<profile>").to_path_buf()
}

/// The cdylib `lib_name` of package `package`: the newer of the one `cargo test` builds into
/// deps/ and the one `cargo build` copies up, built here only if neither exists (a `cargo
/// build -p` of one package inside the test run would rebuild its rlib with other features
/// under the same file name, and the doctests that link it would then fail).
fn library(package: &str, lib_name: &str) -> PathBuf {
    let dir = profile_dir();
    let name = batwing_fmi::platform::cargo_library_file(lib_name);
    let newest = || {
        [dir.join("deps").join(&name), dir.join(&name)]
            .into_iter()
            .filter(|p| p.is_file())
            .max_by_key(|p| p.metadata().and_then(|m| m.modified()).ok())
    };
    if newest().is_none() {
        let target = dir.parent().expect("target dir");
        let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
            .args(["build", "--release", "-p", package, "--lib"])
            .env("CARGO_TARGET_DIR", target)
            .status()
            .expect("run cargo build");
        assert!(status.success(), "cargo build -p {package} failed");
    }
    newest().expect("the built library")
}

fn out_dir() -> PathBuf {
    let d = profile_dir()
        .parent()
        .unwrap()
        .join("fmu-test")
        .join(format!("rig-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// BatWingRig.fmu packed from this build's cdylib (once per test process).
fn rig_fmu() -> PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let files = FmuFiles {
            identifier: batwing_rig_hil::MODEL_IDENTIFIER,
            model_description: batwing_rig_hil::model_description(),
            index_html: batwing_rig_hil::index_html(),
        };
        let lib = library(batwing_rig_hil::PACKAGE, batwing_rig_hil::LIB_NAME);
        pack_files(&files, &lib, &out_dir().join("BatWingRig.fmu")).expect("pack")
    })
    .clone()
}

/// `examples/rig_fmu.py` for rig `id` (the String parameter `rig_id`) with `args`, as this
/// test's controller (its default key), stdout piped.
fn example_command(id: &str, args: &[&str]) -> Command {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/rig_fmu.py");
    let mut c = Command::new(python());
    c.arg(script)
        .args(args)
        .args(["--rig-id", id])
        .env("XDG_CONFIG_HOME", harness::config_home());
    c
}

/// The example's last stdout line, as JSON.
fn last_json(stdout: &str) -> serde_json::Value {
    let line = stdout.lines().last().unwrap_or("");
    serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

/// `examples/rig_fmu.py` for rig `id` with `args`, run to its end; its JSON line.
fn example(id: &str, args: &[&str]) -> serde_json::Value {
    let out = example_command(id, args)
        .output()
        .expect("run examples/rig_fmu.py");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "rig_fmu.py {args:?}: {}\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    last_json(&stdout)
}

/// A `fly` run in the background: returns once its first step has returned (the rig armed
/// and spun up); [`Flight::finish`] reads its JSON line.
struct Flight {
    child: Child,
    lines: std::io::Lines<BufReader<std::process::ChildStdout>>,
}

impl Flight {
    fn start(id: &str, port: u16, extra: &[&str]) -> Self {
        let fmu = rig_fmu();
        let (p, w) = (port.to_string(), WATCHDOG.to_string());
        let mut args = vec!["fly", fmu.to_str().unwrap(), "--port", &p, "--watchdog", &w];
        args.extend_from_slice(extra);
        let mut child = example_command(id, &args)
            .stdout(Stdio::piped())
            .spawn()
            .expect("spawn examples/rig_fmu.py");
        let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
        let first = lines.next().and_then(Result::ok).unwrap_or_default();
        assert!(
            first.contains("flying"),
            "the flight did not start: {first:?}"
        );
        Self { child, lines }
    }

    /// True while the script runs.
    fn running(&mut self) -> bool {
        self.child.try_wait().unwrap().is_none()
    }

    fn finish(mut self) -> serde_json::Value {
        let rest: Vec<String> = self.lines.by_ref().map_while(Result::ok).collect();
        let status = self.child.wait().unwrap();
        assert!(status.success(), "rig_fmu.py fly: {status}: {rest:?}");
        last_json(&rest.join("\n"))
    }
}

fn fly(id: &str, port: u16, step: f64, extra: &[&str]) -> serde_json::Value {
    let fmu = rig_fmu();
    let (p, h, w) = (port.to_string(), step.to_string(), WATCHDOG.to_string());
    let mut args = vec![
        "fly",
        fmu.to_str().unwrap(),
        "--port",
        &p,
        "--step",
        &h,
        "--watchdog",
        &w,
    ];
    args.extend_from_slice(extra);
    example(id, &args)
}

/// 10 s at 1 ms and at 5 ms: every step runs, and the crank turns at the commanded
/// frequency (the unwrapped wingbeat_phase over the run) within 1 %.
#[test]
fn fmpy_flies_the_rig_for_ten_seconds_at_1_and_5_ms() {
    let _serial = serial();
    let p = port(0);
    let _rig = spawn_rig(p, "fly", &RELAXED_WATCHDOG);
    for step in [1e-3, 5e-3] {
        let v = fly("fly", p, step, &["--stop", "10", "--frequency", "9"]);
        eprintln!("h = {step}: {v}");
        assert!(v.get("error").is_none(), "{v}");
        assert_eq!(v["steps"].as_u64().unwrap(), (10.0 / step).round() as u64);
        let f = v["measured_frequency_hz"].as_f64().unwrap();
        assert!(
            (f / 9.0 - 1.0).abs() < 0.01,
            "measured {f} Hz for 9 Hz: {v}"
        );
        assert_eq!(v["rig_state"], 2, "Running at the end: {v}");
    }
}

/// A rig killed mid-run: the next step fails with the loss named, within the watchdog
/// period plus one step of the kill (plus 50 ms for the host's own loop and the kill).
#[test]
fn a_killed_rig_fails_the_next_step_within_the_watchdog() {
    let _serial = serial();
    let p = port(1);
    let rig = spawn_rig(p, "kill", &RELAXED_WATCHDOG);
    let pid = rig.0.id().to_string();
    let step = 5e-3;
    let v = fly(
        "kill",
        p,
        step,
        &["--stop", "5", "--kill-pid", &pid, "--kill-at", "1.5"],
    );
    eprintln!("{v}");
    let error = v["error"].as_str().expect("a failed step");
    assert!(error.contains("fmi2DoStep"), "{v}");
    let said: Vec<&str> = v["messages"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m.as_str())
        .filter(|m| m.contains("rig lost: "))
        .collect();
    assert!(
        !said.is_empty() && said.iter().all(|m| m.matches("lost").count() == 1),
        "the logger names the loss, once: {v}"
    );
    assert_eq!(v["rig_fault"], 2, "{v}");
    let after = v["after_kill"].as_f64().unwrap();
    assert!(
        after <= WATCHDOG + step + 0.05,
        "the step failed {after} s after the kill"
    );
    assert!(v["error_at"].as_f64().unwrap() >= 1.5, "{v}");
}

/// fmi2FreeInstance mid-flight (no fmi2Terminate): the rig ends Disarmed and free, as its
/// own status over Zenoh says.
#[test]
fn freeing_the_instance_mid_flight_disarms_the_rig() {
    let _serial = serial();
    let p = port(2);
    let _rig = spawn_rig(p, "free", &RELAXED_WATCHDOG);
    let watcher = harness::client(p, "free");
    let v = fly("free", p, 1e-3, &["--stop", "4", "--free-at", "1.0"]);
    eprintln!("{v}");
    assert!(v.get("error").is_none(), "{v}");
    assert_eq!(v["freed_at"].as_f64().unwrap(), 1.0);
    let s = watcher
        .wait_status(WAIT, |s| s.state == RigState::Disarmed)
        .unwrap_or_else(|| panic!("not disarmed: {:?}", watcher.status()));
    assert_eq!(s.owner, None, "{s:?}");
    assert!(s.accepted >= 3, "the FMU's arm, servo and motor: {s:?}");
    assert_eq!(
        s.watchdog_trips, 0,
        "disarmed by the FMU, not the watchdog: {s:?}"
    );
    watcher.close();
}

/// The String parameters through FMPy: rig_id starts as "rig1"; fmi2SetString on a Real's
/// value reference (rig_port's) is refused naming it; a rig id no rig answers to fails
/// initialisation with "rig setup:" naming that id, while the rig of another id runs.
#[test]
fn a_wrong_rig_id_fails_initialisation_naming_it() {
    let _serial = serial();
    let p = port(4);
    let _rig = spawn_rig(p, "strings", &RELAXED_WATCHDOG);
    let fmu = rig_fmu();
    let ps = p.to_string();
    let v = example(
        "nosuch",
        &[
            "strings",
            fmu.to_str().unwrap(),
            "--port",
            &ps,
            "--connect-timeout",
            "1",
        ],
    );
    eprintln!("{v}");
    assert_eq!(v["start_rig_id"], "rig1", "{v}");
    let rig_port = batwing_fmi::model::by_name::<batwing_rig_hil::Sim>("rig_port")
        .unwrap()
        .vr;
    let refused = v["set_string_on_real_said"].to_string();
    assert!(
        refused.contains(&format!(
            "fmi2SetString: unknown value reference {rig_port} for a String variable"
        )),
        "{v}"
    );
    assert_eq!(v["rig_id"], "nosuch", "{v}");
    assert_eq!(v["initialised"], false, "{v}");
    let said = v["messages"].to_string();
    assert!(
        said.contains("rig setup: ") && said.contains("no rig nosuch found"),
        "{v}"
    );
}

/// fmi2Terminate mid-flight: the rig reports Disarmed, with no owner and no watchdog trip,
/// while the instance still exists; the FreeInstance after it sends the rig nothing more
/// (its accepted and refused counts stay).
#[test]
fn terminate_disarms_the_rig_and_free_does_not_repeat_it() {
    let _serial = serial();
    let p = port(5);
    let _rig = spawn_rig(p, "term", &RELAXED_WATCHDOG);
    let watcher = harness::client(p, "term");
    let mut flight = Flight::start(
        "term",
        p,
        &["--stop", "6", "--terminate-at", "1.0", "--hold", "4"],
    );
    let s = watcher
        .wait_status(WAIT, |s| s.state == RigState::Disarmed && s.owner.is_none())
        .unwrap_or_else(|| panic!("not disarmed: {:?}", watcher.status()));
    assert!(
        flight.running(),
        "disarmed by Terminate, before FreeInstance"
    );
    assert_eq!(s.watchdog_trips, 0, "disarmed by the FMU: {s:?}");
    let v = flight.finish();
    eprintln!("{v}");
    assert!(v.get("error").is_none(), "{v}");
    assert_eq!(v["terminated_at"].as_f64().unwrap(), 1.0, "{v}");
    std::thread::sleep(Duration::from_millis(500));
    let after = watcher.status().unwrap();
    assert_eq!(
        (after.accepted, after.rejected, after.state),
        (s.accepted, s.rejected, RigState::Disarmed),
        "FreeInstance sent nothing: {s:?} then {after:?}"
    );
    watcher.close();
}

/// The rig's e-stop pressed mid-run (by another process of the operator, as
/// tests/rig_process.rs presses it): the next step fails with "rig e-stopped:" and
/// rig_fault 3.
#[test]
fn an_estop_mid_run_fails_the_next_step() {
    let _serial = serial();
    let p = port(6);
    let _rig = spawn_rig(p, "estop", &RELAXED_WATCHDOG);
    let operator = harness::client(p, "estop");
    let flight = Flight::start("estop", p, &["--stop", "10", "--step", "0.005"]);
    std::thread::sleep(Duration::from_millis(500));
    let pressed = Instant::now();
    operator.estop(EStopAction::Stop).unwrap();
    let v = flight.finish();
    let took = pressed.elapsed();
    eprintln!("{v} ({took:?} after the press)");
    assert!(
        v["error"]
            .as_str()
            .expect("a failed step")
            .contains("fmi2DoStep"),
        "{v}"
    );
    let said = v["messages"].to_string();
    assert!(said.contains("rig e-stopped: "), "{v}");
    assert_eq!(v["rig_fault"], 3, "{v}");
    assert!(
        v["time"].as_f64().unwrap() < 9.0,
        "failed long before the end: {v}"
    );
    operator.close();
}

/// Another controller's motor command (a second key the rig accepts, not the owner) is
/// refused by the rig and the flight goes on; a command under the FMU's own key from another
/// process (which the rig takes as the owner's and acts on) fails the next step with
/// "rig foreign-commanded:" and rig_fault 4.
#[test]
fn another_senders_command_fails_the_next_step() {
    let _serial = serial();
    let p = port(7);
    let keys = harness::authorized_both();
    let _rig = spawn_rig(
        p,
        "foreign",
        &[
            RELAXED_WATCHDOG[0],
            RELAXED_WATCHDOG[1],
            "--authorized-keys",
            keys.to_str().unwrap(),
        ],
    );
    let other = harness::client_with(p, "foreign", harness::second_key().0);
    let mut flight = Flight::start("foreign", p, &["--stop", "10", "--step", "0.005"]);
    other.motor(6.0, 10.0, false).unwrap();
    let s = other
        .wait_status(WAIT, |s| s.foreign >= 1)
        .unwrap_or_else(|| panic!("refused as another key's: {:?}", other.status()));
    assert!(s.owner.is_some_and(|o| o != other.owner()), "{s:?}");
    std::thread::sleep(Duration::from_millis(500));
    assert!(
        flight.running(),
        "another key's refused command does not end the flight"
    );
    let owner = s.owner.unwrap();
    let session = ZenohArgs::loopback(p).open(Role::Connect).unwrap();
    same_key_motor(&session, "foreign", owner);
    let v = flight.finish();
    eprintln!("{v}");
    let said = v["messages"].to_string();
    assert!(said.contains("rig foreign-commanded: "), "{v}");
    assert_eq!(v["rig_fault"], 4, "{v}");
    other.close();
}

/// A 6 Hz motor command on rig `id` signed with this test's default key (the FMU's) on a
/// link of its own, with a command sequence number above the FMU's (the rig refuses an
/// owner's number that does not grow): another process of the same controller, whose
/// command the rig acts on (as tests/bridge_watch.rs sends it).
fn same_key_motor(session: &zenoh::Session, id: &str, owner: OwnerId) {
    let cmd = MotorCommand {
        seq: 5000,
        owner,
        frequency_hz: 6.0,
        ramp_hz_per_s: 10.0,
        stop: false,
    };
    let mut buf = [0u8; MAX_MESSAGE_LEN];
    let key = RigKeys::new(id).unwrap().key(keys::MOTOR);
    let mut signer = harness::signer(harness::own_key());
    let bytes = encode_signed(&cmd, &mut signer, &key, stamp_now(), &mut buf)
        .unwrap()
        .to_vec();
    session.put(key, bytes).wait().unwrap();
}

/// BatWingRig.fmu declares Co-Simulation only, and `fmpy validate` finds no problem in it.
#[test]
fn the_rig_fmu_is_co_simulation_only_and_valid() {
    let md = batwing_rig_hil::model_description();
    assert!(
        md.contains("<CoSimulation ") && !md.contains("<ModelExchange"),
        "{md}"
    );
    let fmpy = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/fmpy");
    let out = Command::new(fmpy)
        .arg("validate")
        .arg(rig_fmu())
        .output()
        .expect("run fmpy validate");
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("No problems found"), "{text}");
}

/// BatWing.fmu packed from this build.
fn model_fmu() -> PathBuf {
    let lib = library(batwing_fmu::PACKAGE, batwing_fmu::LIB_NAME);
    pack_files(&FmuFiles::batwing(), &lib, &out_dir().join("BatWing.fmu")).expect("pack")
}

/// The clamped BatWing.fmu and BatWingRig.fmu fly one schedule (the trim of 5 m/s, ξ 2,
/// Σ 45° at the rig's wind and fold, then a step in fold amplitude): over the trimmed
/// segment's wingbeats they agree within tests/bridge_options.rs's bands (frequency 1e-3,
/// lift 10 %, thrust 30 %, the rig's positive power above the model's and within 30 %);
/// after the step the model's lift moves and the rig's (whose fold is passive) does not.
#[test]
fn the_clamped_model_and_the_rig_agree_side_by_side() {
    let _serial = serial();
    let p = port(3);
    let _rig = spawn_rig(p, "side", &RELAXED_WATCHDOG);
    let params = Params::default();
    let cmd = trim(&params, &FlightCase::level(5.0, 2.0, 45f64.to_radians()))
        .unwrap()
        .command()
        .expect("a trimmed orbit");
    let dir = out_dir();
    let trim_json = dir.join("trim.json");
    let json = serde_json::json!({
        "frequency": cmd.frequency_hz, "pitch_phase": cmd.pitch_phase,
        "pitch_offset": cmd.pitch_offset, "twist_ratio": cmd.twist_ratio,
        "fold_amplitude": cmd.fold_amplitude,
    });
    std::fs::write(&trim_json, json.to_string()).unwrap();
    let (model, rig) = (model_fmu(), rig_fmu());
    let (ps, w, weight) = (
        p.to_string(),
        WATCHDOG.to_string(),
        params.weight().to_string(),
    );
    let v = example(
        "side",
        &[
            "side",
            model.to_str().unwrap(),
            rig.to_str().unwrap(),
            "--trim",
            trim_json.to_str().unwrap(),
            "--port",
            &ps,
            "--watchdog",
            &w,
            "--weight",
            &weight,
            "--stop",
            "6",
            "--step-at",
            "4",
            "--fold-step",
            "0.2",
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    eprintln!("{v}");
    let (m, r) = (&v["model"], &v["rig"]);
    let g = |x: &serde_json::Value, k: &str| x[k].as_f64().unwrap();
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(rel(g(r, "frequency_hz"), cmd.frequency_hz) < 1e-3, "{v}");
    assert!(rel(g(r, "mean_lift"), g(m, "mean_lift")) < 0.10, "{v}");
    assert!(rel(g(r, "mean_thrust"), g(m, "mean_thrust")) < 0.30, "{v}");
    assert!(
        g(r, "mean_positive_power") > g(m, "mean_positive_power"),
        "{v}"
    );
    assert!(
        rel(g(r, "mean_positive_power"), g(m, "mean_positive_power")) < 0.30,
        "{v}"
    );
    // The fold step reaches the model's lift and not the rig's passive fold.
    assert!(
        rel(g(m, "mean_lift_after_step"), g(m, "mean_lift")) > 0.05,
        "{v}"
    );
    assert!(
        rel(g(r, "mean_lift_after_step"), g(r, "mean_lift")) < 0.02,
        "{v}"
    );
    for f in ["side_by_side.csv", "side_by_side.svg"] {
        assert!(dir.join(f).metadata().unwrap().len() > 1000, "{f}");
    }
}
