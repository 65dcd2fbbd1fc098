//! `bridge run`'s options and its stated purpose, with the real rig and bridge processes on
//! loopback (a unique port per test): `--plan` flies each step's set point, `--zenoh-config`
//! carries the session (and a broken file is a clear error), and the balance-against-model
//! comparison the bridge reports agrees with batwing-model's clamped-body prediction
//! computed here.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::sync::mpsc::Receiver;
use std::time::Instant;

use batwing_bridge::client::RigClient;
use batwing_model::clamped::{wingbeat_average, ClampedWingbeat, Mount};
use batwing_model::{trim::trim, FlightCase};
use batwing_model::{Params, WingBody, WingCommand};
use batwing_protocol::{flags, Telemetry};
use batwing_session::{RigKeys, Role, ZenohArgs};

mod harness;
use harness::{serial, Proc, WAIT};

mod scratch;
use scratch::TestDir;

/// The virtual rig's defaults (`rig sim --wind`, `--fold`).
const WIND: f64 = 5.0;
const FOLD_DEG: f64 = 45.0;

/// This file's loopback ports.
fn port(test: u16) -> u16 {
    harness::port(50_000, test)
}

/// A virtual rig with a 500 ms watchdog (a loaded machine; the watchdog is not the subject)
/// and the Zenoh options `zenoh`.
fn spawn_rig(id: &str, zenoh: &[&str]) -> Proc {
    Proc(
        harness::batwing()
            .args(["rig", "sim", "--id", id, "--watchdog-ms", "500"])
            .args(zenoh)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn rig"),
    )
}

/// `bridge run --id id --json --no-local` with `extra` arguments, to its end.
fn bridge(id: &str, extra: &[&str]) -> Output {
    harness::batwing()
        .args(["bridge", "run", "--id", id, "--json", "--no-local"])
        .args(["--rig-timeout", "20"])
        .args(extra)
        .output()
        .expect("run bridge")
}

fn summary(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "bridge failed: {}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("summary JSON")
}

fn observer(zenoh: &ZenohArgs, id: &str) -> (RigClient, Receiver<(Instant, Telemetry)>) {
    let c = RigClient::new(
        zenoh.open(Role::Connect).unwrap(),
        RigKeys::new(id).unwrap(),
        harness::signer(harness::own_key()),
    )
    .unwrap();
    c.wait_for_rig(WAIT).unwrap();
    let t = c.take_telemetry().unwrap();
    (c, t)
}

/// The model's trimmed command for level flight at `speed` with twist `twist`, Σ = 45°.
fn trimmed(speed: f64, twist: f64) -> WingCommand {
    trim(
        &Params::default(),
        &FlightCase::level(speed, twist, FOLD_DEG.to_radians()),
    )
    .unwrap()
    .command()
    .expect("a trimmed orbit")
}

/// Writes `text` to the file `name` in `dir`; returns its path.
fn temp_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::File::create(&path)
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    path
}

/// Mean crank frequency (Hz) and servo angle (rad) of the running samples with rig time in
/// `[from_ns, to_ns)`.
fn window_means(samples: &[Telemetry], from_ns: u64, to_ns: u64) -> (f64, f64, usize) {
    let w: Vec<_> = samples
        .iter()
        .filter(|t| (from_ns..to_ns).contains(&t.rig_time_ns) && t.flags & flags::RUNNING != 0)
        .collect();
    let n = w.len().max(1) as f64;
    let f = w.iter().map(|t| t.crank_rate as f64).sum::<f64>() / n / std::f64::consts::TAU;
    let servo = w.iter().map(|t| t.servo_angle as f64).sum::<f64>() / n;
    (f, servo, w.len())
}

