//! The bridge's own signature stamps across a wall clock that steps back, with real
//! processes: a virtual rig, and `bridge run` three times with one key. The first run's
//! wall clock is two minutes ahead (libfaketime, Debian package `faketime`, shifts the
//! process's `CLOCK_REALTIME` only), as on a host whose clock ran fast until NTP set it
//! right; the rig keeps the last stamp it took. A run with the right clock and no memory of
//! the first run's stamps is refused (every frame a replay); a run with the right clock and
//! the first run's stamp file flies.

use std::path::Path;
use std::process::{Command, Output};

mod harness;
use harness::{serial, RELAXED_WATCHDOG};

mod scratch;
use scratch::TestDir;

use batwing_protocol::RigStatus;

/// This file's loopback ports.
fn port(test: u16) -> u16 {
    harness::port(60_000, test)
}

/// libfaketime's preload library (Debian's path).
const FAKETIME: &str = "/usr/lib/x86_64-linux-gnu/faketime/libfaketime.so.1";

/// How far ahead the first run's clock is.
const AHEAD: &str = "+120s";

/// A 2-second `bridge run` on rig `id` with its stamps in `stamps`; its clock [`AHEAD`]
/// when `ahead`.
fn bridge_run(p: u16, id: &str, stamps: &Path, ahead: bool) -> Output {
    let mut c: Command = harness::batwing();
    c.args(["bridge", "run", "--id", id, "--port", &p.to_string()])
        .args([
            "--duration",
            "2",
            "--no-local",
            "--rig-timeout",
            "20",
            "--json",
        ])
        .arg("--stamp-state")
        .arg(stamps);
    if ahead {
        c.env("LD_PRELOAD", FAKETIME)
            .env("FAKETIME", AHEAD)
            .env("FAKETIME_DONT_FAKE_MONOTONIC", "1");
    }
    c.output().expect("bridge run")
}

fn text(o: &Output) -> String {
    format!(
        "{}\nstdout: {}\nstderr: {}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Asserts a clean run: exit 0, a flight that ended Disarmed with nothing refused.
fn assert_flew(o: &Output, what: &str) {
    assert!(o.status.success(), "{what}: {}", text(o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{what}: no summary ({e}): {}", text(o)));
    assert_eq!(v["final_state"], "Disarmed", "{what}: {v}");
    assert_eq!(v["rig_rejected"], 0, "{what}: {v}");
    assert!(v["wingbeats"].as_u64() > Some(0), "{what}: {v}");
}

fn replayed(s: &RigStatus) -> u32 {
    s.dropped.replayed
}

#[test]
fn a_bridge_whose_wall_clock_stepped_back_signs_above_its_earlier_stamps() {
    assert!(
        Path::new(FAKETIME).exists(),
        "{FAKETIME} is missing: install Debian's faketime (scripts/setup.sh)"
    );
    let _serial = serial();
    let p = port(1);
    let dir = TestDir::new("stamps");
    let _rig = harness::spawn_rig(p, "stepped", &RELAXED_WATCHDOG);
    let obs = harness::client(p, "stepped");

    let kept = dir.join("kept.stamps");
    assert_flew(
        &bridge_run(p, "stepped", &kept, true),
        "the run with its clock ahead",
    );
    let reserved: u64 = std::fs::read_to_string(&kept)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let now = batwing_session::signing::stamp_now();
    // 10 µs units: the first run signed about 120 s ahead of the clock.
    assert!(
        reserved > now + 100 * 100_000,
        "reserved {reserved}, now {now}"
    );

    // The control: the clock set right and the earlier stamps forgotten. Every frame is
    // below the rig's last stamp of this key and link, so the rig drops it as a replay and
    // the bridge cannot arm.
    let before = obs.status().map_or(0, |s| replayed(&s));
    let forgot = bridge_run(p, "stepped", &dir.join("forgotten.stamps"), false);
    assert!(!forgot.status.success(), "{}", text(&forgot));
    assert!(
        String::from_utf8_lossy(&forgot.stderr).contains("arming: no answer"),
        "{}",
        text(&forgot)
    );
    let s = obs
        .wait_status(harness::WAIT, |s| replayed(s) > before)
        .expect("the forgotten run's frames dropped as replays");
    eprintln!(
        "without the stamp file: {} frames dropped as replays",
        replayed(&s) - before
    );

    // The clock set right, the first run's stamp file kept: the run flies.
    let before = replayed(&obs.status().unwrap());
    assert_flew(
        &bridge_run(p, "stepped", &kept, false),
        "the run after the step back",
    );
    assert_eq!(
        replayed(&obs.status().unwrap()),
        before,
        "nothing of the third run was taken for a replay"
    );
    let after: u64 = std::fs::read_to_string(&kept)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!(
        after > reserved,
        "the reservation moved on: {after} ≤ {reserved}"
    );
}
