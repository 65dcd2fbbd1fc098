//! `batwing-local`: the bridge's local, zero-copy interface over iceoryx2 — the one place
//! that defines the shared-memory payload types, the service names and how every party
//! opens the services (so the bridge, the MCAP logger, the benchmark and any local
//! controller or co-simulation master agree on every attribute).
//!
//! # Services
//!
//! Under a prefix (default [`DEFAULT_PREFIX`]) and the rig id, `<prefix>/<id>/...`:
//!
//! | service | payload | direction |
//! |---|---|---|
//! | `telemetry` | [`LocalTelemetry`] | bridge → local (every telemetry sample it receives) |
//! | `commands` | [`LocalCommand`] | bridge → local (every command it sends, or refuses) |
//! | `status` | [`LocalStatus`] | bridge → local (every change of the rig's status) |
//! | `wake` | event | bridge → local: notified after every publish (wakes a waiting logger) |
//! | `cmd/motor` | [`MotorRequest`] | local → bridge |
//! | `cmd/servo` | [`ServoRequest`] | local → bridge |
//!
//! Publish-subscribe services use safe overflow: a subscriber that falls behind loses its
//! oldest samples and the publisher never waits ([`BackpressureStrategy::DiscardData`] is
//! never reached, since safe overflow overwrites). Every bridge → local payload starts with a
//! [`Header`] whose per-stream `seq` lets a receiver count what it lost.
//!
//! This crate is small on purpose (iceoryx2 and `batwing-protocol`, no Zenoh, no model), so a
//! local controller depends on it alone; it is a crate rather than a module of
//! `batwing-bridge` for that reason.
//!
//! Units: times ns (wall clock, `CLOCK_REALTIME`, unless named `rig_time`), angles rad,
//! rates rad/s, frequencies Hz, forces N, moments N m, currents A, voltages V.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use batwing_protocol::{
    CommandKind, Field, MotorCommand, RejectReason, RigState, RigStatus, ServoCommand, Telemetry,
};
pub use iceoryx2;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::{event, publish_subscribe};

/// The iceoryx2 service variant used everywhere: inter-process, with thread-safe ports
/// (the bridge publishes commands from its heartbeat thread and its main loop). It shares
/// its shared-memory layout with `ipc::Service`.
pub type Ipc = ipc_threadsafe::Service;

/// Default service prefix: `batwing/<id>/...`.
pub const DEFAULT_PREFIX: &str = "batwing";

/// Version of the payload layouts below; part of every type name.
pub const LAYOUT_VERSION: u32 = 1;

/// Subscriber buffer of the telemetry service, samples (16 s at 1 kHz, 160 ms at 100 kHz).
pub const TELEMETRY_BUFFER: usize = 16384;
/// Subscriber buffer of the command, status and ingress services, samples.
pub const EVENT_BUFFER: usize = 1024;
/// Most subscribers per service (a logger, a controller, two more). The shared memory a
/// publisher needs grows with subscribers × buffer (≈ 6.5 MB for telemetry).
pub const MAX_SUBSCRIBERS: usize = 4;
/// Most publishers per service.
pub const MAX_PUBLISHERS: usize = 4;
/// Most nodes per service.
pub const MAX_NODES: usize = 16;

/// Errors of the local interface.
#[derive(Debug, thiserror::Error)]
pub enum LocalError {
    /// A service name or prefix that iceoryx2 does not accept.
    #[error("iceoryx2 service name {0:?} is invalid")]
    BadName(String),
    /// An iceoryx2 operation failed (what, and iceoryx2's error).
    #[error("iceoryx2: {what}: {error}")]
    Iox {
        /// What was being done.
        what: String,
        /// iceoryx2's error, formatted.
        error: String,
    },
}

fn iox<E: std::fmt::Debug>(what: impl Into<String>) -> impl FnOnce(E) -> LocalError {
    let what = what.into();
    move |e| LocalError::Iox {
        what,
        error: format!("{e:?}"),
    }
}

