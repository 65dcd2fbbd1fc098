//! The shared-memory payloads: `#[repr(C)]` records of fixed size, and the one-byte codes
//! they carry as enums with conversions.

use batwing_protocol::{
    wire_code, Field, MotorCommand, OwnerId, RejectReason, RigInfo, RigStatus, ServoCommand,
    Telemetry, UnknownCode,
};
use iceoryx2::prelude::*;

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
    /// From a decoded protocol sample, with `header`. The sample is taken apart field by
    /// field, so a field added to `Telemetry` fails to compile here until it is carried.
    pub fn from_protocol(header: Header, t: &Telemetry) -> Self {
        let Telemetry {
            seq,
            rig_time_ns,
            crank_angle,
            crank_rate,
            flap_angle,
            motor_current,
            bus_voltage,
            servo_angle,
            balance,
            flags,
            command_seq,
        } = *t;
        Self {
            header,
            seq,
            rig_time_ns,
            crank_angle,
            crank_rate,
            flap_angle,
            motor_current,
            bus_voltage,
            servo_angle,
            balance,
            command_seq,
            flags,
            reserved: 0,
        }
    }

    /// The protocol sample it carries (every field but the stream header).
    pub fn to_protocol(&self) -> Telemetry {
        let Self {
            header: _,
            seq,
            rig_time_ns,
            crank_angle,
            crank_rate,
            flap_angle,
            motor_current,
            bus_voltage,
            servo_angle,
            balance,
            command_seq,
            flags,
            reserved: _,
        } = *self;
        Telemetry {
            seq,
            rig_time_ns,
            crank_angle,
            crank_rate,
            flap_angle,
            motor_current,
            bus_voltage,
            servo_angle,
            balance,
            flags,
            command_seq,
        }
    }
}

/// Where a [`LocalCommand`] came from ([`LocalCommand::source`] code).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The bridge's own plan, heartbeats and shutdown.
    Bridge,
    /// A local process over `cmd/motor` or `cmd/servo`.
    Local,
}
wire_code!(Source { Bridge => "bridge", Local => "local" });

/// What became of a [`LocalCommand`] ([`LocalCommand::outcome`] code).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Sent to the rig over Zenoh.
    Sent,
    /// Refused by the bridge's validation (the reason fields say why); not sent.
    Refused,
    /// Sending over Zenoh failed.
    Failed,
}
wire_code!(Outcome { Sent => "sent", Refused => "refused", Failed => "failed" });

/// The kind of refusal in a [`Reason`] ([`Reason::code`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReasonCode {
    /// No refusal.
    None,
    /// [`RejectReason::NotArmed`].
    NotArmed,
    /// [`RejectReason::EStopLatched`].
    EStopLatched,
    /// [`RejectReason::NotLatched`].
    NotLatched,
    /// [`RejectReason::NotFinite`].
    NotFinite,
    /// [`RejectReason::OutOfRange`].
    OutOfRange,
    /// [`RejectReason::NotOwner`] (the owner in [`Reason::owner`]).
    NotOwner,
    /// [`RejectReason::StaleSeq`] (the last number in [`Reason::last_seq`]).
    StaleSeq,
}
wire_code!(ReasonCode {
    None => "none",
    NotArmed => "not_armed",
    EStopLatched => "estop_latched",
    NotLatched => "not_latched",
    NotFinite => "not_finite",
    OutOfRange => "out_of_range",
    NotOwner => "not_owner",
    StaleSeq => "stale_seq",
});

/// Field code of a [`Reason`] that names no field.
pub const NO_FIELD: u8 = 255;

/// A refusal reason in fixed-size form: a [`ReasonCode`], a `batwing_protocol::Field` code
/// ([`NO_FIELD`] when none), and value, min, max (units of the field; out of range only).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::Reason::v2")]
pub struct Reason {
    /// [`ReasonCode`] code.
    pub code: u8,
    /// `batwing_protocol::Field` code, [`NO_FIELD`] when none.
    pub field: u8,
    /// Zero.
    pub reserved: [u8; 2],
    /// The value sent (out of range only).
    pub value: f32,
    /// Smallest allowed value (out of range only).
    pub min: f32,
    /// Largest allowed value (out of range only).
    pub max: f32,
    /// The owner's last sequence number on the key (stale_seq only).
    pub last_seq: u32,
    /// The rig's owner, `batwing_protocol::OwnerId` bytes (not_owner only).
    pub owner: [u8; 16],
}

impl Default for Reason {
    fn default() -> Self {
        Self::NONE
    }
}

impl Reason {
    /// No reason.
    pub const NONE: Reason = Reason {
        code: ReasonCode::None.code(),
        field: NO_FIELD,
        reserved: [0; 2],
        value: 0.0,
        min: 0.0,
        max: 0.0,
        last_seq: 0,
        owner: [0; 16],
    };

    fn coded(code: ReasonCode, field: Option<Field>) -> Self {
        Reason {
            code: code.code(),
            field: field.map_or(NO_FIELD, Field::code),
            ..Self::NONE
        }
    }