/// A two-step plan is flown step by step: the rig's telemetry shows each step's trimmed
/// crank frequency and pitch offset (the mean servo angle), computed here from the model.
#[test]
fn a_plan_is_flown_step_by_step() {
    let _serial = serial();
    let p = port(1);
    let ps = p.to_string();
    let _rig = spawn_rig("planned", &["--port", &ps]);
    let (_obs, telemetry) = observer(&ZenohArgs::loopback(p), "planned");
    let dir = TestDir::new("options-plan");
    let plan = temp_file(
        &dir,
        "plan.toml",
        "[[step]]\nat = 0.0\nspeed = 5.0\ntwist = 1.0\nfold = 45.0\n\n\
         [[step]]\nat = 5.0\nspeed = 5.0\ntwist = 3.0\nfold = 45.0\nramp = 20.0\n",
    );
    let out = bridge(
        "planned",
        &[
            "--port",
            &ps,
            "--plan",
            plan.to_str().unwrap(),
            "--duration",
            "9",
        ],
    );
    let v = summary(&out);
    let samples: Vec<Telemetry> = telemetry.try_iter().map(|(_, t)| t).collect();
    // Commands of step k carry sequence number k on the servo and motor keys (arm is #0):
    // the first echo of #1 is when step 2 was commanded.
    let step2 = samples
        .iter()
        .find(|t| t.flags & flags::COMMAND_ECHO != 0 && t.command_seq == 1)
        .expect("step 2 commanded")
        .rig_time_ns;
    let s = 1_000_000_000u64;
    for (twist, from, to) in [
        (1.0, step2 - 3 * s / 2, step2),
        (3.0, step2 + 2 * s, step2 + 7 * s / 2),
    ] {
        let cmd = trimmed(5.0, twist);
        let (f, servo, n) = window_means(&samples, from, to);
        assert!(n > 1000, "{n} running samples for ξ = {twist}");
        eprintln!(
            "ξ = {twist}: crank {f:.4} Hz (trim {:.4}), mean servo {:.3}° (Θ_o {:.3}°)",
            cmd.frequency_hz,
            servo.to_degrees(),
            cmd.pitch_offset.to_degrees()
        );
        // The speed loop holds the mean rate; 1.5 s is not a whole number of revolutions,
        // which leaves the loop's ripple in the mean: 2 %, against 9 % between the steps.
        assert!(
            (f / cmd.frequency_hz - 1.0).abs() < 0.02,
            "ξ = {twist}: crank {f} Hz, trim {} Hz",
            cmd.frequency_hz
        );
        // Mean of −Θ_r sin(ψ + Θ_p) + Θ_o over ~13 revolutions: Θ_o within Θ_r/(13π) ≈
        // 0.4°; 1° against 11° between the steps.
        assert!(
            (servo - cmd.pitch_offset).abs() < 1f64.to_radians(),
            "ξ = {twist}: mean servo {}°, Θ_o {}°",
            servo.to_degrees(),
            cmd.pitch_offset.to_degrees()
        );
    }
    // The summary's prediction is the last step's.
    let last = prediction(&trimmed(5.0, 3.0), 1024);
    assert!((v["predicted_lift"].as_f64().unwrap() - last.mean_balance_z).abs() < 1e-6);
}

/// One JSON5 file carries the Zenoh session of rig and bridge on a non-default loopback
/// port: the flight works (with the default port nothing would be found).
#[test]
fn a_zenoh_config_file_carries_the_session() {
    let _serial = serial();
    let p = port(2);
    let endpoint = format!("tcp/127.0.0.1:{p}");
    let dir = TestDir::new("options-config");
    let config = temp_file(
        &dir,
        "zenoh.json5",
        &format!(
            "// rig and bridge on one machine, a non-default port\n{{\n  mode: \"peer\",\n  \
             connect: {{ endpoints: [\"{endpoint}\"] }},\n  \
             scouting: {{ multicast: {{ enabled: false }} }},\n}}\n"
        ),
    );
    let cfg = config.to_str().unwrap();
    let _rig = spawn_rig(
        "configured",
        &["--zenoh-config", cfg, "--listen", &endpoint],
    );
    let out = bridge("configured", &["--zenoh-config", cfg, "--duration", "4"]);
    let v = summary(&out);
    assert!(v["link"]["received"].as_u64().unwrap() > 2000, "{v}");
    assert!(v["wingbeats"].as_u64().unwrap() > 10, "{v}");
    assert_eq!(v["final_state"], "Disarmed", "{v}");
}

