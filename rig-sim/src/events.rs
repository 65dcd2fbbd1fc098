//! The rig's events as logging lines, kept off its control loop: the loop hands each event to [`RigEvents`], which
//! rate-limits it per kind ([`PER_SECOND`] a second, then one summary line with the count)
//! and queues it without waiting ([`QUEUE`] lines; a full queue loses the line and counts
//! it). A writer thread turns the queued lines into tracing events. A slow or blocked
//! stderr then stalls only the writer thread, never telemetry or the watchdog.

use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TrySendError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use batwing_protocol::auth::AuthError;
use batwing_protocol::{CommandKind, DecodeError, OwnerId, RejectReason};

/// Why a payload was dropped before the safety contract saw it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DropReason {
    /// It did not decode.
    Decode(DecodeError),
    /// Its signature was missing, wrong or a replay.
    Auth(AuthError),
}

impl core::fmt::Display for DropReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            DropReason::Decode(e) => e.fmt(f),
            DropReason::Auth(e) => e.fmt(f),
        }
    }
}

/// Lines of one kind written per second before the rest are only counted.
pub const PER_SECOND: u32 = 5;

/// Lines the queue to the writer thread holds; beyond it lines are lost (and counted).
pub const QUEUE: usize = 256;

/// The rate-limiting window, ns (1 s).
const WINDOW_NS: u64 = 1_000_000_000;

/// Something the rig's loop reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// The rig is up.
    Up {
        /// Telemetry rate, Hz.
        telemetry_hz: f64,
    },
    /// A command was refused.
    Refused {
        /// Which command.
        kind: CommandKind,
        /// Its sequence number.
        seq: u32,
        /// Why.
        reason: RejectReason,
    },
    /// A payload did not decode and was dropped.
    Dropped {
        /// The key it came on.
        kind: CommandKind,
        /// Its length, bytes.
        len: usize,
        /// Why.
        reason: DropReason,
        /// Payloads dropped since start.
        total: u32,
    },
    /// The loop itself did not run for a while; the watchdog does not count that time.
    Stalled {
        /// How long, ms.
        stall_ms: u64,
        /// How much of it the watchdog excused, ms.
        excused_ms: u64,
    },
    /// The loop was more than 100 periods late and re-anchored its schedule.
    FellBehind,
    /// The watchdog tripped.
    WatchdogTripped {
        /// Rig time of the last contact, ns.
        last_contact_ns: u64,
    },
    /// The rig's owner changed (None: free again).
    Owner(Option<OwnerId>),
    /// The latched e-stop was released.
    Released {
        /// By whom.
        by: OwnerId,
        /// True when by the owner of the stopped flight, false by an operator.
        by_owner: bool,
    },
}

/// The kinds rate-limited separately.
const KINDS: usize = 8;

impl Event {
    fn kind(&self) -> usize {
        match self {
            Event::Up { .. } => 0,
            Event::Refused { .. } => 1,
            Event::Dropped { .. } => 2,
            Event::Stalled { .. } => 3,
            Event::FellBehind => 4,
            Event::WatchdogTripped { .. } => 5,
            Event::Owner(_) => 6,
            Event::Released { .. } => 7,
        }
    }

    fn name(kind: usize) -> &'static str {
        [
            "start-up",
            "command refused",
            "payload dropped",
            "rig loop stalled",
            "rig loop fell behind",
            "watchdog tripped",
            "owner changed",
            "e-stop released",
        ][kind]
    }

    /// Writes the event as a tracing event (on the writer thread).
    fn emit(&self) {
        match *self {
            Event::Up { telemetry_hz } => tracing::info!(rate = telemetry_hz, "virtual rig up"),
            Event::Refused { kind, seq, reason } => {
                tracing::warn!(%kind, seq, %reason, "command refused")
            }
            Event::Dropped {
                kind,
                len,
                reason,
                total,
            } => tracing::warn!(%kind, len, %reason, total, "payload dropped"),
            Event::Stalled {
                stall_ms,
                excused_ms,
            } => tracing::warn!(
                stall_ms,
                excused_ms,
                "rig loop stalled; the watchdog does not count the stall"
            ),
            Event::FellBehind => {
                tracing::warn!("rig loop fell behind; re-anchoring its schedule")
            }
            Event::WatchdogTripped { last_contact_ns } => tracing::warn!(
                last_contact_ns,
                "watchdog tripped: ramping down, servo centred, disarmed"
            ),
            Event::Owner(Some(owner)) => {
                tracing::info!(%owner, "armed; the rig is owned by {owner}")
            }
            Event::Owner(None) => tracing::info!("disarmed; the rig is free"),
            Event::Released { by, by_owner } => tracing::info!(
                %by,
                by_owner,
                "e-stop released by {} {by}",
                if by_owner { "the owner" } else { "operator" }
            ),
        }
    }
}

/// A line for the writer thread.
enum Line {
    Event(Event),
    /// `count` lines of `kind` were only counted in the last window.
    Suppressed {
        kind: usize,
        count: u32,
    },
    /// `count` lines were lost to a full queue before the next line.
    Lost {
        count: u64,
    },
}

