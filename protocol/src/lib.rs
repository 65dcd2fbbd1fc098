#![doc = include_str!("../README.md")]
//! The BatWing rig protocol: the messages exchanged between a rig controller (the virtual
//! rig here, Rust firmware on a microcontroller with zenoh-pico on the real rig), the
//! bridge, the tail and the logger.
//!
//! `#![no_std]`, serde + postcard only, and nothing allocates: [`encode`] writes into a
//! caller's buffer (`postcard::to_slice`), [`decode`] reads from a borrowed slice.
//!
//! # Wire format
//!
//! Every payload is one byte of schema version ([`SCHEMA_VERSION`], 3), then the CRC-32
//! (IEEE 802.3, as zlib's `crc32`) of the version byte and the message, four bytes
//! little-endian, then the postcard encoding of the message:
//!
//! ```text
//! [version u8][crc32 u32 LE over version + message][postcard message]
//! ```
//!
//! The checksum is what keeps random or corrupted bytes from being acted on: the version
//! byte alone let about 3 % of random payloads decode as heartbeats. Postcard: integers `u16`/`u32`/`u64` are LEB128 varints
//! (7 bits a byte, low first), `u8` and `bool` one byte, `f32` four bytes little-endian,
//! `Option` a 0/1 byte then the value, an enum a varint variant index then its fields,
//! structs and arrays their fields in declaration order with no length prefix.
//! A payload of another version (v1 and v2 included), one that does not decode, one whose checksum
//! does not match, or one with bytes left over is rejected by [`decode`] with a
//! [`DecodeError`]; receivers count it and drop it.
//!
//! Each message type names itself through [`Message::TYPE_NAME`]; the Zenoh encoding of
//! a sample is `application/octet-stream;batwing/<type>/v<version>` (see [`Message::SCHEMA`]).
//!
//! The rig's side of the contract, the state machine every rig controller runs (arming,
//! limits, watchdog, e-stop), is [`safety`].
//!
//! The enums that travel as one-byte codes outside postcard (the iceoryx2 payloads of
//! `batwing-local`) convert with `TryFrom<u8>` and [`code`](CommandKind::code), and name
//! themselves with `Display`, so a code, a name and a meaning cannot drift apart.
//!
//! Angles are in rad, angular rates in rad/s, frequencies in Hz, times in ns, forces in N,
//! moments in N m, currents in A, voltages in V.
#![no_std]
#![forbid(unsafe_code)]

pub mod auth;
pub mod safety;

use auth::{AuthError, Signer, Trailer, TRAILER_LEN};

use serde::{Deserialize, Serialize};

/// A byte that names no variant of a wire-code enum (the byte found).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownCode(pub u8);

impl core::fmt::Display for UnknownCode {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "unknown code {}", self.0)
    }
}

/// Gives a fieldless enum its one-byte code (the declaration order), `TryFrom<u8>` and a
/// `Display` name: `wire_code!(Kind { A => "a", B => "b" });` after `enum Kind { A, B }`.
#[macro_export]
macro_rules! wire_code {
    ($t:ident { $($v:ident => $name:literal),+ $(,)? }) => {
        impl $t {
            /// Every variant, in code order.
            pub const ALL: &'static [$t] = &[$($t::$v),+];

            /// The one-byte code (declaration order, from 0).
            pub const fn code(self) -> u8 {
                self as u8
            }

            /// The name `Display` prints.
            pub const fn name(self) -> &'static str {
                match self {
                    $($t::$v => $name),+
                }
            }
        }

        impl TryFrom<u8> for $t {
            type Error = $crate::UnknownCode;
            fn try_from(code: u8) -> Result<Self, $crate::UnknownCode> {
                Self::ALL
                    .get(code as usize)
                    .copied()
                    .ok_or($crate::UnknownCode(code))
            }
        }

        impl core::fmt::Display for $t {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

/// The schema version as a literal: the one source of [`SCHEMA_VERSION`] and of every
/// [`Message::SCHEMA`] string.
macro_rules! schema_version {
    () => {
        4
    };
}

/// Version of this schema, the first byte of every payload.
pub const SCHEMA_VERSION: u8 = schema_version!();

/// Bytes before the message: the version and the CRC-32.
pub const HEADER_LEN: usize = 5;

/// Upper bound on the encoded size of any message of this version, bytes (with the version
/// byte). Buffers of this size never overflow.
pub const MAX_MESSAGE_LEN: usize = 256;

/// Key prefix of every rig: `batwing/rig/<id>/...`.
pub const KEY_ROOT: &str = "batwing/rig";

/// Bit flags of [`Telemetry::flags`].
pub mod flags {
    /// The rig is armed (Armed or Running).
    pub const ARMED: u16 = 1 << 0;
    /// The motor is commanded to a frequency above zero (Running).
    pub const RUNNING: u16 = 1 << 1;
    /// The e-stop is latched; only a reset clears it.
    pub const ESTOP_LATCHED: u16 = 1 << 2;
    /// The watchdog tripped since the last arm.
    pub const WATCHDOG_TRIPPED: u16 = 1 << 3;
    /// The motor speed set point is ramping towards its target.
    pub const RAMPING: u16 = 1 << 4;
    /// The servo is at its slew-rate limit.
    pub const SERVO_SATURATED: u16 = 1 << 5;
    /// This sample was published right after a command was handled, out of the periodic
    /// schedule (its `command_seq` names that command).
    pub const COMMAND_ECHO: u16 = 1 << 6;
    /// The motor current is at its limit.
    pub const CURRENT_LIMIT: u16 = 1 << 7;
}

/// A message type of the protocol.
pub trait Message: Serialize + for<'de> Deserialize<'de> {
    /// Short name of the type, e.g. `"telemetry"`.
    const TYPE_NAME: &'static str;
    /// The Zenoh encoding schema: `batwing/<type>/v<version>`.
    const SCHEMA: &'static str;
}

macro_rules! message {
    ($t:ty, $name:literal) => {
        impl Message for $t {
            const TYPE_NAME: &'static str = $name;
            const SCHEMA: &'static str = concat!("batwing/", $name, "/v", schema_version!());
        }
    };
    ($t:ty, $name:literal, command) => {
        message!($t, $name);
        impl Command for $t {
            fn sender(&self) -> OwnerId {
                self.owner
            }
        }
    };
}

/// A command: a message that is signed ([`encode_signed`], [`decode_command`]) and names
/// its sender.
pub trait Command: Message {
    /// The key id the command claims to be signed with (its `owner` field).
    fn sender(&self) -> OwnerId;
}

/// Who sent a command: 16 bytes that name one controller for the length of its run. The
/// bridge uses its Zenoh session id (`ZenohId::to_le_bytes`), so that the owner a refusal
/// names is the `<zid>` of its liveliness token `batwing/rig/<id>/alive/bridge/<zid>`. The
/// rig only compares the bytes, which a firmware can do without Zenoh.
///
/// `Display` prints it as Zenoh prints a Zenoh id: the bytes as a little-endian `u128` in
/// lowercase hex without leading zeros.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct OwnerId(pub [u8; 16]);

impl core::fmt::Display for OwnerId {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{:x}", u128::from_le_bytes(self.0))
    }
}

/// Motor command, key `batwing/rig/<id>/cmd/motor`: the flapping frequency set point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotorCommand {
    /// Sender's sequence number on this key (gaps are counted by the rig).
    pub seq: u32,
    /// The sender, who must own the rig ([`OwnerId`]).
    pub owner: OwnerId,
    /// Target flapping (crank) frequency, Hz, 0…20.
    pub frequency_hz: f32,
    /// Ramp rate of the frequency set point, Hz/s, > 0 and at most the rig's limit.
    pub ramp_hz_per_s: f32,
    /// Stop: ramp to zero at `ramp_hz_per_s` (the target is then ignored).
    pub stop: bool,
}
message!(MotorCommand, "motor", command);

