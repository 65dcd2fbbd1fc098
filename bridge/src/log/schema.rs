//! The JSON form of each logged stream and its JSON Schema (one MCAP channel per stream,
//! message encoding `json`, schema encoding `jsonschema`), so Foxglove and other MCAP tools
//! show every field without a plugin. Units are in each field's description.

use batwing_local::{
    kind_name, outcome, source, state_name, LocalCommand, LocalStatus, LocalTelemetry,
};
use batwing_protocol::flags;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

/// Topic of the telemetry channel.
pub const TELEMETRY_TOPIC: &str = "/telemetry";
/// Topic of the command channel.
pub const COMMANDS_TOPIC: &str = "/commands";
/// Topic of the status channel.
pub const STATUS_TOPIC: &str = "/status";
/// Topic of the gap channel (what the logger lost, written by the logger itself).
pub const GAPS_TOPIC: &str = "/gaps";

/// Balance channels, N and N m.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Balance {
    /// Force along x (forward, thrust), N.
    pub fx: f32,
    /// Force along y (left), N.
    pub fy: f32,
    /// Force along z (up, lift), N.
    pub fz: f32,
    /// Moment about x, N m.
    pub mx: f32,
    /// Moment about y, nose-up positive, N m.
    pub my: f32,
    /// Moment about z, N m.
    pub mz: f32,
}

/// `/telemetry` message.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct TelemetryJson {
    /// Local stream sequence number (the logger's gap detection uses it).
    pub local_seq: u64,
    /// The rig's telemetry sequence number.
    pub seq: u64,
    /// Rig time, ns since rig start.
    pub rig_time_ns: u64,
    /// Rig time, s since rig start.
    pub rig_time_s: f64,
    /// Crank angle, rad.
    pub crank_angle: f32,
    /// Crank rate, rad/s.
    pub crank_rate: f32,
    /// Crank frequency, Hz (crank rate / 2π).
    pub crank_hz: f32,
    /// Flap angle, rad.
    pub flap_angle: f32,
    /// Motor current, A.
    pub motor_current: f32,
    /// Bus voltage, V.
    pub bus_voltage: f32,
    /// Servo angle, rad.
    pub servo_angle: f32,
    /// Balance.
    pub balance: Balance,
    /// Raw state flags.
    pub flags: u16,
    /// Flag: armed.
    pub armed: bool,
    /// Flag: running.
    pub running: bool,
    /// Flag: e-stop latched.
    pub estop: bool,
    /// Flag: watchdog tripped.
    pub watchdog_tripped: bool,
    /// Last command the rig handled.
    pub command_seq: u32,
}

impl From<&LocalTelemetry> for TelemetryJson {
    fn from(t: &LocalTelemetry) -> Self {
        let b = t.balance;
        Self {
            local_seq: t.header.seq,
            seq: t.seq,
            rig_time_ns: t.rig_time_ns,
            rig_time_s: t.rig_time_ns as f64 * 1e-9,
            crank_angle: t.crank_angle,
            crank_rate: t.crank_rate,
            crank_hz: t.crank_rate / std::f32::consts::TAU,
            flap_angle: t.flap_angle,
            motor_current: t.motor_current,
            bus_voltage: t.bus_voltage,
            servo_angle: t.servo_angle,
            balance: Balance {
                fx: b[0],
                fy: b[1],
                fz: b[2],
                mx: b[3],
                my: b[4],
                mz: b[5],
            },
            flags: t.flags,
            armed: t.flags & flags::ARMED != 0,
            running: t.flags & flags::RUNNING != 0,
            estop: t.flags & flags::ESTOP_LATCHED != 0,
            watchdog_tripped: t.flags & flags::WATCHDOG_TRIPPED != 0,
            command_seq: t.command_seq,
        }
    }
}

/// `/commands` message.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CommandJson {
    /// Local stream sequence number.
    pub local_seq: u64,
    /// motor, servo, arm, estop or heartbeat.
    pub kind: String,
    /// bridge or local.
    pub source: String,
    /// sent, refused (by the bridge, not sent) or failed.
    pub outcome: String,
    /// Why it was refused (empty otherwise).
    pub reason: String,
    /// Sequence number on the Zenoh key (0 when not sent).
    pub wire_seq: u32,
    /// A local requester's sequence number (0 for the bridge's own).
    pub request_seq: u64,
    /// Motor: target frequency, Hz.
    pub target_hz: f32,
    /// Motor: ramp, Hz/s.
    pub ramp_hz_per_s: f32,
    /// Servo: pitch amplitude, rad.
    pub amplitude: f32,
    /// Servo: pitch phase, rad.
    pub phase: f32,
    /// Servo: pitch offset, rad.
    pub offset: f32,
    /// Servo: twist ratio.
    pub twist_ratio: f32,
    /// Motor stop / arm / e-stop reset flag.
    pub flag: bool,
    /// Heartbeat: bridge monotonic time, ns.
    pub sender_time_ns: u64,
}

