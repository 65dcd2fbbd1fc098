//! One owner per flight and a rig loop that never blocks, with the virtual rig in its own
//! process and real Zenoh sessions on loopback (a unique port per test): another
//! controller's commands refused naming the owner, a second `bridge run` refused without
//! touching the first one's flight, replayed sequence numbers refused, the e-stop latch and
//! its recorded release, and a flood of refused commands while the rig's stderr is a full
//! pipe.

#![allow(
    clippy::too_many_lines,
    reason = "each test (or bench) reads as one scenario from start to end"
)]

use std::io::{BufRead, Write};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use batwing_bridge::client::RigClient;
use batwing_protocol::{
    encode_signed, flags, keys, CommandKind, EStopAction, MotorCommand, RejectReason, RigState,
    RigStatus, MAX_MESSAGE_LEN,
};
use batwing_session::signing::stamp_now;
use batwing_session::{RigKeys, Role, ZenohArgs};
use zenoh::Wait;

mod harness;
use harness::{
    arm_and_run, authorized_both, rig_command, sample_where, second_key, serial, state_is,
    Heartbeats, Proc, RELAXED_WATCHDOG, WAIT,
};

/// This file's loopback ports.
fn port(test: u16) -> u16 {
    harness::port(40_000, test)
}

/// A virtual rig with the relaxed watchdog (these tests are about ownership, not the
/// watchdog's timing; the flood test uses the default 100 ms).
fn spawn_rig(port: u16, id: &str) -> Proc {
    let keys = authorized_both();
    let mut args = RELAXED_WATCHDOG.to_vec();
    args.extend(["--authorized-keys", keys.to_str().unwrap()]);
    harness::spawn_rig(port, id, &args)
}

/// A client of the default key (the owner in these tests), to share with a heartbeat
/// thread.
fn client(port: u16, id: &str) -> Arc<RigClient> {
    Arc::new(harness::client(port, id))
}

/// A client of the second controller's key: authorized by the rig, not the owner.
fn other_client(port: u16, id: &str) -> Arc<RigClient> {
    Arc::new(harness::client_with(port, id, second_key().0))
}

fn rejected(c: &RigClient, kind: CommandKind, seq: u32) -> RigStatus {
    c.wait_status(WAIT, |s| {
        s.last_rejection
            .is_some_and(|r| r.kind == kind && r.seq == seq)
    })
    .unwrap_or_else(|| panic!("{kind:?} #{seq} not refused: {:?}", c.status()))
}

fn reason(s: &RigStatus) -> RejectReason {
    s.last_rejection.unwrap().reason
}

#[test]
fn another_controllers_commands_are_refused_naming_the_owner() {
    let _serial = serial();
    let p = port(1);
    let _rig = spawn_rig(p, "owned");
    let owner = client(p, "owned");
    let other = other_client(p, "owned");
    assert_ne!(owner.owner(), other.owner());
    let _hb = arm_and_run(&owner, 6.0);
    let s = owner.status().unwrap();
    assert_eq!(s.owner, Some(owner.owner()));
    let before = s.rejected;
    let expected = RejectReason::NotOwner(owner.owner());
    let seq = other.motor(15.0, 40.0, false).unwrap();
    assert_eq!(reason(&rejected(&other, CommandKind::Motor, seq)), expected);
    let seq = other.heartbeat(1).unwrap();
    assert_eq!(
        reason(&rejected(&other, CommandKind::Heartbeat, seq)),
        expected
    );
    let seq = other.arm(true).unwrap();
    assert_eq!(reason(&rejected(&other, CommandKind::Arm, seq)), expected);
    let seq = other.arm(false).unwrap();
    let s = rejected(&other, CommandKind::Arm, seq);
    assert_eq!(reason(&s), expected);
    // The reason names the owner's key id, and the refusal names its sender.
    assert_eq!(
        reason(&s).to_string(),
        format!("rig is owned by {}", owner.owner())
    );
    assert_eq!(s.last_rejection.unwrap().by, other.owner());
    assert_eq!(s.foreign, 4, "{s:?}");
    assert_eq!(s.rejected, before + 4);
    assert_eq!(s.state, RigState::Running, "the flight went on");
    assert_eq!(s.owner, Some(owner.owner()));
    // The owner's commands still go through: its motor command is echoed, and the status
    // the rig published when it handled it (at the echo's rig time or later; an older one
    // may still be the owner's latest) shows the flight running and no refusal added.
    let telemetry = owner.take_telemetry().unwrap();
    let seq = owner.motor(7.0, 40.0, false).unwrap();
    let echo = sample_where(&telemetry, WAIT, |t| {
        t.flags & flags::COMMAND_ECHO != 0 && t.command_seq == seq
    });
    let s = owner
        .wait_status(WAIT, |s| s.rig_time_ns >= echo.rig_time_ns)
        .unwrap_or_else(|| panic!("no status after the echo: {:?}", owner.status()));
    assert_eq!(s.state, RigState::Running, "{s:?}");
    assert_eq!(s.rejected, before + 4, "{s:?}");
    assert_eq!(s.foreign, 4, "{s:?}");
}