/// Servo command, key `batwing/rig/<id>/cmd/servo`: the root pitch waveform relative to
/// the crank phase ψ (ψ = 0 at the top of the stroke):
/// θ_r(ψ) = −Θ_r sin(ψ + Θ_p) + Θ_o, and the twist ratio ξ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ServoCommand {
    /// Sender's sequence number on this key.
    pub seq: u32,
    /// The sender, who must own the rig.
    pub owner: OwnerId,
    /// Pitch amplitude Θ_r, rad, ≥ 0.
    pub pitch_amplitude: f32,
    /// Pitch phase Θ_p, rad, finite (any value; wrapped by the rig).
    pub pitch_phase: f32,
    /// Pitch offset Θ_o, rad.
    pub pitch_offset: f32,
    /// Twist ratio ξ = tip/root pitch, dimensionless.
    pub twist_ratio: f32,
}
message!(ServoCommand, "servo", command);

/// Arm or disarm, key `batwing/rig/<id>/arm`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArmCommand {
    /// Sender's sequence number on this key.
    pub seq: u32,
    /// The sender: arming makes it the rig's owner; a disarm must come from the owner.
    pub owner: OwnerId,
    /// True to arm, false to disarm (the motor ramps down, the servo centres).
    pub arm: bool,
}
message!(ArmCommand, "arm", command);

/// What an [`EStop`] message asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum EStopAction {
    /// Stop at once and latch.
    Stop,
    /// Clear the latch; the rig goes to Disarmed.
    Reset,
}

/// E-stop and reset, key `batwing/rig/<id>/estop`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EStop {
    /// Sender's sequence number on this key.
    pub seq: u32,
    /// The sender: a stop is taken from anyone, a reset is recorded with who sent it.
    pub owner: OwnerId,
    /// Stop or reset.
    pub action: EStopAction,
}
message!(EStop, "estop", command);

/// Heartbeat of the commanding side, key `batwing/rig/<id>/heartbeat`; feeds the rig's
/// watchdog.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Heartbeat {
    /// Sender's sequence number on this key.
    pub seq: u32,
    /// The sender, who must own the rig while it is armed.
    pub owner: OwnerId,
    /// Sender's monotonic clock, ns (for information; the rig uses its own clock).
    pub sender_time_ns: u64,
}
message!(Heartbeat, "heartbeat", command);

/// Which command a [`Rejection`] or a [`Telemetry::command_seq`] refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CommandKind {
    /// [`MotorCommand`].
    Motor,
    /// [`ServoCommand`].
    Servo,
    /// [`ArmCommand`].
    Arm,
    /// [`EStop`].
    EStop,
    /// [`Heartbeat`].
    Heartbeat,
}
wire_code!(CommandKind { Motor => "motor", Servo => "servo", Arm => "arm", EStop => "estop", Heartbeat => "heartbeat" });

