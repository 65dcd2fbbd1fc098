#![doc = include_str!("../README.md")]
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

mod ingress;
pub mod json;
mod payload;
mod republisher;
mod service;

use std::time::{SystemTime, UNIX_EPOCH};

pub use iceoryx2;
use iceoryx2::prelude::*;

pub use ingress::{Controller, Ingress, Request, WAKE_TIMEOUT};
pub use json::{Balance, TelemetryJson};
pub use payload::type_names;
pub use payload::{
    Header, LocalCommand, LocalRigInfo, LocalStatus, LocalTelemetry, MotorRequest, Outcome, Reason,
    ReasonCode, ServoRequest, Source, NO_FIELD,
};
pub use republisher::{RepublishCounters, Republisher};
pub use service::{leaf, node, open_stream, open_wake, publisher, subscriber, Names};

/// The iceoryx2 service variant used everywhere: inter-process, with thread-safe ports
/// (the bridge publishes commands from its heartbeat thread and its main loop). It shares
/// its shared-memory layout with `ipc::Service`.
pub type Ipc = ipc_threadsafe::Service;

/// The same inter-process variant with ports confined to the thread that created them (its
/// node and ports are neither `Send` nor `Sync`): no lock or shared reference count per
/// sample, so a loan, send or receive costs less. Its ports talk to [`Ipc`] ports on the
/// same services (the shared memory is the same); the logger's receiving thread uses it.
pub type IpcSingleThread = ipc::Service;

/// Default service prefix: `batwing/<id>/...`.
pub const DEFAULT_PREFIX: &str = "batwing";

/// Subscriber buffer of the telemetry service, samples (65 ms at 1 M samples/s, 65 s at
/// 1 kHz): how long a subscriber may stall (a logger descheduled while its other threads and
/// the publisher share the cores) before it loses samples.
pub const TELEMETRY_BUFFER: usize = 65536;
/// Subscriber buffer of the command, status and ingress services, samples.
pub const EVENT_BUFFER: usize = 1024;
/// Most subscribers per service (a logger, a controller, two more). The shared memory a
/// publisher needs grows with subscribers × buffer (≈ 25 MB for telemetry: 4 × 65 538 samples of
/// 96 B).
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

pub(crate) fn iox<E: std::fmt::Debug>(what: impl Into<String>) -> impl FnOnce(E) -> LocalError {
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

#[cfg(test)]
mod tests {
    use super::*;
    use batwing_protocol::{Field, RejectReason, Telemetry};

    #[test]
    fn reason_round_trip_text() {
        let r = Reason::from_protocol(&RejectReason::OutOfRange {
            field: Field::FrequencyHz,
            value: 25.0,
            min: 0.0,
            max: 20.0,
        });
        assert_eq!(r.code, 5);
        assert_eq!(r.text(), "frequency_hz = 25 outside 0…20");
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
        assert_eq!(std::mem::size_of::<Reason>(), 36);
        assert_eq!(std::mem::size_of::<LocalStatus>(), 232);
        assert_eq!(std::mem::size_of::<LocalRigInfo>(), 32);
        assert_eq!(std::mem::size_of::<MotorRequest>(), 24);
        assert_eq!(std::mem::size_of::<ServoRequest>(), 24);
    }

    #[test]
    fn publish_subscribe_round_trip_with_gaps_on_overflow() {
        let names = Names::new(&format!("batwing-test-{}", std::process::id()), "unit");
        let rp = Republisher::new(names.clone()).unwrap();
        let n = node::<Ipc>("unit-sub").unwrap();
        let sub = subscriber::<Ipc, LocalTelemetry>(&n, &names, leaf::TELEMETRY, TELEMETRY_BUFFER)
            .unwrap();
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
        assert_eq!(rp.counters().telemetry, (TELEMETRY_BUFFER + 10) as u64);
    }
}