impl Line {
    fn emit(&self) {
        match self {
            Line::Event(e) => e.emit(),
            Line::Suppressed { kind, count } => tracing::warn!(
                count,
                "{count} more \"{}\" lines in the last second, not written",
                Event::name(*kind)
            ),
            Line::Lost { count } => {
                tracing::warn!(count, "{count} log lines lost (stderr too slow)")
            }
        }
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Window {
    start_ns: u64,
    written: u32,
    suppressed: u32,
}

/// The rig's logging: rate limiter and queue on the loop's side, a writer thread on the other.
pub struct RigEvents {
    tx: Option<SyncSender<Line>>,
    windows: [Window; KINDS],
    /// Lines lost to a full queue and not yet reported.
    lost: u64,
    /// Lines lost to a full queue since start.
    pub lost_total: u64,
    /// Lines only counted by the rate limiter since start.
    pub suppressed_total: u64,
    writer: Option<JoinHandle<()>>,
}

impl RigEvents {
    /// Starts the writer thread.
    pub fn start() -> std::io::Result<Self> {
        let (tx, rx) = sync_channel::<Line>(QUEUE);
        let writer = std::thread::Builder::new()
            .name("rig-logging".into())
            .spawn(move || write_lines(rx))?;
        Ok(Self {
            tx: Some(tx),
            windows: [Window::default(); KINDS],
            lost: 0,
            lost_total: 0,
            suppressed_total: 0,
            writer: Some(writer),
        })
    }

    /// Logs `event` at rig time `now_ns`, unless its kind already wrote [`PER_SECOND`]
    /// lines in the current window. Never waits.
    pub fn report(&mut self, now_ns: u64, event: Event) {
        let kind = event.kind();
        self.roll(kind, now_ns);
        let w = &mut self.windows[kind];
        if w.written < PER_SECOND {
            w.written += 1;
            self.send(Line::Event(event));
        } else {
            w.suppressed += 1;
            self.suppressed_total += 1;
        }
    }

    /// Writes the summary of every window that has closed (call it periodically).
    pub fn flush(&mut self, now_ns: u64) {
        for kind in 0..KINDS {
            self.roll(kind, now_ns);
        }
    }

    fn roll(&mut self, kind: usize, now_ns: u64) {
        let w = self.windows[kind];
        if now_ns.saturating_sub(w.start_ns) < WINDOW_NS {
            return;
        }
        self.windows[kind] = Window {
            start_ns: now_ns,
            ..Window::default()
        };
        if w.suppressed > 0 {
            self.send(Line::Suppressed {
                kind,
                count: w.suppressed,
            });
        }
    }

    fn send(&mut self, line: Line) {
        let Some(tx) = &self.tx else { return };
        if self.lost > 0 {
            match tx.try_send(Line::Lost { count: self.lost }) {
                Ok(()) => self.lost = 0,
                Err(_) => {
                    self.lost += 1;
                    self.lost_total += 1;
                    return;
                }
            }
        }
        match tx.try_send(line) {
            Ok(()) => {}
            Err(TrySendError::Full(_)) => {
                self.lost += 1;
                self.lost_total += 1;
            }
            Err(TrySendError::Disconnected(_)) => {}
        }
    }

    /// Closes the queue and gives the writer thread up to `limit` to write what is queued
    /// (a blocked stderr cannot hold the rig's exit longer).
    pub fn close(&mut self, limit: Duration) {
        self.tx = None;
        if let Some(w) = self.writer.take() {
            let deadline = Instant::now() + limit;
            while !w.is_finished() && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(5));
            }
            if w.is_finished() {
                let _ = w.join();
            }
        }
    }
}

fn write_lines(rx: Receiver<Line>) {
    for line in rx {
        line.emit();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(seq: u32) -> Event {
        Event::Refused {
            kind: CommandKind::Motor,
            seq,
            reason: RejectReason::NotArmed,
        }
    }

    #[test]
    fn a_flood_writes_a_few_lines_a_second_and_counts_the_rest() {
        let mut events = RigEvents::start().unwrap();
        let ms = 1_000_000;
        for i in 0..10_000u32 {
            events.report(i as u64 * ms / 10, refused(i));
        }
        // 1 s of events: 5 written in the first window, the rest counted.
        assert_eq!(events.windows[1].written, PER_SECOND);
        assert_eq!(events.suppressed_total, 10_000 - PER_SECOND as u64);
        events.flush(2_000 * ms);
        assert_eq!(events.windows[1].suppressed, 0, "the summary was sent");
        // Another kind has its own budget.
        events.report(2_000 * ms, Event::FellBehind);
        assert_eq!(events.windows[4].written, 1);
        events.close(Duration::from_secs(1));
    }

    #[test]
    fn a_full_queue_loses_lines_without_waiting() {
        // No writer thread: nothing drains the queue.
        let (tx, _rx) = sync_channel::<Line>(QUEUE);
        let mut events = RigEvents {
            tx: Some(tx),
            windows: [Window::default(); KINDS],
            lost: 0,
            lost_total: 0,
            suppressed_total: 0,
            writer: None,
        };
        // Each event in its own window, so none is rate-limited.
        for i in 0..(QUEUE as u64 + 100) {
            events.report(i * WINDOW_NS, refused(i as u32));
        }
        assert!(events.lost_total >= 100, "{}", events.lost_total);
    }
}
