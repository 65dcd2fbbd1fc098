//! The JSON form of each logged stream and its JSON Schema (one MCAP channel per stream,
//! message encoding `json`, schema encoding `jsonschema`), so Foxglove and other MCAP tools
//! show every field without a plugin. Units are in each field's description.

pub use batwing_local::{Balance, TelemetryJson};
use batwing_local::{LocalCommand, LocalRigInfo, LocalStatus, Outcome, Source};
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
    /// Motor: target flapping frequency, Hz.
    pub frequency_hz: f32,
    /// Motor: ramp, Hz/s.
    pub ramp_hz_per_s: f32,
    /// Servo: pitch amplitude, rad.
    pub pitch_amplitude: f32,
    /// Servo: pitch phase, rad.
    pub pitch_phase: f32,
    /// Servo: pitch offset, rad.
    pub pitch_offset: f32,
    /// Servo: twist ratio.
    pub twist_ratio: f32,
    /// Motor stop / arm / e-stop reset flag.
    pub flag: bool,
    /// Heartbeat: bridge monotonic time, ns.
    pub sender_time_ns: u64,
}

impl From<&LocalCommand> for CommandJson {
    fn from(c: &LocalCommand) -> Self {
        // Field by field, so that a field added to `LocalCommand` fails to compile here.
        let LocalCommand {
            header,
            frequency_hz,
            ramp_hz_per_s,
            pitch_amplitude,
            pitch_phase,
            pitch_offset,
            twist_ratio,
            sender_time_ns,
            request_seq,
            wire_seq,
            reason,
            kind,
            source,
            outcome,
            flag,
        } = *c;
        Self {
            local_seq: header.seq,
            kind: code_name::<CommandKind>(kind),
            source: code_name::<Source>(source),
            outcome: code_name::<Outcome>(outcome),
            reason: reason.text(),
            wire_seq,
            request_seq,
            frequency_hz,
            ramp_hz_per_s,
            pitch_amplitude,
            pitch_phase,
            pitch_offset,
            twist_ratio,
            flag: flag != 0,
            sender_time_ns,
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
    /// Payloads the rig dropped (all reasons, the three below included).
    pub dropped: u32,
    /// Of those, commands without a signature where one is needed.
    pub dropped_unsigned: u32,
    /// Of those, commands signed with an unknown key or a tag that does not match.
    pub dropped_forged: u32,
    /// Of those, signed commands whose stamp is not above the last one taken on their
    /// (key, link) stream (replays).
    pub dropped_replayed: u32,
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
    /// Who sent it: the key id it was signed with, in hex (empty if none).
    pub rejection_by: String,
    /// The controller that owns the flight (the id of the key it signs with, in hex), empty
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
    /// The rig's fixed configuration.
    pub info: RigInfoJson,
}

/// The rig's fixed configuration in a `/status` message (`batwing_protocol::RigInfo`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, JsonSchema)]
#[schemars(inline)]
pub struct RigInfoJson {
    /// Telemetry rate, Hz.
    pub telemetry_hz: f32,
    /// Tunnel wind speed, m/s.
    pub wind_speed: f32,
    /// Flap amplitude of the linkage, rad.
    pub flap_amplitude: f32,
    /// Amplitude of the passive handwing fold, rad (BatWing.fmu's `fold_amplitude`).
    pub fold_amplitude: f32,
    /// Crank torque per motor amp, N m/A.
    pub crank_torque_per_amp: f32,
    /// Largest accepted frequency, Hz.
    pub max_frequency_hz: f32,
    /// Largest accepted ramp, Hz/s.
    pub max_ramp_hz_per_s: f32,
    /// Servo travel, ± rad.
    pub servo_travel: f32,
}

impl From<&LocalRigInfo> for RigInfoJson {
    fn from(i: &LocalRigInfo) -> Self {
        // Field by field, so that a field added to `LocalRigInfo` fails to compile here.
        let LocalRigInfo {
            telemetry_hz,
            wind_speed,
            flap_amplitude,
            fold_amplitude,
            crank_torque_per_amp,
            max_frequency_hz,
            max_ramp_hz_per_s,
            servo_travel,
        } = *i;
        Self {
            telemetry_hz,
            wind_speed,
            flap_amplitude,
            fold_amplitude,
            crank_torque_per_amp,
            max_frequency_hz,
            max_ramp_hz_per_s,
            servo_travel,
        }
    }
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
        // Field by field, so that a field added to `LocalStatus` fails to compile here.
        let LocalStatus {
            header,
            seq,
            rig_time_ns,
            last_contact_ns,
            rejection_time_ns: _,
            accepted,
            rejected,
            dropped,
            dropped_unsigned,
            dropped_forged,
            dropped_replayed,
            sequence_gaps,
            watchdog_trips,
            rejection_seq,
            rejection_reason,
            state,
            has_rejection,
            rejection_kind,
            rejection_by,
            has_owner,
            owner,
            foreign,
            stale_seq,
            released_by,
            release,
            reserved: _,
            info,
        } = *s;
        let has = has_rejection != 0;
        Self {
            local_seq: header.seq,
            seq,
            rig_time_ns,
            state: code_name::<RigState>(state),
            accepted,
            rejected,
            dropped,
            dropped_unsigned,
            dropped_forged,
            dropped_replayed,
            sequence_gaps,
            watchdog_trips,
            last_contact_ns,
            rejection_kind: if has {
                code_name::<CommandKind>(rejection_kind)
            } else {
                String::new()
            },
            rejection_seq,
            rejection_reason: if has {
                rejection_reason.text()
            } else {
                String::new()
            },
            rejection_by: owner_hex(has, rejection_by),
            owner: owner_hex(has_owner != 0, owner),
            foreign,
            stale_seq,
            released_by: owner_hex(release != 0, released_by),
            released_by_owner: release == 2,
            info: RigInfoJson::from(&info),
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

/// How the logger encodes the messages of `/telemetry`, `/commands` and `/status` (`/gaps`,
/// the logger's own rare record, is JSON in every file so that every reader counts gaps).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Encoding {
    /// ROS 2 CDR with a `ros2msg` message definition (a quarter of JSON's size before
    /// compression, about the same after zstd, and a tenth of its encoding cost); Foxglove
    /// and Python's `mcap-ros2-support` decode it.
    Cdr,
    /// JSON with a JSON Schema; Foxglove and Python's `mcap` read it without a plugin, and
    /// so do `batwing log export` and `plot`.
    #[default]
    Json,
}

impl Encoding {
    /// The MCAP message encoding: `cdr` or `json`.
    pub fn message_encoding(self) -> &'static str {
        match self {
            Encoding::Cdr => "cdr",
            Encoding::Json => "json",
        }
    }

    /// The MCAP schema encoding: `ros2msg` or `jsonschema`.
    pub fn schema_encoding(self) -> &'static str {
        match self {
            Encoding::Cdr => "ros2msg",
            Encoding::Json => "jsonschema",
        }
    }

    /// The (schema name, schema data) of a channel whose JSON form is `sample`'s type and
    /// whose JSON Schema is `json`: the JSON Schema itself, or the ROS 2 message definition
    /// derived from the same type (with the JSON Schema's descriptions as comments).
    pub fn schema<T: Serialize>(
        self,
        (name, json): (&'static str, Value),
        sample: &T,
    ) -> Result<(String, Vec<u8>), crate::LogError> {
        match self {
            Encoding::Json => Ok((name.to_string(), json.to_string().into_bytes())),
            Encoding::Cdr => {
                let (name, text) = crate::cdr::ros2msg(sample, &json)
                    .map_err(|e| crate::LogError::Format(e.to_string()))?;
                Ok((name, text.into_bytes()))
            }
        }
    }

    /// Replaces `buf` with the message `v` in this encoding.
    pub fn encode<T: Serialize>(self, v: &T, buf: &mut Vec<u8>) -> Result<(), crate::LogError> {
        let fmt = |e: &dyn std::fmt::Display| crate::LogError::Format(e.to_string());
        match self {
            Encoding::Json => {
                buf.clear();
                serde_json::to_writer(buf, v).map_err(|e| fmt(&e))
            }
            Encoding::Cdr => crate::cdr::to_cdr(v, buf).map_err(|e| fmt(&e)),
        }
    }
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
#[allow(
    clippy::too_many_lines,
    reason = "a test lists every wire message in full"
)]
mod tests {
    use super::*;

