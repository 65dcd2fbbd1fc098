//! The FMU's connection to one rig: the bridge's [`RigClient`] on a Zenoh session, the
//! heartbeats from their own thread, the bridge's [`RigWatch`] over every sample and status,
//! and the telemetry window a step interpolates in. Opening it arms the rig and spins it up
//! to the first command; shutting it down (fmi2Terminate, or dropping it at
//! fmi2FreeInstance) stops the motor, disarms the rig and closes the session.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use batwing_bridge::client::RigClient;
use batwing_bridge::watch::RigWatch;
use batwing_protocol::auth::Signer;
use batwing_protocol::safety::ServoWave;
use batwing_protocol::{RigInfo, RigState, RigStatus, Telemetry};
use batwing_session::signing::KeyArgs;
use batwing_session::{RigKeys, Role, ZenohArgs};

use crate::config::Config;
use crate::error::RigFault;
use crate::inputs::Inputs;
use crate::sample::Sample;

/// The signature link id of BatWingRig.fmu's commands (the bridge's `bridge run` is 0, its
/// `estop` 1): one stamp sequence of its own per key.
pub const LINK_FMU: u8 = 2;

/// How close the crank rate must come to the first commanded frequency before
/// initialisation ends (relative).
pub const SPIN_UP_TOLERANCE: f64 = 0.01;

/// Longest wait on the telemetry queue between looks at the rig's status and liveliness.
const POLL: Duration = Duration::from_millis(10);

/// Heartbeats from their own thread, so that a host busy between steps never starves the
/// rig's watchdog.
struct Heartbeats {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Heartbeats {
    fn start(client: Arc<RigClient>, period: Duration) -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let s = stop.clone();
        let thread = std::thread::spawn(move || {
            let t0 = Instant::now();
            while !s.load(Ordering::Relaxed) {
                let _ = client.heartbeat(t0.elapsed().as_nanos() as u64);
                std::thread::sleep(period);
            }
        });
        Self {
            stop,
            thread: Some(thread),
        }
    }

    fn stop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// An armed rig flown by one FMU instance.
pub struct Link {
    client: Arc<RigClient>,
    telemetry: Receiver<(Instant, Telemetry)>,
    heartbeats: Heartbeats,
    watch: RigWatch,
    /// The rig's fixed configuration, from its status.
    pub info: RigInfo,
    /// The last two samples received: the window a step end is interpolated in.
    prev: Option<Telemetry>,
    next: Option<Telemetry>,
    /// The last servo wave and motor frequency sent.
    sent_wave: Option<ServoWave>,
    sent_frequency: Option<f32>,
    /// Telemetry sequence gaps seen.
    pub gaps: u64,
    /// A fault seen, latched: every later step reports it again.
    fault: Option<RigFault>,
    /// Whether [`Link::shut_down`] ran.
    closed: bool,
}

impl Link {
    /// Opens the session, finds the rig, refuses a latched e-stop or a rig another
    /// controller owns, arms it and brings it to `inputs` (motor at its steepest accepted
    /// ramp, servo wave), waiting until the crank rate is within [`SPIN_UP_TOLERANCE`].
    pub fn open(config: &Config, inputs: &Inputs) -> Result<Self, RigFault> {
        let zenoh = ZenohArgs {
            zenoh_config: config.zenoh_config_file(),
            ..ZenohArgs::loopback(config.rig_port)
        };
        let setup = |e: &dyn std::fmt::Display| RigFault::Setup(e.to_string());
        let session = zenoh.open(Role::Connect).map_err(|e| setup(&e))?;
        let keys = RigKeys::new(&config.rig_id).map_err(|e| setup(&e))?;
        let key = KeyArgs {
            key: config.key_file(),
        }
        .signing_key()
        .map_err(|e| setup(&e))?;
        let client = Arc::new(
            RigClient::new(session, keys, Signer::new(key, LINK_FMU, 0)).map_err(|e| setup(&e))?,
        );
        let timeout = Duration::from_secs_f64(config.connect_timeout);
        let armed = arm(&client, timeout)?;
        let telemetry = client
            .take_telemetry()
            .ok_or(RigFault::Setup("the telemetry queue was taken".into()))?;
        let period = Duration::from_secs_f64(config.watchdog_period / 4.0);
        let heartbeats = Heartbeats::start(client.clone(), period);
        let mut link = Self {
            watch: RigWatch::new(&client.keys().id, &armed),
            info: armed.info,
            client,
            telemetry,
            heartbeats,
            prev: None,
            next: None,
            sent_wave: None,
            sent_frequency: None,
            gaps: 0,
            fault: None,
            closed: false,
        };
        link.command(config, inputs)?;
        link.spin_up(inputs.frequency, timeout)?;
        Ok(link)
    }