/// Another controller's heartbeats do not feed the watchdog of the owner's flight.
#[test]
fn another_controllers_heartbeats_do_not_keep_the_flight_alive() {
    let _serial = serial();
    let p = port(2);
    let _rig = spawn_rig(p, "silent");
    let owner = client(p, "silent");
    let other = other_client(p, "silent");
    let hb = arm_and_run(&owner, 6.0);
    let _other_hb = Heartbeats::start(other.clone());
    std::thread::sleep(Duration::from_millis(300));
    drop(hb);
    let s = owner
        .wait_status(WAIT, |s| s.watchdog_trips >= 1)
        .unwrap_or_else(|| panic!("no trip: {:?}", owner.status()));
    assert_eq!(s.state, RigState::Disarmed);
    assert!(s.foreign > 0, "{s:?}");
    // Disarmed by the trip, the rig is free again: the other controller may arm it.
    let s = owner.wait_status(WAIT, |s| s.owner.is_none()).unwrap();
    assert_eq!(s.state, RigState::Disarmed);
    other.arm(true).unwrap();
    let s = other
        .wait_status(WAIT, |s| s.state == RigState::Armed)
        .unwrap();
    assert_eq!(s.owner, Some(other.owner()));
}

fn bridge_run(p: u16, id: &str, duration: &str) -> Command {
    let mut c = harness::batwing();
    c.args(["bridge", "run", "--id", id, "--port", &p.to_string()])
        .args(["--duration", duration, "--rig-timeout", "20", "--no-local"]);
    c
}