    /// From a protocol reason.
    pub fn from_protocol(r: &RejectReason) -> Self {
        match *r {
            RejectReason::NotArmed => Self::coded(ReasonCode::NotArmed, None),
            RejectReason::EStopLatched => Self::coded(ReasonCode::EStopLatched, None),
            RejectReason::NotLatched => Self::coded(ReasonCode::NotLatched, None),
            RejectReason::NotFinite(f) => Self::coded(ReasonCode::NotFinite, Some(f)),
            RejectReason::NotOwner(owner) => Reason {
                owner: owner.0,
                ..Self::coded(ReasonCode::NotOwner, None)
            },
            RejectReason::StaleSeq { last } => Reason {
                last_seq: last,
                ..Self::coded(ReasonCode::StaleSeq, None)
            },
            RejectReason::OutOfRange {
                field,
                value,
                min,
                max,
            } => Reason {
                value,
                min,
                max,
                ..Self::coded(ReasonCode::OutOfRange, Some(field))
            },
        }
    }

    /// Back to the protocol reason: `Ok(None)` for none, `Err` for a code this build does
    /// not know.
    pub fn to_protocol(&self) -> Result<Option<RejectReason>, UnknownCode> {
        let field = || Field::try_from(self.field);
        Ok(Some(match ReasonCode::try_from(self.code)? {
            ReasonCode::None => return Ok(None),
            ReasonCode::NotArmed => RejectReason::NotArmed,
            ReasonCode::EStopLatched => RejectReason::EStopLatched,
            ReasonCode::NotLatched => RejectReason::NotLatched,
            ReasonCode::NotFinite => RejectReason::NotFinite(field()?),
            ReasonCode::NotOwner => RejectReason::NotOwner(OwnerId(self.owner)),
            ReasonCode::StaleSeq => RejectReason::StaleSeq {
                last: self.last_seq,
            },
            ReasonCode::OutOfRange => RejectReason::OutOfRange {
                field: field()?,
                value: self.value,
                min: self.min,
                max: self.max,
            },
        }))
    }

    /// The protocol reason's text, empty for none.
    pub fn text(&self) -> String {
        match self.to_protocol() {
            Ok(Some(r)) => r.to_string(),
            Ok(None) => String::new(),
            Err(e) => format!("unreadable reason ({e})"),
        }
    }
}

/// One command the bridge sent to the rig (or refused to send), flattened: the fields of
/// the command's kind are set, the others zero.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::Command::v2")]
pub struct LocalCommand {
    /// Stream header.
    pub header: Header,
    /// Motor: target frequency, Hz.
    pub frequency_hz: f32,
    /// Motor: ramp, Hz/s.
    pub ramp_hz_per_s: f32,
    /// Servo: pitch amplitude Θ_r, rad.
    pub pitch_amplitude: f32,
    /// Servo: pitch phase Θ_p, rad.
    pub pitch_phase: f32,
    /// Servo: pitch offset Θ_o, rad.
    pub pitch_offset: f32,
    /// Servo: twist ratio ξ.
    pub twist_ratio: f32,
    /// Heartbeat: sender time, ns (the bridge's monotonic clock).
    pub sender_time_ns: u64,
    /// For a local command, the requester's `seq`; else 0.
    pub request_seq: u64,
    /// The command's sequence number on its Zenoh key (0 if not sent).
    pub wire_seq: u32,
    /// Why the bridge refused it ([`Outcome::Refused`]).
    pub reason: Reason,
    /// `batwing_protocol::CommandKind` code: 0 motor, 1 servo, 2 arm, 3 e-stop, 4 heartbeat.
    pub kind: u8,
    /// [`Source`] code.
    pub source: u8,
    /// [`Outcome`] code.
    pub outcome: u8,
    /// Motor: stop (1) or not (0). Arm: arm (1) or disarm (0). E-stop: reset (1) or stop (0).
    pub flag: u8,
}

/// A rig status change as the bridge saw it (see `batwing_protocol::RigStatus`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::Status::v4")]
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
    /// Payloads dropped by the rig since start (all reasons, the three below included).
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
    /// Watchdog trips since rig start.
    pub watchdog_trips: u32,
    /// Sequence number of the last refused command.
    pub rejection_seq: u32,
    /// Why the last command was refused.
    pub rejection_reason: Reason,
    /// `batwing_protocol::RigState` code: 0 disarmed, 1 armed, 2 running, 3 e-stopped.
    pub state: u8,
    /// 1 when a refusal is reported.
    pub has_rejection: u8,
    /// Kind code of the refused command.
    pub rejection_kind: u8,
    /// The key id the last refused command is signed with (`OwnerId` bytes), zeros when
    /// none.
    pub rejection_by: [u8; 16],
    /// 1 when the rig has an owner ([`LocalStatus::owner`]).
    pub has_owner: u8,
    /// The controller that armed the rig and owns the flight (`batwing_protocol::OwnerId`:
    /// the id of the key it signs with), zeros when none.
    pub owner: [u8; 16],
    /// Another controller's commands and heartbeats refused since rig start.
    pub foreign: u32,
    /// The owner's commands refused for a stale sequence number since rig start.
    pub stale_seq: u32,
    /// Who released the last e-stop (`OwnerId` bytes), zeros when none.
    pub released_by: [u8; 16],
    /// 1 when an e-stop release is reported, 2 when it was the owner's own.
    pub release: u8,
    /// Zero.
    pub reserved: [u8; 11],
    /// The rig's fixed configuration (`batwing_protocol::RigInfo`).
    pub info: LocalRigInfo,
}

