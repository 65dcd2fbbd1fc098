//! A logged flight played back through BatWing.fmu, with real processes: the virtual rig,
//! `batwing bridge run` republishing over iceoryx2, and `batwing log record` writing the
//! MCAP file; then `batwing log export --fmi-input` and `examples/playback.py`, which runs
//! the export through the packed BatWing.fmu (clamped body, `body_mode` 1) in FMPy.
//!
//! Checked: the inputs the FMU received equal the logged commands bit for bit (every servo
//! value while it held, every motor set point once its ramp had ended); the model's mean
//! lift and thrust per wingbeat match the rig's measured balance within the bands of
//! `tests/bridge_options.rs` once the flight has settled. The one figure (model against
//! measurement over the flight) is written to `target/playback/playback.png`.

#![allow(
    clippy::too_many_lines,
    reason = "the test reads as one scenario from start to end"
)]

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use batwing_log::read::scan;
use batwing_log::schema::CommandJson;
use plotters::prelude::*;
use serde_json::Value;

mod harness;
use harness::{serial, Proc, RELAXED_WATCHDOG};

mod scratch;
use scratch::TestDir;

/// This file's loopback ports.
fn port(test: u16) -> u16 {
    harness::port(20_000, test)
}

/// The Python with FMPy: $BATWING_PYTHON, else the workspace's .venv.
fn python() -> PathBuf {
    std::env::var_os("BATWING_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"))
}

/// BatWing.fmu packed from this build's library (built into the same target folder when
/// missing).
fn fmu(out: &Path) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile = exe.parent().and_then(Path::parent).unwrap().to_path_buf();
    let name = batwing_fmu_pack::locate::library_file_name();
    let newest = || {
        [profile.join("deps").join(&name), profile.join(&name)]
            .into_iter()
            .filter(|p| p.is_file())
            .max_by_key(|p| p.metadata().and_then(|m| m.modified()).ok())
    };
    if newest().is_none() {
        let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
            .args(["build", "--release", "-p", "batwing-fmu", "--lib"])
            .env("CARGO_TARGET_DIR", profile.parent().unwrap())
            .status()
            .unwrap();
        assert!(status.success(), "cargo build -p batwing-fmu");
    }
    batwing_fmu_pack::pack(&newest().unwrap(), &out.join("BatWing.fmu")).unwrap()
}

/// The logger on rig `id`'s local streams under `prefix`, once its file has its header.
fn logger(file: &Path, id: &str, prefix: &str) -> Proc {
    let p = Proc(
        harness::batwing()
            .args(["log", "record", "--out", file.to_str().unwrap()])
            .args(["--id", id, "--iox-prefix", prefix])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let t0 = Instant::now();
    while std::fs::metadata(file).map_or(0, |m| m.len()) < 100 {
        assert!(t0.elapsed() < harness::WAIT, "the logger never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    p
}

/// Columns of a CSV file with a header, as f64 by name.
fn columns(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols = vec![Vec::new(); head.len()];
    for l in lines {
        for (c, v) in cols.iter_mut().zip(l.split(',')) {
            c.push(v.parse().unwrap_or(f64::NAN));
        }
    }
    (head, cols)
}

/// (t, mean vertical force, mean horizontal force) per wingbeat, from the example's JSON.
fn means(v: &Value) -> Vec<(f64, f64, f64)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|w| {
            (
                w[0].as_f64().unwrap(),
                w[1].as_f64().unwrap(),
                w[2].as_f64().unwrap(),
            )
        })
        .collect()
}

/// The one figure: mean vertical and horizontal force per wingbeat, model and rig.
fn figure(path: &Path, model: &[(f64, f64, f64)], rig: &[(f64, f64, f64)]) {
    let root = BitMapBackend::new(path, (1100, 800)).into_drawing_area();
    root.fill(&WHITE).unwrap();
    let (top, bottom) = root.split_vertically(400);
    let t_end = model.iter().chain(rig).map(|m| m.0).fold(0.0, f64::max);
    for (area, name, pick) in [
        (&top, "vertical force (lift), N", 1usize),
        (&bottom, "horizontal force (thrust), N", 2usize),
    ] {
        let get = |m: &(f64, f64, f64)| if pick == 1 { m.1 } else { m.2 };
        let values: Vec<f64> = model.iter().chain(rig).map(get).collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let pad = 0.1 * (hi - lo).max(1e-3);
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("Playback through BatWing.fmu (clamped): wingbeat mean {name}"),
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
            .unwrap();
        chart
            .configure_mesh()
            .x_desc("time since the first motor command, s")
            .y_desc(name)
            .draw()
            .unwrap();
        chart
            .draw_series(LineSeries::new(model.iter().map(|m| (m.0, get(m))), &BLUE))
            .unwrap()
            .label("BatWing.fmu, the logged inputs played back")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        chart
            .draw_series(
                rig.iter()
                    .map(|m| Circle::new((m.0, get(m)), 3, RED.filled())),
            )
            .unwrap()
            .label("the rig's balance, per crank revolution")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, RED.filled()));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .unwrap();
    }
    root.present().unwrap();
}