/// Which field of a command was out of range; its name is the field's own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Field {
    /// `MotorCommand::frequency_hz`.
    FrequencyHz,
    /// `MotorCommand::ramp_hz_per_s`.
    RampHzPerS,
    /// `ServoCommand::pitch_amplitude`.
    PitchAmplitude,
    /// `ServoCommand::pitch_phase`.
    PitchPhase,
    /// `ServoCommand::pitch_offset`, or the extreme root pitch |Θ_o| + Θ_r.
    PitchOffset,
    /// `ServoCommand::twist_ratio`, or the extreme tip pitch ξ(|Θ_o| + Θ_r).
    TwistRatio,
}
wire_code!(Field {
    FrequencyHz => "frequency_hz",
    RampHzPerS => "ramp_hz_per_s",
    PitchAmplitude => "pitch_amplitude",
    PitchPhase => "pitch_phase",
    PitchOffset => "pitch_offset",
    TwistRatio => "twist_ratio",
});

/// Why the rig refused a command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum RejectReason {
    /// Motor and servo commands need the rig armed.
    NotArmed,
    /// The e-stop is latched; only `EStop { Reset }` is accepted.
    EStopLatched,
    /// A reset was sent while no e-stop was latched.
    NotLatched,
    /// A value was NaN or infinite.
    NotFinite(Field),
    /// The rig is owned by another controller (the owner named): arming, motion,
    /// heartbeats, disarm and its own resets belong to the owner.
    NotOwner(OwnerId),
    /// The owner's sequence number on this key is not above the last one the rig took
    /// from it (a replay or a reordering).
    StaleSeq {
        /// The last sequence number taken from the owner on this key.
        last: u32,
    },
    /// A value outside its allowed range `min…max` (units of the field).
    OutOfRange {
        /// Which field.
        field: Field,
        /// The value sent.
        value: f32,
        /// Smallest allowed value.
        min: f32,
        /// Largest allowed value.
        max: f32,
    },
}

impl RejectReason {
    /// The field at fault, when the reason names one.
    pub fn field(&self) -> Option<Field> {
        match self {
            RejectReason::NotFinite(f) => Some(*f),
            RejectReason::OutOfRange { field, .. } => Some(*field),
            _ => None,
        }
    }
}

impl core::fmt::Display for RejectReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RejectReason::NotArmed => write!(f, "not armed"),
            RejectReason::EStopLatched => write!(f, "e-stop latched (reset first)"),
            RejectReason::NotLatched => write!(f, "reset without a latched e-stop"),
            RejectReason::NotFinite(field) => write!(f, "{field} is not finite"),
            RejectReason::NotOwner(owner) => write!(f, "rig is owned by {owner}"),
            RejectReason::StaleSeq { last } => {
                write!(f, "stale_seq: not above the owner's last {last}")
            }
            RejectReason::OutOfRange {
                field,
                value,
                min,
                max,
            } => write!(f, "{field} = {value} outside {min}…{max}"),
        }
    }
}

/// The last refused command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rejection {
    /// Which command.
    pub kind: CommandKind,
    /// Who sent it (the key id it was signed with).
    pub by: OwnerId,
    /// Its sequence number.
    pub seq: u32,
    /// Why.
    pub reason: RejectReason,
    /// Rig time of the refusal, ns.
    pub rig_time_ns: u64,
}

/// A release of the latched e-stop (an accepted `EStop { Reset }`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Release {
    /// Who sent the reset.
    pub by: OwnerId,
    /// True when that was the owner of the stopped flight, false for an operator.
    pub by_owner: bool,
    /// Rig time of the release, ns.
    pub rig_time_ns: u64,
}

/// The rig's state machine state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RigState {
    /// Safe: motor set point zero, servo centred, commands refused.
    Disarmed,
    /// Armed, motor set point zero; motor and servo commands accepted.
    Armed,
    /// Armed with a motor set point above zero.
    Running,
    /// E-stop latched: drive braked, everything but a reset refused.
    EStopped,
}
wire_code!(RigState { Disarmed => "Disarmed", Armed => "Armed", Running => "Running", EStopped => "EStopped" });

/// Telemetry, key `batwing/rig/<id>/telemetry`, at the rig's rate (default 1 kHz) plus one
/// echo sample per handled command (flag [`flags::COMMAND_ECHO`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Telemetry {
    /// Sequence number, +1 per sample, from 0 at rig start.
    pub seq: u64,
    /// Rig monotonic time, ns since rig start.
    pub rig_time_ns: u64,
    /// Crank angle from the encoder, rad, in [0, 2π), 0 at the top of the stroke
    /// (the crank phase ψ).
    pub crank_angle: f32,
    /// Crank rate, rad/s.
    pub crank_rate: f32,
    /// Flap angle φ_r at the wing root from the linkage, rad, positive wing down.
    pub flap_angle: f32,
    /// Motor current, A.
    pub motor_current: f32,
    /// Bus voltage at the drive, V.
    pub bus_voltage: f32,
    /// Servo (root pitch) angle θ_r, rad, positive leading edge up.
    pub servo_angle: f32,
    /// Balance channels in the balance frame (x downstream-to-upstream = forward, y left,
    /// z up): `[Fx, Fy, Fz]` N, then `[Mx, My, Mz]` N m, My positive nose-up.
    pub balance: [f32; 6],
    /// State flags, see [`flags`].
    pub flags: u16,
    /// Sequence number of the last command handled (any key), for round-trip timing.
    pub command_seq: u32,
}
message!(Telemetry, "telemetry");

