//! The local iceoryx2 path with real processes: the virtual rig and the bridge over Zenoh
//! on loopback, the logger (`batwing log record`) over iceoryx2, a unique service prefix per
//! test. Gap-free recording of 10 s at 1 kHz (read back by the Python `mcap` package too),
//! a killed and restarted logger (its file recovered by `batwing log recover` and then read
//! by the Python `mcap` package), a logger that cannot keep up, a file cut short, local
//! commands validated and forwarded by the bridge, a logger killed at 1 kHz (and, ignored
//! on a loaded machine, at 1 M/s) losing nothing older than its crash window and the readers
//! of its file, and the CDR encoding decoded by Python's `mcap-ros2-support`.

#![allow(
    clippy::too_many_lines,
    reason = "each test (or bench) reads as one scenario from start to end"
)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use batwing_local::{self as local, leaf, LocalCommand, LocalTelemetry, Names};
use batwing_log::read::scan;
use batwing_log::schema::{CommandJson, TelemetryJson};
use serde_json::Value;

mod scratch;
use scratch::TestDir;

const EXE: &str = env!("CARGO_BIN_EXE_batwing");

/// `batwing log ...`.
fn log_command() -> Command {
    let mut c = Command::new(EXE);
    c.arg("log");
    c
}

/// One rig process at a time (2-core CI: parallel 1 kHz loops would test the machine).
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn port(test: u16) -> u16 {
    40_000 + (std::process::id() % 2000) as u16 * 10 + test
}

fn prefix(test: &str) -> String {
    format!("bwtest-{}-{test}", std::process::id())
}

struct Proc(Option<Child>);

