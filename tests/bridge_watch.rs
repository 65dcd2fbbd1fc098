//! The bridge watches the rig: a real `bridge run` process flying a real virtual rig (its
//! own process, Zenoh on loopback, a unique port per test), and an outside Zenoh client
//! doing what the bridge did not command. Each ends the run at once with exit code 4 and a
//! message saying what happened; a frozen or killed rig ends it within 2 s; no measured
//! figure is printed once the rig has stopped running.

use std::io::{BufRead, BufReader};
use std::process::{ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, Receiver};
use std::sync::Arc;
use std::time::{Duration, Instant};

use batwing_bridge::client::RigClient;
use batwing_protocol::{
    encode_signed, keys, ArmCommand, Command as Signed, EStop, EStopAction, MotorCommand, OwnerId,
    MAX_MESSAGE_LEN,
};
use batwing_session::signing::stamp_now;
use batwing_session::{RigKeys, Role, ZenohArgs};
use zenoh::{Session, Wait};

mod harness;
use harness::{serial, signal, Proc, RELAXED_WATCHDOG, WAIT};

/// `bridge run`'s exit code for a rig event (src/common.rs, docs/cli.md).
const EXIT_RIG_EVENT: i32 = 4;

/// This file's loopback ports.
fn port(test: u16) -> u16 {
    harness::port(30_000, test)
}

/// A virtual rig with the relaxed watchdog (these tests are about what the bridge sees, not
/// the watchdog), or with `watchdog` arguments.
fn spawn_rig(port: u16, id: &str, watchdog: &[&str]) -> Proc {
    let watchdog = if watchdog.is_empty() {
        &RELAXED_WATCHDOG[..]
    } else {
        watchdog
    };
    harness::spawn_rig(port, id, watchdog)
}

/// A line of the bridge's stderr and when the test read it.
type Line = (Instant, String);

/// A `bridge run` process with its stderr read line by line on a thread.
struct Bridge {
    proc: Proc,
    lines: Receiver<Line>,
    seen: Vec<Line>,
}

impl Bridge {
    fn spawn(port: u16, id: &str) -> Self {
        Self::spawn_for(port, id, "60")
    }