    /// The rig time of the newest sample received, ns.
    pub fn newest_rig_time_ns(&self) -> Option<u64> {
        self.next.or(self.prev).map(|t| t.rig_time_ns)
    }

    /// The rig's latest status.
    pub fn status(&self) -> Option<RigStatus> {
        self.client.status()
    }

    /// Sends what changed of `inputs`: the servo wave, then the motor frequency at the rig's
    /// steepest accepted ramp.
    pub fn command(&mut self, config: &Config, inputs: &Inputs) -> Result<(), RigFault> {
        self.check()?;
        let wave = ServoWave {
            pitch_amplitude: config.pitch_amplitude as f32,
            pitch_phase: inputs.pitch_phase as f32,
            pitch_offset: inputs.pitch_offset as f32,
            twist_ratio: inputs.twist_ratio as f32,
        };
        let send = |e: batwing_bridge::BridgeError| RigFault::Lost(format!("sending: {e}"));
        if self.sent_wave != Some(wave) {
            self.client.servo(wave).map_err(send)?;
            self.sent_wave = Some(wave);
        }
        let f = inputs.frequency as f32;
        if self.sent_frequency != Some(f) {
            self.client
                .motor(f, self.info.max_ramp_hz_per_s, false)
                .map_err(send)?;
            self.sent_frequency = Some(f);
        }
        Ok(())
    }

    /// The latched fault, or what the status and liveliness say now.
    fn check(&mut self) -> Result<(), RigFault> {
        if let Some(f) = &self.fault {
            return Err(f.clone());
        }
        if self.closed {
            return Err(RigFault::Setup(
                "the rig was disarmed and the session closed at fmi2Terminate; instantiate again to fly".into(),
            ));
        }
        let r = self.look();
        if let Err(f) = &r {
            self.fault = Some(f.clone());
        }
        r
    }

    fn look(&mut self) -> Result<(), RigFault> {
        if let Some(s) = self.client.status() {
            if let Some(owner) = s.owner.filter(|&o| o != self.client.owner()) {
                return Err(RigFault::Foreign(format!(
                    "the rig is now owned by another controller ({owner})"
                )));
            }
            self.watch.status(&s).map_err(RigFault::from)?;
        }
        self.watch
            .contact(self.client.rig_alive())
            .map_err(RigFault::from)
    }

    /// Takes the next sample from the queue, waiting until `deadline`; judges it.
    fn receive(&mut self, deadline: Instant) -> Result<Option<Telemetry>, RigFault> {
        let left = deadline.saturating_duration_since(Instant::now());
        match self.telemetry.recv_timeout(left.min(POLL)) {
            Ok((at, t)) => {
                if let Some(last) = self.next.or(self.prev) {
                    if t.seq > last.seq + 1 {
                        self.gaps += t.seq - last.seq - 1;
                    }
                }
                let sent = self.client.commands_sent();
                if let Err(e) = self.watch.telemetry(at, &t, sent) {
                    self.fault = Some(e.into());
                }
                Ok(Some(t))
            }
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => {
                Err(RigFault::Lost("the telemetry subscription ended".into()))
            }
        }
    }