    /// A wire message's name, its keys, and its keys' other names in the JSON form.
    type WireKeys<'a> = (&'a str, Vec<String>, &'a [(&'a str, &'a str)]);

    /// The top-level keys of a serialised value.
    fn keys<T: Serialize>(value: &T) -> Vec<String> {
        let v = serde_json::to_value(value).unwrap();
        v.as_object().unwrap().keys().cloned().collect()
    }

    /// Checks that every field of a wire message reaches its JSON form: under its own
    /// name, under the name `renamed` gives it, or `left_out` of the log on purpose.
    fn assert_reaches(
        wire: &str,
        wire_keys: &[String],
        json_schema: &Value,
        renamed: &[(&str, &str)],
        left_out: &[&str],
    ) {
        let props = json_schema["properties"].as_object().unwrap();
        for key in wire_keys {
            let json_key = renamed
                .iter()
                .find(|(w, _)| w == key)
                .map_or(key.as_str(), |(_, j)| *j);
            assert!(
                props.contains_key(json_key) || left_out.contains(&key.as_str()),
                "{wire}.{key} has no JSON form ({json_key}) and is not named as left out"
            );
        }
    }

    #[test]
    fn every_wire_field_reaches_its_json_form() {
        use batwing_protocol::{
            ArmCommand, DropCounters, EStop, EStopAction, Heartbeat, MotorCommand, OwnerId,
            RigInfo, RigStatus, ServoCommand, Telemetry,
        };
        let owner = OwnerId::default();
        let telemetry = Telemetry {
            seq: 0,
            rig_time_ns: 0,
            crank_angle: 0.0,
            crank_rate: 0.0,
            flap_angle: 0.0,
            motor_current: 0.0,
            bus_voltage: 0.0,
            servo_angle: 0.0,
            balance: [0.0; 6],
            flags: 0,
            command_seq: 0,
        };
        assert_reaches(
            "Telemetry",
            &keys(&telemetry),
            &telemetry_schema().1,
            &[],
            &[],
        );
        let status = RigStatus {
            seq: 0,
            rig_time_ns: 0,
            state: RigState::Disarmed,
            last_rejection: None,
            accepted: 0,
            rejected: 0,
            dropped: DropCounters::default(),
            sequence_gaps: 0,
            owner: None,
            foreign: 0,
            stale_seq: 0,
            last_release: None,
            watchdog_trips: 0,
            last_contact_ns: 0,
            watchdog_ns: 0,
            info: RigInfo {
                telemetry_hz: 0.0,
                wind_speed: 0.0,
                flap_amplitude: 0.0,
                fold_amplitude: 0.0,
                crank_torque_per_amp: 0.0,
                max_frequency_hz: 0.0,
                max_ramp_hz_per_s: 0.0,
                servo_travel: 0.0,
            },
        };
        assert_reaches(
            "RigStatus",
            &keys(&status),
            &status_schema().1,
            &[
                ("last_rejection", "rejection_reason"),
                ("last_release", "released_by"),
            ],
            // The watchdog period is the rig's own business.
            &["watchdog_ns"],
        );
        // A command's sequence number is its wire_seq; its owner is the bridge's own id.
        let seq = [("seq", "wire_seq")];
        let commands: [WireKeys; 5] = [
            (
                "MotorCommand",
                keys(&MotorCommand {
                    seq: 0,
                    owner,
                    frequency_hz: 0.0,
                    ramp_hz_per_s: 0.0,
                    stop: false,
                }),
                &[("seq", "wire_seq"), ("stop", "flag")],
            ),
            (
                "ServoCommand",
                keys(&ServoCommand {
                    seq: 0,
                    owner,
                    pitch_amplitude: 0.0,
                    pitch_phase: 0.0,
                    pitch_offset: 0.0,
                    twist_ratio: 0.0,
                }),
                &seq,
            ),
            (
                "ArmCommand",
                keys(&ArmCommand {
                    seq: 0,
                    owner,
                    arm: true,
                }),
                &[("seq", "wire_seq"), ("arm", "flag")],
            ),
            (
                "EStop",
                keys(&EStop {
                    seq: 0,
                    owner,
                    action: EStopAction::Stop,
                }),
                &[("seq", "wire_seq"), ("action", "flag")],
            ),
            (
                "Heartbeat",
                keys(&Heartbeat {
                    seq: 0,
                    owner,
                    sender_time_ns: 0,
                }),
                &seq,
            ),
        ];
        for (name, wire_keys, renamed) in &commands {
            assert_reaches(name, wire_keys, &command_schema().1, renamed, &["owner"]);
        }
    }