/// Wall-clock time now, ns since the Unix epoch.
pub fn now_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0)
}

/// The first bytes of every bridge → local payload.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ZeroCopySend)]
#[type_name("batwing::local::Header::v1")]
pub struct Header {
    /// Per-stream sequence number, +1 per published sample, from 0 for each `session`.
    pub seq: u64,
    /// Publisher's wall clock when it published, ns since the Unix epoch.
    pub publish_time_ns: u64,
    /// Identifies one run of the publisher (its start time, ns); a new value restarts `seq`.
    pub session: u64,
}

/// One telemetry sample as the bridge received it from the rig (see
/// `batwing_protocol::Telemetry` for the meaning of each field).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::Telemetry::v1")]
pub struct LocalTelemetry {
    /// Stream header.
    pub header: Header,
    /// The rig's telemetry sequence number.
    pub seq: u64,
    /// Rig monotonic time, ns since rig start.
    pub rig_time_ns: u64,
    /// Crank angle, rad, [0, 2π).
    pub crank_angle: f32,
    /// Crank rate, rad/s.
    pub crank_rate: f32,
    /// Flap angle at the wing root, rad, positive wing down.
    pub flap_angle: f32,
    /// Motor current, A.
    pub motor_current: f32,
    /// Bus voltage, V.
    pub bus_voltage: f32,
    /// Servo (root pitch) angle, rad.
    pub servo_angle: f32,
    /// Balance `[Fx, Fy, Fz]` N then `[Mx, My, Mz]` N m (x forward, y left, z up).
    pub balance: [f32; 6],
    /// Sequence number of the last command the rig handled.
    pub command_seq: u32,
    /// State flags (`batwing_protocol::flags`).
    pub flags: u16,
    /// Zero.
    pub reserved: u16,
}

impl LocalTelemetry {
    /// From a decoded protocol sample, with `header`.
    pub fn from_protocol(header: Header, t: &Telemetry) -> Self {
        Self {
            header,
            seq: t.seq,
            rig_time_ns: t.rig_time_ns,
            crank_angle: t.crank_angle,
            crank_rate: t.crank_rate,
            flap_angle: t.flap_angle,
            motor_current: t.motor_current,
            bus_voltage: t.bus_voltage,
            servo_angle: t.servo_angle,
            balance: t.balance,
            command_seq: t.command_seq,
            flags: t.flags,
            reserved: 0,
        }
    }
}

/// Where a [`LocalCommand`] came from.
pub mod source {
    /// The bridge's own plan, heartbeats and shutdown.
    pub const BRIDGE: u8 = 0;
    /// A local process over `cmd/motor` or `cmd/servo`.
    pub const LOCAL: u8 = 1;
}

/// What became of a [`LocalCommand`].
pub mod outcome {
    /// Sent to the rig over Zenoh.
    pub const SENT: u8 = 0;
    /// Refused by the bridge's validation (the reason fields say why); not sent.
    pub const REFUSED: u8 = 1;
    /// Sending over Zenoh failed.
    pub const FAILED: u8 = 2;
}

/// Command kind codes of [`LocalCommand::kind`] (the order of `batwing_protocol::CommandKind`).
pub fn kind_code(k: CommandKind) -> u8 {
    k as u8
}

/// Name of a [`LocalCommand::kind`] code.
pub fn kind_name(code: u8) -> &'static str {
    match code {
        0 => "motor",
        1 => "servo",
        2 => "arm",
        3 => "estop",
        4 => "heartbeat",
        _ => "unknown",
    }
}

/// A refusal reason in fixed-size form: code (0 none, 1 not armed, 2 e-stop latched,
/// 3 not latched, 4 not finite, 5 out of range), field (`batwing_protocol::Field` order,
/// 255 none), value, min, max (units of the field).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::Reason::v1")]
pub struct Reason {
    /// Reason code.
    pub code: u8,
    /// Field code, 255 when none.
    pub field: u8,
    /// Zero.
    pub reserved: [u8; 2],
    /// The value sent (out of range only).
    pub value: f32,
    /// Smallest allowed value (out of range only).
    pub min: f32,
    /// Largest allowed value (out of range only).
    pub max: f32,
}

