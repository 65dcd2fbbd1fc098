//! The commanding side of a rig: publishers for every command key, a telemetry and status
//! subscription with drop and gap counters, and the rig's liveliness. Used by the bridge,
//! the tests and the benchmark.
//!
//! Every command is signed with the client's key ([`batwing_protocol::auth`]) and carries
//! the key's id as its owner ([`RigClient::owner`]): the rig belongs to the key that armed
//! it until it is disarmed, and refuses every other key's arming, motion, heartbeats and
//! disarm, and every frame that is unsigned, forged or replayed.

use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use batwing_protocol::auth::Signer;
use batwing_protocol::safety::ServoWave;
use batwing_protocol::{
    decode, keys, ArmCommand, Command, CommandKind, DropCounters, EStop, EStopAction, Heartbeat,
    MotorCommand, OwnerId, RigStatus, ServoCommand, Telemetry,
};
use batwing_session::signing::stamp_now;
use batwing_session::{publisher, put_signed, RigKeys, SessionError, COMMAND_QOS, ESTOP_QOS};
use zenoh::pubsub::Publisher;
use zenoh::sample::SampleKind;
use zenoh::{Session, Wait};

use crate::error::BridgeError;
use crate::stamps::StampReserve;

/// Counters of the telemetry link as the client sees it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct LinkCounters {
    /// Telemetry samples decoded.
    pub received: u64,
    /// Missing telemetry sequence numbers.
    pub gaps: u64,
    /// First and last telemetry sequence number seen.
    pub first_seq: Option<u64>,
    /// Last telemetry sequence number seen.
    pub last_seq: Option<u64>,
    /// Payloads dropped (telemetry and status), by reason.
    pub dropped_empty: u32,
    /// Wrong schema version.
    pub dropped_wrong_version: u32,
    /// Did not decode.
    pub dropped_malformed: u32,
    /// Bytes left over.
    pub dropped_trailing: u32,
    /// Checksum mismatch.
    pub dropped_checksum: u32,
    /// Samples lost because the local consumer fell behind (queue full).
    pub local_overflow: u64,
}

impl LinkCounters {
    /// Payloads dropped, all reasons.
    pub fn dropped_total(&self) -> u32 {
        self.dropped_empty
            + self.dropped_wrong_version
            + self.dropped_malformed
            + self.dropped_trailing
            + self.dropped_checksum
    }
}

#[derive(Default)]
struct Shared {
    counters: Mutex<(LinkCounters, DropCounters)>,
    status: Mutex<Option<RigStatus>>,
    status_changed: Condvar,
    rig_alive: Mutex<bool>,
    rig_alive_changed: Condvar,
}

impl Shared {
    /// Counts one telemetry payload received at `at` (sequence gaps, drops by reason) and
    /// queues the decoded sample on `tx` without waiting (a full queue is counted).
    fn on_telemetry(&self, at: Instant, bytes: &[u8], tx: &SyncSender<(Instant, Telemetry)>) {
        let mut g = self.counters.lock().unwrap();
        match decode::<Telemetry>(bytes) {
            Ok(t) => {
                let (s, _) = &mut *g;
                s.received += 1;
                if let Some(last) = s.last_seq {
                    if t.seq > last + 1 {
                        s.gaps += t.seq - last - 1;
                    }
                }
                s.first_seq.get_or_insert(t.seq);
                s.last_seq = Some(t.seq);
                if tx.try_send((at, t)).is_err() {
                    s.local_overflow += 1;
                }
            }
            Err(e) => {
                g.1.count(&e);
                tracing::warn!(reason = %e, "telemetry payload dropped");
            }
        }
    }
}

/// A connection to rig `<id>` over a Zenoh session.
pub struct RigClient {
    session: Session,
    keys: RigKeys,
    motor: Publisher<'static>,
    servo: Publisher<'static>,
    arm: Publisher<'static>,
    estop: Publisher<'static>,
    heartbeat: Publisher<'static>,
    /// The id every command carries: the signing key's.
    owner: OwnerId,
    /// Signs every command (one stamp sequence for all keys), and keeps the stamps
    /// reserved on disk when [`RigClient::keep_stamps`] gave it a file.
    signer: Mutex<(Signer, Option<StampReserve>)>,
    /// True once this client has sent an arm.
    arm_sent: AtomicBool,
    /// One sequence counter per key (the rig counts gaps per key).
    seq: [AtomicU32; 5],
    shared: Arc<Shared>,
    telemetry: Mutex<Option<Receiver<(Instant, Telemetry)>>>,
    /// The telemetry, status and liveliness subscribers, undeclared before the close.
    subs: Mutex<Vec<zenoh::pubsub::Subscriber<()>>>,
    _token: zenoh::liveliness::LivelinessToken,
    closed: AtomicBool,
}

/// How long [`RigClient::close`] waits between undeclaring its subscribers and closing the
/// session: the undeclarations reach the rig, and samples already under way arrive while
/// their key expressions are still known.
pub const UNDECLARE_SETTLE: Duration = Duration::from_millis(50);