/// Finding 4 of the issue: a second `bridge run` ended the first one's flight. Now it is
/// refused naming the owner, exits non-zero, and sends nothing: the first bridge's flight
/// stays Running throughout and its run ends normally.
#[test]
fn a_second_bridge_is_refused_and_the_first_flight_goes_on() {
    let _serial = serial();
    let p = port(3);
    let _rig = spawn_rig(p, "shared");
    let observer = client(p, "shared");
    let telemetry = observer.take_telemetry().unwrap();
    let first = bridge_run(p, "shared", "14")
        .arg("--json")
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut first = Proc(first);
    sample_where(&telemetry, WAIT, |t| {
        t.flags & flags::RUNNING != 0 && t.crank_rate > 30.0
    });
    let flying = observer.status().unwrap();
    let owner = flying.owner.expect("the first bridge owns the rig");
    let second = bridge_run(p, "shared", "3")
        .arg("--key")
        .arg(second_key().1)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let end_of_second = Instant::now();
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert!(!second.status.success(), "{second:?}");
    assert!(
        stderr.contains(&format!("is owned by key {owner}")),
        "names the owner: {stderr}"
    );
    // Every sample while the second bridge tried, and a second after, shows the flight.
    let mut samples = 0;
    while let Ok((at, t)) = telemetry.recv_timeout(WAIT) {
        assert_ne!(t.flags & flags::RUNNING, 0, "the flight was touched: {t:?}");
        samples += 1;
        if at > end_of_second + Duration::from_secs(1) {
            break;
        }
    }
    assert!(samples > 1000, "{samples}");
    let s = observer.status().unwrap();
    assert_eq!(s.state, RigState::Running);
    assert_eq!(s.owner, Some(owner));
    assert_eq!(
        (s.foreign, s.rejected),
        (flying.foreign, flying.rejected),
        "the second bridge sent nothing"
    );
    let status = first.0.wait().unwrap();
    let mut out = String::new();
    std::io::Read::read_to_string(&mut first.0.stdout.take().unwrap(), &mut out).unwrap();
    assert!(status.success(), "the first bridge's run: {status:?} {out}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).expect("summary JSON");
    assert_eq!(v["final_state"], "Disarmed", "{v}");
    assert_eq!(v["watchdog_trips"], 0, "{v}");
    assert_eq!(v["rig_rejected"], 0, "{v}");
}

/// A motor command of the owner with its sequence number sent again, and an older one
/// (signed anew: a reordering, not a byte-for-byte replay), are refused as stale and
/// counted; neither changes the set point.
#[test]
fn replayed_sequence_numbers_are_refused() {
    let _serial = serial();
    let p = port(4);
    let _rig = spawn_rig(p, "replay");
    let c = client(p, "replay");
    let _hb = arm_and_run(&c, 6.0);
    let seq = c.motor(7.0, 40.0, false).unwrap();
    state_is(&c, RigState::Running);
    // Frames signed with the owner's key on a link of their own, with fresh stamps and
    // old sequence numbers: the signature passes, the sequence check refuses them.
    let raw = ZenohArgs::loopback(p).open(Role::Connect).unwrap();
    let key = RigKeys::new("replay").unwrap().key(keys::MOTOR);
    let signer = std::sync::Mutex::new(harness::signer(harness::own_key()));
    let put = |seq: u32, hz: f32| {
        let mut buf = [0u8; MAX_MESSAGE_LEN];
        let payload = encode_signed(
            &MotorCommand {
                seq,
                owner: c.owner(),
                frequency_hz: hz,
                ramp_hz_per_s: 40.0,
                stop: false,
            },
            &mut signer.lock().unwrap(),
            &key,
            stamp_now(),
            &mut buf,
        )
        .unwrap()
        .to_vec();
        raw.put(key.clone(), payload).wait().unwrap();
    };
    put(seq, 15.0);
    let s = c
        .wait_status(WAIT, |s| s.stale_seq >= 1)
        .unwrap_or_else(|| panic!("replay not refused: {:?}", c.status()));
    assert_eq!(reason(&s), RejectReason::StaleSeq { last: seq });
    put(seq - 1, 16.0);
    let s = c.wait_status(WAIT, |s| s.stale_seq >= 2).unwrap();
    assert_eq!(reason(&s), RejectReason::StaleSeq { last: seq });
    assert_eq!(s.last_rejection.unwrap().seq, seq - 1);
    // The set point is still the owner's 7 Hz.
    let telemetry = c.take_telemetry().unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let mut last = None;
    while let Ok((_, t)) = telemetry.try_recv() {
        last = Some(t);
    }
    let f = last.unwrap().crank_rate / std::f32::consts::TAU;
    assert!((f - 7.0).abs() < 1.0, "still near 7 Hz, not 15: {f}");
    assert_eq!(c.status().unwrap().stale_seq, 2);
}

fn estop_cli(p: u16, id: &str, extra: &[&str]) -> String {
    // The operator is the second controller (its own key, authorized by the rig).
    let out = harness::batwing()
        .args(["bridge", "estop", "--id", id, "--port", &p.to_string()])
        .arg("--key")
        .arg(second_key().1)
        .args(extra)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The e-stop latch with the rig process: an operator's `bridge estop` stops a flight it
/// does not own, motor and arm are refused until the reset, the operator's reset releases
/// to Disarmed and the rig records and logs who released it; the owner's own release is
/// recorded as the owner's.
#[test]
fn estop_latches_and_its_release_is_recorded_with_who_released_it() {
    let _serial = serial();
    let p = port(5);
    let mut rig = Proc(
        rig_command(p, "latch", &RELAXED_WATCHDOG)
            .arg("--authorized-keys")
            .arg(authorized_both())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let (lines_tx, lines) = std::sync::mpsc::channel::<String>();
    let stderr = rig.0.stderr.take().unwrap();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            let _ = lines_tx.send(line);
        }
    });
    let c = client(p, "latch");
    let telemetry = c.take_telemetry().unwrap();
    let hb = arm_and_run(&c, 8.0);
    assert!(estop_cli(p, "latch", &[]).contains("EStopped"));
    let s = state_is(&c, RigState::EStopped);
    assert_eq!(s.owner, Some(c.owner()), "the stopped flight's owner");
    sample_where(&telemetry, WAIT, |t| {
        t.flags & flags::ESTOP_LATCHED != 0 && t.crank_rate == 0.0
    });
    let seq = c.motor(5.0, 10.0, false).unwrap();
    assert_eq!(
        reason(&rejected(&c, CommandKind::Motor, seq)),
        RejectReason::EStopLatched
    );
    let seq = c.arm(true).unwrap();
    assert_eq!(
        reason(&rejected(&c, CommandKind::Arm, seq)),
        RejectReason::EStopLatched
    );
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(
        c.status().unwrap().state,
        RigState::EStopped,
        "still latched"
    );
    while let Ok((_, t)) = telemetry.try_recv() {
        assert_eq!(t.crank_rate, 0.0, "never moved while latched");
    }
    assert!(estop_cli(p, "latch", &["--reset"]).contains("Disarmed"));
    let s = state_is(&c, RigState::Disarmed);
    let release = s.last_release.expect("the release is recorded");
    assert!(!release.by_owner, "released by the operator");
    assert_ne!(release.by, c.owner());
    assert_eq!(s.owner, None, "the release frees the rig");
    let logged = format!("e-stop released by operator {}", release.by);
    let deadline = Instant::now() + WAIT;
    loop {
        let line = lines
            .recv_timeout(deadline.saturating_duration_since(Instant::now()))
            .unwrap_or_else(|_| panic!("the rig did not log \"{logged}\""));
        if line.contains(&logged) {
            break;
        }
    }
    // The owner stops and releases its own flight.
    c.arm(true).unwrap();
    state_is(&c, RigState::Armed);
    c.estop(EStopAction::Stop).unwrap();
    state_is(&c, RigState::EStopped);
    c.estop(EStopAction::Reset).unwrap();
    let s = state_is(&c, RigState::Disarmed);
    let release = s.last_release.unwrap();
    assert_eq!((release.by, release.by_owner), (c.owner(), true));
    drop(hb);
}