impl Default for Reason {
    fn default() -> Self {
        Self::NONE
    }
}

const FIELD_NAMES: [&str; 6] = [
    "target_hz",
    "ramp",
    "amplitude",
    "phase",
    "offset",
    "twist_ratio",
];

impl Reason {
    /// No reason.
    pub const NONE: Reason = Reason {
        code: 0,
        field: 255,
        reserved: [0; 2],
        value: 0.0,
        min: 0.0,
        max: 0.0,
    };

    /// From a protocol reason.
    pub fn from_protocol(r: &RejectReason) -> Self {
        let f = |f: &Field| *f as u8;
        match r {
            RejectReason::NotArmed => Reason {
                code: 1,
                ..Self::NONE
            },
            RejectReason::EStopLatched => Reason {
                code: 2,
                ..Self::NONE
            },
            RejectReason::NotLatched => Reason {
                code: 3,
                ..Self::NONE
            },
            RejectReason::NotFinite(field) => Reason {
                code: 4,
                field: f(field),
                ..Self::NONE
            },
            RejectReason::OutOfRange {
                field,
                value,
                min,
                max,
            } => Reason {
                code: 5,
                field: f(field),
                reserved: [0; 2],
                value: *value,
                min: *min,
                max: *max,
            },
        }
    }

    /// Human-readable text, empty for none.
    pub fn text(&self) -> String {
        let field = FIELD_NAMES.get(self.field as usize).copied().unwrap_or("?");
        match self.code {
            0 => String::new(),
            1 => "not armed".into(),
            2 => "e-stop latched".into(),
            3 => "reset without a latched e-stop".into(),
            4 => format!("{field} is not finite"),
            5 => format!("{field} = {} outside {}…{}", self.value, self.min, self.max),
            _ => format!("unknown reason {}", self.code),
        }
    }
}

/// One command the bridge sent to the rig (or refused to send), flattened: the fields of
/// the command's kind are set, the others zero.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::Command::v1")]
pub struct LocalCommand {
    /// Stream header.
    pub header: Header,
    /// Motor: target frequency, Hz.
    pub target_hz: f32,
    /// Motor: ramp, Hz/s.
    pub ramp_hz_per_s: f32,
    /// Servo: pitch amplitude Θ_r, rad.
    pub amplitude: f32,
    /// Servo: pitch phase Θ_p, rad.
    pub phase: f32,
    /// Servo: pitch offset Θ_o, rad.
    pub offset: f32,
    /// Servo: twist ratio ξ.
    pub twist_ratio: f32,
    /// Heartbeat: sender time, ns (the bridge's monotonic clock).
    pub sender_time_ns: u64,
    /// For a local command, the requester's `seq`; else 0.
    pub request_seq: u64,
    /// The command's sequence number on its Zenoh key (0 if not sent).
    pub wire_seq: u32,
    /// Why the bridge refused it ([`outcome::REFUSED`]).
    pub reason: Reason,
    /// [`kind_name`] code: 0 motor, 1 servo, 2 arm, 3 e-stop, 4 heartbeat.
    pub kind: u8,
    /// [`source`] code.
    pub source: u8,
    /// [`outcome`] code.
    pub outcome: u8,
    /// Motor: stop (1) or not (0). Arm: arm (1) or disarm (0). E-stop: reset (1) or stop (0).
    pub flag: u8,
}