    /// Waits until a sample at or after rig time `target_ns` has arrived, then returns the
    /// measurement interpolated there. Gives up at `deadline` (the rig is lost) or at the
    /// first fault.
    pub fn sample_at(&mut self, target_ns: u64, deadline: Instant) -> Result<Sample, RigFault> {
        loop {
            self.check()?;
            if let Some(n) = self.next {
                if n.rig_time_ns >= target_ns {
                    let p = self.prev.unwrap_or(n);
                    return Ok(Sample::between(&p, &n, target_ns, &self.info));
                }
            }
            if Instant::now() >= deadline {
                let fault = RigFault::Lost(format!(
                    "no telemetry reached rig time {:.4} s within the watchdog period (newest: {})",
                    target_ns as f64 * 1e-9,
                    self.newest_rig_time_ns()
                        .map_or("none".into(), |t| format!("{:.4} s", t as f64 * 1e-9))
                ));
                self.fault = Some(fault.clone());
                return Err(fault);
            }
            if let Some(t) = self.receive(deadline)? {
                if self.next.is_none_or(|n| t.rig_time_ns > n.rig_time_ns) {
                    self.prev = self.next.or(Some(t));
                    self.next = Some(t);
                }
            }
        }
    }

    /// Waits until the crank rate is within [`SPIN_UP_TOLERANCE`] of `frequency_hz` (at
    /// once for 0 Hz); drains the queue meanwhile.
    fn spin_up(&mut self, frequency_hz: f64, timeout: Duration) -> Result<(), RigFault> {
        let deadline = Instant::now() + timeout;
        let target = std::f64::consts::TAU * frequency_hz;
        loop {
            if let Some(t) = self.receive(deadline)? {
                self.prev = self.next.or(Some(t));
                self.next = Some(t);
                let rate = t.crank_rate as f64;
                if (rate - target).abs() <= SPIN_UP_TOLERANCE * target.max(1e-9) {
                    return Ok(());
                }
            }
            self.check()?;
            if Instant::now() >= deadline {
                return Err(RigFault::Setup(format!(
                    "the crank did not reach {frequency_hz} Hz within {} s",
                    timeout.as_secs_f64()
                )));
            }
        }
    }

    /// Stops the motor, disarms the rig (when it is still this instance's) and waits up
    /// to 1 s for the Disarmed status; stops the heartbeats and closes the session. Once:
    /// a second call does nothing.
    pub fn shut_down(&mut self) {
        if std::mem::replace(&mut self.closed, true) {
            return;
        }
        let me = self.client.owner();
        let ours = self
            .client
            .status()
            .is_none_or(|s| s.owner.is_none_or(|o| o == me));
        if ours {
            let _ = self.client.motor(0.0, self.info.max_ramp_hz_per_s, true);
            let _ = self.client.arm(false);
            let alive = self.client.rig_alive() && self.fault.is_none();
            if alive {
                let _ = self
                    .client
                    .wait_status(Duration::from_secs(1), |s| s.state == RigState::Disarmed);
            }
        }
        self.heartbeats.stop();
        self.client.close();
    }
}

impl Drop for Link {
    fn drop(&mut self) {
        self.shut_down();
    }
}

/// Waits for the rig, refuses a latched e-stop or another controller's rig, arms it and
/// waits until it is Armed by this client; returns that status.
fn arm(client: &RigClient, timeout: Duration) -> Result<RigStatus, RigFault> {
    let id = client.keys().id.clone();
    client
        .wait_for_rig(timeout)
        .map_err(|e| RigFault::Setup(e.to_string()))?;
    let status = client
        .wait_status(timeout, |_| true)
        .ok_or_else(|| RigFault::Setup(format!("rig {id} sent no status")))?;
    if status.state == RigState::EStopped {
        return Err(RigFault::EStopped(
            "the rig's e-stop is latched; reset it first (batwing bridge estop --reset)".into(),
        ));
    }
    if let Some(owner) = status.owner.filter(|&o| o != client.owner()) {
        return Err(RigFault::Foreign(format!(
            "rig {id} is owned by another controller ({owner})"
        )));
    }
    client
        .arm(true)
        .map_err(|e| RigFault::Setup(e.to_string()))?;
    let me = client.owner();
    client
        .wait_status(timeout, |s| {
            s.state == RigState::Armed && s.owner == Some(me)
        })
        .ok_or_else(|| {
            RigFault::Setup(format!(
                "rig {id} did not arm within {} s (last refusal: {:?})",
                timeout.as_secs_f64(),
                client.status().and_then(|s| s.last_rejection)
            ))
        })
}
