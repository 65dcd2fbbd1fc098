//! The eclipse-zenoh Python example of docs/deployment.md, taken from the document and run
//! against a real virtual rig on loopback: it connects as a client, listens on no socket,
//! counts and decodes the telemetry, and closes its session.

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use batwing_rig_sim::physics::RigParams;

mod scratch;
use scratch::TestDir;

const EXE: &str = env!("CARGO_BIN_EXE_batwing");

struct Proc(Child);

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Sockets that process `pid` listens on (TCP or UDP), as `ss` prints them.
fn listening_sockets(pid: u32) -> Vec<String> {
    let out = Command::new("ss")
        .args(["-H", "-l", "-n", "-t", "-u", "-p"])
        .output()
        .expect("running ss (Debian package iproute2)");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.contains(&format!("pid={pid},")))
        .map(str::to_string)
        .collect()
}

#[test]
fn python_example_counts_and_decodes_the_rigs_telemetry() {
    let py = common::python();
    let dir = TestDir::new("pyclient");
    let script = common::write_doc_example(&dir);

    let port = 21_000 + (std::process::id() % 2000) as u16 * 2;
    let mut rig = Proc(
        Command::new(EXE)
            .args(["rig", "sim", "--port", &port.to_string()])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn rig"),
    );
    // The example connects once (a client's default): start it when the rig listens.
    let mut err = BufReader::new(rig.0.stderr.take().unwrap());
    let mut line = String::new();
    let start = Instant::now();
    while !line.contains("virtual rig up") {
        line.clear();
        assert!(
            err.read_line(&mut line).unwrap() > 0 && start.elapsed() < Duration::from_secs(20),
            "the rig did not come up"
        );
    }
    std::thread::spawn(move || std::io::copy(&mut err, &mut std::io::sink()));

    let endpoint = format!("tcp/127.0.0.1:{port}");
    let client = Command::new(&py)
        .arg(&script)
        .args([endpoint.as_str(), "2"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1000));
    let sockets = listening_sockets(client.id());
    let out = client.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "the example failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        sockets.is_empty(),
        "the example listens on sockets: {sockets:?}"
    );

    let s = common::example_summary(&out.stdout);
    eprintln!("python example: {s}");
    assert_eq!(s["key"], "batwing/rig/rig1/telemetry", "{s}");
    let samples = s["samples"].as_u64().unwrap();
    let decoded = s["decoded"].as_u64().unwrap();
    // 2 s at 1 kHz; a loaded machine may start the subscription late, not lose samples.
    assert!(samples >= 100, "{s}");
    assert_eq!(decoded, samples, "every telemetry sample decodes: {s}");
    let first = s["first_seq"].as_u64().unwrap();
    let last = &s["last"];
    let last_seq = last["seq"].as_u64().unwrap();
    // Sequence numbers rise by one a sample: no duplicate (a loaded machine may drop some).
    assert!(last_seq + 1 - first >= decoded, "{s}");
    // The idle rig: periodic samples at (seq + 1) ms or later (a loop that fell behind
    // re-anchors its schedule later), the supply voltage, no command yet.
    let t = last["rig_time_s"].as_f64().unwrap();
    assert!(t >= (last_seq + 1) as f64 * 1e-3 - 1e-9 && t < 60.0, "{s}");
    assert_eq!(
        last["bus_voltage_v"].as_f64().unwrap(),
        RigParams::default().supply_voltage as f32 as f64,
        "{s}"
    );
    assert_eq!(last["flags"], 0, "{s}");
    assert_eq!(last["command_seq"], 0, "{s}");
}