/// A rig status change as the bridge saw it (see `batwing_protocol::RigStatus`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::Status::v1")]
pub struct LocalStatus {
    /// Stream header.
    pub header: Header,
    /// The rig's status sequence number.
    pub seq: u64,
    /// Rig time, ns.
    pub rig_time_ns: u64,
    /// Rig time of the last valid contact, ns.
    pub last_contact_ns: u64,
    /// Rig time of the last refusal, ns (0 if none).
    pub rejection_time_ns: u64,
    /// Commands accepted since rig start.
    pub accepted: u32,
    /// Commands refused since rig start.
    pub rejected: u32,
    /// Payloads dropped by the rig since start (all reasons).
    pub dropped: u32,
    /// Sequence gaps on the rig's command keys.
    pub sequence_gaps: u32,
    /// Watchdog trips since rig start.
    pub watchdog_trips: u32,
    /// Sequence number of the last refused command.
    pub rejection_seq: u32,
    /// Why the last command was refused.
    pub rejection_reason: Reason,
    /// State: 0 disarmed, 1 armed, 2 running, 3 e-stopped.
    pub state: u8,
    /// 1 when a refusal is reported.
    pub has_rejection: u8,
    /// Kind code of the refused command.
    pub rejection_kind: u8,
    /// Zero.
    pub reserved: u8,
}

impl LocalStatus {
    /// From a protocol status, with `header`.
    pub fn from_protocol(header: Header, s: &RigStatus) -> Self {
        let r = s.last_rejection;
        Self {
            header,
            seq: s.seq,
            rig_time_ns: s.rig_time_ns,
            last_contact_ns: s.last_contact_ns,
            rejection_time_ns: r.map_or(0, |r| r.rig_time_ns),
            accepted: s.accepted,
            rejected: s.rejected,
            dropped: s.dropped.total(),
            sequence_gaps: s.sequence_gaps,
            watchdog_trips: s.watchdog_trips,
            rejection_seq: r.map_or(0, |r| r.seq),
            rejection_reason: r.map_or(Reason::NONE, |r| Reason::from_protocol(&r.reason)),
            state: state_code(s.state),
            has_rejection: r.is_some() as u8,
            rejection_kind: r.map_or(0, |r| kind_code(r.kind)),
            reserved: 0,
        }
    }
}

/// Code of a rig state (0 disarmed, 1 armed, 2 running, 3 e-stopped).
pub fn state_code(s: RigState) -> u8 {
    match s {
        RigState::Disarmed => 0,
        RigState::Armed => 1,
        RigState::Running => 2,
        RigState::EStopped => 3,
    }
}

/// Name of a state code.
pub fn state_name(code: u8) -> &'static str {
    match code {
        0 => "Disarmed",
        1 => "Armed",
        2 => "Running",
        3 => "EStopped",
        _ => "unknown",
    }
}

/// A local process asks the bridge to send a motor command (`<prefix>/<id>/cmd/motor`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::MotorRequest::v1")]
pub struct MotorRequest {
    /// Requester's sequence number (echoed in [`LocalCommand::request_seq`]).
    pub seq: u64,
    /// Target flapping frequency, Hz.
    pub target_hz: f32,
    /// Ramp of the set point, Hz/s.
    pub ramp_hz_per_s: f32,
    /// 1 to stop (ramp to zero), else 0.
    pub stop: u8,
    /// Zero.
    pub reserved: [u8; 7],
}

impl MotorRequest {
    /// The protocol command with the bridge's wire sequence number `seq`.
    pub fn to_protocol(&self, seq: u32) -> MotorCommand {
        MotorCommand {
            seq,
            target_hz: self.target_hz,
            ramp_hz_per_s: self.ramp_hz_per_s,
            stop: self.stop != 0,
        }
    }
}

/// A local process asks the bridge to send a servo command (`<prefix>/<id>/cmd/servo`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::ServoRequest::v1")]
pub struct ServoRequest {
    /// Requester's sequence number (echoed in [`LocalCommand::request_seq`]).
    pub seq: u64,
    /// Pitch amplitude Θ_r, rad.
    pub amplitude: f32,
    /// Pitch phase Θ_p, rad.
    pub phase: f32,
    /// Pitch offset Θ_o, rad.
    pub offset: f32,
    /// Twist ratio ξ.
    pub twist_ratio: f32,
}