/// Counters of payloads a receiver dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct DropCounters {
    /// Empty payloads.
    pub empty: u32,
    /// Payloads of another schema version.
    pub wrong_version: u32,
    /// Payloads that did not decode (garbage or truncated).
    pub malformed: u32,
    /// Payloads with bytes left over after the message.
    pub trailing: u32,
    /// Payloads whose CRC-32 did not match (corrupted, or not ours).
    pub checksum: u32,
    /// Commands without a signature where one is needed (all but an e-stop Stop).
    pub unsigned: u32,
    /// Commands signed with an unknown key, or whose signature does not match (forged).
    pub forged: u32,
    /// Signed commands whose stamp was not new (replays).
    pub replayed: u32,
}

impl DropCounters {
    /// Counts one dropped payload by its reason.
    pub fn count(&mut self, e: &DecodeError) {
        match e {
            DecodeError::Empty => self.empty += 1,
            DecodeError::WrongVersion(_) => self.wrong_version += 1,
            DecodeError::Malformed => self.malformed += 1,
            DecodeError::TrailingBytes(_) => self.trailing += 1,
            DecodeError::BadChecksum => self.checksum += 1,
        }
    }

    /// Counts one command dropped by its signature check.
    pub fn count_auth(&mut self, e: &AuthError) {
        match e {
            AuthError::Unsigned => self.unsigned += 1,
            AuthError::UnknownKey(_) | AuthError::BadSignature => self.forged += 1,
            AuthError::Replayed { .. } => self.replayed += 1,
        }
    }

    /// All dropped payloads.
    pub fn total(&self) -> u32 {
        self.empty
            + self.wrong_version
            + self.malformed
            + self.trailing
            + self.checksum
            + self.unsigned
            + self.forged
            + self.replayed
    }
}

/// Rig status, key `batwing/rig/<id>/status`: published on every change and at 10 Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigStatus {
    /// Sequence number, +1 per status.
    pub seq: u64,
    /// Rig time, ns.
    pub rig_time_ns: u64,
    /// State machine state.
    pub state: RigState,
    /// Last refused command.
    pub last_rejection: Option<Rejection>,
    /// Commands accepted since start.
    pub accepted: u32,
    /// Commands refused since start.
    pub rejected: u32,
    /// Payloads dropped since start, by reason.
    pub dropped: DropCounters,
    /// Sequence gaps seen on the owner's command and heartbeat keys (missing numbers).
    pub sequence_gaps: u32,
    /// The controller that armed the rig and owns it until it is disarmed (None: free).
    pub owner: Option<OwnerId>,
    /// Commands refused because another controller owns the rig (counted in `rejected`).
    pub foreign: u32,
    /// The owner's commands refused for a stale sequence number (counted in `rejected`).
    pub stale_seq: u32,
    /// The last release of a latched e-stop: who sent the reset, and when.
    pub last_release: Option<Release>,
    /// Watchdog trips since start.
    pub watchdog_trips: u32,
    /// Rig time of the last valid heartbeat or command, ns.
    pub last_contact_ns: u64,
    /// Watchdog time, ns.
    pub watchdog_ns: u64,
    /// The rig's fixed configuration.
    pub info: RigInfo,
}
message!(RigStatus, "status");

/// The rig's fixed configuration, reported in every status.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigInfo {
    /// Telemetry rate, Hz.
    pub telemetry_hz: f32,
    /// Tunnel wind speed, m/s.
    pub wind_speed: f32,
    /// Flap amplitude of the linkage, rad.
    pub flap_amplitude: f32,
    /// Amplitude Σ of the passive fold, rad.
    pub fold_amplitude: f32,
    /// Crank torque per motor amp (motor constant × gear ratio), N m/A.
    pub crank_torque_per_amp: f32,
    /// Largest accepted frequency, Hz.
    pub max_frequency_hz: f32,
    /// Largest accepted ramp, Hz/s.
    pub max_ramp_hz_per_s: f32,
    /// Servo travel, ± rad.
    pub servo_travel: f32,
}

/// Why a payload was refused by [`decode`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DecodeError {
    /// No bytes at all.
    Empty,
    /// The leading schema version is not [`SCHEMA_VERSION`] (the version found).
    WrongVersion(u8),
    /// Postcard could not decode the message (garbage or truncated).
    Malformed,
    /// The message decoded but this many bytes were left over.
    TrailingBytes(usize),
    /// The CRC-32 does not match the version and the message.
    BadChecksum,
}

impl core::fmt::Display for DecodeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            DecodeError::Empty => write!(f, "empty payload"),
            DecodeError::WrongVersion(v) => {
                write!(f, "schema version {v}, expected {SCHEMA_VERSION}")
            }
            DecodeError::Malformed => write!(f, "payload does not decode (garbage or truncated)"),
            DecodeError::TrailingBytes(n) => write!(f, "{n} bytes left over after the message"),
            DecodeError::BadChecksum => write!(f, "checksum does not match (corrupted payload)"),
        }
    }
}

/// Why [`encode`] failed: the buffer is too small.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EncodeError;

