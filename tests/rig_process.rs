//! The virtual rig in its own process, real Zenoh sessions on loopback, a unique port per
//! test: gap-free telemetry, the watchdog after a killed bridge, the e-stop latch, bad
//! payloads and out-of-range commands.

use std::process::{Child, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};

use batwing_bridge::client::RigClient;
use batwing_protocol::safety::ServoWave;
use batwing_protocol::{
    encode, flags, keys, CommandKind, EStopAction, Field, MotorCommand, RejectReason, RigState,
    HEADER_LEN, MAX_MESSAGE_LEN, SCHEMA_VERSION,
};
use batwing_session::{RigKeys, Role, ZenohArgs};
use zenoh::Wait;

mod harness;
use harness::{
    arm_and_run, client, sample_where, serial, signal, spawn_rig, state_is, Heartbeats, Proc,
    RELAXED_WATCHDOG, WAIT,
};

/// This file's loopback ports.
fn port(test: u16) -> u16 {
    harness::port(20_000, test)
}

fn rejected(c: &RigClient, kind: CommandKind, seq: u32) -> RejectReason {
    c.wait_status(WAIT, |s| {
        s.last_rejection
            .is_some_and(|r| r.kind == kind && r.seq == seq)
    })
    .unwrap_or_else(|| panic!("{kind:?} #{seq} not refused: {:?}", c.status()))
    .last_rejection
    .unwrap()
    .reason
}