impl ServoRequest {
    /// The protocol command with the bridge's wire sequence number `seq`.
    pub fn to_protocol(&self, seq: u32) -> ServoCommand {
        ServoCommand {
            seq,
            amplitude: self.amplitude,
            phase: self.phase,
            offset: self.offset,
            twist_ratio: self.twist_ratio,
        }
    }
}

/// The service names of one rig under one prefix.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Names {
    /// Prefix, e.g. `batwing`.
    pub prefix: String,
    /// Rig id.
    pub id: String,
}

impl Names {
    /// Names under `prefix` for rig `id`.
    pub fn new(prefix: &str, id: &str) -> Self {
        Self {
            prefix: prefix.trim_end_matches('/').to_string(),
            id: id.to_string(),
        }
    }

    /// `<prefix>/<id>/<leaf>`.
    pub fn name(&self, leaf: &str) -> String {
        format!("{}/{}/{leaf}", self.prefix, self.id)
    }

    fn service(&self, leaf: &str) -> Result<ServiceName, LocalError> {
        let n = self.name(leaf);
        ServiceName::new(&n).map_err(|_| LocalError::BadName(n))
    }
}

/// Service leaf names.
pub mod leaf {
    /// Telemetry.
    pub const TELEMETRY: &str = "telemetry";
    /// Commands.
    pub const COMMANDS: &str = "commands";
    /// Status changes.
    pub const STATUS: &str = "status";
    /// Wake-up event.
    pub const WAKE: &str = "wake";
    /// Motor requests.
    pub const MOTOR: &str = "cmd/motor";
    /// Servo requests.
    pub const SERVO: &str = "cmd/servo";
}

/// Creates a node named `name` that leaves signals to the application, after removing the
/// stale resources of dead nodes (a killed logger, bridge or controller).
pub fn node(name: &str) -> Result<Node<Ipc>, LocalError> {
    let node_name = NodeName::new(name).map_err(|_| LocalError::BadName(name.to_string()))?;
    let node = NodeBuilder::new()
        .name(&node_name)
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<Ipc>()
        .map_err(iox("creating node"))?;
    let report = node.try_cleanup_dead_nodes();
    tracing::debug!(?report, "iceoryx2 dead-node cleanup");
    Ok(node)
}

/// Opens (or creates) the publish-subscribe service `leaf` with the attributes every party
/// uses: safe overflow, `buffer` samples per subscriber, no history.
pub fn open_stream<T: std::fmt::Debug + ZeroCopySend>(
    node: &Node<Ipc>,
    names: &Names,
    leaf: &str,
    buffer: usize,
) -> Result<publish_subscribe::PortFactory<Ipc, T, ()>, LocalError> {
    node.service_builder(&names.service(leaf)?)
        .publish_subscribe::<T>()
        .enable_safe_overflow(true)
        .subscriber_max_buffer_size(buffer)
        .history_size(0)
        .subscriber_max_borrowed_samples(2)
        .max_publishers(MAX_PUBLISHERS)
        .max_subscribers(MAX_SUBSCRIBERS)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox(format!("opening {}", names.name(leaf))))
}

/// Opens (or creates) the wake-up event service.
pub fn open_wake(node: &Node<Ipc>, names: &Names) -> Result<event::PortFactory<Ipc>, LocalError> {
    node.service_builder(&names.service(leaf::WAKE)?)
        .event()
        .max_notifiers(MAX_PUBLISHERS)
        .max_listeners(MAX_SUBSCRIBERS)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox(format!("opening {}", names.name(leaf::WAKE))))
}

/// A subscriber of a bridge → local stream.
pub fn subscriber<T: std::fmt::Debug + ZeroCopySend>(
    node: &Node<Ipc>,
    names: &Names,
    leaf: &str,
    buffer: usize,
) -> Result<Subscriber<Ipc, T, ()>, LocalError> {
    open_stream::<T>(node, names, leaf, buffer)?
        .subscriber_builder()
        .buffer_size(buffer)
        .create()
        .map_err(iox(format!("subscribing to {}", names.name(leaf))))
}