impl core::fmt::Display for EncodeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "buffer too small for the message")
    }
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320; zlib's `crc32`) of `parts` in
/// order.
pub fn crc32(parts: &[&[u8]]) -> u32 {
    const TABLE: [u32; 256] = {
        let mut t = [0u32; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = i as u32;
            let mut k = 0;
            while k < 8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
                k += 1;
            }
            t[i] = c;
            i += 1;
        }
        t
    };
    let mut crc = !0u32;
    for part in parts {
        for &b in *part {
            crc = TABLE[((crc ^ b as u32) & 0xFF) as usize] ^ (crc >> 8);
        }
    }
    !crc
}

/// Encodes `msg` into `buf`: the version byte, the CRC-32, then postcard. Returns the
/// bytes written.
pub fn encode<'b, M: Message>(msg: &M, buf: &'b mut [u8]) -> Result<&'b mut [u8], EncodeError> {
    if buf.len() < HEADER_LEN {
        return Err(EncodeError);
    }
    let (head, body) = buf.split_at_mut(HEADER_LEN);
    let n = postcard::to_slice(msg, body)
        .map_err(|_| EncodeError)?
        .len();
    let crc = crc32(&[&[SCHEMA_VERSION], &body[..n]]);
    head[0] = SCHEMA_VERSION;
    head[1..].copy_from_slice(&crc.to_le_bytes());
    Ok(&mut buf[..HEADER_LEN + n])
}

/// Decodes a payload: checks the version byte, decodes the message, checks the CRC-32 over
/// the version and the message, and refuses leftovers.
pub fn decode<M: Message>(payload: &[u8]) -> Result<M, DecodeError> {
    let (msg, _, rest) = decode_parts::<M>(payload)?;
    if !rest.is_empty() {
        return Err(DecodeError::TrailingBytes(rest.len()));
    }
    Ok(msg)
}

/// The version check, the message, the CRC-32 over the version and everything after the
/// header: (message, its bytes, the bytes after it).
fn decode_parts<M: Message>(payload: &[u8]) -> Result<(M, &[u8], &[u8]), DecodeError> {
    let (&version, _) = payload.split_first().ok_or(DecodeError::Empty)?;
    if version != SCHEMA_VERSION {
        return Err(DecodeError::WrongVersion(version));
    }
    if payload.len() < HEADER_LEN {
        return Err(DecodeError::Malformed);
    }
    let (head, body) = payload.split_at(HEADER_LEN);
    let (msg, rest) = postcard::take_from_bytes::<M>(body).map_err(|_| DecodeError::Malformed)?;
    let message = &body[..body.len() - rest.len()];
    let crc = u32::from_le_bytes([head[1], head[2], head[3], head[4]]);
    if crc32(&[&[version], body]) != crc {
        return Err(DecodeError::BadChecksum);
    }
    Ok((msg, message, rest))
}

/// Encodes a command signed by `signer` for key expression `key_expr` (the full
/// `batwing/rig/<id>/<suffix>`): the frame of [`encode`] with the signature trailer
/// ([`auth`]) after the message, all of it under the CRC-32. `now_stamp` is the wall clock
/// as a stamp ([`auth::stamp_from_unix_ns`]). The message's `owner` should be
/// [`Signer::id`]: the receiver looks the key up by it.
pub fn encode_signed<'b, M: Command>(
    msg: &M,
    signer: &mut Signer,
    key_expr: &str,
    now_stamp: u64,
    buf: &'b mut [u8],
) -> Result<&'b mut [u8], EncodeError> {
    let n = encode(msg, buf)?.len();
    if buf.len() < n + TRAILER_LEN {
        return Err(EncodeError);
    }
    let trailer = signer.sign(key_expr, SCHEMA_VERSION, &buf[HEADER_LEN..n], now_stamp);
    let mut t = [0u8; TRAILER_LEN];
    trailer.write(&mut t);
    buf[n..n + TRAILER_LEN].copy_from_slice(&t);
    let crc = crc32(&[&[SCHEMA_VERSION], &buf[HEADER_LEN..n + TRAILER_LEN]]);
    buf[1..HEADER_LEN].copy_from_slice(&crc.to_le_bytes());
    Ok(&mut buf[..n + TRAILER_LEN])
}

/// A decoded command frame: the message, its bytes (what the signature covers) and its
/// trailer when it was signed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame<'a, M> {
    /// The message.
    pub msg: M,
    /// The postcard bytes of the message.
    pub message: &'a [u8],
    /// The signature trailer (None: unsigned).
    pub trailer: Option<Trailer>,
}

impl<M: Command> Frame<'_, M> {
    /// Checks the signature with `verifier` (the key the message names, the tag over
    /// `key_expr`, the stamp new) and takes the stamp.
    pub fn verify(&self, verifier: &mut auth::Verifier, key_expr: &str) -> Result<(), AuthError> {
        verifier.accept(
            key_expr,
            SCHEMA_VERSION,
            self.message,
            self.msg.sender(),
            self.trailer.as_ref(),
        )
    }
}

/// Decodes a command frame, signed or not: the checks of [`decode`], with exactly nothing
/// or exactly one signature trailer after the message (other leftovers are
/// [`DecodeError::TrailingBytes`]). The signature is not checked here
/// ([`Frame::verify`]).
pub fn decode_command<M: Command>(payload: &[u8]) -> Result<Frame<'_, M>, DecodeError> {
    let (msg, message, rest) = decode_parts::<M>(payload)?;
    let trailer = match rest.len() {
        0 => None,
        TRAILER_LEN => Trailer::read(rest),
        n => return Err(DecodeError::TrailingBytes(n)),
    };
    Ok(Frame {
        msg,
        message,
        trailer,
    })
}