/// A broken or missing configuration file is a refused value (exit 1) naming the file.
#[test]
fn a_broken_zenoh_config_file_is_a_clear_error() {
    let dir = TestDir::new("options-broken");
    let broken = temp_file(
        &dir,
        "broken.json5",
        "{ mode: \"peer\", connect: { endpoints: [ ",
    );
    let missing = broken.with_file_name("missing.json5");
    for path in [&broken, &missing] {
        let out = bridge(
            "nowhere",
            &["--zenoh-config", path.to_str().unwrap(), "--duration", "1"],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{}: {err}", path.display());
        assert!(
            err.contains("Zenoh configuration") && err.contains(path.to_str().unwrap()),
            "the error names the file: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// The model's clamped-body cycle averages for `cmd` in the rig's wind, body level, with
/// `samples` phases.
fn prediction(cmd: &WingCommand, samples: usize) -> ClampedWingbeat {
    let mount = Mount {
        wind_speed: WIND,
        pitch: 0.0,
    };
    wingbeat_average(&WingBody::new(Params::default()), &mount, cmd, samples).unwrap()
}

/// Where a measured cycle may lie around a clamped-body prediction. The virtual rig has no
/// random noise: its balance is the model's clamped-body loads at the rig's own kinematics,
/// so the measured cycle differs from the prediction only by what the rig does differently
/// (rig-sim/src/physics.rs): a four-bar linkage instead of a sinusoidal flap (same amplitude,
/// quick return), a servo with a 2 ms lag, a speed loop with ripple, and friction and inertia
/// in the shaft power. Seen: lift +3 %, thrust −15 %, power +19 % (friction alone is
/// 2e-3 N m × ω + 2e-5 N m s × ω² ≈ 0.18 W at 9 Hz), and the revolution's frequency within
/// 2e-6 of the set point (the speed loop integrates the rate error; 1e-3 leaves room for
/// its ripple over one revolution).
fn within_rig_tolerance(measured: &serde_json::Value, p: &ClampedWingbeat, f_hz: f64) -> bool {
    let m = |k: &str| measured[k].as_f64().unwrap();
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    rel(m("frequency_hz"), f_hz) < 1e-3
        && rel(m("mean_lift"), p.mean_balance_z) < 0.10
        && rel(m("mean_thrust"), p.mean_balance_x) < 0.30
        && m("mean_positive_power") > p.mean_positive_power
        && rel(m("mean_positive_power"), p.mean_positive_power) < 0.30
}

/// What `bridge run` reports against the model: its predicted figures are the model's
/// clamped-body prediction at the set point (computed here with 4× the phases, to the
/// discretisation), and its measured cycle lies within the rig's tolerance of it, which
/// wrong predictions (lift and thrust swapped, the wind 1 m/s off) do not.
#[test]
fn the_balance_is_compared_with_the_models_clamped_body_prediction() {
    let _serial = serial();
    let p = port(3);
    let ps = p.to_string();
    let _rig = spawn_rig("balance", &["--port", &ps]);
    let v = summary(&bridge("balance", &["--port", &ps, "--duration", "8"]));
    let cmd = trimmed(WIND, 2.0);
    let fine = prediction(&cmd, 1024);
    let coarse = prediction(&cmd, 256);
    for (key, model, coarse) in [
        ("predicted_lift", fine.mean_balance_z, coarse.mean_balance_z),
        (
            "predicted_thrust",
            fine.mean_balance_x,
            coarse.mean_balance_x,
        ),
        (
            "predicted_power",
            fine.mean_positive_power,
            coarse.mean_positive_power,
        ),
    ] {
        let reported = v[key].as_f64().unwrap();
        // Twice the change from 256 to 1024 phases bounds the error of a 256-phase average.
        let tol = 2.0 * (model - coarse).abs() + 1e-9 * model.abs();
        eprintln!("{key}: bridge {reported}, model {model} ± {tol:e}");
        assert!(
            (reported - model).abs() <= tol,
            "{key}: bridge {reported}, model {model} ± {tol}"
        );
    }
    let measured = &v["last_wingbeat"];
    eprintln!("measured {measured}; model {fine:?}");
    assert!(
        within_rig_tolerance(measured, &fine, cmd.frequency_hz),
        "measured {measured} against the model {fine:?} at {} Hz",
        cmd.frequency_hz
    );
    // The tolerance tells a wrong prediction from the right one.
    let swapped = ClampedWingbeat {
        mean_balance_x: fine.mean_balance_z,
        mean_balance_z: fine.mean_balance_x,
        ..fine
    };
    assert!(!within_rig_tolerance(measured, &swapped, cmd.frequency_hz));
    for wind in [WIND - 1.0, WIND + 1.0] {
        let off = wingbeat_average(
            &WingBody::new(Params::default()),
            &Mount {
                wind_speed: wind,
                pitch: 0.0,
            },
            &cmd,
            1024,
        )
        .unwrap();
        assert!(
            !within_rig_tolerance(measured, &off, cmd.frequency_hz),
            "a prediction at {wind} m/s passes: {off:?}"
        );
    }
}
