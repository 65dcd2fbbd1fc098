//! The bridge watching the rig: what the rig does that the bridge did not command, and a
//! rig gone silent. [`RigWatch`] judges every telemetry sample and status of an armed
//! flight; the first [`RigEvent`] ends the flight (`bridge run` exits with code 4).
//!
//! - A disarm, an e-stop or a watchdog trip: the bridge never disarms nor e-stops during a
//!   flight (only in its clean-up afterwards), so any of these seen in the telemetry flags
//!   or the status state came from elsewhere.
//! - A command it did not send: the rig answers every command of its owner (accepted, or
//!   refused for its values) with one echo sample (flag `COMMAND_ECHO`); commands refused as
//!   another controller's or as stale are not echoed. More echoes than commands this bridge
//!   has sent means someone is commanding the rig under this bridge's owner id.
//! - A lost rig: its liveliness token gone, or neither telemetry nor a status for
//!   [`RIG_SILENCE`] (the rig publishes its status at 10 Hz whatever its telemetry rate).

use std::time::{Duration, Instant};

use batwing_protocol::{flags, RigState, RigStatus, Telemetry};

/// How long the rig may stay silent (no telemetry, no status) before the bridge calls it
/// lost: five status periods. The liveliness token would say so only after the Zenoh
/// lease (1 s).
pub const RIG_SILENCE: Duration = Duration::from_millis(500);

/// How long the rig must also have been silent before a report that its liveliness token
/// is gone ends the flight. Through a router, a token can be reported gone while the rig's
/// telemetry and status still arrive (seen in the network-namespace deployment test); a
/// killed rig falls silent at once, so its loss is still named within this time.
pub const TOKEN_CONFIRM: Duration = Duration::from_millis(200);

/// A pass of the bridge's own loop later than this after the previous one means the bridge
/// was not running (a loaded machine): the rig's silence over that time is not counted.
pub const OWN_STALL: Duration = Duration::from_millis(100);

/// Something the rig did that the bridge did not command, or the rig gone.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigEvent {
    /// The rig went to Disarmed without a disarm from this bridge.
    #[error("the rig was disarmed by someone else (this bridge sent no disarm)")]
    Disarmed,
    /// The e-stop latched without this bridge pressing it.
    #[error("the rig's e-stop was pressed (not by this bridge)")]
    EStopped,
    /// The rig's watchdog tripped: no heartbeat reached it within its watchdog time.
    #[error("the rig's watchdog tripped: no heartbeat reached it within {watchdog_ms} ms")]
    WatchdogTripped {
        /// The rig's watchdog time, ms (0 when no status told it).
        watchdog_ms: u64,
    },
    /// The rig handled a command this bridge did not send.
    #[error(
        "the rig handled a command this bridge did not send (echo of command #{command_seq}: \
         {echoes} echoes for {sent} commands sent): someone else is commanding the rig"
    )]
    ForeignCommand {
        /// Sequence number the echo names (the other sender's).
        command_seq: u32,
        /// Echo samples seen.
        echoes: u64,
        /// Commands (not heartbeats) this bridge has sent.
        sent: u64,
    },
    /// The rig's liveliness token is gone.
    #[error("rig {0} lost: its liveliness token is gone")]
    TokenGone(String),
    /// This bridge itself was not running (frozen, stopped, starved) and found `found`
    /// when it ran again.
    #[error("this bridge was frozen for {frozen_ms} ms (its process did not run); on waking it found: {found}")]
    WhileFrozen {
        /// How long the bridge's loop did not run, ms.
        frozen_ms: u64,
        /// What it found.
        found: Box<RigEvent>,
    },
    /// Neither telemetry nor status for too long.
    #[error("rig {id} lost: no telemetry and no status for {silent_ms} ms")]
    Silent {
        /// Rig id.
        id: String,
        /// How long it was silent, ms.
        silent_ms: u64,
    },
}