/// Capacity of the local telemetry queue, samples (about a minute at 1 kHz).
pub const TELEMETRY_QUEUE: usize = 65_536;

impl RigClient {
    /// Declares publishers, subscribers and the bridge's liveliness token on `session`;
    /// every command is signed by `signer`.
    pub fn new(session: Session, keys: RigKeys, signer: Signer) -> Result<Self, BridgeError> {
        let shared = Arc::new(Shared::default());
        let (tx, rx) = sync_channel::<(Instant, Telemetry)>(TELEMETRY_QUEUE);
        let z = |e: zenoh::Error| SessionError::Zenoh(e.to_string());
        let sh = shared.clone();
        let tsub = session
            .declare_subscriber(keys.key(keys::TELEMETRY))
            .callback(move |sample| {
                sh.on_telemetry(Instant::now(), &sample.payload().to_bytes(), &tx)
            })
            .wait()
            .map_err(z)?;
        let sh = shared.clone();
        let ssub = session
            .declare_subscriber(keys.key(keys::STATUS))
            .callback(
                move |sample| match decode::<RigStatus>(&sample.payload().to_bytes()) {
                    Ok(s) => {
                        *sh.status.lock().unwrap() = Some(s);
                        sh.status_changed.notify_all();
                    }
                    Err(e) => {
                        sh.counters.lock().unwrap().1.count(&e);
                        tracing::warn!(reason = %e, "status payload dropped");
                    }
                },
            )
            .wait()
            .map_err(z)?;
        let sh = shared.clone();
        let lsub = session
            .liveliness()
            .declare_subscriber(keys.alive_rig())
            .history(true)
            .callback(move |sample| {
                *sh.rig_alive.lock().unwrap() = sample.kind() == SampleKind::Put;
                sh.rig_alive_changed.notify_all();
            })
            .wait()
            .map_err(z)?;
        let token = session
            .liveliness()
            .declare_token(keys.alive_bridge(&session.zid().to_string()))
            .wait()
            .map_err(z)?;
        Ok(Self {
            motor: publisher::<MotorCommand>(&session, keys.key(keys::MOTOR), COMMAND_QOS)?,
            servo: publisher::<ServoCommand>(&session, keys.key(keys::SERVO), COMMAND_QOS)?,
            arm: publisher::<ArmCommand>(&session, keys.key(keys::ARM), COMMAND_QOS)?,
            estop: publisher::<EStop>(&session, keys.key(keys::ESTOP), ESTOP_QOS)?,
            heartbeat: publisher::<Heartbeat>(&session, keys.key(keys::HEARTBEAT), COMMAND_QOS)?,
            owner: signer.id(),
            signer: Mutex::new((signer, None)),
            arm_sent: AtomicBool::new(false),
            session,
            keys,
            seq: Default::default(),
            shared,
            telemetry: Mutex::new(Some(rx)),
            subs: Mutex::new(vec![tsub, ssub, lsub]),
            _token: token,
            closed: AtomicBool::new(false),
        })
    }

    /// The rig's keys.
    pub fn keys(&self) -> &RigKeys {
        &self.keys
    }

    /// The owner id this client's commands carry: its signing key's id.
    pub fn owner(&self) -> OwnerId {
        self.owner
    }

    /// True once this client has sent an arm command.
    pub fn arm_sent(&self) -> bool {
        self.arm_sent.load(Ordering::Relaxed)
    }

    /// The session.
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// Takes the telemetry queue (receive instant, sample); only once.
    pub fn take_telemetry(&self) -> Option<Receiver<(Instant, Telemetry)>> {
        self.telemetry.lock().unwrap().take()
    }

    /// Link counters.
    pub fn counters(&self) -> LinkCounters {
        let g = self.shared.counters.lock().unwrap();
        let mut s = g.0;
        s.dropped_empty = g.1.empty;
        s.dropped_wrong_version = g.1.wrong_version;
        s.dropped_malformed = g.1.malformed;
        s.dropped_trailing = g.1.trailing;
        s.dropped_checksum = g.1.checksum;
        s
    }

    /// The latest status.
    pub fn status(&self) -> Option<RigStatus> {
        *self.shared.status.lock().unwrap()
    }

    /// Waits until a status satisfies `pred` (checked on the latest and every new one).
    pub fn wait_status(
        &self,
        timeout: Duration,
        mut pred: impl FnMut(&RigStatus) -> bool,
    ) -> Option<RigStatus> {
        let deadline = Instant::now() + timeout;
        let mut g = self.shared.status.lock().unwrap();
        loop {
            if let Some(s) = g.as_ref() {
                if pred(s) {
                    return Some(*s);
                }
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return None;
            }
            g = self.shared.status_changed.wait_timeout(g, left).unwrap().0;
        }
    }

    /// True while the rig's liveliness token is present.
    pub fn rig_alive(&self) -> bool {
        *self.shared.rig_alive.lock().unwrap()
    }