#[test]
fn ten_seconds_at_1khz_without_a_gap() {
    let _serial = serial();
    let p = port(1);
    let _rig = spawn_rig(p, "gapless", &RELAXED_WATCHDOG);
    let out = harness::batwing()
        .args([
            "bridge",
            "run",
            "--id",
            "gapless",
            "--port",
            &p.to_string(),
            "--duration",
            "10",
            "--json",
            "--rig-timeout",
            "20",
        ])
        .stderr(Stdio::piped())
        .output()
        .expect("run bridge");
    assert!(out.status.success(), "bridge failed: {out:?}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("summary JSON");
    let link = &v["link"];
    let received = link["received"].as_u64().unwrap();
    let first = link["first_seq"].as_u64().unwrap();
    let last = link["last_seq"].as_u64().unwrap();
    assert_eq!(link["gaps"], 0, "{v}");
    assert_eq!(received, last - first + 1, "every sample arrived once: {v}");
    assert!(received >= 10_000, "10 s at 1 kHz: {received}");
    for k in [
        "dropped_empty",
        "dropped_wrong_version",
        "dropped_malformed",
        "dropped_trailing",
        "local_overflow",
    ] {
        assert_eq!(link[k], 0, "{k}: {v}");
    }
    assert_eq!(v["rig_rejected"], 0, "{v}");
    assert_eq!(v["rig_sequence_gaps"], 0, "{v}");
    assert_eq!(v["watchdog_trips"], 0, "{v}");
    assert_eq!(
        v["final_state"], "Disarmed",
        "the bridge disarms before it exits"
    );
    assert!(v["wingbeats"].as_u64().unwrap() > 50, "{v}");
}

#[test]
fn killed_bridge_stops_the_rig_within_two_watchdog_times() {
    let _serial = serial();
    let p = port(2);
    let _rig = spawn_rig(p, "orphan", &[]);
    let observer = client(p, "orphan");
    let telemetry = observer.take_telemetry().unwrap();
    let mut bridge = bridge_flying(p, "orphan", &telemetry);
    bridge.0.kill().unwrap();
    let _ = bridge.0.wait();
    let stopped = sample_where(&telemetry, WAIT, |t| t.crank_rate == 0.0);
    assert_ne!(stopped.flags & flags::WATCHDOG_TRIPPED, 0, "{stopped:?}");
    assert_eq!(stopped.flags & flags::ARMED, 0);
    let s = observer
        .wait_status(WAIT, |s| s.watchdog_trips >= 1)
        .expect("trip reported");
    assert_eq!(s.state, RigState::Disarmed);
    assert_eq!(s.watchdog_trips, 1);
    // Two documented watchdog times (100 ms), not the rig's own report of its setting.
    let since_contact = stopped.rig_time_ns - s.last_contact_ns;
    assert!(
        since_contact <= 200_000_000,
        "stopped {} ms after the last heartbeat",
        since_contact / 1_000_000,
    );
}

/// A `bridge run` process on rig `id`, returned once the observer's `telemetry` shows the
/// rig flapping at speed.
fn bridge_flying(
    p: u16,
    id: &str,
    telemetry: &std::sync::mpsc::Receiver<(Instant, batwing_protocol::Telemetry)>,
) -> Proc {
    let bridge = Proc(
        harness::batwing()
            .args(["bridge", "run", "--id", id, "--port", &p.to_string()])
            .args(["--duration", "120"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    sample_where(telemetry, Duration::from_secs(60), |t| {
        t.flags & flags::RUNNING != 0 && t.crank_rate > 30.0
    });
    bridge
}

/// The bridge frozen (SIGSTOP, as a hung process or a cut cable looks to the rig): its
/// heartbeats stop and the default watchdog stops the crank within 200 ms of the last one.
#[test]
fn frozen_bridge_stops_the_motor_within_200_ms() {
    let _serial = serial();
    let p = port(6);
    let _rig = spawn_rig(p, "frozen", &[]);
    let observer = client(p, "frozen");
    let telemetry = observer.take_telemetry().unwrap();
    let bridge = bridge_flying(p, "frozen", &telemetry);
    signal(bridge.0.id(), "-STOP");
    let stopped = sample_where(&telemetry, WAIT, |t| t.crank_rate == 0.0);
    let s = observer
        .wait_status(WAIT, |s| s.watchdog_trips >= 1)
        .expect("trip reported");
    signal(bridge.0.id(), "-CONT");
    let since_contact = stopped.rig_time_ns - s.last_contact_ns;
    assert!(
        since_contact <= 200_000_000,
        "crank stopped {} ms after the last heartbeat",
        since_contact / 1_000_000
    );
}

/// The rig's own process stalls (SIGSTOP for 400 ms, four default watchdog times) while the
/// bridge's heartbeats go on: the stall is the rig's, not the link's, and the watchdog must
/// not trip once the rig runs again and reads the heartbeats that waited.
#[test]
fn a_stalled_rig_does_not_trip_its_watchdog_on_heartbeats_that_waited() {
    let _serial = serial();
    let p = port(7);
    let rig = spawn_rig(p, "stalled", &[]);
    let c = Arc::new(client(p, "stalled"));
    let _hb = arm_and_run(&c, 6.0);
    std::thread::sleep(Duration::from_millis(500));
    for _ in 0..3 {
        signal(rig.0.id(), "-STOP");
        std::thread::sleep(Duration::from_millis(400));
        signal(rig.0.id(), "-CONT");
        std::thread::sleep(Duration::from_millis(600));
    }
    let s = c.wait_status(WAIT, |_| true).unwrap();
    assert_eq!(s.watchdog_trips, 0, "{s:?}");
    assert_eq!(s.state, RigState::Running, "{s:?}");
}

#[test]
fn estop_latches_and_refuses_until_reset() {
    let _serial = serial();
    let p = port(3);
    let _rig = spawn_rig(p, "estop", &RELAXED_WATCHDOG);
    let c = Arc::new(client(p, "estop"));
    let telemetry = c.take_telemetry().unwrap();
    let hb = arm_and_run(&c, 8.0);
    std::thread::sleep(Duration::from_millis(500));
    c.estop(EStopAction::Stop).unwrap();
    state_is(&c, RigState::EStopped);
    // The crank stops and stays stopped with the latch shown in the telemetry.
    sample_where(&telemetry, WAIT, |t| {
        t.flags & flags::ESTOP_LATCHED != 0 && t.crank_rate == 0.0
    });
    let seq = c.arm(true).unwrap();
    assert_eq!(
        rejected(&c, CommandKind::Arm, seq),
        RejectReason::EStopLatched
    );
    let seq = c.motor(5.0, 10.0, false).unwrap();
    assert_eq!(
        rejected(&c, CommandKind::Motor, seq),
        RejectReason::EStopLatched
    );
    let seq = c.arm(false).unwrap();
    assert_eq!(
        rejected(&c, CommandKind::Arm, seq),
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
    c.estop(EStopAction::Reset).unwrap();
    state_is(&c, RigState::Disarmed);
    c.arm(true).unwrap();
    state_is(&c, RigState::Armed);
    drop(hb);
}

#[test]
fn bad_payloads_are_counted_and_dropped_while_the_rig_runs() {
    let _serial = serial();
    let p = port(4);
    let _rig = spawn_rig(p, "garbage", &RELAXED_WATCHDOG);
    let c = Arc::new(client(p, "garbage"));
    let telemetry = c.take_telemetry().unwrap();
    let hb = arm_and_run(&c, 6.0);
    let before = c.status().unwrap();
    let raw = ZenohArgs::loopback(p).open(Role::Connect).unwrap();
    let keys = RigKeys::new("garbage").unwrap();
    let mut buf = [0u8; MAX_MESSAGE_LEN];
    let good = encode(
        &MotorCommand {
            seq: 9999,
            owner: c.owner(),
            frequency_hz: 19.0,
            ramp_hz_per_s: 40.0,
            stop: false,
        },
        &mut buf,
    )
    .unwrap()
    .to_vec();
    let mut wrong_version = good.clone();
    wrong_version[0] = 1;
    // Two bytes after the message, under a right CRC-32 (neither nothing nor a signature).
    let mut trailing = good.clone();
    trailing.extend_from_slice(&[0, 0]);
    let crc = batwing_protocol::crc32(&[&trailing[..1], &trailing[HEADER_LEN..]]);
    trailing[1..HEADER_LEN].copy_from_slice(&crc.to_le_bytes());
    let truncated = good[..good.len() - 1].to_vec();
    let garbage = vec![SCHEMA_VERSION, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff];
    // The version and the command, their checksum one bit off.
    let mut corrupted = good.clone();
    corrupted[2] ^= 0x01;
    let bad: [(&str, Vec<u8>); 7] = [
        (keys::MOTOR, corrupted),
        (keys::MOTOR, wrong_version),
        (keys::MOTOR, trailing),
        (keys::MOTOR, truncated),
        (keys::SERVO, garbage.clone()),
        (keys::ARM, garbage),
        (keys::ESTOP, vec![]),
    ];
    for (suffix, payload) in bad {
        raw.put(keys.key(suffix), payload).wait().unwrap();
    }
    let s = c
        .wait_status(WAIT, |s| s.dropped.total() >= before.dropped.total() + 7)
        .unwrap_or_else(|| panic!("drops not counted: {:?}", c.status()));
    assert_eq!(s.dropped.wrong_version, 1);
    assert_eq!(s.dropped.trailing, 1);
    assert_eq!(s.dropped.malformed, 3);
    assert_eq!(s.dropped.empty, 1);
    assert_eq!(s.dropped.checksum, 1);
    // Nothing was acted on: still running at the old target, e-stop not pressed.
    assert_eq!(s.state, RigState::Running);
    assert_eq!(
        s.rejected, before.rejected,
        "dropped payloads are not commands"
    );
    std::thread::sleep(Duration::from_millis(1500));
    let mut last = None;
    while let Ok((_, t)) = telemetry.try_recv() {
        last = Some(t);
    }
    let t = last.expect("telemetry keeps flowing");
    let f = t.crank_rate / std::f32::consts::TAU;
    assert!((f - 6.0).abs() < 1.5, "still near 6 Hz, not 19: {f}");
    // (Telemetry gaps are checked by the 10 s test; here a second peer joins mid-run.)
    assert!(
        t.rig_time_ns > s.rig_time_ns + 1_000_000_000,
        "the rig's clock runs on"
    );
    assert_eq!(c.status().unwrap().state, RigState::Running);
    drop(hb);
}

#[test]
fn out_of_range_commands_are_refused_with_their_reason() {
    let _serial = serial();
    let p = port(5);
    let _rig = spawn_rig(p, "limits", &RELAXED_WATCHDOG);
    let c = Arc::new(client(p, "limits"));
    let seq = c.motor(5.0, 10.0, false).unwrap();
    assert_eq!(
        rejected(&c, CommandKind::Motor, seq),
        RejectReason::NotArmed
    );
    let hb = Heartbeats::start(c.clone());
    c.arm(true).unwrap();
    state_is(&c, RigState::Armed);
    let field_of = |r: RejectReason| match r {
        RejectReason::OutOfRange { field, .. } => field,
        other => panic!("expected out of range, got {other:?}"),
    };
    let seq = c.motor(25.0, 10.0, false).unwrap();
    let r = rejected(&c, CommandKind::Motor, seq);
    assert_eq!(field_of(r), Field::FrequencyHz);
    if let RejectReason::OutOfRange { value, max, .. } = r {
        assert_eq!((value, max), (25.0, 20.0));
    }
    let seq = c.motor(10.0, 1000.0, false).unwrap();
    assert_eq!(
        field_of(rejected(&c, CommandKind::Motor, seq)),
        Field::RampHzPerS
    );
    let seq = c
        .servo(ServoWave {
            pitch_amplitude: 0.2,
            pitch_phase: 0.0,
            pitch_offset: 70f32.to_radians(),
            twist_ratio: 1.0,
        })
        .unwrap();
    assert_eq!(
        field_of(rejected(&c, CommandKind::Servo, seq)),
        Field::PitchOffset
    );
    let seq = c
        .servo(ServoWave {
            pitch_amplitude: 0.2,
            pitch_phase: f32::NAN,
            pitch_offset: 0.0,
            twist_ratio: 1.0,
        })
        .unwrap();
    assert_eq!(
        rejected(&c, CommandKind::Servo, seq),
        RejectReason::NotFinite(Field::PitchPhase)
    );
    let s = c.status().unwrap();
    assert_eq!(s.state, RigState::Armed, "nothing was clamped into motion");
    assert_eq!(s.rejected, 5);
    drop(hb);
}

/// Waits up to `limit` for `child` to exit; its status, or None if it is still running.
fn exit_within(child: &mut Child, limit: Duration) -> Option<std::process::ExitStatus> {
    let deadline = Instant::now() + limit;
    while Instant::now() < deadline {
        if let Some(s) = child.try_wait().unwrap() {
            return Some(s);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    None
}

/// `batwing tail --json | head -n 5`: one JSON object per line, telemetry in the same form
/// as the MCAP channel, and the tail exits cleanly once the reader closes the pipe.
#[test]
fn tail_json_prints_objects_and_exits_on_a_closed_pipe() {
    use std::io::BufRead;
    let _serial = serial();
    let p = port(8);
    let _rig = spawn_rig(p, "tailed", &RELAXED_WATCHDOG);
    let _c = client(p, "tailed");
    let mut tail = Proc(
        harness::batwing()
            .args(["tail", "--json", "--id", "tailed", "--port", &p.to_string()])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let mut reader = std::io::BufReader::new(tail.0.stdout.take().unwrap());
    let mut lines = Vec::new();
    for _ in 0..5 {
        let mut line = String::new();
        reader.read_line(&mut line).unwrap();
        lines.push(serde_json::from_str::<serde_json::Value>(&line).unwrap());
    }
    drop(reader);
    let t = lines
        .iter()
        .find(|v| v["type"] == "telemetry")
        .expect("a telemetry line");
    assert!(t["key"].as_str().unwrap().ends_with("/tailed/telemetry"));
    for field in ["local_seq", "rig_time_s", "crank_hz", "balance", "armed"] {
        assert!(!t["message"][field].is_null(), "{field} in {t}");
    }
    let status = exit_within(&mut tail.0, Duration::from_secs(10))
        .expect("the tail exits once its reader has gone");
    assert!(status.success(), "{status:?}");
}

/// `batwing bridge estop` latches the rig's e-stop and `--reset` releases it, each
/// confirmed by the rig's status.
#[test]
fn bridge_estop_command_latches_and_resets() {
    let _serial = serial();
    let p = port(9);
    let _rig = spawn_rig(p, "pressed", &RELAXED_WATCHDOG);
    let c = client(p, "pressed");
    let estop = |extra: &[&str]| {
        let out = harness::batwing()
            .args([
                "bridge",
                "estop",
                "--id",
                "pressed",
                "--port",
                &p.to_string(),
            ])
            .args(extra)
            .output()
            .unwrap();
        assert!(out.status.success(), "{out:?}");
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    assert!(estop(&[]).contains("EStopped"));
    state_is(&c, RigState::EStopped);
    assert!(estop(&["--reset"]).contains("Disarmed"));
    state_is(&c, RigState::Disarmed);
}