/// The judge of one armed flight's telemetry and status.
#[derive(Debug, Clone)]
pub struct RigWatch {
    id: String,
    /// The watchdog trips the rig had counted when the flight was armed.
    initial_trips: u32,
    watchdog_ms: u64,
    /// A telemetry sample has shown the rig armed (samples queued before the arm show it
    /// disarmed and are not judged).
    armed_seen: bool,
    last_seq: Option<u64>,
    last_status_seq: Option<u64>,
    echoes: u64,
    last_heard: Instant,
    last_pass: Instant,
    running: bool,
    /// Whether a token-gone report has come while the rig was heard (its warning is logged once).
    token_doubted: bool,
    /// The last stall of the bridge's own loop: when it ended and how long it was.
    frozen: Option<(Instant, Duration)>,
}

/// How long after a stall of its own loop the bridge names the stall with what it finds.
pub const FROZEN_WINDOW: Duration = Duration::from_secs(2);

impl RigWatch {
    /// A watch of rig `id` armed with `armed` as its status, counting echoes from the start
    /// of the bridge's subscription.
    pub fn new(id: &str, armed: &RigStatus) -> Self {
        let now = Instant::now();
        Self {
            id: id.to_string(),
            initial_trips: armed.watchdog_trips,
            watchdog_ms: armed.watchdog_ns / 1_000_000,
            armed_seen: false,
            last_seq: None,
            last_status_seq: None,
            echoes: 0,
            last_heard: now,
            last_pass: now,
            running: false,
            token_doubted: false,
            frozen: None,
        }
    }

    /// `e`, said to have been found after this bridge's own stall when one ended within
    /// [`FROZEN_WINDOW`] ([`RigEvent::WhileFrozen`]).
    pub fn explain(&self, e: RigEvent) -> RigEvent {
        match self.frozen {
            Some((at, len)) if at.elapsed() < FROZEN_WINDOW => RigEvent::WhileFrozen {
                frozen_ms: len.as_millis() as u64,
                found: Box::new(e),
            },
            _ => e,
        }
    }

    /// True while the latest sample shows the rig Running (motor commanded above zero):
    /// the only time the bridge prints measured figures.
    pub fn running(&self) -> bool {
        self.running
    }

    /// Judges one telemetry sample received at `at`; `sent` is the number of commands (not
    /// heartbeats) this bridge has sent so far.
    pub fn telemetry(&mut self, at: Instant, t: &Telemetry, sent: u64) -> Result<(), RigEvent> {
        if self.last_seq.is_some_and(|s| t.seq <= s) {
            return Ok(());
        }
        self.last_seq = Some(t.seq);
        self.last_heard = self.last_heard.max(at);
        if t.flags & flags::COMMAND_ECHO != 0 {
            self.echoes += 1;
        }
        self.running = t.flags & flags::RUNNING != 0;
        if t.flags & flags::ESTOP_LATCHED != 0 {
            return Err(RigEvent::EStopped);
        }
        let armed = t.flags & flags::ARMED != 0;
        if self.armed_seen || armed {
            if t.flags & flags::WATCHDOG_TRIPPED != 0 {
                return Err(self.tripped());
            }
            if !armed {
                return Err(RigEvent::Disarmed);
            }
            self.armed_seen = true;
        }
        self.foreign(t.command_seq, sent)
    }

    /// Echoes beyond the commands sent: someone else's command.
    fn foreign(&self, command_seq: u32, sent: u64) -> Result<(), RigEvent> {
        if self.echoes > sent {
            return Err(RigEvent::ForeignCommand {
                command_seq,
                echoes: self.echoes,
                sent,
            });
        }
        Ok(())
    }

    fn tripped(&self) -> RigEvent {
        RigEvent::WatchdogTripped {
            watchdog_ms: self.watchdog_ms,
        }
    }