/// A publisher that never waits: a full subscriber loses its oldest sample.
pub fn publisher<T: std::fmt::Debug + ZeroCopySend>(
    node: &Node<Ipc>,
    names: &Names,
    leaf: &str,
    buffer: usize,
) -> Result<Publisher<Ipc, T, ()>, LocalError> {
    open_stream::<T>(node, names, leaf, buffer)?
        .publisher_builder()
        .backpressure_strategy(BackpressureStrategy::DiscardData)
        .max_loaned_samples(4)
        .create()
        .map_err(iox(format!("publishing on {}", names.name(leaf))))
}

fn send<T: std::fmt::Debug + ZeroCopySend>(
    p: &Publisher<Ipc, T, ()>,
    value: T,
) -> Result<usize, String> {
    let s = p.loan_uninit().map_err(|e| format!("{e:?}"))?;
    s.write_payload(value).send().map_err(|e| format!("{e:?}"))
}

/// Counters of a [`Republisher`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RepublishStats {
    /// Telemetry samples published.
    pub telemetry: u64,
    /// Command records published.
    pub commands: u64,
    /// Status changes published.
    pub status: u64,
    /// Publishes that failed (logged once; the control path goes on).
    pub failures: u64,
}

struct Stream<T: std::fmt::Debug + ZeroCopySend + 'static> {
    publisher: Publisher<Ipc, T, ()>,
    seq: AtomicU64,
}

/// The bridge side of the bridge → local streams. Every method returns at once: iceoryx2
/// with safe overflow never waits for a subscriber, and a failure is counted, not returned.
/// `Sync`: telemetry and status from one thread, commands from any (serialised by a lock so
/// that their sequence numbers are in publish order).
pub struct Republisher {
    names: Names,
    session: u64,
    telemetry: Stream<LocalTelemetry>,
    status: Stream<LocalStatus>,
    commands: Mutex<Stream<LocalCommand>>,
    wake: Notifier<Ipc>,
    failures: AtomicU64,
    _node: Node<Ipc>,
}

impl Republisher {
    /// Opens the streams of rig `names.id`.
    pub fn new(names: Names) -> Result<Self, LocalError> {
        let node = node(&format!("batwing-bridge-{}", std::process::id()))?;
        let stream = |leaf, buffer| -> Result<_, LocalError> {
            Ok(Stream {
                publisher: publisher(&node, &names, leaf, buffer)?,
                seq: AtomicU64::new(0),
            })
        };
        let telemetry = stream(leaf::TELEMETRY, TELEMETRY_BUFFER)?;
        let status = Stream {
            publisher: publisher(&node, &names, leaf::STATUS, EVENT_BUFFER)?,
            seq: AtomicU64::new(0),
        };
        let commands = Stream {
            publisher: publisher(&node, &names, leaf::COMMANDS, EVENT_BUFFER)?,
            seq: AtomicU64::new(0),
        };
        let wake = open_wake(&node, &names)?
            .notifier_builder()
            .create()
            .map_err(iox("creating the wake notifier"))?;
        Ok(Self {
            names,
            session: now_ns(),
            telemetry,
            status,
            commands: Mutex::new(commands),
            wake,
            failures: AtomicU64::new(0),
            _node: node,
        })
    }

    /// The names this republisher publishes under.
    pub fn names(&self) -> &Names {
        &self.names
    }

    fn header(&self, seq: &AtomicU64) -> Header {
        Header {
            seq: seq.fetch_add(1, Ordering::Relaxed),
            publish_time_ns: now_ns(),
            session: self.session,
        }
    }

    fn done(&self, what: &str, r: Result<usize, String>) {
        match r {
            Ok(_) => {
                if let Err(e) = self.wake.notify() {
                    self.failed(what, format!("wake: {e:?}"));
                }
            }
            Err(e) => self.failed(what, e),
        }
    }