/// Keys of one rig: `batwing/rig/<id>/<suffix>`. The suffixes are the constants below.
pub mod keys {
    /// Motor commands.
    pub const MOTOR: &str = "cmd/motor";
    /// Servo commands.
    pub const SERVO: &str = "cmd/servo";
    /// Arm/disarm.
    pub const ARM: &str = "arm";
    /// E-stop and reset.
    pub const ESTOP: &str = "estop";
    /// Heartbeats.
    pub const HEARTBEAT: &str = "heartbeat";
    /// Telemetry.
    pub const TELEMETRY: &str = "telemetry";
    /// Status.
    pub const STATUS: &str = "status";
    /// Liveliness token of the rig controller (`batwing/rig/<id>/alive/rig`).
    pub const ALIVE_RIG: &str = "alive/rig";
    /// Liveliness token of a bridge (`batwing/rig/<id>/alive/bridge/<zid>`).
    pub const ALIVE_BRIDGE: &str = "alive/bridge";
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::ToString;

    /// Bytes 0, 1, …, 15.
    const OWNER: OwnerId = OwnerId([0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]);
    const OWNER_BYTES: [u8; 16] = OWNER.0;

    fn bytes(parts: &[&[u8]]) -> std::vec::Vec<u8> {
        parts.concat()
    }

    fn telemetry() -> Telemetry {
        Telemetry {
            seq: u64::MAX,
            rig_time_ns: u64::MAX,
            crank_angle: 6.25,
            crank_rate: -1.0,
            flap_angle: 0.7,
            motor_current: 3.0,
            bus_voltage: 12.0,
            servo_angle: -0.3,
            balance: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            flags: u16::MAX,
            command_seq: u32::MAX,
        }
    }

    fn status() -> RigStatus {
        RigStatus {
            seq: u64::MAX,
            rig_time_ns: u64::MAX,
            state: RigState::EStopped,
            last_rejection: Some(Rejection {
                kind: CommandKind::Heartbeat,
                by: OwnerId([0xFF; 16]),
                seq: u32::MAX,
                reason: RejectReason::NotOwner(OwnerId([0xFF; 16])),
                rig_time_ns: u64::MAX,
            }),
            accepted: u32::MAX,
            rejected: u32::MAX,
            dropped: DropCounters {
                empty: u32::MAX,
                wrong_version: u32::MAX,
                malformed: u32::MAX,
                trailing: u32::MAX,
                checksum: u32::MAX,
                unsigned: u32::MAX,
                forged: u32::MAX,
                replayed: u32::MAX,
            },
            sequence_gaps: u32::MAX,
            owner: Some(OwnerId([0xFF; 16])),
            foreign: u32::MAX,
            stale_seq: u32::MAX,
            last_release: Some(Release {
                by: OwnerId([0xFF; 16]),
                by_owner: true,
                rig_time_ns: u64::MAX,
            }),
            watchdog_trips: u32::MAX,
            last_contact_ns: u64::MAX,
            watchdog_ns: u64::MAX,
            info: RigInfo {
                telemetry_hz: 1.0,
                wind_speed: 1.0,
                flap_amplitude: 1.0,
                fold_amplitude: 1.0,
                crank_torque_per_amp: 1.0,
                max_frequency_hz: 1.0,
                max_ramp_hz_per_s: 1.0,
                servo_travel: 1.0,
            },
        }
    }

    #[test]
    fn round_trip_and_worst_case_fits() {
        let mut buf = [0u8; MAX_MESSAGE_LEN];
        let t = telemetry();
        let n = encode(&t, &mut buf).unwrap().len();
        assert!(n <= MAX_MESSAGE_LEN);
        assert_eq!(buf[0], SCHEMA_VERSION);
        assert_eq!(decode::<Telemetry>(&buf[..n]).unwrap(), t);
        let s = status();
        let n = encode(&s, &mut buf).unwrap().len();
        assert!(n <= MAX_MESSAGE_LEN, "status worst case {n} bytes");
        assert_eq!(decode::<RigStatus>(&buf[..n]).unwrap(), s);
        let m = MotorCommand {
            seq: 7,
            owner: OWNER,
            frequency_hz: 8.5,
            ramp_hz_per_s: 10.0,
            stop: false,
        };
        let n = encode(&m, &mut buf).unwrap().len();
        assert_eq!(decode::<MotorCommand>(&buf[..n]).unwrap(), m);
    }

