//! The bridge's local side over iceoryx2 ([`batwing_local`]): it republishes every
//! telemetry sample, every command it sends and every rig status on the local machine, and
//! takes motor and servo requests from local processes, which it forwards to the rig over
//! Zenoh after the same validation the rig applies to every command
//! ([`batwing_protocol::safety::Safety`] with the limits the rig reports).
//!
//! Nothing here can hold up the control path: publishing never waits (safe overflow), and
//! an iceoryx2 failure is counted and logged, never returned to the bridge loop.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use batwing_local::{
    Ingress, LocalCommand, LocalError, Names, Outcome, Reason, Republisher, Request, Source,
};
use batwing_protocol::safety::{Input, Limits, Safety, ServoWave};
use batwing_protocol::{
    ArmCommand, CommandKind, OwnerId, RejectReason, RigInfo, RigStatus, Telemetry,
};
use serde::Serialize;

use crate::client::RigClient;
use crate::error::BridgeError;

/// What the local side did in a run, in the bridge's summary.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct LocalSummary {
    /// Telemetry samples republished.
    pub telemetry: u64,
    /// Command records republished (sent and refused).
    pub commands: u64,
    /// Status samples republished.
    pub status: u64,
    /// iceoryx2 publishes that failed.
    pub failures: u64,
    /// Requests received from local processes.
    pub requests: u64,
    /// Requests the bridge refused (not sent to the rig).
    pub refused: u64,
}

/// The bridge's iceoryx2 ports.
pub struct LocalLink {
    republisher: Republisher,
    ingress: Ingress,
    last_status_seq: Mutex<Option<u64>>,
    requests: AtomicU64,
    refused: AtomicU64,
}

impl std::fmt::Debug for LocalLink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LocalLink")
            .field("names", self.republisher.names())
            .finish_non_exhaustive()
    }
}

/// The rig's limits as it reports them (the twist limit is the contract's default).
pub fn limits_of(info: &RigInfo) -> Limits {
    Limits {
        max_frequency_hz: info.max_frequency_hz,
        max_ramp_hz_per_s: info.max_ramp_hz_per_s,
        servo_travel: info.servo_travel,
        ..Limits::default()
    }
}

/// Checks a local request exactly as an armed rig with `limits` would (the same
/// [`Safety`] code); `Err` is the reason the rig would give.
pub fn validate(limits: &Limits, request: &Request) -> Result<(), RejectReason> {
    let mut s = Safety::new(*limits, 0);
    let owner = OwnerId::default();
    s.handle(
        0,
        Input::Arm(ArmCommand {
            seq: 0,
            owner,
            arm: true,
        }),
    )?;
    match request {
        Request::Motor(m) => s.handle(0, Input::Motor(m.to_protocol(1, owner))),
        Request::Servo(v) => s.handle(0, Input::Servo(v.to_protocol(1, owner))),
    }
}

fn sent(r: &Result<u32, BridgeError>) -> (u8, u32) {
    match r {
        Ok(seq) => (Outcome::Sent.code(), *seq),
        Err(_) => (Outcome::Failed.code(), 0),
    }
}

impl LocalLink {
    /// Opens the streams and the request subscribers of rig `id` under `prefix`.
    pub fn open(prefix: &str, id: &str) -> Result<Self, LocalError> {
        let names = Names::new(prefix, id);
        let ingress = Ingress::new(&names)?;
        let republisher = Republisher::new(names)?;
        tracing::info!(
            prefix,
            id,
            "iceoryx2 republisher and local command ingress ready"
        );
        Ok(Self {
            republisher,
            ingress,
            last_status_seq: Mutex::new(None),
            requests: AtomicU64::new(0),
            refused: AtomicU64::new(0),
        })
    }

    /// Republishes a telemetry sample.
    pub fn telemetry(&self, t: &Telemetry) {
        self.republisher.telemetry(t);
    }

    /// Republishes `s` unless it was already (same status sequence number).
    pub fn status(&self, s: &RigStatus) {
        let mut last = self
            .last_status_seq
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        if *last != Some(s.seq) {
            *last = Some(s.seq);
            drop(last);
            self.republisher.status(s);
        }
    }

    /// Records a motor command (Hz, Hz/s) the bridge sent, with the send's result.
    pub fn motor_sent(
        &self,
        frequency_hz: f32,
        ramp: f32,
        stop: bool,
        r: &Result<u32, BridgeError>,
    ) {
        let (outcome, wire_seq) = sent(r);
        self.republisher.command(LocalCommand {
            kind: CommandKind::Motor.code(),
            source: Source::Bridge.code(),
            outcome,
            wire_seq,
            frequency_hz,
            ramp_hz_per_s: ramp,
            flag: stop as u8,
            ..LocalCommand::default()
        });
    }

    /// Records a servo command (rad) the bridge sent.
    pub fn servo_sent(&self, w: &ServoWave, r: &Result<u32, BridgeError>) {
        let (outcome, wire_seq) = sent(r);
        self.republisher.command(LocalCommand {
            kind: CommandKind::Servo.code(),
            source: Source::Bridge.code(),
            outcome,
            wire_seq,
            pitch_amplitude: w.pitch_amplitude,
            pitch_phase: w.pitch_phase,
            pitch_offset: w.pitch_offset,
            twist_ratio: w.twist_ratio,
            ..LocalCommand::default()
        });
    }