/// Finding 5 of the issue: one WARN per refused command on a slow stderr froze the rig.
/// Here the rig's stderr is a pipe nobody reads, filled to the brim, and another controller
/// floods out-of-range motor commands: periodic telemetry keeps at least 90 % of its 1 kHz
/// at a real subscriber, and the default 100 ms watchdog trips on time once the owner's
/// heartbeats stop.
#[test]
fn a_flood_of_refused_commands_on_a_full_stderr_blocks_neither_telemetry_nor_the_watchdog() {
    let _serial = serial();
    let p = port(6);
    let (reader, writer) = std::io::pipe().unwrap();
    let mut filler = writer.try_clone().unwrap();
    let _rig = Proc(
        rig_command(p, "flooded", &[])
            .arg("--authorized-keys")
            .arg(authorized_both())
            .stderr(writer)
            .spawn()
            .expect("spawn rig"),
    );
    let owner = client(p, "flooded");
    let flooder = other_client(p, "flooded");
    let telemetry = owner.take_telemetry().unwrap();
    let hb = arm_and_run(&owner, 6.0);
    // Fill the pipe: the filler blocks once it is full (64 KiB) and stays blocked.
    let filled = Arc::new(AtomicUsize::new(0));
    let f = filled.clone();
    std::thread::spawn(move || {
        let chunk = [b'.'; 1024];
        while filler.write_all(&chunk).is_ok() {
            f.fetch_add(chunk.len(), Ordering::Relaxed);
        }
    });
    let mut last = usize::MAX;
    loop {
        std::thread::sleep(Duration::from_millis(300));
        let now = filled.load(Ordering::Relaxed);
        if now == last {
            break;
        }
        last = now;
    }
    assert!(
        last > 0 && last <= 64 * 1024,
        "the pipe is full and its writer blocked after {last} bytes"
    );
    // The flood: 50 refused commands every 10 ms for 3 s, from another controller.
    let stop_flood = Arc::new(AtomicBool::new(false));
    let (s, fl) = (stop_flood.clone(), flooder.clone());
    let flood = std::thread::spawn(move || {
        let mut sent = 0u32;
        while !s.load(Ordering::Relaxed) {
            for _ in 0..50 {
                fl.motor(25.0, 40.0, false).unwrap();
                sent += 1;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        sent
    });
    while telemetry.try_recv().is_ok() {}
    let window_start = Instant::now() + Duration::from_millis(500);
    let window = Duration::from_secs(2);
    let mut periodic = 0u32;
    loop {
        let (at, t) = telemetry
            .recv_timeout(Duration::from_secs(2))
            .expect("telemetry during the flood");
        if at >= window_start + window {
            break;
        }
        if at >= window_start && t.flags & flags::COMMAND_ECHO == 0 {
            periodic += 1;
        }
    }
    let s = owner.status().unwrap();
    assert!(
        s.rejected >= 2000,
        "the flood was refused: {} refused",
        s.rejected
    );
    assert!(
        periodic >= 1800,
        "periodic telemetry at {} Hz during the flood (nominal 1000)",
        periodic as f64 / window.as_secs_f64()
    );
    // The owner goes silent while the flood goes on: the watchdog trips on time.
    drop(hb);
    let silent_at = Instant::now();
    let tripped = loop {
        let (at, t) = telemetry
            .recv_timeout(Duration::from_secs(2))
            .expect("telemetry after the heartbeats stopped");
        if t.flags & flags::WATCHDOG_TRIPPED != 0 {
            break (at, t);
        }
    };
    stop_flood.store(true, Ordering::Relaxed);
    let sent = flood.join().unwrap();
    let s = owner
        .wait_status(WAIT, |s| s.watchdog_trips >= 1)
        .expect("trip reported");
    let since_contact = tripped.1.rig_time_ns - s.last_contact_ns;
    eprintln!(
        "flood: {sent} refused commands sent, {} refused by the rig; periodic telemetry {:.1} Hz; \
         watchdog tripped {:.1} ms after the last heartbeat, seen {:.1} ms after the heartbeats stopped",
        s.rejected,
        periodic as f64 / window.as_secs_f64(),
        since_contact as f64 / 1e6,
        (tripped.0 - silent_at).as_secs_f64() * 1e3
    );
    assert!(
        since_contact <= 150_000_000,
        "tripped {} ms after the last heartbeat (watchdog 100 ms)",
        since_contact / 1_000_000
    );
    assert!(
        tripped.0 - silent_at < Duration::from_secs(1),
        "the trip reached the subscriber {:?} after the heartbeats stopped",
        tripped.0 - silent_at
    );
    assert!(sent >= 2000, "{sent} commands flooded");
    drop(reader);
}