    /// Waits for the rig's liveliness token.
    pub fn wait_for_rig(&self, timeout: Duration) -> Result<(), BridgeError> {
        let deadline = Instant::now() + timeout;
        let mut g = self.shared.rig_alive.lock().unwrap();
        while !*g {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Err(BridgeError::RigNotFound(self.keys.id.clone()));
            }
            g = self
                .shared
                .rig_alive_changed
                .wait_timeout(g, left)
                .unwrap()
                .0;
        }
        Ok(())
    }

    /// Commands (motor, servo, arm, e-stop; not heartbeats) sent so far: the rig answers
    /// each with one echo sample.
    pub fn commands_sent(&self) -> u64 {
        [
            CommandKind::Motor,
            CommandKind::Servo,
            CommandKind::Arm,
            CommandKind::EStop,
        ]
        .iter()
        .map(|&k| self.seq[k as usize].load(Ordering::Relaxed) as u64)
        .sum()
    }

    fn next_seq(&self, kind: CommandKind) -> u32 {
        self.seq[kind as usize].fetch_add(1, Ordering::Relaxed)
    }

    /// Signs `msg` for the publisher's key and puts it.
    fn send<M: Command>(&self, publisher: &Publisher<'_>, msg: &M) -> Result<(), BridgeError> {
        let mut guard = self.signer.lock().unwrap_or_else(|p| p.into_inner());
        let (signer, stamps) = &mut *guard;
        if let Some(r) = stamps {
            let next = stamp_now().max(signer.last_stamp() + 1);
            if let Err(e) = r.cover(next) {
                // The flight goes on: a later run may then sign below this one's stamps
                // (and be refused as replays until the clock passes them), never the
                // reverse.
                tracing::warn!(error = %e, "the signature stamps were not saved");
            }
        }
        Ok(put_signed(publisher, msg, signer)?)
    }

    /// Keeps this client's signature stamps reserved in `stamps` (opened by the caller;
    /// the signer must start from `stamps.floor()`).
    pub fn keep_stamps(&self, stamps: StampReserve) {
        let mut guard = self.signer.lock().unwrap_or_else(|p| p.into_inner());
        guard.1 = Some(stamps);
    }

    /// Sends a motor command; returns its sequence number. Frequencies in Hz, ramp in Hz/s.
    pub fn motor(
        &self,
        frequency_hz: f32,
        ramp_hz_per_s: f32,
        stop: bool,
    ) -> Result<u32, BridgeError> {
        let seq = self.next_seq(CommandKind::Motor);
        self.send(
            &self.motor,
            &MotorCommand {
                seq,
                owner: self.owner,
                frequency_hz,
                ramp_hz_per_s,
                stop,
            },
        )?;
        Ok(seq)
    }

    /// Sends a servo command (angles in rad); returns its sequence number.
    pub fn servo(&self, w: ServoWave) -> Result<u32, BridgeError> {
        let seq = self.next_seq(CommandKind::Servo);
        self.send(
            &self.servo,
            &ServoCommand {
                seq,
                owner: self.owner,
                pitch_amplitude: w.pitch_amplitude,
                pitch_phase: w.pitch_phase,
                pitch_offset: w.pitch_offset,
                twist_ratio: w.twist_ratio,
            },
        )?;
        Ok(seq)
    }

    /// Arms (`true`) or disarms the rig; returns the sequence number.
    pub fn arm(&self, arm: bool) -> Result<u32, BridgeError> {
        let seq = self.next_seq(CommandKind::Arm);
        if arm {
            self.arm_sent.store(true, Ordering::Relaxed);
        }
        self.send(
            &self.arm,
            &ArmCommand {
                seq,
                owner: self.owner,
                arm,
            },
        )?;
        Ok(seq)
    }

    /// E-stop or reset; returns the sequence number.
    pub fn estop(&self, action: EStopAction) -> Result<u32, BridgeError> {
        let seq = self.next_seq(CommandKind::EStop);
        self.send(
            &self.estop,
            &EStop {
                seq,
                owner: self.owner,
                action,
            },
        )?;
        Ok(seq)
    }

    /// Sends a heartbeat with `sender_time_ns` (ns); returns its sequence number.
    pub fn heartbeat(&self, sender_time_ns: u64) -> Result<u32, BridgeError> {
        let seq = self.next_seq(CommandKind::Heartbeat);
        self.send(
            &self.heartbeat,
            &Heartbeat {
                seq,
                owner: self.owner,
                sender_time_ns,
            },
        )?;
        Ok(seq)
    }

    /// Closes the session: the subscribers are undeclared first and the rig is given
    /// [`UNDECLARE_SETTLE`] to stop sending, so that no sample arrives for a key expression
    /// the closing session has already forgotten (Zenoh's `Received Data for unknown
    /// expr_id` errors at exit).
    pub fn close(&self) {
        if !self.closed.swap(true, Ordering::Relaxed) {
            let subs = std::mem::take(&mut *self.subs.lock().unwrap_or_else(|p| p.into_inner()));
            for sub in subs {
                let _ = sub.undeclare().wait();
            }
            std::thread::sleep(UNDECLARE_SETTLE);
            let _ = self.session.close().wait();
        }
    }
}
