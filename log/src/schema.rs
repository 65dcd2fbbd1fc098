//! The JSON form of each logged stream and its JSON Schema (one MCAP channel per stream,
//! message encoding `json`, schema encoding `jsonschema`), so Foxglove and other MCAP tools
//! show every field without a plugin. Units are in each field's description.

pub use batwing_local::{Balance, TelemetryJson};
use batwing_local::{LocalCommand, LocalStatus, Outcome, Source};
use batwing_protocol::{CommandKind, RigState};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// Topic of the telemetry channel.
pub const TELEMETRY_TOPIC: &str = "/telemetry";
/// Topic of the command channel.
pub const COMMANDS_TOPIC: &str = "/commands";
/// Topic of the status channel.
pub const STATUS_TOPIC: &str = "/status";
/// Topic of the gap channel (what the logger lost, written by the logger itself).
pub const GAPS_TOPIC: &str = "/gaps";

/// The name of a one-byte code, or `unknown <code>`.
fn code_name<T: TryFrom<u8> + std::fmt::Display>(code: u8) -> String {
    T::try_from(code).map_or_else(|_| format!("unknown {code}"), |v| v.to_string())
}

/// `/commands` message.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, JsonSchema)]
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
            kind: code_name::<CommandKind>(c.kind),
            source: code_name::<Source>(c.source),
            outcome: code_name::<Outcome>(c.outcome),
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
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, JsonSchema)]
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
    /// The controller that owns the flight (its id in hex, the bridge's Zenoh id), empty
    /// when the rig is free.
    pub owner: String,
    /// Another controller's commands and heartbeats the rig refused.
    pub foreign: u32,
    /// The owner's commands refused for a stale sequence number.
    pub stale_seq: u32,
    /// Who released the last e-stop (id in hex), empty if none.
    pub released_by: String,
    /// True when the last e-stop release was the owner's, false for an operator's.
    pub released_by_owner: bool,
}

/// An owner id as the protocol prints it (`batwing_protocol::OwnerId`'s Display).
fn owner_hex(present: bool, id: [u8; 16]) -> String {
    if present {
        batwing_protocol::OwnerId(id).to_string()
    } else {
        String::new()
    }
}

impl From<&LocalStatus> for StatusJson {
    fn from(s: &LocalStatus) -> Self {
        let has = s.has_rejection != 0;
        Self {
            local_seq: s.header.seq,
            seq: s.seq,
            rig_time_ns: s.rig_time_ns,
            state: code_name::<RigState>(s.state),
            accepted: s.accepted,
            rejected: s.rejected,
            dropped: s.dropped,
            sequence_gaps: s.sequence_gaps,
            watchdog_trips: s.watchdog_trips,
            last_contact_ns: s.last_contact_ns,
            rejection_kind: if has {
                code_name::<CommandKind>(s.rejection_kind)
            } else {
                String::new()
            },
            rejection_seq: s.rejection_seq,
            rejection_reason: if has {
                s.rejection_reason.text()
            } else {
                String::new()
            },
            owner: owner_hex(s.has_owner != 0, s.owner),
            foreign: s.foreign,
            stale_seq: s.stale_seq,
            released_by: owner_hex(s.release != 0, s.released_by),
            released_by_owner: s.release == 2,
        }
    }
}

/// `/gaps` message: samples of a stream the logger never received (the iceoryx2 buffer
/// overwrote them because the logger fell behind).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, JsonSchema)]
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

/// (schema name, JSON Schema) of a channel's message type, derived from the type itself:
/// its fields, their types, and their doc comments (with the units) as descriptions.
pub fn schema_of<T: JsonSchema>(name: &'static str) -> (&'static str, Value) {
    let mut schema = serde_json::to_value(schemars::schema_for!(T)).unwrap_or_default();
    schema["title"] = name.into();
    (name, schema)
}

/// (schema name, JSON Schema) of the telemetry channel.
pub fn telemetry_schema() -> (&'static str, Value) {
    schema_of::<TelemetryJson>("batwing.Telemetry")
}

/// (schema name, JSON Schema) of the command channel.
pub fn command_schema() -> (&'static str, Value) {
    schema_of::<CommandJson>("batwing.Command")
}

/// (schema name, JSON Schema) of the status channel.
pub fn status_schema() -> (&'static str, Value) {
    schema_of::<StatusJson>("batwing.Status")
}

/// (schema name, JSON Schema) of the gap channel.
pub fn gap_schema() -> (&'static str, Value) {
    schema_of::<GapJson>("batwing.Gap")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schemas_are_titled_and_describe_every_field() {
        for (name, schema) in [
            telemetry_schema(),
            command_schema(),
            status_schema(),
            gap_schema(),
        ] {
            assert_eq!(schema["title"], name);
            assert_eq!(
                schema["$schema"],
                "https://json-schema.org/draft/2020-12/schema"
            );
            let props = schema["properties"].as_object().unwrap();
            let required = schema["required"].as_array().unwrap();
            assert_eq!(required.len(), props.len(), "{name}: every field required");
            for (field, p) in props {
                assert!(p["description"].is_string(), "{name}.{field} undescribed");
            }
        }
    }
}