impl From<&LocalCommand> for CommandJson {
    fn from(c: &LocalCommand) -> Self {
        Self {
            local_seq: c.header.seq,
            kind: kind_name(c.kind).into(),
            source: if c.source == source::LOCAL {
                "local"
            } else {
                "bridge"
            }
            .into(),
            outcome: match c.outcome {
                outcome::SENT => "sent",
                outcome::REFUSED => "refused",
                _ => "failed",
            }
            .into(),
            reason: c.reason.text(),
            wire_seq: c.wire_seq,
            request_seq: c.request_seq,
            target_hz: c.target_hz,
            ramp_hz_per_s: c.ramp_hz_per_s,
            amplitude: c.amplitude,
            phase: c.phase,
            offset: c.offset,
            twist_ratio: c.twist_ratio,
            flag: c.flag != 0,
            sender_time_ns: c.sender_time_ns,
        }
    }
}

/// `/status` message.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct StatusJson {
    /// Local stream sequence number.
    pub local_seq: u64,
    /// The rig's status sequence number.
    pub seq: u64,
    /// Rig time, ns.
    pub rig_time_ns: u64,
    /// Disarmed, Armed, Running or EStopped.
    pub state: String,
    /// Commands accepted by the rig.
    pub accepted: u32,
    /// Commands refused by the rig.
    pub rejected: u32,
    /// Payloads the rig dropped.
    pub dropped: u32,
    /// Sequence gaps on the rig's command keys.
    pub sequence_gaps: u32,
    /// Watchdog trips.
    pub watchdog_trips: u32,
    /// Rig time of the last valid contact, ns.
    pub last_contact_ns: u64,
    /// Kind of the last refused command (empty if none).
    pub rejection_kind: String,
    /// Its sequence number.
    pub rejection_seq: u32,
    /// Why it was refused.
    pub rejection_reason: String,
}

impl From<&LocalStatus> for StatusJson {
    fn from(s: &LocalStatus) -> Self {
        let has = s.has_rejection != 0;
        Self {
            local_seq: s.header.seq,
            seq: s.seq,
            rig_time_ns: s.rig_time_ns,
            state: state_name(s.state).into(),
            accepted: s.accepted,
            rejected: s.rejected,
            dropped: s.dropped,
            sequence_gaps: s.sequence_gaps,
            watchdog_trips: s.watchdog_trips,
            last_contact_ns: s.last_contact_ns,
            rejection_kind: if has {
                kind_name(s.rejection_kind).into()
            } else {
                String::new()
            },
            rejection_seq: s.rejection_seq,
            rejection_reason: if has {
                s.rejection_reason.text()
            } else {
                String::new()
            },
        }
    }
}

/// `/gaps` message: samples of a stream the logger never received (the iceoryx2 buffer
/// overwrote them because the logger fell behind).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GapJson {
    /// Which stream: telemetry, commands or status.
    pub stream: String,
    /// Last local sequence number received before the gap.
    pub last_seq: u64,
    /// First local sequence number received after it.
    pub next_seq: u64,
    /// Samples lost (next_seq − last_seq − 1).
    pub missing: u64,
}

fn num(desc: &str) -> Value {
    json!({"type": "number", "description": desc})
}
fn int(desc: &str) -> Value {
    json!({"type": "integer", "description": desc})
}
fn text(desc: &str) -> Value {
    json!({"type": "string", "description": desc})
}
fn boolean(desc: &str) -> Value {
    json!({"type": "boolean", "description": desc})
}

fn object(title: &str, props: Vec<(&str, Value)>) -> Value {
    let required: Vec<&str> = props.iter().map(|(k, _)| *k).collect();
    let map: serde_json::Map<String, Value> =
        props.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": title,
        "type": "object",
        "properties": map,
        "required": required,
    })
}