    #[test]
    fn layout_is_as_documented() {
        // The CRC-32s below are zlib's (Python `zlib.crc32`), an independent implementation.
        // Heartbeat { seq: 300, owner: 00 01 … 0F, sender_time_ns: 1 }: version, CRC-32 LE,
        // varint 300 = AC 02, the owner's 16 bytes as they are, varint 1.
        let mut buf = [0u8; 64];
        let b = encode(
            &Heartbeat {
                seq: 300,
                owner: OWNER,
                sender_time_ns: 1,
            },
            &mut buf,
        )
        .unwrap();
        assert_eq!(
            b,
            &bytes(&[&[4, 0x22, 0x4E, 0xF7, 0x97, 0xAC, 0x02], &OWNER_BYTES, &[1]])[..]
        );
        // EStop { seq: 0, owner, action: Reset }: version, seq 0, owner, variant index 1.
        let b = encode(
            &EStop {
                seq: 0,
                owner: OWNER,
                action: EStopAction::Reset,
            },
            &mut buf,
        )
        .unwrap();
        assert_eq!(
            b,
            &bytes(&[&[4, 0xDB, 0x2F, 0x27, 0xBC, 0], &OWNER_BYTES, &[1]])[..]
        );
        // f32 little-endian.
        let b = encode(
            &MotorCommand {
                seq: 1,
                owner: OWNER,
                frequency_hz: 1.0,
                ramp_hz_per_s: 2.0,
                stop: true,
            },
            &mut buf,
        )
        .unwrap();
        assert_eq!(
            b,
            &bytes(&[
                &[4, 0x00, 0xBE, 0x1C, 0xC2, 1],
                &OWNER_BYTES,
                &[0, 0, 0x80, 0x3F, 0, 0, 0, 0x40, 1]
            ])[..]
        );
        // Zenoh prints this id as the little-endian u128 in hex without leading zeros.
        assert_eq!(OWNER.to_string(), "f0e0d0c0b0a09080706050403020100");
    }

    /// Payloads of the earlier versions are refused as `wrong_version`, their own checksum
    /// right or not: v3 (owner, no signature), v2 (CRC-32, no owner) and v1 (no checksum).
    #[test]
    fn v1_v2_and_v3_payloads_are_wrong_version() {
        // v3 Heartbeat { seq: 300, owner: 00 01 … 0F, sender_time_ns: 1 } as v3 wrote it.
        let v3 = bytes(&[&[3, 0xB1, 0xE8, 0xB3, 0x76, 0xAC, 0x02], &OWNER_BYTES, &[1]]);
        assert_eq!(decode::<Heartbeat>(&v3), Err(DecodeError::WrongVersion(3)));
        assert_eq!(
            decode_command::<Heartbeat>(&v3).map(|f| f.msg),
            Err(DecodeError::WrongVersion(3))
        );
        // v2 Heartbeat { seq: 300, sender_time_ns: 1 } as v2 wrote it.
        let v2 = [2, 0x87, 0xE1, 0x1E, 0x1E, 0xAC, 0x02, 0x01];
        assert_eq!(decode::<Heartbeat>(&v2), Err(DecodeError::WrongVersion(2)));
        // v1 EStop { seq: 0, action: Stop }.
        assert_eq!(
            decode::<EStop>(&[1, 0, 0]),
            Err(DecodeError::WrongVersion(1))
        );
        let mut c = DropCounters::default();
        c.count(&decode::<Heartbeat>(&v2).unwrap_err());
        assert_eq!(c.wrong_version, 1);
    }

    #[test]
    fn bad_payloads_are_refused_with_their_reason() {
        let mut buf = [0u8; MAX_MESSAGE_LEN];
        let n = encode(&telemetry(), &mut buf).unwrap().len();
        assert_eq!(decode::<Telemetry>(&[]), Err(DecodeError::Empty));
        let mut wrong = buf;
        wrong[0] = 1;
        assert_eq!(
            decode::<Telemetry>(&wrong[..n]),
            Err(DecodeError::WrongVersion(1)),
            "v1 is refused as wrong_version"
        );
        let mut flipped = buf;
        flipped[n - 3] ^= 0x10;
        assert_eq!(
            decode::<Telemetry>(&flipped[..n]),
            Err(DecodeError::BadChecksum)
        );
        for cut in 1..n {
            assert_eq!(
                decode::<Telemetry>(&buf[..cut]),
                Err(DecodeError::Malformed),
                "truncated to {cut}"
            );
        }
        assert_eq!(
            decode::<Telemetry>(&buf[..n + 2]),
            Err(DecodeError::BadChecksum),
            "the CRC-32 covers everything after the header"
        );
        let mut long = buf;
        long[n..n + 2].copy_from_slice(&[7, 7]);
        let crc = crc32(&[&[SCHEMA_VERSION], &long[HEADER_LEN..n + 2]]);
        long[1..HEADER_LEN].copy_from_slice(&crc.to_le_bytes());
        assert_eq!(
            decode::<Telemetry>(&long[..n + 2]),
            Err(DecodeError::TrailingBytes(2))
        );
        // A bad enum index does not decode.
        let mut bad_enum = bytes(&[&[4, 0, 0, 0, 0, 0], &OWNER_BYTES, &[9]]);
        assert_eq!(decode::<EStop>(&bad_enum), Err(DecodeError::Malformed));
        bad_enum[0] = 2;
        assert_eq!(
            decode::<EStop>(&bad_enum),
            Err(DecodeError::WrongVersion(2))
        );
        let mut c = DropCounters::default();
        c.count(&DecodeError::Malformed);
        c.count(&DecodeError::WrongVersion(3));
        assert_eq!(c.total(), 2);
    }