    /// Judges the latest status (a new one is contact with the rig).
    pub fn status(&mut self, s: &RigStatus) -> Result<(), RigEvent> {
        if self.last_status_seq != Some(s.seq) {
            self.last_status_seq = Some(s.seq);
            self.last_heard = Instant::now();
        }
        self.watchdog_ms = s.watchdog_ns / 1_000_000;
        match s.state {
            RigState::EStopped => Err(RigEvent::EStopped),
            RigState::Disarmed if s.watchdog_trips > self.initial_trips => Err(self.tripped()),
            RigState::Disarmed => Err(RigEvent::Disarmed),
            RigState::Armed | RigState::Running => Ok(()),
        }
    }

    /// Ends the flight when the rig's token is gone (`alive` false) and it has been silent
    /// for [`TOKEN_CONFIRM`], or it has been silent for [`RIG_SILENCE`]; a late pass of the
    /// bridge's own loop is excused.
    pub fn contact(&mut self, alive: bool) -> Result<(), RigEvent> {
        let now = Instant::now();
        let gap = now.duration_since(self.last_pass);
        if gap > OWN_STALL {
            self.last_heard = self.last_heard.max(now);
            self.frozen = Some((now, gap));
        }
        self.last_pass = now;
        let silent = now.saturating_duration_since(self.last_heard);
        if !alive && silent > TOKEN_CONFIRM {
            return Err(RigEvent::TokenGone(self.id.clone()));
        }
        if !alive && !self.token_doubted {
            self.token_doubted = true;
            tracing::warn!(
                id = %self.id,
                "the rig's liveliness token is reported gone, but the rig is still heard; \
                 flying on while it is"
            );
        }
        if silent > RIG_SILENCE {
            return Err(RigEvent::Silent {
                id: self.id.clone(),
                silent_ms: silent.as_millis() as u64,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use batwing_protocol::{DropCounters, RigInfo};

    fn status(state: RigState, trips: u32) -> RigStatus {
        RigStatus {
            seq: 1,
            rig_time_ns: 0,
            state,
            last_rejection: None,
            accepted: 0,
            rejected: 0,
            dropped: DropCounters::default(),
            sequence_gaps: 0,
            owner: None,
            foreign: 0,
            stale_seq: 0,
            last_release: None,
            watchdog_trips: trips,
            last_contact_ns: 0,
            watchdog_ns: 100_000_000,
            info: RigInfo {
                telemetry_hz: 1000.0,
                wind_speed: 5.0,
                flap_amplitude: 0.5,
                fold_amplitude: 0.5,
                crank_torque_per_amp: 0.01,
                max_frequency_hz: 20.0,
                max_ramp_hz_per_s: 40.0,
                servo_travel: 1.0,
            },
        }
    }

    fn sample(seq: u64, flags: u16) -> Telemetry {
        Telemetry {
            seq,
            rig_time_ns: seq * 1_000_000,
            crank_angle: 0.0,
            crank_rate: 0.0,
            flap_angle: 0.0,
            motor_current: 0.0,
            bus_voltage: 12.0,
            servo_angle: 0.0,
            balance: [0.0; 6],
            flags,
            command_seq: 7,
        }
    }

    #[test]
    fn samples_before_the_arm_are_not_judged_and_a_later_disarm_is() {
        let mut w = RigWatch::new("r", &status(RigState::Armed, 2));
        let now = Instant::now();
        // Queued from before the arm: disarmed, with an old trip flag.
        w.telemetry(now, &sample(0, flags::WATCHDOG_TRIPPED), 1)
            .unwrap();
        w.telemetry(now, &sample(1, flags::ARMED | flags::COMMAND_ECHO), 1)
            .unwrap();
        w.telemetry(now, &sample(2, flags::ARMED | flags::RUNNING), 1)
            .unwrap();
        assert!(w.running());
        assert_eq!(
            w.telemetry(now, &sample(3, flags::COMMAND_ECHO), 2),
            Err(RigEvent::Disarmed)
        );
    }

    #[test]
    fn trips_estops_and_foreign_echoes_are_named() {
        let now = Instant::now();
        let mut w = RigWatch::new("r", &status(RigState::Armed, 0));
        w.telemetry(now, &sample(1, flags::ARMED), 0).unwrap();
        assert_eq!(
            w.telemetry(now, &sample(2, flags::WATCHDOG_TRIPPED), 0),
            Err(RigEvent::WatchdogTripped { watchdog_ms: 100 })
        );
        let mut w = RigWatch::new("r", &status(RigState::Armed, 0));
        assert_eq!(
            w.telemetry(now, &sample(1, flags::ESTOP_LATCHED), 0),
            Err(RigEvent::EStopped)
        );
        let mut w = RigWatch::new("r", &status(RigState::Armed, 0));
        w.telemetry(now, &sample(1, flags::ARMED | flags::COMMAND_ECHO), 1)
            .unwrap();
        w.telemetry(now, &sample(2, flags::ARMED | flags::COMMAND_ECHO), 2)
            .unwrap();
        let e = w
            .telemetry(now, &sample(3, flags::ARMED | flags::COMMAND_ECHO), 2)
            .unwrap_err();
        assert_eq!(
            e,
            RigEvent::ForeignCommand {
                command_seq: 7,
                echoes: 3,
                sent: 2
            }
        );
        assert!(e.to_string().contains("did not send"), "{e}");
        // An old or repeated sample is not counted twice.
        let mut w = RigWatch::new("r", &status(RigState::Armed, 0));
        w.telemetry(now, &sample(5, flags::ARMED | flags::COMMAND_ECHO), 1)
            .unwrap();
        w.telemetry(now, &sample(5, flags::ARMED | flags::COMMAND_ECHO), 1)
            .unwrap();
    }

    #[test]
    fn status_states_and_silence() {
        let mut w = RigWatch::new("r", &status(RigState::Armed, 1));
        assert_eq!(w.status(&status(RigState::Running, 1)), Ok(()));
        assert_eq!(
            w.status(&status(RigState::Disarmed, 1)),
            Err(RigEvent::Disarmed)
        );
        assert_eq!(
            w.status(&status(RigState::Disarmed, 2)),
            Err(RigEvent::WatchdogTripped { watchdog_ms: 100 })
        );
        assert_eq!(
            w.status(&status(RigState::EStopped, 1)),
            Err(RigEvent::EStopped)
        );
        // A token reported gone while the rig is still heard ends nothing; once the rig
        // is silent too, it is lost.
        assert_eq!(w.contact(false), Ok(()));
        w.last_heard -= TOKEN_CONFIRM * 2;
        assert_eq!(w.contact(false), Err(RigEvent::TokenGone("r".into())));
        let mut w = RigWatch::new("r", &status(RigState::Armed, 0));
        w.last_heard -= RIG_SILENCE * 2;
        assert!(matches!(w.contact(true), Err(RigEvent::Silent { .. })));
        // The bridge's own stall is excused.
        let mut w = RigWatch::new("r", &status(RigState::Armed, 0));
        w.last_heard -= RIG_SILENCE * 2;
        w.last_pass -= OWN_STALL * 2;
        assert_eq!(w.contact(true), Ok(()));
        // ... and named with what the bridge finds after it.
        let e = w.explain(RigEvent::WatchdogTripped { watchdog_ms: 100 });
        assert!(
            matches!(e, RigEvent::WhileFrozen { frozen_ms, .. } if frozen_ms >= 200),
            "{e:?}"
        );
        let text = e.to_string();
        assert!(
            text.contains("frozen for") && text.contains("watchdog tripped"),
            "{text}"
        );
        let fresh = RigWatch::new("r", &status(RigState::Armed, 0));
        assert_eq!(fresh.explain(RigEvent::Disarmed), RigEvent::Disarmed);
    }
}