/// (schema name, JSON Schema) of the telemetry channel.
pub fn telemetry_schema() -> (&'static str, Value) {
    let balance = json!({
        "type": "object",
        "description": "Six-axis balance: x forward, y left, z up",
        "properties": {
            "fx": num("Force x (thrust), N"), "fy": num("Force y, N"), "fz": num("Force z (lift), N"),
            "mx": num("Moment x, N m"), "my": num("Moment y, nose-up, N m"), "mz": num("Moment z, N m"),
        },
        "required": ["fx", "fy", "fz", "mx", "my", "mz"],
    });
    (
        "batwing.Telemetry",
        object(
            "batwing.Telemetry",
            vec![
                ("local_seq", int("Local stream sequence number")),
                ("seq", int("Rig telemetry sequence number")),
                ("rig_time_ns", int("Rig time, ns since rig start")),
                ("rig_time_s", num("Rig time, s since rig start")),
                ("crank_angle", num("Crank angle, rad, [0, 2π), 0 at the top of the stroke")),
                ("crank_rate", num("Crank rate, rad/s")),
                ("crank_hz", num("Crank (flapping) frequency, Hz")),
                ("flap_angle", num("Flap angle at the root, rad, positive wing down")),
                ("motor_current", num("Motor current, A")),
                ("bus_voltage", num("Bus voltage, V")),
                ("servo_angle", num("Servo (root pitch) angle, rad")),
                ("balance", balance),
                ("flags", int("State flags: 1 armed, 2 running, 4 e-stop, 8 watchdog, 16 ramping, 32 servo slew, 64 echo, 128 current limit")),
                ("armed", boolean("Armed")),
                ("running", boolean("Running")),
                ("estop", boolean("E-stop latched")),
                ("watchdog_tripped", boolean("Watchdog tripped")),
                ("command_seq", int("Last command handled by the rig")),
            ],
        ),
    )
}

/// (schema name, JSON Schema) of the command channel.
pub fn command_schema() -> (&'static str, Value) {
    (
        "batwing.Command",
        object(
            "batwing.Command",
            vec![
                ("local_seq", int("Local stream sequence number")),
                (
                    "kind",
                    json!({"type": "string", "enum": ["motor", "servo", "arm", "estop", "heartbeat"]}),
                ),
                (
                    "source",
                    json!({"type": "string", "enum": ["bridge", "local"]}),
                ),
                (
                    "outcome",
                    json!({"type": "string", "enum": ["sent", "refused", "failed"]}),
                ),
                (
                    "reason",
                    text("Why the bridge refused it (empty when sent)"),
                ),
                ("wire_seq", int("Sequence number on the Zenoh key")),
                ("request_seq", int("Local requester's sequence number")),
                ("target_hz", num("Motor target frequency, Hz")),
                ("ramp_hz_per_s", num("Motor ramp, Hz/s")),
                ("amplitude", num("Servo pitch amplitude, rad")),
                ("phase", num("Servo pitch phase, rad")),
                ("offset", num("Servo pitch offset, rad")),
                ("twist_ratio", num("Servo twist ratio")),
                ("flag", boolean("Motor stop / arm / e-stop reset")),
                ("sender_time_ns", int("Heartbeat sender time, ns")),
            ],
        ),
    )
}

/// (schema name, JSON Schema) of the status channel.
pub fn status_schema() -> (&'static str, Value) {
    (
        "batwing.Status",
        object(
            "batwing.Status",
            vec![
                ("local_seq", int("Local stream sequence number")),
                ("seq", int("Rig status sequence number")),
                ("rig_time_ns", int("Rig time, ns")),
                (
                    "state",
                    json!({"type": "string", "enum": ["Disarmed", "Armed", "Running", "EStopped"]}),
                ),
                ("accepted", int("Commands accepted")),
                ("rejected", int("Commands refused")),
                ("dropped", int("Payloads dropped by the rig")),
                ("sequence_gaps", int("Gaps on the rig's command keys")),
                ("watchdog_trips", int("Watchdog trips")),
                ("last_contact_ns", int("Rig time of the last contact, ns")),
                ("rejection_kind", text("Kind of the last refused command")),
                ("rejection_seq", int("Its sequence number")),
                ("rejection_reason", text("Why")),
            ],
        ),
    )
}

/// (schema name, JSON Schema) of the gap channel.
pub fn gap_schema() -> (&'static str, Value) {
    (
        "batwing.Gap",
        object(
            "batwing.Gap",
            vec![
                (
                    "stream",
                    json!({"type": "string", "enum": ["telemetry", "commands", "status"]}),
                ),
                ("last_seq", int("Last local sequence number before the gap")),
                ("next_seq", int("First local sequence number after it")),
                ("missing", int("Samples lost")),
            ],
        ),
    )
}
