//! The harness of the process tests (`mod harness;` in each): the `batwing` binary, one rig
//! at a time, a port per test, processes killed when dropped, a commanding client of the
//! rig, heartbeats from a thread, and waits on the rig's status.
//!
//! Each test binary compiles its own copy and uses its own part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::sync::mpsc::Receiver;
use std::sync::OnceLock;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use batwing_bridge::client::RigClient;
use batwing_protocol::auth::{Key, Signer};
use batwing_protocol::safety::ServoWave;
use batwing_protocol::{RigState, RigStatus, Telemetry};
use batwing_session::signing::{hex, read_one, write_new};
use batwing_session::{RigKeys, Role, ZenohArgs};

/// The `batwing` binary under test.
pub const EXE: &str = env!("CARGO_BIN_EXE_batwing");

/// How long a test waits for a rig, a status or a sample before it fails.
pub const WAIT: Duration = Duration::from_secs(20);

/// One rig process at a time: on a 2-core CI machine several rigs and their bridges in
/// parallel starve each other's 1 kHz loops, which would test the machine, not the rig.
static SERIAL: Mutex<()> = Mutex::new(());

/// Holds the one-rig-at-a-time lock for a test (a failed test does not poison it).
pub fn serial() -> MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// A loopback port per test and per test-binary process: `base` is the test file's own
/// range (10 000 ports), `test` the test's number in it (0…9).
pub fn port(base: u16, test: u16) -> u16 {
    base + (std::process::id() % 1000) as u16 * 10 + test
}

/// A child process, killed and reaped when dropped (also when the test panics).
pub struct Proc(pub Child);

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Sends `sig` (e.g. `"-STOP"`, `"-CONT"`) to process `pid` with kill(1); fails the test if
/// it cannot.
pub fn signal(pid: u32, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &pid.to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {sig} {pid}");
}

/// This test process's configuration directory (`XDG_CONFIG_HOME` of every `batwing` it
/// starts): its default key, `batwing/key`, is created here once, so that the rig and the
/// bridge processes find the same key without flags, as on a lab machine.
pub fn config_home() -> &'static Path {
    static HOME: OnceLock<PathBuf> = OnceLock::new();
    HOME.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("batwing-test-home-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        write_new(&d.join("batwing").join("key"), "tests").unwrap();
        d
    })
}

/// The default key of [`config_home`]: the key the spawned rigs accept and the spawned
/// bridges sign with.
pub fn own_key() -> Key {
    read_one(&config_home().join("batwing").join("key")).unwrap()
}

/// A second controller's key (another lab member's), in its own file; the rig accepts it
/// only when started with [`authorized_both`].
pub fn second_key() -> (Key, PathBuf) {
    let path = config_home().join("second.key");
    if !path.exists() {
        let _ = write_new(&path, "second");
    }
    (read_one(&path).unwrap(), path)
}

/// An authorized-keys file with [`own_key`] and [`second_key`].
pub fn authorized_both() -> PathBuf {
    let path = config_home().join("authorized_keys");
    if !path.exists() {
        let text = format!(
            "# both controllers\n{} own\n{} second\n",
            hex(own_key().secret()),
            hex(second_key().0.secret())
        );
        let tmp = path.with_extension("tmp");
        std::fs::write(&tmp, text).unwrap();
        #[cfg(unix)]
        std::fs::set_permissions(&tmp, std::os::unix::fs::PermissionsExt::from_mode(0o600))
            .unwrap();
        std::fs::rename(&tmp, &path).unwrap();
    }
    path
}

/// `batwing` with [`config_home`] as its configuration directory.
pub fn batwing() -> Command {
    let mut c = Command::new(EXE);
    c.env("XDG_CONFIG_HOME", config_home());
    c
}

/// A signer of `key` on a link of its own (every client of a test process gets the next
/// link, so that two clients with one key never share a stamp sequence).
pub fn signer(key: Key) -> Signer {
    static LINK: AtomicU8 = AtomicU8::new(10);
    Signer::new(key, LINK.fetch_add(1, Ordering::Relaxed), 0)
}