    /// Random bytes, with any first byte or with the right version byte, are never
    /// accepted as any message (v1, guarded by its version byte alone, took ~3 % of
    /// version-led random payloads as heartbeats).
    #[test]
    fn random_payloads_are_never_accepted() {
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut buf = [0u8; 64];
        let mut accepted = 0;
        for i in 0..400_000 {
            let len = (next() % 40) as usize;
            for b in &mut buf[..len] {
                *b = next() as u8;
            }
            if i % 2 == 0 && len > 0 {
                buf[0] = SCHEMA_VERSION;
            }
            let p = &buf[..len];
            accepted += decode::<Heartbeat>(p).is_ok() as u32
                + decode::<EStop>(p).is_ok() as u32
                + decode::<ArmCommand>(p).is_ok() as u32
                + decode::<MotorCommand>(p).is_ok() as u32;
        }
        assert_eq!(accepted, 0);
    }

    /// A signed command: the v4 frame with the trailer after the message, under the CRC;
    /// it decodes as a command, verifies once, and not as a plain message.
    #[test]
    fn signed_commands_carry_their_trailer_under_the_checksum() {
        use auth::{Key, Verifier};
        let key = Key::new([9; auth::SECRET_LEN]);
        let mut signer = Signer::new(key.clone(), 3, 0);
        let hb = Heartbeat {
            seq: 300,
            owner: signer.id(),
            sender_time_ns: 1,
        };
        let expr = "batwing/rig/rig1/heartbeat";
        let mut buf = [0u8; MAX_MESSAGE_LEN];
        let n = encode_signed(&hb, &mut signer, expr, 0x0102_0304_0506, &mut buf)
            .unwrap()
            .len();
        let plain_len = encode(&hb, &mut [0u8; 64]).unwrap().len();
        assert_eq!(n, plain_len + TRAILER_LEN);
        assert_eq!(buf[plain_len], 3, "link");
        assert_eq!(
            &buf[plain_len + 1..plain_len + 7],
            &[6, 5, 4, 3, 2, 1],
            "stamp LE"
        );
        let frame = decode_command::<Heartbeat>(&buf[..n]).unwrap();
        assert_eq!(frame.msg, hb);
        assert_eq!(frame.trailer.unwrap().stamp, 0x0102_0304_0506);
        let mut v = Verifier::default();
        v.keys.add(key).unwrap();
        assert_eq!(frame.verify(&mut v, expr), Ok(()));
        assert_eq!(
            frame.verify(&mut v, expr),
            Err(AuthError::Replayed {
                last: 0x0102_0304_0506
            })
        );
        assert_eq!(
            decode::<Heartbeat>(&buf[..n]),
            Err(DecodeError::TrailingBytes(TRAILER_LEN))
        );
        let mut flipped = buf;
        flipped[n - 1] ^= 1;
        assert_eq!(
            decode_command::<Heartbeat>(&flipped[..n]).map(|f| f.msg),
            Err(DecodeError::BadChecksum)
        );
        assert_eq!(
            encode_signed(&hb, &mut signer, expr, 0, &mut [0u8; 30]),
            Err(EncodeError)
        );
        // Unsigned: no trailer, refused by the verifier.
        let m = encode(&hb, &mut buf).unwrap().len();
        let frame = decode_command::<Heartbeat>(&buf[..m]).unwrap();
        assert_eq!(frame.trailer, None);
        assert_eq!(frame.verify(&mut v, expr), Err(AuthError::Unsigned));
        let mut c = DropCounters::default();
        c.count_auth(&AuthError::Unsigned);
        c.count_auth(&AuthError::BadSignature);
        c.count_auth(&AuthError::UnknownKey(OWNER));
        c.count_auth(&AuthError::Replayed { last: 0 });
        assert_eq!((c.unsigned, c.forged, c.replayed, c.total()), (1, 2, 1, 4));
    }

    #[test]
    fn crc32_is_zlibs() {
        // zlib.crc32(b"123456789") == 0xCBF43926, the check value of CRC-32/ISO-HDLC.
        assert_eq!(crc32(&[b"123456789"]), 0xCBF4_3926);
        assert_eq!(crc32(&[b"1234", b"56789"]), 0xCBF4_3926);
    }

    #[test]
    fn small_buffer_is_an_error() {
        let mut buf = [0u8; 8];
        assert_eq!(encode(&telemetry(), &mut buf), Err(EncodeError));
        assert_eq!(encode(&telemetry(), &mut []), Err(EncodeError));
    }

    #[test]
    fn wire_codes_round_trip_and_name_themselves() {
        for (i, k) in CommandKind::ALL.iter().enumerate() {
            assert_eq!(k.code() as usize, i);
            assert_eq!(CommandKind::try_from(k.code()), Ok(*k));
        }
        assert_eq!(CommandKind::EStop.to_string(), "estop");
        assert_eq!(RigState::try_from(3), Ok(RigState::EStopped));
        assert_eq!(RigState::try_from(4), Err(UnknownCode(4)));
        assert_eq!(Field::try_from(5).unwrap().to_string(), "twist_ratio");
        let r = RejectReason::NotFinite(Field::FrequencyHz);
        assert_eq!(r.to_string(), "frequency_hz is not finite");
        let r = RejectReason::NotOwner(OwnerId([0x2A; 16]));
        assert_eq!(
            r.to_string(),
            "rig is owned by 2a2a2a2a2a2a2a2a2a2a2a2a2a2a2a2a"
        );
    }

    #[test]
    fn schemas_name_type_and_version() {
        assert_eq!(Telemetry::SCHEMA, "batwing/telemetry/v4");
        assert_eq!(MotorCommand::SCHEMA, "batwing/motor/v4");
        assert_eq!(RigStatus::TYPE_NAME, "status");
    }
}