    /// Records an arm (`true`) or disarm command.
    pub fn arm_sent(&self, arm: bool, r: &Result<u32, BridgeError>) {
        let (outcome, wire_seq) = sent(r);
        self.republisher.command(LocalCommand {
            kind: CommandKind::Arm.code(),
            source: Source::Bridge.code(),
            outcome,
            wire_seq,
            flag: arm as u8,
            ..LocalCommand::default()
        });
    }

    /// Records a heartbeat (sender time in ns of the bridge's monotonic clock).
    pub fn heartbeat_sent(&self, sender_time_ns: u64, r: &Result<u32, BridgeError>) {
        let (outcome, wire_seq) = sent(r);
        self.republisher.command(LocalCommand {
            kind: CommandKind::Heartbeat.code(),
            source: Source::Bridge.code(),
            outcome,
            wire_seq,
            sender_time_ns,
            ..LocalCommand::default()
        });
    }

    /// Takes every pending local request; validates each against the rig's `limits` and
    /// forwards the valid ones to the rig through `client` (with the bridge's own sequence
    /// numbers); records every request, sent or refused, on the command stream. Returns
    /// how many were forwarded.
    pub fn serve(&self, client: &RigClient, limits: &Limits) -> usize {
        let mut forwarded = 0;
        let r = self.ingress.drain(|req| {
            self.requests.fetch_add(1, Ordering::Relaxed);
            let mut c = LocalCommand {
                source: Source::Local.code(),
                ..LocalCommand::default()
            };
            match &req {
                Request::Motor(m) => {
                    c.kind = CommandKind::Motor.code();
                    c.request_seq = m.seq;
                    c.frequency_hz = m.frequency_hz;
                    c.ramp_hz_per_s = m.ramp_hz_per_s;
                    c.flag = m.stop;
                }
                Request::Servo(s) => {
                    c.kind = CommandKind::Servo.code();
                    c.request_seq = s.seq;
                    c.pitch_amplitude = s.pitch_amplitude;
                    c.pitch_phase = s.pitch_phase;
                    c.pitch_offset = s.pitch_offset;
                    c.twist_ratio = s.twist_ratio;
                }
            }
            match validate(limits, &req) {
                Err(reason) => {
                    self.refused.fetch_add(1, Ordering::Relaxed);
                    tracing::warn!(?req, %reason, "local request refused");
                    c.outcome = Outcome::Refused.code();
                    c.reason = Reason::from_protocol(&reason);
                }
                Ok(()) => {
                    let r = match &req {
                        Request::Motor(m) => {
                            client.motor(m.frequency_hz, m.ramp_hz_per_s, m.stop != 0)
                        }
                        Request::Servo(s) => client.servo(ServoWave {
                            pitch_amplitude: s.pitch_amplitude,
                            pitch_phase: s.pitch_phase,
                            pitch_offset: s.pitch_offset,
                            twist_ratio: s.twist_ratio,
                        }),
                    };
                    if let Err(e) = &r {
                        tracing::warn!(%e, "forwarding a local request failed");
                    } else {
                        forwarded += 1;
                    }
                    (c.outcome, c.wire_seq) = sent(&r);
                }
            }
            self.republisher.command(c);
        });
        if let Err(e) = r {
            tracing::warn!(%e, "local ingress");
        }
        forwarded
    }

    /// Counters so far.
    pub fn summary(&self) -> LocalSummary {
        let s = self.republisher.counters();
        LocalSummary {
            telemetry: s.telemetry,
            commands: s.commands,
            status: s.status,
            failures: s.failures,
            requests: self.requests.load(Ordering::Relaxed),
            refused: self.refused.load(Ordering::Relaxed),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use batwing_local::{MotorRequest, ServoRequest};
    use batwing_protocol::Field;

    #[test]
    fn validation_is_the_rigs() {
        let l = Limits::default();
        let m = |hz: f32, ramp: f32| {
            Request::Motor(MotorRequest {
                seq: 1,
                frequency_hz: hz,
                ramp_hz_per_s: ramp,
                ..MotorRequest::default()
            })
        };
        assert_eq!(validate(&l, &m(8.0, 10.0)), Ok(()));
        assert!(matches!(
            validate(&l, &m(25.0, 10.0)),
            Err(RejectReason::OutOfRange {
                field: Field::FrequencyHz,
                ..
            })
        ));
        assert!(matches!(
            validate(&l, &m(5.0, 0.0)),
            Err(RejectReason::OutOfRange {
                field: Field::RampHzPerS,
                ..
            })
        ));
        assert!(matches!(
            validate(&l, &m(f32::NAN, 10.0)),
            Err(RejectReason::NotFinite(Field::FrequencyHz))
        ));
        let s = |amp: f32, off: f32| {
            Request::Servo(ServoRequest {
                seq: 2,
                pitch_amplitude: amp,
                pitch_phase: 0.0,
                pitch_offset: off,
                twist_ratio: 2.0,
            })
        };
        assert_eq!(validate(&l, &s(0.26, 0.05)), Ok(()));
        assert!(matches!(
            validate(&l, &s(0.8, 0.5)),
            Err(RejectReason::OutOfRange {
                field: Field::PitchOffset,
                ..
            })
        ));
    }
}
