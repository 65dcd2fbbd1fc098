//! The bridge side of the bridge → local streams.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use batwing_protocol::{RigStatus, Telemetry};
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::prelude::*;

use crate::service::{leaf, node, open_wake, publisher, send, Names};
use crate::{
    iox, now_ns, Header, Ipc, LocalCommand, LocalError, LocalStatus, LocalTelemetry, EVENT_BUFFER,
    TELEMETRY_BUFFER,
};

/// Counters of a [`Republisher`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RepublishCounters {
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

    /// Republishes a burst of raw local telemetry records (each header is replaced), as a rig
    /// that samples in bursts hands them over, and wakes the subscribers once after the
    /// last: one wake-up per burst instead of one per sample. For benchmarks and replays.
    pub fn telemetry_burst(&self, records: impl IntoIterator<Item = LocalTelemetry>) {
        let s = &self.telemetry;
        let mut any = false;
        for mut v in records {
            v.header = self.header(&s.seq);
            match send(&s.publisher, v) {
                Ok(_) => any = true,
                Err(e) => self.failed("telemetry", e),
            }
        }
        if any {
            self.done("telemetry", Ok(1));
        }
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
    pub fn counters(&self) -> RepublishCounters {
        RepublishCounters {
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