    fn failed(&self, what: &str, e: String) {
        if self.failures.fetch_add(1, Ordering::Relaxed) == 0 {
            tracing::warn!(what, error = %e, "iceoryx2 republish failed (counted; logged once)");
        }
    }

    /// Republishes one telemetry sample.
    pub fn telemetry(&self, t: &Telemetry) {
        let s = &self.telemetry;
        let v = LocalTelemetry::from_protocol(self.header(&s.seq), t);
        self.done("telemetry", send(&s.publisher, v));
    }

    /// Republishes a raw local telemetry record (its header is replaced). For benchmarks and
    /// replays.
    pub fn telemetry_record(&self, mut v: LocalTelemetry) {
        let s = &self.telemetry;
        v.header = self.header(&s.seq);
        self.done("telemetry", send(&s.publisher, v));
    }

    /// Republishes a status change.
    pub fn status(&self, st: &RigStatus) {
        let s = &self.status;
        let v = LocalStatus::from_protocol(self.header(&s.seq), st);
        self.done("status", send(&s.publisher, v));
    }

    /// Republishes a command record (its header is filled in here).
    pub fn command(&self, mut c: LocalCommand) {
        let s = self.commands.lock().unwrap_or_else(|e| e.into_inner());
        c.header = self.header(&s.seq);
        let r = send(&s.publisher, c);
        drop(s);
        self.done("command", r);
    }

    /// Counters.
    pub fn stats(&self) -> RepublishStats {
        RepublishStats {
            telemetry: self.telemetry.seq.load(Ordering::Relaxed),
            status: self.status.seq.load(Ordering::Relaxed),
            commands: self
                .commands
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .seq
                .load(Ordering::Relaxed),
            failures: self.failures.load(Ordering::Relaxed),
        }
    }
}

/// The bridge side of local → bridge requests: motor and servo subscribers.
pub struct Ingress {
    motor: Subscriber<Ipc, MotorRequest, ()>,
    servo: Subscriber<Ipc, ServoRequest, ()>,
    _node: Node<Ipc>,
}

/// One request from a local process.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Request {
    /// A motor request.
    Motor(MotorRequest),
    /// A servo request.
    Servo(ServoRequest),
}

impl Ingress {
    /// Subscribes to `cmd/motor` and `cmd/servo` of rig `names.id`.
    pub fn new(names: &Names) -> Result<Self, LocalError> {
        let node = node(&format!("batwing-bridge-ingress-{}", std::process::id()))?;
        Ok(Self {
            motor: subscriber(&node, names, leaf::MOTOR, EVENT_BUFFER)?,
            servo: subscriber(&node, names, leaf::SERVO, EVENT_BUFFER)?,
            _node: node,
        })
    }

    /// Takes every pending request, motor first then servo, without waiting.
    pub fn drain(&self, mut f: impl FnMut(Request)) -> Result<(), LocalError> {
        while let Some(s) = self.motor.receive().map_err(iox("receiving cmd/motor"))? {
            f(Request::Motor(*s.payload()));
        }
        while let Some(s) = self.servo.receive().map_err(iox("receiving cmd/servo"))? {
            f(Request::Servo(*s.payload()));
        }
        Ok(())
    }
}

/// A local controller's side of the requests: publishers on `cmd/motor` and `cmd/servo`.
pub struct Controller {
    motor: Publisher<Ipc, MotorRequest, ()>,
    servo: Publisher<Ipc, ServoRequest, ()>,
    seq: u64,
    _node: Node<Ipc>,
}

impl Controller {
    /// Opens the request services of rig `names.id`.
    pub fn new(names: &Names) -> Result<Self, LocalError> {
        let node = node(&format!("batwing-controller-{}", std::process::id()))?;
        Ok(Self {
            motor: publisher(&node, names, leaf::MOTOR, EVENT_BUFFER)?,
            servo: publisher(&node, names, leaf::SERVO, EVENT_BUFFER)?,
            seq: 0,
            _node: node,
        })
    }