#[test]
fn a_logged_flight_plays_back_through_the_fmu_with_its_exact_inputs() {
    let _serial = serial();
    let p = port(1);
    let id = "playback";
    let prefix = format!("bwplay-{}", std::process::id());
    let dir = TestDir::new("playback");
    let fmu = fmu(&dir);
    let run = dir.join("run.mcap");

    let _rig = harness::spawn_rig(p, id, &RELAXED_WATCHDOG);
    let mut log = logger(&run, id, &prefix);
    let flight = harness::batwing()
        .args(["bridge", "run", "--id", id, "--port", &p.to_string()])
        .args(["--duration", "6", "--rig-timeout", "20", "--json"])
        .args(["--iox-prefix", &prefix])
        .output()
        .unwrap();
    assert!(flight.status.success(), "bridge run: {flight:?}");
    std::thread::sleep(Duration::from_millis(300));
    harness::signal(log.0.id(), "-INT");
    let status = log.0.wait().unwrap();
    assert!(status.success(), "the logger: {status:?}");

    let inputs = dir.join("inputs.csv");
    let export = harness::batwing()
        .args(["log", "export", run.to_str().unwrap()])
        .args(["--fmi-input", inputs.to_str().unwrap()])
        .args(["--csv", dir.join("run").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(export.status.success(), "log export: {export:?}");
    let stdout = String::from_utf8_lossy(&export.stdout).to_string();
    let summary_line = stdout.lines().last().unwrap().to_string();
    let summary: Value = serde_json::from_str(&summary_line).unwrap();
    let summary_file = dir.join("playback.json");
    std::fs::write(&summary_file, &summary_line).unwrap();
    let t0 = summary["t0_ns"].as_u64().unwrap();

    let model_csv = dir.join("model.csv");
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/playback.py");
    let played = Command::new(python())
        .arg(&example)
        .args([&fmu, &inputs, &summary_file])
        .arg(dir.join("run").join("telemetry.csv"))
        .arg(&model_csv)
        .output()
        .unwrap();
    assert!(
        played.status.success(),
        "examples/playback.py: {}",
        String::from_utf8_lossy(&played.stderr)
    );
    let result: Value = serde_json::from_str(
        String::from_utf8_lossy(&played.stdout)
            .lines()
            .last()
            .unwrap(),
    )
    .unwrap();

    // The logged commands, read from the MCAP file.
    // Times as the export computes them (s after time 0), negative before it.
    let since_t0 = |p: u64| {
        if p >= t0 {
            (p - t0) as f64 * 1e-9
        } else {
            -((t0 - p) as f64 * 1e-9)
        }
    };
    let mut commands: Vec<(f64, CommandJson)> = Vec::new();
    let mut fold: Option<f64> = None;
    scan(&run, |m| {
        if m.channel.topic == "/commands" {
            let c: CommandJson = serde_json::from_slice(m.data).unwrap();
            if c.outcome == "sent" && (c.kind == "motor" || c.kind == "servo") {
                commands.push((since_t0(m.publish_time), c));
            }
        }
        if m.channel.topic == "/status" && fold.is_none() {
            let v: Value = serde_json::from_slice(m.data).unwrap();
            fold = v["info"]["fold_amplitude"].as_f64();
        }
    })
    .unwrap();
    commands.sort_by(|a, b| a.0.total_cmp(&b.0));
    let servos: Vec<_> = commands.iter().filter(|(_, c)| c.kind == "servo").collect();
    let motors: Vec<_> = commands.iter().filter(|(_, c)| c.kind == "motor").collect();
    assert!(!servos.is_empty() && motors.len() >= 2, "{commands:?}");

    // The playback inputs: each servo command's values in the row after its step, each
    // motor set point in the row where its ramp ends, bit for bit.
    let (ihead, icols) = columns(&inputs);
    assert_eq!(
        ihead,
        [
            "time",
            "frequency",
            "pitch_phase",
            "pitch_offset",
            "twist_ratio",
            "fold_amplitude"
        ]
    );
    let rows: Vec<Vec<f64>> = (0..icols[0].len())
        .map(|k| icols.iter().map(|c| c[k]).collect())
        .collect();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (at, c) in &servos {
        if *at < 0.0 {
            continue; // before time 0: the first row carries it
        }
        let k = rows
            .windows(2)
            .position(|w| w[0][0] == *at && w[1][0] == *at)
            .unwrap_or_else(|| panic!("no step at {at} s"));
        let want = [c.pitch_phase, c.pitch_offset, c.twist_ratio].map(f64::from);
        assert_eq!(
            bits(&rows[k + 1][2..5]),
            bits(&want),
            "servo step at {at} s"
        );
    }
    let first_servo = servos.iter().rev().find(|(at, _)| *at <= 0.0).unwrap();
    let want = [
        first_servo.1.pitch_phase,
        first_servo.1.pitch_offset,
        first_servo.1.twist_ratio,
    ]
    .map(f64::from);
    assert_eq!(bits(&rows[0][2..5]), bits(&want), "the servo at time 0");
    for (i, (at, c)) in motors.iter().enumerate() {
        let target = if c.flag {
            0.0
        } else {
            f64::from(c.frequency_hz)
        };
        let until = motors.get(i + 1).map_or(f64::INFINITY, |m| m.0);
        let k = rows
            .iter()
            .position(|r| r[0] == *at)
            .expect("a row per motor command");
        let end = rows[k + 1..]
            .iter()
            .take_while(|r| r[0] <= until)
            .find(|r| r[1].to_bits() == target.to_bits());
        assert!(
            end.is_some() || i + 1 < motors.len(),
            "the ramp to {target} Hz at {at} s ends in the file"
        );
    }
    // The fold: the rig's configuration, in every row.
    let fold = f64::from(fold.expect("a status in the log") as f32);
    assert!(
        rows.iter().all(|r| r[5].to_bits() == fold.to_bits()),
        "fold {fold}"
    );

    // What the FMU received, sample by sample: the same values, within one unit in the
    // last place. FMPy interpolates a held input as w0·v + w1·v with w0 + w1 = 1 (its
    // `Input.interpolate`), which is v or a neighbour of it.
    let (head, cols) = columns(&model_csv);
    let col = |name: &str| &cols[head.iter().position(|h| h == name).unwrap()];
    let (t, f, phase, offset, twist) = (
        col("time"),
        col("frequency"),
        col("pitch_phase"),
        col("pitch_offset"),
        col("twist_ratio"),
    );
    let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
    let end = *t.last().unwrap();
    let (mut checked, mut off_by_one) = (0, 0);
    // Each servo command's values, while they held (1 ms clear of the steps).
    for (i, (at, c)) in servos.iter().enumerate() {
        let until = servos.get(i + 1).map_or(end, |s| s.0);
        for k in (0..t.len()).filter(|&k| t[k] > at + 1e-3 && t[k] < until - 1e-3) {
            let want = [c.pitch_phase, c.pitch_offset, c.twist_ratio].map(f64::from);
            let got = [phase[k], offset[k], twist[k]];
            for (g, w) in got.iter().zip(want) {
                assert!(
                    ulps(*g, w) <= 1,
                    "servo inputs at {} s: {got:?}, logged {want:?}",
                    t[k]
                );
                off_by_one += usize::from(ulps(*g, w) == 1);
            }
            checked += 1;
        }
    }
    // Each motor set point once the ramp to it had ended, until the next command.
    for (i, (at, c)) in motors.iter().enumerate() {
        let target = if c.flag {
            0.0
        } else {
            f64::from(c.frequency_hz)
        };
        let until = motors.get(i + 1).map_or(end, |m| m.0);
        let reached =
            (0..t.len()).find(|&k| t[k] > *at && t[k] < until - 1e-3 && ulps(f[k], target) <= 1);
        if let Some(k0) = reached {
            for k in (k0..t.len()).take_while(|&k| t[k] < until - 1e-3) {
                assert!(
                    ulps(f[k], target) <= 1,
                    "frequency at {} s: {}, logged set point {target}",
                    t[k],
                    f[k]
                );
                off_by_one += usize::from(ulps(f[k], target) == 1);
                checked += 1;
            }
        }
        if i == 0 {
            assert!(
                reached.is_some(),
                "the first set point {target} Hz was reached"
            );
        }
    }
    assert!(checked > 3000, "{checked} input samples checked");

    // Model against measurement, per wingbeat, once settled: after the first set point's
    // ramp and 1 s more, until the stop.
    let model = means(&result["model"]);
    let rig = means(&result["rig"]);
    let settled_from = motors[0].0
        + f64::from(motors[0].1.frequency_hz) / f64::from(motors[0].1.ramp_hz_per_s)
        + 1.0;
    let settled_to = motors[1].0;
    let mean_in = |w: &[(f64, f64, f64)], pick: fn(&(f64, f64, f64)) -> f64| {
        let v: Vec<f64> = w
            .iter()
            .filter(|m| m.0 > settled_from && m.0 < settled_to)
            .map(pick)
            .collect();
        assert!(v.len() >= 5, "{} wingbeats settled", v.len());
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (model_lift, rig_lift) = (mean_in(&model, |m| m.1), mean_in(&rig, |m| m.1));
    let (model_thrust, rig_thrust) = (mean_in(&model, |m| m.2), mean_in(&rig, |m| m.2));
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/playback");
    std::fs::create_dir_all(&out).unwrap();
    figure(&out.join("playback.png"), &model, &rig);
    eprintln!(
        "playback: {} rows equal to the log; the FMU's inputs at {checked} samples within 1 \
         ulp ({off_by_one} values 1 ulp off); settled means: lift model {model_lift:.4} N \
         rig {rig_lift:.4} N, thrust model {model_thrust:.4} N rig {rig_thrust:.4} N; \
         figure {}",
        summary["rows"],
        out.join("playback.png").display()
    );
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(
        rel(rig_lift, model_lift) < 0.10,
        "lift {rig_lift} vs {model_lift}"
    );
    assert!(
        rel(rig_thrust, model_thrust) < 0.30,
        "thrust {rig_thrust} vs {model_thrust}"
    );
}