/// `batwing rig sim --id id --port port` with `args` added, stdout discarded.
pub fn rig_command(port: u16, id: &str, args: &[&str]) -> Command {
    let mut c = batwing();
    c.args(["rig", "sim", "--id", id, "--port", &port.to_string()])
        .args(args)
        .stdout(Stdio::null());
    c
}

/// A virtual rig with `args` (e.g. `["--watchdog-ms", "500"]`; none: the defaults), its
/// stderr discarded.
pub fn spawn_rig(port: u16, id: &str, args: &[&str]) -> Proc {
    Proc(
        rig_command(port, id, args)
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn rig"),
    )
}

/// The watchdog of rigs whose tests are not about the watchdog: a 2-core machine running
/// rig, bridge, logger and the test harness can delay a 25 ms heartbeat past the default
/// 100 ms. The default itself is tested in `rig_process.rs` and `rig_ownership.rs`.
pub const RELAXED_WATCHDOG: [&str; 2] = ["--watchdog-ms", "500"];

/// A commanding client of rig `id` on the loopback `port`, once the rig is alive and has
/// published a status.
pub fn client(port: u16, id: &str) -> RigClient {
    client_with(port, id, own_key())
}

/// A commanding client of rig `id` signing with `key`, once the rig is alive and has
/// published a status.
pub fn client_with(port: u16, id: &str, key: Key) -> RigClient {
    let session = ZenohArgs::loopback(port).open(Role::Connect).unwrap();
    let c = RigClient::new(session, RigKeys::new(id).unwrap(), signer(key)).unwrap();
    c.wait_for_rig(WAIT).unwrap();
    c.wait_status(WAIT, |_| true).expect("a status");
    c
}

/// Heartbeats every 20 ms from a thread until dropped.
pub struct Heartbeats(Arc<AtomicBool>, Option<std::thread::JoinHandle<()>>);

impl Heartbeats {
    /// Starts heartbeats of `c`.
    pub fn start(c: Arc<RigClient>) -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let s = stop.clone();
        let h = std::thread::spawn(move || {
            while !s.load(Ordering::Relaxed) {
                c.heartbeat(0).unwrap();
                std::thread::sleep(Duration::from_millis(20));
            }
        });
        Self(stop, Some(h))
    }
}

impl Drop for Heartbeats {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
        if let Some(h) = self.1.take() {
            let _ = h.join();
        }
    }
}

/// Waits for a status in `state`; fails the test with the last status if none comes.
pub fn state_is(c: &RigClient, state: RigState) -> RigStatus {
    c.wait_status(WAIT, |s| s.state == state)
        .unwrap_or_else(|| panic!("rig never reached {state:?}: {:?}", c.status()))
}

/// Arms with `c`, sets a wave and `hz` (Hz); heartbeats run until the guard is dropped.
pub fn arm_and_run(c: &Arc<RigClient>, hz: f32) -> Heartbeats {
    let hb = Heartbeats::start(c.clone());
    c.arm(true).unwrap();
    state_is(c, RigState::Armed);
    c.servo(ServoWave {
        pitch_amplitude: 0.26,
        pitch_phase: 0.5,
        pitch_offset: 0.05,
        twist_ratio: 2.0,
    })
    .unwrap();
    c.motor(hz, 40.0, false).unwrap();
    state_is(c, RigState::Running);
    hb
}

/// Waits up to `within` for a telemetry sample that satisfies `pred` and returns it; fails
/// the test if none comes (or no sample at all for [`WAIT`]).
pub fn sample_where(
    telemetry: &Receiver<(Instant, Telemetry)>,
    within: Duration,
    mut pred: impl FnMut(&Telemetry) -> bool,
) -> Telemetry {
    let deadline = Instant::now() + within;
    loop {
        let (_, t) = telemetry.recv_timeout(WAIT).expect("telemetry");
        if pred(&t) {
            return t;
        }
        assert!(
            Instant::now() < deadline,
            "no such sample within {within:?}"
        );
    }
}