/// The rig's fixed configuration as it reports it in every status (see
/// `batwing_protocol::RigInfo`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("batwing::local::RigInfo::v1")]
pub struct LocalRigInfo {
    /// Telemetry rate, Hz.
    pub telemetry_hz: f32,
    /// Tunnel wind speed, m/s.
    pub wind_speed: f32,
    /// Flap amplitude of the linkage, rad.
    pub flap_amplitude: f32,
    /// Amplitude Σ of the passive fold, rad.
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

impl From<&RigInfo> for LocalRigInfo {
    fn from(i: &RigInfo) -> Self {
        // Field by field, so that a field added to `RigInfo` fails to compile here.
        let RigInfo {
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

impl LocalStatus {
    /// From a protocol status, with `header`. The status is taken apart field by field, so
    /// a field added to `RigStatus` fails to compile here until it is carried or named as
    /// left out: the watchdog period `watchdog_ns` is.
    pub fn from_protocol(header: Header, s: &RigStatus) -> Self {
        let RigStatus {
            seq,
            rig_time_ns,
            state,
            last_rejection,
            accepted,
            rejected,
            dropped,
            sequence_gaps,
            owner,
            foreign,
            stale_seq,
            last_release,
            watchdog_trips,
            last_contact_ns,
            watchdog_ns: _,
            info,
        } = *s;
        let r = last_rejection;
        Self {
            header,
            seq,
            rig_time_ns,
            last_contact_ns,
            rejection_time_ns: r.map_or(0, |r| r.rig_time_ns),
            accepted,
            rejected,
            dropped: dropped.total(),
            dropped_unsigned: dropped.unsigned,
            dropped_forged: dropped.forged,
            dropped_replayed: dropped.replayed,
            sequence_gaps,
            watchdog_trips,
            rejection_seq: r.map_or(0, |r| r.seq),
            rejection_reason: r.map_or(Reason::NONE, |r| Reason::from_protocol(&r.reason)),
            state: state.code(),
            has_rejection: r.is_some() as u8,
            rejection_kind: r.map_or(0, |r| r.kind.code()),
            rejection_by: r.map_or([0; 16], |r| r.by.0),
            has_owner: owner.is_some() as u8,
            owner: owner.map_or([0; 16], |o| o.0),
            foreign,
            stale_seq,
            released_by: last_release.map_or([0; 16], |r| r.by.0),
            release: last_release.map_or(0, |r| 1 + r.by_owner as u8),
            reserved: [0; 11],
            info: LocalRigInfo::from(&info),
        }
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
    pub frequency_hz: f32,
    /// Ramp of the set point, Hz/s.
    pub ramp_hz_per_s: f32,
    /// 1 to stop (ramp to zero), else 0.
    pub stop: u8,
    /// Zero.
    pub reserved: [u8; 7],
}

impl MotorRequest {
    /// The protocol command with the bridge's wire sequence number `seq` and owner id.
    pub fn to_protocol(&self, seq: u32, owner: OwnerId) -> MotorCommand {
        MotorCommand {
            seq,
            owner,
            frequency_hz: self.frequency_hz,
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
    pub pitch_amplitude: f32,
    /// Pitch phase Θ_p, rad.
    pub pitch_phase: f32,
    /// Pitch offset Θ_o, rad.
    pub pitch_offset: f32,
    /// Twist ratio ξ.
    pub twist_ratio: f32,
}

impl ServoRequest {
    /// The protocol command with the bridge's wire sequence number `seq` and owner id.
    pub fn to_protocol(&self, seq: u32, owner: OwnerId) -> ServoCommand {
        ServoCommand {
            seq,
            owner,
            pitch_amplitude: self.pitch_amplitude,
            pitch_phase: self.pitch_phase,
            pitch_offset: self.pitch_offset,
            twist_ratio: self.twist_ratio,
        }
    }
}

/// The iceoryx2 type names of every payload, each with its own layout version
/// (`batwing::local::<Type>::v<N>`, declared once in the payload's `type_name` attribute).
/// A reader of a log compares these to know which layouts wrote it.
pub fn type_names() -> [&'static str; 8] {
    // SAFETY: `type_name` only returns the derive's string literal; the safety contract of
    // `ZeroCopySend` concerns implementing the trait, not calling it.
    unsafe {
        [
            Header::type_name(),
            LocalTelemetry::type_name(),
            Reason::type_name(),
            LocalCommand::type_name(),
            LocalStatus::type_name(),
            LocalRigInfo::type_name(),
            MotorRequest::type_name(),
            ServoRequest::type_name(),
        ]
    }
}
