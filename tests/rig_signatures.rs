//! Signed commands against an outsider, with real processes: the virtual rig and
//! `batwing bridge run` (one default key in the test's configuration directory, no key
//! flags), and an outsider that is a real Zenoh session in client mode on the rig's
//! loopback port, which receives every command the bridge sends. The outsider has
//! everything but the key: it copies the owner id from the status, replays captured frames
//! byte for byte, and forges frames with a key of its own. The rig refuses all of it and
//! counts it (`dropped.unsigned`, `forged`, `replayed`), the flight goes on, a frozen bridge
//! still disarms the rig within 200 ms whatever the outsider sends, and a restarted rig or
//! bridge refuses the frames from before the restart.

#![allow(
    clippy::too_many_lines,
    reason = "each test reads as one scenario from start to end"
)]

use std::io::{BufRead, BufReader, Read};
use std::process::{ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Receiver;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use batwing_bridge::client::RigClient;
use batwing_protocol::auth::{Key, Signer, SECRET_LEN};
use batwing_protocol::{
    encode, encode_signed, flags, keys, ArmCommand, Command, Heartbeat, MotorCommand, OwnerId,
    RigState, RigStatus, Telemetry, MAX_MESSAGE_LEN,
};
use batwing_session::signing::stamp_now;
use batwing_session::{RigKeys, Role, ZenohArgs};
use zenoh::{Session, Wait};

mod harness;
use harness::{serial, signal, Proc, RELAXED_WATCHDOG, WAIT};

/// This file's loopback ports.
fn port(test: u16) -> u16 {
    harness::port(50_000, test)
}

/// The command keys of a rig.
const COMMAND_KEYS: [&str; 5] = [
    keys::MOTOR,
    keys::SERVO,
    keys::ARM,
    keys::ESTOP,
    keys::HEARTBEAT,
];

/// A Zenoh session in client mode on the rig's loopback port: not the bridge's, without
/// its key.
fn outsider(port: u16) -> Session {
    let mut config = ZenohArgs::loopback(port).config(Role::Connect).unwrap();
    config.insert_json5("mode", "\"client\"").unwrap();
    zenoh::open(config).wait().unwrap()
}

/// A captured frame: its key and its payload.
type Frame = (String, Vec<u8>);

/// The outsider's capture of every command frame put on a rig's keys: (key, payload).
struct Capture {
    _session: Session,
    frames: Arc<Mutex<Vec<Frame>>>,
    _sub: zenoh::pubsub::Subscriber<()>,
}

impl Capture {
    fn start(port: u16, id: &str) -> Self {
        let session = outsider(port);
        let frames = Arc::new(Mutex::new(Vec::new()));
        let f = frames.clone();
        let sub = session
            .declare_subscriber(format!("batwing/rig/{id}/**"))
            .callback(move |s| {
                let key = s.key_expr().as_str().to_string();
                if COMMAND_KEYS.iter().any(|k| key.ends_with(k)) {
                    let bytes = s.payload().to_bytes().into_owned();
                    f.lock().unwrap().push((key, bytes));
                }
            })
            .wait()
            .unwrap();
        Self {
            _session: session,
            frames,
            _sub: sub,
        }
    }

    fn frames(&self) -> Vec<Frame> {
        self.frames.lock().unwrap().clone()
    }

    /// The captured frames on keys ending with `suffix`.
    fn on(&self, suffix: &str) -> Vec<Frame> {
        self.frames()
            .into_iter()
            .filter(|(k, _)| k.ends_with(suffix))
            .collect()
    }
}

/// Puts each frame again, byte for byte, from `session`; returns how many.
fn replay(session: &Session, frames: &[Frame]) -> u32 {
    for (key, bytes) in frames {
        session.put(key.clone(), bytes.clone()).wait().unwrap();
    }
    frames.len() as u32
}

/// Puts `msg` unsigned (a v4 frame built from docs/protocol.md, valid CRC, no signature).
fn put_unsigned<M: Command>(session: &Session, id: &str, suffix: &str, msg: &M) {
    let mut buf = [0u8; MAX_MESSAGE_LEN];
    let bytes = encode(msg, &mut buf).unwrap().to_vec();
    session
        .put(RigKeys::new(id).unwrap().key(suffix), bytes)
        .wait()
        .unwrap();
}

/// Puts `msg` signed with `signer`, whatever owner it names (a forgery when the key is
/// not the owner's).
fn put_signed_by<M: Command>(session: &Session, id: &str, suffix: &str, msg: &M, s: &mut Signer) {
    let key = RigKeys::new(id).unwrap().key(suffix);
    let mut buf = [0u8; MAX_MESSAGE_LEN];
    let bytes = encode_signed(msg, s, &key, stamp_now(), &mut buf)
        .unwrap()
        .to_vec();
    session.put(key, bytes).wait().unwrap();
}

/// A key the rig does not know.
fn outsiders_key() -> Signer {
    let mut secret = [0u8; SECRET_LEN];
    secret[..8].copy_from_slice(&(std::process::id() as u64).to_le_bytes());
    secret[8] = 0x5A;
    Signer::new(Key::new(secret), 0, 0)
}

/// Every kind of outsider frame that names `owner`: unsigned and forged motor 14.35 Hz,
/// disarm and heartbeat.
fn impersonate(session: &Session, id: &str, owner: OwnerId, forger: &mut Signer, seq: u32) {
    let motor = MotorCommand {
        seq,
        owner,
        frequency_hz: 14.35,
        ramp_hz_per_s: 50.0,
        stop: false,
    };
    let disarm = ArmCommand {
        seq,
        owner,
        arm: false,
    };
    let hb = Heartbeat {
        seq,
        owner,
        sender_time_ns: 0,
    };
    put_unsigned(session, id, keys::MOTOR, &motor);
    put_unsigned(session, id, keys::ARM, &disarm);
    put_unsigned(session, id, keys::HEARTBEAT, &hb);
    put_signed_by(session, id, keys::MOTOR, &motor, forger);
    put_signed_by(session, id, keys::ARM, &disarm, forger);
    put_signed_by(session, id, keys::HEARTBEAT, &hb, forger);
}

/// A `bridge run` process (default key, no key flags) with its stderr collected.
struct Bridge {
    proc: Proc,
    stderr: Arc<Mutex<String>>,
}

impl Bridge {
    fn spawn(port: u16, id: &str, duration: &str) -> Self {
        let mut child = harness::batwing()
            .args(["bridge", "run", "--id", id, "--port", &port.to_string()])
            .args([
                "--duration",
                duration,
                "--no-local",
                "--rig-timeout",
                "20",
                "--json",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn bridge");
        let stderr = Arc::new(Mutex::new(String::new()));
        let (pipe, text) = (child.stderr.take().unwrap(), stderr.clone());
        std::thread::spawn(move || {
            for line in BufReader::new(pipe).lines().map_while(Result::ok) {
                let mut t = text.lock().unwrap();
                t.push_str(&line);
                t.push('\n');
            }
        });
        Self {
            proc: Proc(child),
            stderr,
        }
    }

    /// Waits for the exit; the status and the JSON summary (Null when none).
    fn finish(&mut self, limit: Duration) -> (ExitStatus, serde_json::Value) {
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = self.proc.0.try_wait().unwrap() {
                break s;
            }
            assert!(
                t0.elapsed() < limit,
                "bridge still running:\n{}",
                self.text()
            );
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut out = String::new();
        let _ = self.proc.0.stdout.take().unwrap().read_to_string(&mut out);
        std::thread::sleep(Duration::from_millis(100));
        (status, serde_json::from_str(out.trim()).unwrap_or_default())
    }

    fn text(&self) -> String {
        self.stderr.lock().unwrap().clone()
    }
}

/// An observer of the rig (the default key, sends nothing) and its telemetry.
fn observer(port: u16, id: &str) -> (RigClient, Receiver<(Instant, Telemetry)>) {
    let c = harness::client(port, id);
    let t = c.take_telemetry().unwrap();
    (c, t)
}

/// Waits until the rig runs at speed; the status then.
fn flying(obs: &RigClient, telemetry: &Receiver<(Instant, Telemetry)>) -> RigStatus {
    harness::sample_where(telemetry, Duration::from_secs(60), |t| {
        t.flags & flags::RUNNING != 0 && t.crank_rate > 30.0
    });
    obs.wait_status(WAIT, |s| s.owner.is_some() && s.state == RigState::Running)
        .expect("flying status")
}

/// Crank frequency of a sample, Hz.
fn hz(t: &Telemetry) -> f32 {
    t.crank_rate / std::f32::consts::TAU
}

/// Asserts a bridge run ended normally with an undisturbed flight.
fn assert_clean_run(status: ExitStatus, v: &serde_json::Value, text: &str) {
    assert!(status.success(), "bridge run: {status:?}\n{text}");
    assert_eq!(v["final_state"], "Disarmed", "{v}");
    assert_eq!(v["watchdog_trips"], 0, "{v}");
    assert_eq!(v["rig_rejected"], 0, "{v}");
}

/// An outsider that copies the owner id (unsigned), forges signatures with its own key,
/// and replays every frame it captured of the bridge byte for byte, for 2 s during the
/// flight: all of it is refused and counted, every telemetry sample shows the flight
/// running at the bridge's frequency (never the outsider's 14.35 Hz), and the bridge's run
/// ends normally. On main the copied id alone took the rig.
#[test]
fn an_outsider_copying_replaying_or_forging_is_refused_and_the_flight_goes_on() {
    let _serial = serial();
    let p = port(1);
    let _rig = harness::spawn_rig(p, "guarded", &RELAXED_WATCHDOG);
    let (obs, telemetry) = observer(p, "guarded");
    let capture = Capture::start(p, "guarded");
    let mut bridge = Bridge::spawn(p, "guarded", "7");
    let before = flying(&obs, &telemetry);
    let owner = before.owner.unwrap();
    // The bridge prints its plan: `… → f 9.090 Hz …`.
    let text = bridge.text();
    let commanded: f32 = text
        .split("→ f ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|f| f.parse().ok())
        .unwrap_or_else(|| panic!("no commanded frequency in:\n{text}"));
    assert!((commanded - 14.35).abs() > 2.0, "{commanded}");
    harness::sample_where(&telemetry, WAIT, |t| (hz(t) - commanded).abs() < 0.2);
    while telemetry.try_recv().is_ok() {}
    // What the outsider captured of the bridge so far (its own puts come back to its
    // subscriber too, and are not replayed).
    let captured = capture.frames();
    let z = outsider(p);
    let mut forger = outsiders_key();
    let (mut impersonated, mut replayed) = (0u32, 0u32);
    let t0 = Instant::now();
    let mut seq = 1_000_000;
    while t0.elapsed() < Duration::from_secs(2) {
        impersonate(&z, "guarded", owner, &mut forger, seq);
        impersonated += 1;
        seq += 1;
        replayed += replay(&z, &captured);
        std::thread::sleep(Duration::from_millis(50));
    }
    let on = |suffix| captured.iter().filter(|(k, _)| k.ends_with(suffix)).count();
    assert!(
        on(keys::ARM) > 0 && on(keys::MOTOR) > 0 && on(keys::HEARTBEAT) > 0,
        "the outsider saw the bridge's arm, motor commands and heartbeats"
    );
    let s = obs
        .wait_status(WAIT, |s| {
            s.dropped.unsigned >= before.dropped.unsigned + 3 * impersonated
                && s.dropped.forged >= before.dropped.forged + 3 * impersonated
                && s.dropped.replayed >= before.dropped.replayed + replayed
        })
        .unwrap_or_else(|| {
            panic!(
                "not all refused ({impersonated} rounds, {replayed} replays): {:?}",
                obs.status()
            )
        });
    eprintln!(
        "outsider: {impersonated} rounds of 3 unsigned + 3 forged frames, {replayed} replays; \
         rig dropped {:?}",
        s.dropped
    );
    assert_eq!(s.state, RigState::Running);
    assert_eq!(s.owner, Some(owner));
    assert_eq!(
        s.rejected, before.rejected,
        "nothing of it reached the state machine"
    );
    let mut samples = 0;
    while let Ok((at, t)) = telemetry.try_recv() {
        if at > t0 + Duration::from_millis(300) {
            assert_ne!(t.flags & flags::RUNNING, 0, "the flight was touched: {t:?}");
            assert!(
                (hz(&t) - commanded).abs() < 1.0,
                "{} Hz, not {commanded}",
                hz(&t)
            );
            samples += 1;
        }
    }
    assert!(samples > 1000, "{samples} samples");
    let (status, v) = bridge.finish(Duration::from_secs(30));
    assert_clean_run(status, &v, &bridge.text());
}

/// The bridge frozen (SIGSTOP) while the outsider sends heartbeats every 20 ms under the
/// owner's id (unsigned, forged, and the bridge's own captured heartbeats replayed): the
/// rig disarms within 200 ms of the freeze (default 100 ms watchdog). On main the copied
/// id kept the rig flying.
#[test]
fn a_frozen_bridge_disarms_the_rig_within_200_ms_whatever_the_outsider_sends() {
    let _serial = serial();
    let p = port(2);
    let _rig = harness::spawn_rig(p, "frozen-bridge", &[]);
    let (obs, telemetry) = observer(p, "frozen-bridge");
    let capture = Capture::start(p, "frozen-bridge");
    let mut bridge = Bridge::spawn(p, "frozen-bridge", "30");
    let owner = flying(&obs, &telemetry).owner.unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    let heartbeats = capture.on(keys::HEARTBEAT);
    assert!(!heartbeats.is_empty(), "captured the bridge's heartbeats");
    let feeder = std::thread::spawn(move || {
        let z = outsider(p);
        let mut forger = outsiders_key();
        let mut seq = 2_000_000;
        while !s.load(Ordering::Relaxed) {
            let hb = Heartbeat {
                seq,
                owner,
                sender_time_ns: 0,
            };
            put_unsigned(&z, "frozen-bridge", keys::HEARTBEAT, &hb);
            put_signed_by(&z, "frozen-bridge", keys::HEARTBEAT, &hb, &mut forger);
            let i = seq as usize % heartbeats.len();
            replay(&z, &heartbeats[i..=i]);
            seq += 1;
            std::thread::sleep(Duration::from_millis(20));
        }
    });
    std::thread::sleep(Duration::from_millis(200));
    while telemetry.try_recv().is_ok() {}
    let frozen_at = Instant::now();
    signal(bridge.proc.0.id(), "-STOP");
    let disarmed = loop {
        let (at, t) = telemetry.recv_timeout(WAIT).expect("telemetry");
        if t.flags & flags::ARMED == 0 {
            break (at, t);
        }
        assert!(
            at < frozen_at + Duration::from_secs(3),
            "still armed 3 s after the freeze: {t:?}"
        );
    };
    stop.store(true, Ordering::Relaxed);
    feeder.join().unwrap();
    let took = disarmed.0 - frozen_at;
    let s = obs
        .wait_status(WAIT, |s| s.watchdog_trips >= 1)
        .expect("a trip");
    eprintln!(
        "frozen bridge: disarmed {:.1} ms after SIGSTOP (trip {:.1} ms after the last valid \
         heartbeat); rig dropped {:?}",
        took.as_secs_f64() * 1e3,
        (disarmed.1.rig_time_ns - s.last_contact_ns) as f64 / 1e6,
        s.dropped
    );
    assert_ne!(
        disarmed.1.flags & flags::WATCHDOG_TRIPPED,
        0,
        "{:?}",
        disarmed.1
    );
    assert!(
        took <= Duration::from_millis(200),
        "disarmed {took:?} after the freeze"
    );
    assert!(s.dropped.unsigned > 0 && s.dropped.forged > 0 && s.dropped.replayed > 0);
    signal(bridge.proc.0.id(), "-CONT");
    let (status, _) = bridge.finish(Duration::from_secs(20));
    let text = bridge.text();
    assert_eq!(status.code(), Some(4), "{text}");
    assert!(text.contains("watchdog tripped"), "{text}");
}

/// A flight, then the rig killed (SIGKILL, no clean exit) and started again: every frame
/// of the flight replayed byte for byte to the new rig process is refused as a replay, and
/// the rig stays Disarmed and free.
#[test]
fn a_restarted_rig_refuses_replays_from_before_its_restart() {
    let _serial = serial();
    let p = port(3);
    let mut rig = harness::spawn_rig(p, "restarted", &RELAXED_WATCHDOG);
    let frames = {
        let c = Arc::new(harness::client(p, "restarted"));
        let capture = Capture::start(p, "restarted");
        let hb = harness::arm_and_run(&c, 8.0);
        std::thread::sleep(Duration::from_millis(300));
        drop(hb);
        c.arm(false).unwrap();
        harness::state_is(&c, RigState::Disarmed);
        c.close();
        capture.frames()
    };
    assert!(frames.len() > 10, "{} frames", frames.len());
    std::thread::sleep(Duration::from_millis(200));
    rig.0.kill().unwrap();
    let _ = rig.0.wait();
    let _rig = harness::spawn_rig(p, "restarted", &RELAXED_WATCHDOG);
    let (obs, _t) = observer(p, "restarted");
    let z = outsider(p);
    // The arm first, then everything in order.
    let arms: Vec<_> = frames
        .iter()
        .filter(|(k, _)| k.ends_with(keys::ARM))
        .cloned()
        .collect();
    let n = replay(&z, &arms) + replay(&z, &frames);
    let s = obs
        .wait_status(WAIT, |s| s.dropped.replayed >= n)
        .unwrap_or_else(|| panic!("{n} replays not all refused: {:?}", obs.status()));
    assert_eq!(s.state, RigState::Disarmed);
    assert_eq!(s.owner, None);
    assert_eq!((s.accepted, s.rejected), (0, 0), "{s:?}");
    std::thread::sleep(Duration::from_millis(300));
    let s = obs.status().unwrap();
    assert_eq!((s.state, s.accepted), (RigState::Disarmed, 0));
}

/// Two runs of `bridge run` with the same key: the frames of the first, replayed byte for
/// byte during the second (its arm and its disarm among them), are refused as replays,
/// and the second flight goes on to a normal end.
#[test]
fn a_restarted_bridge_is_not_disturbed_by_replays_of_its_earlier_run() {
    let _serial = serial();
    let p = port(4);
    let _rig = harness::spawn_rig(p, "rerun", &RELAXED_WATCHDOG);
    let (obs, telemetry) = observer(p, "rerun");
    let capture = Capture::start(p, "rerun");
    let mut first = Bridge::spawn(p, "rerun", "2");
    let (status, v) = first.finish(Duration::from_secs(60));
    assert_clean_run(status, &v, &first.text());
    let earlier = capture.frames();
    assert!(earlier.iter().any(|(k, _)| k.ends_with(keys::ARM)));
    let mut second = Bridge::spawn(p, "rerun", "6");
    let before = flying(&obs, &telemetry);
    let z = outsider(p);
    let n = replay(&z, &earlier);
    let s = obs
        .wait_status(WAIT, |s| s.dropped.replayed >= before.dropped.replayed + n)
        .unwrap_or_else(|| panic!("{n} replays not all refused: {:?}", obs.status()));
    assert_eq!(s.state, RigState::Running);
    assert_eq!(s.rejected, before.rejected);
    let (status, v) = second.finish(Duration::from_secs(60));
    assert_clean_run(status, &v, &second.text());
}