    /// Asks for a motor frequency (Hz) with a ramp (Hz/s); returns the request's seq and
    /// how many subscribers got it.
    pub fn motor(
        &mut self,
        target_hz: f32,
        ramp_hz_per_s: f32,
        stop: bool,
    ) -> Result<(u64, usize), LocalError> {
        self.seq += 1;
        let r = MotorRequest {
            seq: self.seq,
            target_hz,
            ramp_hz_per_s,
            stop: stop as u8,
            reserved: [0; 7],
        };
        let n = send(&self.motor, r).map_err(|e| LocalError::Iox {
            what: "sending cmd/motor".into(),
            error: e,
        })?;
        Ok((self.seq, n))
    }

    /// Asks for a servo waveform (angles rad); returns the request's seq and how many
    /// subscribers got it.
    pub fn servo(
        &mut self,
        amplitude: f32,
        phase: f32,
        offset: f32,
        twist_ratio: f32,
    ) -> Result<(u64, usize), LocalError> {
        self.seq += 1;
        let r = ServoRequest {
            seq: self.seq,
            amplitude,
            phase,
            offset,
            twist_ratio,
        };
        let n = send(&self.servo, r).map_err(|e| LocalError::Iox {
            what: "sending cmd/servo".into(),
            error: e,
        })?;
        Ok((self.seq, n))
    }
}

/// How long a receiver waits on the wake event before it looks again anyway.
pub const WAKE_TIMEOUT: Duration = Duration::from_millis(20);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reason_round_trip_text() {
        let r = Reason::from_protocol(&RejectReason::OutOfRange {
            field: Field::TargetHz,
            value: 25.0,
            min: 0.0,
            max: 20.0,
        });
        assert_eq!(r.code, 5);
        assert_eq!(r.text(), "target_hz = 25 outside 0…20");
        assert_eq!(
            Reason::from_protocol(&RejectReason::NotArmed).text(),
            "not armed"
        );
        assert_eq!(Reason::NONE.text(), "");
    }

    #[test]
    fn layouts_are_stable() {
        // Part of the v1 contract: a change of size needs a new type name version.
        assert_eq!(std::mem::size_of::<Header>(), 24);
        assert_eq!(std::mem::size_of::<LocalTelemetry>(), 96);
        assert_eq!(std::mem::size_of::<Reason>(), 16);
        assert_eq!(std::mem::size_of::<MotorRequest>(), 24);
        assert_eq!(std::mem::size_of::<ServoRequest>(), 24);
    }

    #[test]
    fn publish_subscribe_round_trip_with_gaps_on_overflow() {
        let names = Names::new(&format!("batwing-test-{}", std::process::id()), "unit");
        let rp = Republisher::new(names.clone()).unwrap();
        let n = node("unit-sub").unwrap();
        let sub =
            subscriber::<LocalTelemetry>(&n, &names, leaf::TELEMETRY, TELEMETRY_BUFFER).unwrap();
        let t = Telemetry {
            seq: 7,
            rig_time_ns: 1,
            crank_angle: 0.5,
            crank_rate: 1.0,
            flap_angle: 0.0,
            motor_current: 0.0,
            bus_voltage: 12.0,
            servo_angle: 0.0,
            balance: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            flags: 3,
            command_seq: 9,
        };
        // More than the buffer: the oldest are overwritten, the publisher never waits.
        for _ in 0..TELEMETRY_BUFFER + 10 {
            rp.telemetry(&t);
        }
        let mut got = Vec::new();
        while let Some(s) = sub.receive().unwrap() {
            got.push(*s.payload());
        }
        assert_eq!(got.len(), TELEMETRY_BUFFER);
        assert_eq!(got[0].header.seq, 10, "the 10 oldest were lost");
        assert_eq!(got[0].balance, t.balance);
        assert_eq!(got[0].seq, 7);
        assert_eq!(rp.stats().telemetry, (TELEMETRY_BUFFER + 10) as u64);
    }
}