impl Proc {
    fn child(&mut self) -> &mut Child {
        self.0.as_mut().expect("running")
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        if let Some(c) = self.0.as_mut() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// A virtual rig whose watchdog is 500 ms: these tests are about telemetry, commands and
/// logging, not the watchdog, and a 2-core machine running rig, bridge, logger and the test
/// harness can delay a 25 ms heartbeat past the default 100 ms (seen: "the rig's watchdog
/// tripped"). The watchdog itself is tested with its default in `rig_process.rs`.
fn spawn_rig(port: u16, id: &str) -> Proc {
    spawn_rig_with_watchdog(port, id, &["--watchdog-ms", "500"])
}

/// A virtual rig with extra watchdog arguments (none: the default 100 ms).
fn spawn_rig_with_watchdog(port: u16, id: &str, watchdog: &[&str]) -> Proc {
    Proc(Some(
        Command::new(EXE)
            .args(["rig", "sim", "--id", id, "--port", &port.to_string()])
            .args(watchdog)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn rig"),
    ))
}

fn bridge_cmd(port: u16, id: &str, prefix: &str, secs: u32) -> Command {
    let mut c = Command::new(EXE);
    c.args([
        "bridge",
        "run",
        "--id",
        id,
        "--port",
        &port.to_string(),
        "--duration",
        &secs.to_string(),
        "--json",
        "--rig-timeout",
        "20",
        "--iox-prefix",
        prefix,
    ])
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    c
}

fn summary(out: &Output) -> Value {
    assert!(out.status.success(), "process failed: {out:?}");
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("summary JSON ({e}): {out:?}"))
}

fn logger(file: &Path, id: &str, prefix: &str, extra: &[&str]) -> Proc {
    logger_with_log(file, id, prefix, extra, None)
}

/// A logger as [`logger`] does, its debug-level logging (the writer's chunk hand-offs)
/// written to `debug_log` if given.
fn logger_with_log(
    file: &Path,
    id: &str,
    prefix: &str,
    extra: &[&str],
    debug_log: Option<&Path>,
) -> Proc {
    let stderr = debug_log.map_or_else(Stdio::null, |p| {
        Stdio::from(std::fs::File::create(p).expect("the logger's log file"))
    });
    let mut cmd = log_command();
    if debug_log.is_some() {
        cmd.env("RUST_LOG", "warn,batwing_log=debug");
    }
    let p = Proc(Some(
        cmd.args([
            "record",
            "--out",
            file.to_str().unwrap(),
            "--id",
            id,
            "--iox-prefix",
            prefix,
            "--json",
        ])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(stderr)
        .spawn()
        .expect("spawn logger"),
    ));
    // Until the file has its header, channels and metadata, the logger is not subscribed.
    let t0 = Instant::now();
    while std::fs::metadata(file).map_or(0, |m| m.len()) < 100 {
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "logger never started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    p
}

/// SIGINT (the logger finishes its file), then its summary.
fn stop_logger(mut p: Proc) -> Value {
    let pid = p.child().id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    let child = p.0.take().expect("running");
    summary(&child.wait_with_output().unwrap())
}

fn info_json(file: &Path) -> Value {
    let out = log_command()
        .args(["info", file.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    summary(&out)
}

/// Telemetry and commands of a file, in file order.
/// The `/status` messages of a file.
fn statuses(file: &Path) -> Vec<Value> {
    let mut s = Vec::new();
    scan(file, |m| {
        if m.channel.topic == "/status" {
            s.push(serde_json::from_slice(m.data).unwrap());
        }
    })
    .unwrap();
    s
}

fn contents(file: &Path) -> (Vec<TelemetryJson>, Vec<CommandJson>) {
    let (mut t, mut c) = (Vec::new(), Vec::new());
    scan(file, |m| match m.channel.topic.as_str() {
        "/telemetry" => t.push(serde_json::from_slice(m.data).unwrap()),
        "/commands" => c.push(serde_json::from_slice(m.data).unwrap()),
        _ => {}
    })
    .unwrap();
    (t, c)
}

/// Asserts the local sequence is gap-free; returns the rig samples missing between the
/// recorded ones (lost on the Zenoh link before the bridge, counted there as `link.gaps`).
fn assert_contiguous(t: &[TelemetryJson], what: &str) -> u64 {
    let mut rig_missing = 0;
    for w in t.windows(2) {
        assert_eq!(
            w[1].local_seq,
            w[0].local_seq + 1,
            "{what}: local gap after {}",
            w[0].local_seq
        );
        assert!(
            w[1].seq > w[0].seq,
            "{what}: rig sequence out of order at {}",
            w[0].seq
        );
        rig_missing += w[1].seq - w[0].seq - 1;
    }
    rig_missing
}

fn python() -> PathBuf {
    if let Ok(p) = std::env::var("BATWING_PYTHON") {
        return p.into();
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let p = root.join(".venv/bin/python");
    assert!(
        p.exists(),
        "no Python with the mcap package: set BATWING_PYTHON or run scripts/setup.sh"
    );
    p
}

const PY_READ: &str = r#"
import json, sys
from mcap.reader import make_reader
with open(sys.argv[1], "rb") as f:
    r = make_reader(f)
    s = r.get_summary()
    chans = {}
    for c in s.channels.values():
        sc = s.schemas[c.schema_id]
        json.loads(sc.data)
        chans[c.topic] = {"encoding": c.message_encoding, "schema": sc.name, "schema_encoding": sc.encoding}
    stats = {s.channels[k].topic: v for k, v in s.statistics.channel_message_counts.items()}
    counts = {}
    for schema, channel, message in r.iter_messages():
        json.loads(message.data)
        counts[channel.topic] = counts.get(channel.topic, 0) + 1
print(json.dumps({"channels": chans, "statistics": stats, "counts": counts,
                  "compression": sorted({ci.compression for ci in s.chunk_indexes}),
                  "chunks": len(s.chunk_indexes)}))
"#;

/// The four channels of a BatWing MCAP file as the Python `mcap` reader reports them
/// (`py`, the JSON that PY_READ prints): JSON messages with a JSON Schema each.
fn assert_batwing_channels(py: &Value) {
    for (topic, schema) in [
        ("/telemetry", "batwing.Telemetry"),
        ("/commands", "batwing.Command"),
        ("/status", "batwing.Status"),
        ("/gaps", "batwing.Gap"),
    ] {
        let ch = &py["channels"][topic];
        assert_eq!(ch["encoding"], "json", "{py}");
        assert_eq!(ch["schema"], schema, "{py}");
        assert_eq!(ch["schema_encoding"], "jsonschema", "{py}");
    }
}

#[test]
fn ten_seconds_at_1khz_recorded_without_a_gap_and_read_by_python_mcap() {
    let _s = serial();
    let (p, id, pre, d) = (
        port(1),
        "logged",
        prefix("gapless"),
        TestDir::new("local-gapless"),
    );
    let file = d.join("run.mcap");
    let _rig = spawn_rig(p, id);
    let log = logger(&file, id, &pre, &[]);
    // 11 s of flight: the count starts at arming, so 10 s at 1 kHz fit with a margin.
    let b = summary(&bridge_cmd(p, id, &pre, 11).output().unwrap());
    let l = stop_logger(log);
    let published = b["local"]["telemetry"].as_u64().unwrap();
    // (Zenoh link gaps are issue 4's test; under a loaded machine telemetry may drop there,
    // by design. What reaches the bridge must reach the file.)
    assert_eq!(b["watchdog_trips"], 0, "{b}");
    assert_eq!(b["link"]["local_overflow"], 0, "{b}");
    assert_eq!(b["local"]["failures"], 0, "{b}");
    assert!(published >= 10_000, "10 s at 1 kHz: {published}");
    let lt = &l["telemetry"];
    assert_eq!(
        lt["received"].as_u64(),
        Some(published),
        "every sample: {l}"
    );
    assert_eq!(
        (lt["gaps"].as_u64(), lt["missing"].as_u64()),
        (Some(0), Some(0)),
        "{l}"
    );
    assert_eq!(
        (lt["first_seq"].as_u64(), lt["last_seq"].as_u64()),
        (Some(0), Some(published - 1))
    );
    assert_eq!(l["commands"]["received"], b["local"]["commands"], "{l} {b}");
    assert_eq!(l["status"]["received"], b["local"]["status"], "{l} {b}");

    let (t, c) = contents(&file);
    assert_eq!(t.len() as u64, published);
    let rig_missing = assert_contiguous(&t, "file");
    assert!(
        rig_missing <= b["link"]["gaps"].as_u64().unwrap(),
        "only what Zenoh dropped: {rig_missing} {b}"
    );
    assert!(
        t.iter().any(|s| s.running && s.crank_hz > 3.0),
        "the rig flapped"
    );
    for kind in ["arm", "servo", "motor", "heartbeat"] {
        assert!(
            c.iter().any(|c| c.kind == kind && c.outcome == "sent"),
            "{kind} recorded"
        );
    }
    // The log says who flew: every armed or running status names this bridge as the owner,
    // and nothing of anyone else's was refused.
    let flying: Vec<Value> = statuses(&file)
        .into_iter()
        .filter(|s| s["state"] == "Armed" || s["state"] == "Running")
        .collect();
    assert!(!flying.is_empty(), "no armed status recorded");
    for s in &flying {
        assert_eq!(s["owner"], b["owner"], "{s} {b}");
        assert_eq!(
            (s["foreign"].as_u64(), s["stale_seq"].as_u64()),
            (Some(0), Some(0)),
            "{s}"
        );
    }
    let info = info_json(&file);
    assert_eq!(info["complete"], true, "{info}");
    assert!(info["truncated"].is_null(), "{info}");
    assert!(info["gaps"].as_object().unwrap().is_empty(), "{info}");
    assert!(info["duration_s"].as_f64().unwrap() > 9.0, "{info}");

    // A reader other than ours.
    let out = Command::new(python())
        .args(["-c", PY_READ, file.to_str().unwrap()])
        .output()
        .unwrap();
    let py = summary(&out);
    assert_batwing_channels(&py);
    assert_eq!(py["counts"]["/telemetry"].as_u64(), Some(published), "{py}");
    assert_eq!(
        py["statistics"]["/telemetry"].as_u64(),
        Some(published),
        "{py}"
    );
    assert_eq!(py["counts"]["/commands"], l["commands"]["received"], "{py}");
    assert_eq!(py["compression"], serde_json::json!(["zstd"]), "{py}");
    assert!(
        py["chunks"].as_u64().unwrap() >= 50,
        "small chunks (≤100 ms each): {py}"
    );

    // Export and plot the same file.
    let out = log_command()
        .args([
            "export",
            file.to_str().unwrap(),
            "--csv",
            d.join("csv").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let csv = std::fs::read_to_string(d.join("csv/telemetry.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("log_time_ns,publish_time_ns,sequence,")
            && header.contains("balance.fz"),
        "{header}"
    );
    assert_eq!(lines.count() as u64, published);
    assert!(d.join("csv/commands.csv").exists());
    let out = log_command()
        .args([
            "plot",
            file.to_str().unwrap(),
            "--out",
            d.join("png").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    for png in ["balance.png", "crank_rate.png"] {
        let bytes = std::fs::read(d.join("png").join(png)).unwrap();
        assert!(
            bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"),
            "{png}"
        );
    }
}

#[test]
fn a_killed_logger_leaves_a_readable_file_and_a_restarted_one_joins_where_it_starts() {
    let _s = serial();
    let (p, id, pre, d) = (
        port(2),
        "relog",
        prefix("restart"),
        TestDir::new("local-restart"),
    );
    let (first, second) = (d.join("first.mcap"), d.join("second.mcap"));
    let _rig = spawn_rig(p, id);
    let mut a = logger(&first, id, &pre, &[]);
    let bridge = bridge_cmd(p, id, &pre, 8).spawn().unwrap();
    std::thread::sleep(Duration::from_secs(4));
    a.child().kill().unwrap(); // SIGKILL: no summary, no end magic
    let _ = a.child().wait();
    std::thread::sleep(Duration::from_millis(500));
    let b_log = logger(&second, id, &pre, &[]);
    let b = summary(&bridge.wait_with_output().unwrap());
    let l2 = stop_logger(b_log);
    // The bridge and the rig never noticed.
    assert_eq!(b["link"]["local_overflow"], 0, "{b}");
    assert_eq!(b["watchdog_trips"], 0, "{b}");
    assert_eq!(b["rig_sequence_gaps"], 0, "{b}");
    assert_eq!(b["final_state"], "Disarmed", "{b}");
    assert_eq!(b["local"]["failures"], 0, "{b}");
    let published = b["local"]["telemetry"].as_u64().unwrap();

    // The first file: cut short but readable, gap-free from the start.
    let info = info_json(&first);
    assert_eq!(info["complete"], false, "{info}");
    assert!(info["truncated"].as_str().is_some(), "{info}");
    let (t1, _) = contents(&first);
    assert!(
        t1.len() > 1000,
        "the first ~3 s are in the killed file: {}",
        t1.len()
    );
    assert_eq!(t1[0].local_seq, 0);
    assert_contiguous(&t1, "first file");
    let text = log_command()
        .args(["info", first.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(text.status.success());
    assert!(
        String::from_utf8_lossy(&text.stdout).contains("NOTE:"),
        "a clear note"
    );

    // The standard reader does not open the killed file; `log recover` makes one it opens.
    let unrecovered = Command::new(python())
        .args(["-c", PY_READ, first.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        !unrecovered.status.success(),
        "make_reader on a file without summary: {unrecovered:?}"
    );
    let original = std::fs::read(&first).unwrap();
    let recovered = d.join("recovered.mcap");
    let out = log_command()
        .args([
            "recover",
            first.to_str().unwrap(),
            recovered.to_str().unwrap(),
            "--json",
        ])
        .output()
        .unwrap();
    let r = summary(&out);
    assert_eq!(r["messages"], info["messages"], "{r} {info}");
    assert_eq!(r["input_complete"], false, "{r}");
    assert!(r["damage"].as_str().is_some(), "{r}");
    assert_eq!(
        std::fs::read(&first).unwrap(),
        original,
        "IN is not modified"
    );
    let py = summary(
        &Command::new(python())
            .args(["-c", PY_READ, recovered.to_str().unwrap()])
            .output()
            .unwrap(),
    );
    assert_batwing_channels(&py);
    let read: u64 = py["counts"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(Some(read), info["messages"].as_u64(), "{py} {info}");
    assert_eq!(py["counts"]["/telemetry"].as_u64(), Some(t1.len() as u64));
    assert_eq!(py["statistics"]["/telemetry"], py["counts"]["/telemetry"]);
    let rinfo = info_json(&recovered);
    assert_eq!(rinfo["complete"], true, "{rinfo}");
    assert_eq!(rinfo["metadata"]["batwing"], info["metadata"]["batwing"]);
    // An existing OUT, and OUT = IN, are refused with exit 1; neither file changes.
    let before = std::fs::read(&recovered).unwrap();
    for target in [&recovered, &first] {
        let out = log_command()
            .args(["recover", first.to_str().unwrap(), target.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{out:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("exists already") || err.contains("is the input"),
            "{err}"
        );
    }
    assert_eq!(std::fs::read(&recovered).unwrap(), before);
    assert_eq!(std::fs::read(&first).unwrap(), original);

    // The second file starts where it joined and has no gap up to the end.
    let (t2, _) = contents(&second);
    assert!(t2.len() > 1000, "{}", t2.len());
    assert!(
        t2[0].local_seq > t1.last().unwrap().local_seq,
        "joined after the first ended"
    );
    assert_contiguous(&t2, "second file");
    assert_eq!(t2.last().unwrap().local_seq, published - 1);
    assert_eq!(l2["telemetry"]["gaps"], 0, "{l2}");
    assert_eq!(l2["telemetry"]["first_seq"].as_u64(), Some(t2[0].local_seq));
    assert_eq!(info_json(&second)["complete"], true);
}

#[test]
fn a_logger_that_cannot_keep_up_records_its_gaps_and_the_bridge_is_not_slowed() {
    let _s = serial();
    let (p, id, pre, d) = (
        port(3),
        "slowlog",
        prefix("slow"),
        TestDir::new("local-slow"),
    );
    let file = d.join("slow.mcap");
    let _rig = spawn_rig(p, id);
    // A writer that takes 3 ms per sample against 1 kHz, behind a 64-sample queue and a
    // 64-sample iceoryx2 buffer: the queue fills, the receiving thread holds 64 more, then
    // waits for room, and the buffer overflows.
    let log = logger(
        &file,
        id,
        &pre,
        &[
            "--buffer",
            "64",
            "--queue",
            "64",
            "--sample-delay-us",
            "3000",
        ],
    );
    let b = summary(&bridge_cmd(p, id, &pre, 4).output().unwrap());
    let l = stop_logger(log);
    assert_eq!(
        b["link"]["local_overflow"], 0,
        "the bridge loop kept up: {b}"
    );
    assert_eq!(b["watchdog_trips"], 0, "{b}");
    assert_eq!(b["final_state"], "Disarmed", "{b}");
    assert!(b["wingbeats"].as_u64().unwrap() > 10, "{b}");
    let published = b["local"]["telemetry"].as_u64().unwrap();
    assert!(published >= 3500, "{b}");
    let lt = &l["telemetry"];
    let (received, missing) = (
        lt["received"].as_u64().unwrap(),
        lt["missing"].as_u64().unwrap(),
    );
    assert!(
        lt["gaps"].as_u64().unwrap() > 0 && missing > published / 2,
        "gaps recorded: {l}"
    );
    // A logger that subscribes after the bridge's first samples starts at the sequence
    // number it joined at (documented, not a gap): those `first_seq` samples were never its.
    let joined_at = lt["first_seq"].as_u64().unwrap();
    assert_eq!(
        joined_at + received + missing,
        published,
        "every sample from the join on either written or counted lost: {l}"
    );
    assert!(
        l["queue_full"].as_u64().unwrap() > 0 && l["queue_waits"].as_u64().unwrap() > 0,
        "the receiving thread held its batch, then waited for the writer: {l}"
    );
    let info = info_json(&file);
    assert_eq!(
        info["gaps"]["telemetry"][1].as_u64(),
        Some(missing),
        "the file's /gaps: {info}"
    );
    assert_eq!(info["gaps"]["telemetry"][0], lt["gaps"], "{info}");
}

#[test]
fn a_file_cut_short_is_read_with_a_clear_note() {
    let (pre, d) = (prefix("cut"), TestDir::new("local-cut"));
    let file = d.join("full.mcap");
    let log = logger(&file, "cut", &pre, &["--flush-ms", "20"]);
    let rp = local::Republisher::new(Names::new(&pre, "cut")).unwrap();
    for i in 0..3000u64 {
        rp.telemetry_record(LocalTelemetry {
            seq: i,
            rig_time_ns: i * 1_000_000,
            ..LocalTelemetry::default()
        });
        if i % 10 == 0 {
            std::thread::sleep(Duration::from_millis(1));
        }
    }
    std::thread::sleep(Duration::from_millis(200));
    let l = stop_logger(log);
    assert_eq!(l["telemetry"]["received"], 3000, "{l}");
    let bytes = std::fs::read(&file).unwrap();
    let cut = d.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 6 / 10]).unwrap();
    let info = info_json(&cut);
    assert_eq!(info["complete"], false, "{info}");
    assert!(
        info["truncated"].as_str().unwrap().contains("cut short"),
        "{info}"
    );
    let n = info["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["topic"] == "/telemetry")
        .unwrap()["messages"]
        .as_u64()
        .unwrap();
    assert!(
        n > 500 && n < 3000,
        "the complete chunks before the cut: {n}"
    );
    let text = log_command()
        .args(["info", cut.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(text.status.success(), "{text:?}");
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("NOTE: the file is cut short"), "{text}");
    let (t, _) = contents(&cut);
    assert_eq!(t.len() as u64, n);
    assert_contiguous(&t, "cut file");
}

#[test]
fn local_commands_are_validated_and_forwarded_by_the_bridge() {
    let _s = serial();
    let (p, id, pre) = (port(5), "localctl", prefix("ctl"));
    let _rig = spawn_rig(p, id);
    let names = Names::new(&pre, id);
    let node = local::node::<local::Ipc>("ctl-test").unwrap();
    let commands = local::subscriber::<local::Ipc, LocalCommand>(
        &node,
        &names,
        leaf::COMMANDS,
        local::EVENT_BUFFER,
    )
    .unwrap();
    let telemetry = local::subscriber::<local::Ipc, LocalTelemetry>(
        &node,
        &names,
        leaf::TELEMETRY,
        local::TELEMETRY_BUFFER,
    )
    .unwrap();
    let mut ctl = local::Controller::new(&names).unwrap();
    let bridge = bridge_cmd(p, id, &pre, 7).spawn().unwrap();
    let mut seen: Vec<LocalCommand> = Vec::new();
    let drain = |seen: &mut Vec<LocalCommand>| {
        while let Some(s) = commands.receive().unwrap() {
            seen.push(*s.payload());
        }
    };
    // Wait until the bridge flies the rig (its own motor command went out).
    let t0 = Instant::now();
    while !seen
        .iter()
        .any(|c| c.kind == 0 && c.source == local::Source::Bridge.code())
    {
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "the bridge never commanded the motor"
        );
        drain(&mut seen);
        std::thread::sleep(Duration::from_millis(10));
    }
    let (ok_seq, delivered) = ctl.motor(6.0, 40.0, false).unwrap();
    assert_eq!(delivered, 1, "the bridge subscribes to cmd/motor");
    let (bad_seq, _) = ctl.motor(30.0, 10.0, false).unwrap();
    let (servo_seq, _) = ctl.servo(0.2, 0.4, 0.05, 1.5).unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    drain(&mut seen);
    let find = |seq: u64| {
        *seen
            .iter()
            .find(|c| c.source == local::Source::Local.code() && c.request_seq == seq)
            .unwrap_or_else(|| panic!("request {seq} not on the command stream"))
    };
    let ok = find(ok_seq);
    assert_eq!(ok.outcome, local::Outcome::Sent.code());
    assert!(ok.wire_seq > 0);
    let bad = find(bad_seq);
    assert_eq!(bad.outcome, local::Outcome::Refused.code());
    assert_eq!(bad.reason.text(), "frequency_hz = 30 outside 0…20");
    assert_eq!(find(servo_seq).outcome, local::Outcome::Sent.code());
    // The rig follows the local request: 6 Hz after a 40 Hz/s ramp.
    let mut last = None;
    while let Some(s) = telemetry.receive().unwrap() {
        last = Some(*s.payload());
    }
    let t = last.expect("telemetry over iceoryx2");
    let hz = t.crank_rate / std::f32::consts::TAU;
    assert!((hz - 6.0).abs() < 0.5, "crank at {hz} Hz");
    let b = summary(&bridge.wait_with_output().unwrap());
    assert_eq!(b["local"]["requests"], 3, "{b}");
    assert_eq!(b["local"]["refused"], 1, "{b}");
    assert_eq!(
        b["rig_rejected"], 0,
        "the refused request never reached the rig: {b}"
    );
}

/// The Python readers on one file: how many messages `make_reader(f).iter_messages()` and
/// `NonSeekingReader(f).iter_messages()` yield before they stop, and the exception that
/// stopped them (null when they read to the end).
const PY_READERS: &str = r#"
import json, sys
from mcap.reader import make_reader, NonSeekingReader
def count(make):
    n = 0
    try:
        with open(sys.argv[1], "rb") as f:
            for _ in make(f).iter_messages():
                n += 1
        return {"messages": n, "error": None}
    except Exception as e:
        return {"messages": n, "error": type(e).__name__}
print(json.dumps({"make_reader": count(make_reader), "NonSeekingReader": count(NonSeekingReader)}))
"#;

/// The Rust `mcap` crate's `MessageStream` on a file: messages read before it stopped, and
/// whether it stopped on an error.
fn rust_mcap_stream(file: &Path) -> (u64, Option<String>) {
    let bytes = std::fs::read(file).unwrap();
    let mut n = 0;
    let stream = match mcap::MessageStream::new(&bytes) {
        Ok(s) => s,
        Err(e) => return (0, Some(e.to_string())),
    };
    for m in stream {
        match m {
            Ok(_) => n += 1,
            Err(e) => return (n, Some(e.to_string())),
        }
    }
    (n, None)
}

/// What a logger killed at a rate left: the files, the recovered telemetry's sequence
/// numbers (first, and how many), and the crash loss counted two ways.
struct Killed {
    /// The test's directory, which holds the two files.
    _dir: TestDir,
    killed: PathBuf,
    recovered: PathBuf,
    /// Samples published more than the window before the kill.
    published_older: u64,
    /// Of those, samples neither recovered nor on `/gaps` (the logger had them but had not
    /// written them: still queued for its writer, on a machine where it fell behind).
    published_older_lost: u64,
    /// Highest sequence number the writer had handed the file thread, in a closed chunk,
    /// more than the window before the kill (from its debug log).
    accepted_older: u64,
    /// Of 0..=`accepted_older` from the first recovered, samples neither recovered nor on
    /// `/gaps`: what recover or the writer lost of what the writer had accepted.
    accepted_older_lost: Vec<u64>,
    /// First sequence number recovered.
    first: u64,
}

/// The crash-loss window of `--flush-ms 100`: a chunk closes at most 100 ms after its first
/// message, and the file thread writes it once it is compressed; the 100 ms more allow for
/// the compression and for a file thread descheduled on a loaded machine.
const CRASH_WINDOW_NS: u64 = 200_000_000;

/// (wall clock ns, sequence number) of every chunk hand-off in a logger's debug log: the
/// writer had accepted every telemetry sample up to that number.
fn chunk_handoffs(log: &Path) -> Vec<(u64, u64)> {
    let text = std::fs::read_to_string(log).unwrap_or_default();
    text.lines()
        .filter_map(|l| {
            let rest = l.split("chunk closed: telemetry up to seq ").nth(1)?;
            let (seq, rest) = rest.split_once(" at ")?;
            let ns = rest.split_whitespace().next()?;
            Some((ns.parse().ok()?, seq.parse().ok()?))
        })
        .collect()
}

/// A logger killed with SIGKILL while `rate` samples/s arrive (published from this process,
/// bursts of rate/1000 per ms), its file recovered with `log recover`, and every telemetry
/// sample checked against [`CRASH_WINDOW_NS`] before the kill in two ways: by when it was
/// published, and by when the writer had it in a closed chunk. Either way a sample may be
/// missing only if it is on `/gaps` (the logger never received it); the caller says which
/// count must be 0.
fn kill_at_rate(test: &str, rate: u64, extra: &[&str]) -> Killed {
    let (pre, d) = (prefix(test), TestDir::new(&format!("local-{test}")));
    let (killed, recovered) = (d.join("killed.mcap"), d.join("recovered.mcap"));
    let debug_log = d.join("logger.log");
    let rp = local::Republisher::new(Names::new(&pre, "crash")).unwrap();
    let mut args = vec!["--flush-ms", "100"];
    args.extend_from_slice(extra);
    let mut l = logger_with_log(&killed, "crash", &pre, &args, Some(&debug_log));
    let burst = (rate / 1000).max(1);
    // (wall clock after a burst, samples published by then), to find what was older than
    // the window at the kill.
    let mut sent: Vec<(u64, u64)> = Vec::new();
    let (t0, mut next, mut n) = (Instant::now(), Instant::now(), 0u64);
    let mut killed_ns = None;
    while t0.elapsed() < Duration::from_millis(2500) {
        for _ in 0..burst {
            rp.telemetry_record(LocalTelemetry {
                seq: n,
                ..LocalTelemetry::default()
            });
            n += 1;
        }
        sent.push((local::now_ns(), n));
        if killed_ns.is_none() && t0.elapsed() >= Duration::from_secs(2) {
            killed_ns = Some(local::now_ns());
            l.child().kill().unwrap(); // SIGKILL: no summary, no footer
        }
        next += Duration::from_millis(1);
        while Instant::now() < next {
            std::hint::spin_loop();
        }
    }
    let publish_s = t0.elapsed().as_secs_f64();
    let _ = l.child().wait();
    let cutoff = killed_ns.unwrap() - CRASH_WINDOW_NS;
    let published_older = sent
        .iter()
        .take_while(|(t, _)| *t < cutoff)
        .last()
        .map_or(0, |(_, n)| *n);
    let accepted_older = chunk_handoffs(&debug_log)
        .iter()
        .take_while(|(t, _)| *t < cutoff)
        .map(|(_, seq)| *seq)
        .max()
        .expect("the writer handed over a chunk before the window");

    let out = log_command()
        .args([
            "recover",
            killed.to_str().unwrap(),
            recovered.to_str().unwrap(),
            "--json",
        ])
        .output()
        .unwrap();
    let r = summary(&out);
    assert_eq!(r["input_complete"], false, "{r}");
    let mut seqs = Vec::new();
    let mut lost = Vec::new();
    let info = scan(&recovered, |m| match m.channel.topic.as_str() {
        "/telemetry" => seqs.push(u64::from(m.sequence)),
        "/gaps" => {
            let g: Value = serde_json::from_slice(m.data).unwrap();
            lost.push((
                g["last_seq"].as_u64().unwrap(),
                g["next_seq"].as_u64().unwrap(),
            ));
        }
        _ => {}
    })
    .unwrap();
    assert!(info.complete, "the recovered file is complete: {info:?}");
    let first = *seqs.first().expect("samples recovered");
    let in_gap = |s: u64| lost.iter().any(|(a, b)| *a < s && s < *b);
    let have: std::collections::HashSet<u64> = seqs.iter().copied().collect();
    let unaccounted = |s: &u64| !have.contains(s) && !in_gap(*s);
    let published_older_lost = (first..published_older).filter(unaccounted).count() as u64;
    let accepted_older_lost: Vec<u64> = (first..=accepted_older).filter(unaccounted).collect();
    eprintln!(
        "{test}: {rate}/s offered, published {n} in {publish_s:.2} s; recovered {} from {first}, {} gaps \
         ({} samples) on /gaps; older than the window at the kill: {published_older} published, \
         {} of them not recovered and not on /gaps; {accepted_older} accepted by the writer, \
         {} of them not recovered and not on /gaps",
        seqs.len(),
        lost.len(),
        lost.iter().map(|(a, b)| b - a - 1).sum::<u64>(),
        published_older_lost,
        accepted_older_lost.len(),
    );
    Killed {
        _dir: d,
        killed,
        recovered,
        published_older,
        published_older_lost,
        accepted_older,
        accepted_older_lost,
        first,
    }
}

/// At 1 kHz: nothing older than the window is lost, and which readers open the killed file.
#[test]
fn a_logger_killed_at_1khz_loses_only_its_crash_window() {
    let _s = serial();
    let k = kill_at_rate("crash-1k", 1_000, &[]);
    // At 1 kHz the logger keeps up on any machine: nothing published before the window is
    // lost, received or not.
    assert!(k.published_older > k.first + 500, "ran for a while");
    assert_eq!(k.published_older_lost, 0);
    assert!(
        k.accepted_older_lost.is_empty(),
        "{:?}",
        k.accepted_older_lost
    );
    let (killed, recovered) = (k.killed, k.recovered);
    // Which readers open the killed file (no summary, no footer) and which need `recover`.
    let py = |file: &Path| -> Value {
        let out = Command::new(python())
            .args(["-c", PY_READERS, file.to_str().unwrap()])
            .output()
            .unwrap();
        summary(&out)
    };
    let (on_killed, on_recovered) = (py(&killed), py(&recovered));
    let info = info_json(&killed);
    assert_eq!(info["complete"], false, "{info}");
    let kept = info["messages"].as_u64().unwrap();
    // Python's readers give nothing: `make_reader` looks for the footer first and reads
    // the last bytes as one; `NonSeekingReader` sorts by log time, so it reads to the end
    // before it yields, and the end comes without a footer (`EndOfFile`: the logger writes
    // whole chunks, so the kill leaves the file between two records unless it cut a write).
    let no_footer = ["EndOfFile", "RecordLengthLimitExceeded"];
    assert_eq!(
        on_killed["make_reader"]["error"], "RecordLengthLimitExceeded",
        "{on_killed}"
    );
    for reader in ["make_reader", "NonSeekingReader"] {
        assert_eq!(on_killed[reader]["messages"], 0, "{on_killed}");
        let error = on_killed[reader]["error"].as_str();
        assert!(error.is_some_and(|e| no_footer.contains(&e)), "{on_killed}");
        assert_eq!(
            on_recovered[reader]["messages"].as_u64(),
            Some(kept),
            "{on_recovered}"
        );
        assert_eq!(on_recovered[reader]["error"], Value::Null, "{on_recovered}");
    }
    // The Rust `mcap` crate's MessageStream yields every message `log info` counts, then
    // stops with an error where the file ends without a footer; on the recovered file it
    // reads to the end.
    let (n, err) = rust_mcap_stream(&killed);
    assert_eq!(n, kept);
    assert!(err.is_some(), "the killed file has no footer");
    assert_eq!(rust_mcap_stream(&recovered), (kept, None));
}

/// At 1 M samples/s offered. Whatever the writer had accepted before the window is
/// recovered, or on `/gaps` if the logger never received it. What was published before the
/// window but still queued for the writer at the kill (a logger behind on a loaded machine)
/// is counted and printed, not required to be 0; on an idle machine it is 0.
#[test]
fn a_logger_killed_at_1m_per_s_loses_only_its_crash_window() {
    let _s = serial();
    let k = kill_at_rate("crash-1m", 1_000_000, &["--encoding", "cdr"]);
    assert!(
        k.accepted_older > k.first + 100_000,
        "the writer accepted a good part of the run: {} from {}",
        k.accepted_older,
        k.first
    );
    assert!(
        k.accepted_older_lost.is_empty(),
        "{} samples the writer had accepted before the window were lost, first {:?}",
        k.accepted_older_lost.len(),
        k.accepted_older_lost.first()
    );
}

/// Every message of a file as Python reads it: CDR channels decoded by `mcap-ros2-support`
/// from their `ros2msg` definitions, JSON ones by `json.loads`; every CDR channel's
/// definition parsed, with or without messages; and each channel's encodings and schema.
const PY_DECODE: &str = r#"
import json, sys
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
def plain(m):
    if hasattr(m, "__slots__"):
        return {k: plain(getattr(m, k)) for k in m.__slots__}
    return m
factory, decoders, out = DecoderFactory(), {}, {"messages": {}}
with open(sys.argv[1], "rb") as f:
    r = make_reader(f)
    s = r.get_summary()
    out["channels"] = {}
    for c in s.channels.values():
        sc = s.schemas[c.schema_id]
        out["channels"][c.topic] = [c.message_encoding, sc.encoding, sc.name]
        if c.message_encoding == "cdr":
            decoders[c.id] = factory.decoder_for("cdr", sc)
    out["compression"] = sorted({ci.compression for ci in s.chunk_indexes})
    for schema, channel, message in r.iter_messages():
        if channel.message_encoding == "cdr":
            v = plain(decoders[channel.id](message.data))
        else:
            v = json.loads(message.data)
        out["messages"].setdefault(channel.topic, []).append(v)
print(json.dumps(out))
"#;

/// `a` and `b` hold the same values (numbers to 1e-6, relative: the JSON form prints an f32
/// as its shortest decimal, the CDR decoder gives it as the f64 it widens to).
fn assert_same(a: &Value, b: &Value, at: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{at}: fields"
            );
            for (k, v) in x {
                assert_same(v, &y[k], &format!("{at}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: length");
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                assert_same(v, w, &format!("{at}[{i}]"));
            }
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-6 * x.abs().max(1.0), "{at}: {x} ≠ {y}");
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// Two loggers on the same streams, one writing CDR and one JSON: Python decodes the CDR
/// file (`mcap-ros2-support`) into exactly the messages it reads from the JSON one. The CDR
/// file has the default zstd chunks, the JSON one LZ4 chunks, so Python reads both.
#[test]
fn cdr_messages_decode_in_python_to_what_the_json_logger_wrote() {
    let _s = serial();
    let (pre, d) = (prefix("cdr"), TestDir::new("local-cdr"));
    let (cdr, json) = (d.join("cdr.mcap"), d.join("json.mcap"));
    let rp = local::Republisher::new(Names::new(&pre, "enc")).unwrap();
    let a = logger(&cdr, "enc", &pre, &["--encoding", "cdr"]);
    let b = logger(
        &json,
        "enc",
        &pre,
        &["--encoding", "json", "--compression", "lz4"],
    );
    for i in 0..2000u64 {
        let x = i as f32;
        rp.telemetry_record(LocalTelemetry {
            seq: 10 + i,
            rig_time_ns: i * 1_000_000,
            crank_angle: (x * 0.01) % std::f32::consts::TAU,
            crank_rate: 60.0 + x * 1e-3,
            flap_angle: -0.3 + x * 1e-4,
            motor_current: 1.25,
            bus_voltage: 12.1,
            servo_angle: 0.05,
            balance: [0.1, -0.2, 0.3 + x * 1e-5, 1e-3, -2e-3, 3e-3],
            flags: (i % 256) as u16,
            command_seq: (i / 100) as u32,
            ..LocalTelemetry::default()
        });
        if i % 500 == 0 {
            rp.command(LocalCommand {
                frequency_hz: 4.5 + x * 1e-3,
                ramp_hz_per_s: 2.0,
                request_seq: i,
                ..LocalCommand::default()
            });
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    std::thread::sleep(Duration::from_millis(300));
    let (sa, sb) = (stop_logger(a), stop_logger(b));
    assert_eq!(sa["telemetry"]["received"], 2000, "{sa}");
    assert_eq!(sb["telemetry"]["received"], 2000, "{sb}");
    let read = |file: &Path| -> Value {
        let out = Command::new(python())
            .args(["-c", PY_DECODE, file.to_str().unwrap()])
            .output()
            .unwrap();
        summary(&out)
    };
    let (c, j) = (read(&cdr), read(&json));
    for (topic, name) in [
        ("/telemetry", "batwing/msg/Telemetry"),
        ("/commands", "batwing/msg/Command"),
        ("/status", "batwing/msg/Status"),
    ] {
        assert_eq!(
            c["channels"][topic],
            serde_json::json!(["cdr", "ros2msg", name])
        );
    }
    assert_eq!(c["channels"]["/gaps"][0], "json", "/gaps stays JSON");
    assert_eq!(c["compression"], serde_json::json!(["zstd"]), "{c}");
    assert_eq!(j["compression"], serde_json::json!(["lz4"]), "{j}");
    assert_eq!(j["channels"]["/telemetry"][0], "json");
    for topic in ["/telemetry", "/commands"] {
        let (x, y) = (&c["messages"][topic], &j["messages"][topic]);
        assert_eq!(
            x.as_array().map(Vec::len),
            y.as_array().map(Vec::len),
            "{topic}"
        );
        assert_same(x, y, topic);
    }
    assert_eq!(c["messages"]["/commands"].as_array().map(Vec::len), Some(4));
    // `log info` and `log recover` do not decode messages: they read either encoding.
    let info = info_json(&cdr);
    assert_eq!(info["complete"], true, "{info}");
    // `log export` decodes both into the same CSV, `log plot` draws both.
    for (file, sub) in [(&cdr, "cdr"), (&json, "json")] {
        for cmd in [["export", "--csv"], ["plot", "--out"]] {
            let out = log_command()
                .args([cmd[0], file.to_str().unwrap(), cmd[1]])
                .arg(d.join(sub))
                .output()
                .unwrap();
            assert!(out.status.success(), "{cmd:?} {sub}: {out:?}");
        }
        assert!(d.join(sub).join("balance.png").exists(), "{sub}");
    }
    // Every column but the first, log_time_ns: each logger's own clock at receipt.
    let rows = |path: PathBuf| -> Vec<String> {
        let text = std::fs::read_to_string(path).unwrap();
        text.lines()
            .map(|l| l.split_once(',').map_or(l, |(_, rest)| rest).to_string())
            .collect()
    };
    // Equal fields, or numbers a last f64 digit apart (serde_json's parser, without its
    // float_roundtrip feature, reads some f64 one ULP off; the CDR path reads the bits).
    let same = |x: &str, y: &str| {
        x == y
            || matches!((x.parse::<f64>(), y.parse::<f64>()),
                (Ok(a), Ok(b)) if (a - b).abs() <= 1e-15 * a.abs().max(1e-300))
    };
    for csv in ["telemetry.csv", "commands.csv"] {
        let (a, b) = (
            rows(d.join("cdr").join(csv)),
            rows(d.join("json").join(csv)),
        );
        assert_eq!(a.len(), b.len(), "{csv}");
        for (x, y) in a.iter().zip(&b) {
            assert!(
                x.split(',').count() == y.split(',').count()
                    && x.split(',').zip(y.split(',')).all(|(u, v)| same(u, v)),
                "{csv}: the CDR export differs from the JSON one:\n{x}\n{y}"
            );
        }
    }
}