    /// A `bridge run` of `duration` seconds.
    fn spawn_for(port: u16, id: &str, duration: &str) -> Self {
        let mut child = harness::batwing()
            .args(["bridge", "run", "--id", id, "--port", &port.to_string()])
            .args(["--duration", duration, "--no-local", "--rig-timeout", "20"])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn bridge");
        let stderr = child.stderr.take().unwrap();
        let (tx, lines) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines() {
                let Ok(line) = line else { break };
                if tx.send((Instant::now(), line)).is_err() {
                    break;
                }
            }
        });
        Self {
            proc: Proc(child),
            lines,
            seen: Vec::new(),
        }
    }

    /// Waits until the bridge prints a live line with measured figures (the rig runs and a
    /// crank revolution has been measured).
    fn wait_flying(&mut self) {
        let deadline = Instant::now() + Duration::from_secs(60);
        while Instant::now() < deadline {
            if let Ok(l) = self.lines.recv_timeout(Duration::from_millis(100)) {
                let figures = is_figures(&l.1);
                self.seen.push(l);
                if figures {
                    return;
                }
            }
            if let Some(s) = self.proc.0.try_wait().unwrap() {
                panic!("bridge exited before flying: {s:?}\n{}", self.text());
            }
        }
        panic!("bridge never printed figures:\n{}", self.text());
    }

    /// Waits up to `limit` for the bridge to exit; its status and the time it took.
    fn exit_within(&mut self, limit: Duration) -> (ExitStatus, Duration) {
        let t0 = Instant::now();
        loop {
            if let Some(s) = self.proc.0.try_wait().unwrap() {
                let took = t0.elapsed();
                eprintln!("bridge exited {took:?} after the event: {s:?}");
                self.drain();
                return (s, took);
            }
            if t0.elapsed() > limit {
                self.drain();
                panic!(
                    "bridge still running {limit:?} after the event:\n{}",
                    self.text()
                );
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Waits up to `limit` for a line that passes `pred`; fails the test if none comes or
    /// the bridge exits first.
    fn wait_line(&mut self, limit: Duration, what: &str, pred: impl Fn(&str) -> bool) {
        let deadline = Instant::now() + limit;
        while Instant::now() < deadline {
            if let Ok(l) = self.lines.recv_timeout(Duration::from_millis(50)) {
                let hit = pred(&l.1);
                self.seen.push(l);
                if hit {
                    return;
                }
            }
            if let Some(s) = self.proc.0.try_wait().unwrap() {
                self.drain();
                panic!("bridge exited ({s:?}) before {what}:\n{}", self.text());
            }
        }
        panic!("bridge: no {what} within {limit:?}:\n{}", self.text());
    }

    fn drain(&mut self) {
        while let Ok(l) = self.lines.recv_timeout(Duration::from_millis(200)) {
            self.seen.push(l);
        }
    }

    fn text(&self) -> String {
        self.seen
            .iter()
            .map(|(_, l)| l.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// A live line with measured figures.
fn is_figures(line: &str) -> bool {
    line.contains("lift") && line.contains("power")
}

/// An outside Zenoh client on the rig's port: not the bridge's session.
fn outside(port: u16) -> Session {
    ZenohArgs::loopback(port).open(Role::Connect).unwrap()
}

/// Publishes `msg` on rig `id`'s `suffix` key from `session`, signed with the owner's key
/// on a link of its own: another process of whoever holds the bridge's key (outsiders
/// without the key are refused by the rig, `tests/rig_signatures.rs`), whose commands the
/// rig takes as the owner's.
fn outside_put<M: Signed>(session: &Session, id: &str, suffix: &str, msg: &M) {
    let mut buf = [0u8; MAX_MESSAGE_LEN];
    let key = RigKeys::new(id).unwrap().key(suffix);
    let mut signer = harness::signer(harness::own_key());
    let bytes = encode_signed(msg, &mut signer, &key, stamp_now(), &mut buf)
        .unwrap()
        .to_vec();
    session.put(key, bytes).wait().unwrap();
}

/// The owner the rig reports (the flying bridge's key id), as anyone who reads its status
/// sees it.
fn rig_owner(obs: &RigClient) -> OwnerId {
    let deadline = Instant::now() + WAIT;
    while Instant::now() < deadline {
        if let Some(owner) = obs.status().and_then(|s| s.owner) {
            return owner;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    panic!("the rig never reported an owner");
}

/// A stranger's id: not the owner's.
const STRANGER: OwnerId = OwnerId([0x5A; 16]);

/// The foreign motor command of the echo test: one motor set point from an outside client
/// that copies the owner's id.
fn foreign_motor_command(session: &Session, id: &str, owner: OwnerId, seq: u32) {
    let cmd = MotorCommand {
        seq,
        owner,
        frequency_hz: 6.0,
        ramp_hz_per_s: 10.0,
        stop: false,
    };
    outside_put(session, id, keys::MOTOR, &cmd);
}

/// Asserts the bridge exited with the rig-event code and said `what`.
fn assert_rig_event(b: &Bridge, status: ExitStatus, what: &str) {
    assert_eq!(
        status.code(),
        Some(EXIT_RIG_EVENT),
        "exit code: {status:?}\n{}",
        b.text()
    );
    let error = b
        .seen
        .iter()
        .find(|(_, l)| l.contains("batwing: error:"))
        .unwrap_or_else(|| panic!("no error line:\n{}", b.text()));
    assert!(error.1.contains(what), "{:?} should say {what:?}", error.1);
}

/// The observer a test uses to wait for the rig.
fn observer(port: u16, id: &str) -> RigClient {
    let c = RigClient::new(
        outside(port),
        RigKeys::new(id).unwrap(),
        harness::signer(harness::own_key()),
    )
    .unwrap();
    c.wait_for_rig(WAIT).unwrap();
    c
}

/// An outside disarm (from another process with the owner's key, since the rig refuses
/// anyone else's) ends the run at once (code 4, saying so), and no lift or power figure is printed
/// once the rig has stopped running.
#[test]
fn an_outside_disarm_ends_the_run_at_once_without_stale_figures() {
    let _serial = serial();
    let p = port(1);
    let _rig = spawn_rig(p, "disarmed", &[]);
    let obs = observer(p, "disarmed");
    let mut b = Bridge::spawn(p, "disarmed");
    b.wait_flying();
    let owner = rig_owner(&obs);
    let z = outside(p);
    std::thread::sleep(Duration::from_millis(200));
    let t0 = Instant::now();
    outside_put(
        &z,
        "disarmed",
        keys::ARM,
        &ArmCommand {
            seq: 7000,
            owner,
            arm: false,
        },
    );
    let (status, took) = b.exit_within(Duration::from_secs(10));
    assert_rig_event(&b, status, "disarmed by someone else");
    assert!(
        took < Duration::from_secs(1),
        "exit {took:?} after the disarm"
    );
    let stale: Vec<_> = b
        .seen
        .iter()
        .filter(|(at, l)| is_figures(l) && (*at > t0 || l.contains("Disarmed")))
        .map(|(_, l)| l.as_str())
        .collect();
    assert!(stale.is_empty(), "figures after the disarm: {stale:?}");
}

/// Another controller, with its own key that the rig also accepts, sends its own motor
/// command and heartbeat during the flight. The rig refuses both, naming the owner; the
/// bridge prints each as another controller's refusal with that controller's key id and
/// never as a refusal of its own commands, and its flight goes on to a normal end.
#[test]
fn another_controllers_refusals_are_printed_as_theirs_and_the_flight_goes_on() {
    let _serial = serial();
    let p = port(7);
    let keys = harness::authorized_both();
    let _rig = spawn_rig(
        p,
        "theirs",
        &[
            RELAXED_WATCHDOG[0],
            RELAXED_WATCHDOG[1],
            "--authorized-keys",
            keys.to_str().unwrap(),
        ],
    );
    let obs = observer(p, "theirs");
    let mut b = Bridge::spawn_for(p, "theirs", "8");
    b.wait_flying();
    let owner = rig_owner(&obs);
    let other = harness::client_with(p, "theirs", harness::second_key().0);
    let them = other.owner();
    assert_ne!(them, owner);
    let motor = other.motor(6.0, 10.0, false).unwrap();
    let theirs = |kind: &'static str, seq: u32| {
        move |l: &str| {
            l.contains(&format!(
                "rig refused another controller's {kind} #{seq} (key {them}): "
            )) && l.contains(&format!("owned by {owner}"))
        }
    };
    b.wait_line(WAIT, "the motor refusal as theirs", theirs("Motor", motor));
    let heartbeat = other.heartbeat(0).unwrap();
    b.wait_line(
        WAIT,
        "the heartbeat refusal as theirs",
        theirs("Heartbeat", heartbeat),
    );
    let s = obs
        .wait_status(WAIT, |s| s.foreign >= 2)
        .unwrap_or_else(|| panic!("both refused as another key's: {:?}", obs.status()));
    assert_eq!(s.owner, Some(owner));
    let (status, _) = b.exit_within(Duration::from_secs(30));
    assert!(status.success(), "{status:?}\n{}", b.text());
    let own: Vec<&str> = b
        .seen
        .iter()
        .map(|(_, l)| l.as_str())
        .filter(|l| l.contains("rig refused ") && !l.contains("another controller's"))
        .collect();
    assert!(own.is_empty(), "printed as the bridge's own: {own:?}");
    other.close();
}

/// An outside e-stop ends the run at once, saying so.
#[test]
fn an_outside_estop_ends_the_run_at_once() {
    let _serial = serial();
    let p = port(2);
    let _rig = spawn_rig(p, "pressed", &[]);
    let _obs = observer(p, "pressed");
    let mut b = Bridge::spawn(p, "pressed");
    b.wait_flying();
    let z = outside(p);
    std::thread::sleep(Duration::from_millis(200));
    outside_put(
        &z,
        "pressed",
        keys::ESTOP,
        &EStop {
            seq: 7000,
            owner: STRANGER,
            action: EStopAction::Stop,
        },
    );
    let (status, took) = b.exit_within(Duration::from_secs(10));
    assert_rig_event(&b, status, "e-stop was pressed");
    assert!(
        took < Duration::from_secs(1),
        "exit {took:?} after the e-stop"
    );
}

/// An outside client sending motor commands at 15 Hz with the owner's key: the rig's echo of
/// a command the bridge did not send ends the run.
#[test]
fn an_outside_15_hz_motor_command_is_seen_in_the_echo() {
    let _serial = serial();
    let p = port(3);
    let _rig = spawn_rig(p, "hijacked", &[]);
    let obs = observer(p, "hijacked");
    let mut b = Bridge::spawn(p, "hijacked");
    b.wait_flying();
    let owner = rig_owner(&obs);
    let z = outside(p);
    std::thread::sleep(Duration::from_millis(200));
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    let sender = std::thread::spawn(move || {
        let mut seq = 5000;
        while !s.load(Ordering::Relaxed) {
            foreign_motor_command(&z, "hijacked", owner, seq);
            seq += 1;
            std::thread::sleep(Duration::from_millis(1000 / 15));
        }
    });
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        b.exit_within(Duration::from_secs(10))
    }));
    stop.store(true, Ordering::Relaxed);
    sender.join().unwrap();
    let (status, took) = result.unwrap_or_else(|e| std::panic::resume_unwind(e));
    assert_rig_event(&b, status, "did not send");
    assert!(
        took < Duration::from_secs(1),
        "exit {took:?} after the first foreign command"
    );
}

/// The bridge itself frozen past the rig's default watchdog (a trip it did not command):
/// once it runs again it sees the trip and ends the run instead of flying on.
#[test]
fn a_watchdog_trip_ends_the_run() {
    let _serial = serial();
    let p = port(4);
    let _rig = spawn_rig(p, "tripped", &["--watchdog-ms", "100"]);
    let _obs = observer(p, "tripped");
    let mut b = Bridge::spawn(p, "tripped");
    b.wait_flying();
    signal(b.proc.0.id(), "-STOP");
    std::thread::sleep(Duration::from_millis(400));
    signal(b.proc.0.id(), "-CONT");
    let (status, _) = b.exit_within(Duration::from_secs(10));
    assert_rig_event(&b, status, "watchdog tripped");
}

/// A frozen rig (SIGSTOP): the bridge ends the run within 2 s wall clock, exit included
/// (the Zenoh session close is bounded, not Zenoh's 10 s default).
#[test]
fn a_frozen_rig_ends_the_run_within_2_s() {
    let _serial = serial();
    let p = port(5);
    let rig = spawn_rig(p, "frozen", &[]);
    let obs = observer(p, "frozen");
    let mut b = Bridge::spawn(p, "frozen");
    b.wait_flying();
    drop(obs);
    signal(rig.0.id(), "-STOP");
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        b.exit_within(Duration::from_secs(15))
    }));
    signal(rig.0.id(), "-CONT");
    let (status, took) = r.unwrap_or_else(|e| std::panic::resume_unwind(e));
    assert_rig_event(&b, status, "lost");
    assert!(
        took <= Duration::from_secs(2),
        "exit {took:?} after SIGSTOP"
    );
}

/// A killed rig (SIGKILL): the bridge ends the run within 2 s, exit included.
#[test]
fn a_killed_rig_ends_the_run_within_2_s() {
    let _serial = serial();
    let p = port(6);
    let mut rig = spawn_rig(p, "killed", &[]);
    let obs = observer(p, "killed");
    let mut b = Bridge::spawn(p, "killed");
    b.wait_flying();
    drop(obs);
    rig.0.kill().unwrap();
    let _ = rig.0.wait();
    let (status, took) = b.exit_within(Duration::from_secs(15));
    assert_rig_event(&b, status, "lost");
    assert!(
        took <= Duration::from_secs(2),
        "exit {took:?} after SIGKILL"
    );
}

/// `batwing --help` states the rig-event exit code that these tests see.
#[test]
fn help_states_the_rig_event_exit_code() {
    let o = harness::batwing().arg("--help").output().unwrap();
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(
        help.contains(&format!(
            "{EXIT_RIG_EVENT}  `bridge run` stopped the flight"
        )),
        "{help}"
    );
}