    /// The three signature drop counters, the sender of the last refusal and the rig's
    /// configuration reach the status JSON (and through it the CDR form), each under its
    /// own name.
    #[test]
    fn signature_drops_and_the_refused_sender_reach_the_status_json() {
        use batwing_local::Header;
        use batwing_protocol::{
            CommandKind, DropCounters, OwnerId, RejectReason, Rejection, RigInfo, RigStatus,
        };
        let owner = OwnerId([7; 16]);
        let mut by = [0u8; 16];
        by[0] = 0xAB;
        by[15] = 0x01;
        let status = RigStatus {
            seq: 3,
            rig_time_ns: 5,
            state: RigState::Running,
            last_rejection: Some(Rejection {
                kind: CommandKind::Motor,
                by: OwnerId(by),
                seq: 12,
                reason: RejectReason::NotOwner(owner),
                rig_time_ns: 4,
            }),
            accepted: 1,
            rejected: 2,
            dropped: DropCounters {
                empty: 1,
                unsigned: 11,
                forged: 22,
                replayed: 33,
                ..DropCounters::default()
            },
            sequence_gaps: 0,
            owner: Some(owner),
            foreign: 2,
            stale_seq: 0,
            last_release: None,
            watchdog_trips: 0,
            last_contact_ns: 5,
            watchdog_ns: 0,
            info: RigInfo {
                telemetry_hz: 0.0,
                wind_speed: 0.0,
                flap_amplitude: 0.0,
                fold_amplitude: 0.75,
                crank_torque_per_amp: 0.0,
                max_frequency_hz: 0.0,
                max_ramp_hz_per_s: 0.0,
                servo_travel: 0.0,
            },
        };
        let header = Header {
            seq: 0,
            publish_time_ns: 0,
            session: 0,
        };
        let json = StatusJson::from(&LocalStatus::from_protocol(header, &status));
        assert_eq!(json.dropped, 67);
        assert_eq!(
            (
                json.dropped_unsigned,
                json.dropped_forged,
                json.dropped_replayed
            ),
            (11, 22, 33)
        );
        // Byte 15 first (a little-endian u128 in hex): 01, fourteen zero bytes, ab.
        assert_eq!(json.rejection_by, format!("1{}ab", "0".repeat(28)));
        assert_eq!(json.rejection_by, OwnerId(by).to_string());
        assert_eq!(json.owner, owner.to_string());
        assert_eq!(json.rejection_kind, "motor");
        assert_eq!(json.info.fold_amplitude, 0.75, "the rig's configuration");
        let free = StatusJson::from(&LocalStatus::from_protocol(
            header,
            &RigStatus {
                last_rejection: None,
                ..status
            },
        ));
        assert_eq!(free.rejection_by, "", "no refusal, no sender");
    }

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
