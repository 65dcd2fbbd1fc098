//! The virtual rig as a Zenoh node: subscribers feed the safety state machine, the physics
//! advances on the rig's own monotonic clock, telemetry goes out at the rig's rate (plus one
//! echo sample per handled command) and the status on every change and at 10 Hz.
//!
//! One tick of the loop is [`RigNode::step`]: wait for a message until the next period, then
//! either handle the message ([`RigNode::on_message`]) or run the period
//! ([`RigNode::on_period`]); both advance the physics to now first.
//!
//! The loop never blocks on the network: telemetry and status are published with
//! congestion control Drop, so a frozen subscriber cannot stall the control loop. Nor on
//! its logging: lines go through [`RigEvents`] (rate-limited, queued, written by its own thread).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use batwing_protocol::auth::{Keyring, Verifier};
use batwing_protocol::safety::{Input, Limits, Safety};
use batwing_protocol::{
    decode_command, flags, keys, ArmCommand, Command, CommandKind, DropCounters, EStop,
    EStopAction, Heartbeat, MotorCommand, RejectReason, RigInfo, RigState, RigStatus, ServoCommand,
    Telemetry,
};
use batwing_session::{
    publisher, put, RigKeys, Role, SessionError, ZenohArgs, TELEMETRY_ECHO_QOS, TELEMETRY_QOS,
};
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::{Session, Wait};

use crate::error::RigError;
use crate::events::{DropReason, Event, RigEvents};
use crate::physics::{Measurements, RigParams, VirtualRig};
use crate::replay::ReplayStore;

/// Physics step of the virtual rig, s.
pub const PHYSICS_STEP: f64 = 2.5e-4;

/// Period of the status when nothing changes, ns (10 Hz).
pub const STATUS_PERIOD_NS: u64 = 100_000_000;

/// A gap between two passes of the loop longer than this is a stall of the rig itself (its
/// process was not scheduled), excused to the watchdog: 20 ms.
pub const STALL: Duration = Duration::from_millis(20);

/// Configuration of a virtual rig run.
#[derive(Debug, Clone)]
pub struct RigConfig {
    /// Rig id (key chunk).
    pub id: String,
    /// Telemetry rate, Hz.
    pub telemetry_hz: f64,
    /// Physical parameters.
    pub params: RigParams,
    /// Safety limits.
    pub limits: Limits,
    /// Stop after this long (None: until `stop`).
    pub duration: Option<Duration>,
    /// The keys whose signed commands the rig accepts.
    pub keys: Keyring,
    /// Where the last stamp per sender is kept across restarts (None: in memory only).
    pub replay_state: Option<std::path::PathBuf>,
}

/// What a rig run did.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RigSummary {
    /// Telemetry samples published.
    pub telemetry: u64,
    /// Commands accepted.
    pub accepted: u32,
    /// Commands refused.
    pub rejected: u32,
    /// Payloads dropped, all reasons.
    pub dropped: u32,
    /// Watchdog trips.
    pub watchdog_trips: u32,
    /// Ticks the loop ran late by more than 100 periods and re-anchored its schedule.
    pub schedule_resets: u32,
}

/// A received payload and the command key it came on.
type Inbound = (CommandKind, Vec<u8>);

/// Decodes a command payload and checks its signature against `verifier` (`key_expr` is
/// the key it came on). An e-stop Stop is taken signed or not, its signature right or not:
/// the e-stop is everyone's.
fn authenticate(
    verifier: &mut Verifier,
    key_expr: &str,
    kind: CommandKind,
    bytes: &[u8],
) -> Result<Input, DropReason> {
    fn checked<M: Command + Copy>(
        v: &mut Verifier,
        key_expr: &str,
        bytes: &[u8],
        open: impl Fn(&M) -> bool,
    ) -> Result<M, DropReason> {
        let frame = decode_command::<M>(bytes).map_err(DropReason::Decode)?;
        match frame.verify(v, key_expr) {
            Ok(()) => Ok(frame.msg),
            Err(_) if open(&frame.msg) => Ok(frame.msg),
            Err(e) => Err(DropReason::Auth(e)),
        }
    }
    let v = verifier;
    Ok(match kind {
        CommandKind::Motor => Input::Motor(checked::<MotorCommand>(v, key_expr, bytes, |_| false)?),
        CommandKind::Servo => Input::Servo(checked::<ServoCommand>(v, key_expr, bytes, |_| false)?),
        CommandKind::Arm => Input::Arm(checked::<ArmCommand>(v, key_expr, bytes, |_| false)?),
        CommandKind::EStop => Input::EStop(checked::<EStop>(v, key_expr, bytes, |e| {
            e.action == EStopAction::Stop
        })?),
        CommandKind::Heartbeat => {
            Input::Heartbeat(checked::<Heartbeat>(v, key_expr, bytes, |_| false)?)
        }
    })
}

/// The key suffix each command kind arrives on.
fn command_key(kind: CommandKind) -> &'static str {
    match kind {
        CommandKind::Motor => keys::MOTOR,
        CommandKind::Servo => keys::SERVO,
        CommandKind::Arm => keys::ARM,
        CommandKind::EStop => keys::ESTOP,
        CommandKind::Heartbeat => keys::HEARTBEAT,
    }
}

/// The rig's Zenoh side: the session, its command subscribers (feeding `inbox`), the
/// telemetry and status publishers and the liveliness token.
struct Links {
    session: Session,
    inbox: Receiver<Inbound>,
    telemetry: Publisher<'static>,
    echo: Publisher<'static>,
    status: Publisher<'static>,
    _subscribers: Vec<Subscriber<()>>,
    _token: zenoh::liveliness::LivelinessToken,
}

impl Links {
    fn open(zenoh: &ZenohArgs, keys: &RigKeys) -> Result<Self, SessionError> {
        let z = |what: String| move |e: zenoh::Error| SessionError::Zenoh(format!("{what}: {e}"));
        let session = zenoh.open(Role::Listen)?;
        let (tx, inbox) = channel::<Inbound>();
        let mut subscribers = Vec::new();
        for &kind in CommandKind::ALL {
            let tx = tx.clone();
            let key = keys.key(command_key(kind));
            let sub = session
                .declare_subscriber(key.clone())
                .callback(move |sample| {
                    let _ = tx.send((kind, sample.payload().to_bytes().into_owned()));
                })
                .wait()
                .map_err(z(format!("subscribing {key}")))?;
            subscribers.push(sub);
        }
        let telemetry_key = keys.key(keys::TELEMETRY);
        Ok(Self {
            telemetry: publisher::<Telemetry>(&session, telemetry_key.clone(), TELEMETRY_QOS)?,
            echo: publisher::<Telemetry>(&session, telemetry_key, TELEMETRY_ECHO_QOS)?,
            status: publisher::<RigStatus>(&session, keys.key(keys::STATUS), TELEMETRY_QOS)?,
            _token: session
                .liveliness()
                .declare_token(keys.alive_rig())
                .wait()
                .map_err(z("liveliness token".into()))?,
            _subscribers: subscribers,
            inbox,
            session,
        })
    }
}

/// The rig's clock and schedule: ns since start, the next periodic tick.
struct Clock {
    start: Instant,
    period: Duration,
    next_tick: Instant,
    schedule_resets: u32,
    /// When the loop last finished a pass.
    last_pass: Instant,
}

impl Clock {
    fn ns(&self, t: Instant) -> u64 {
        t.duration_since(self.start).as_nanos() as u64
    }

    /// Moves the schedule one period on; re-anchors it when the loop is more than 100
    /// periods late (then true).
    fn advance(&mut self) -> bool {
        self.next_tick += self.period;
        let now = Instant::now();
        if now > self.next_tick + self.period * 100 {
            self.schedule_resets += 1;
            self.next_tick = now + self.period;
            return true;
        }
        false
    }
}

/// Sequence numbers and what the last status reported.
#[derive(Default)]
struct Counters {
    telemetry_seq: u64,
    status_seq: u64,
    last_command_seq: u32,
    /// Safety revision of the last status (None: a status is due).
    published_revision: Option<u64>,
    last_status_ns: u64,
}

/// The virtual rig on a Zenoh session: physics, safety contract, links, clock.
pub struct RigNode {
    rig: VirtualRig,
    safety: Safety,
    dropped: DropCounters,
    info: RigInfo,
    links: Links,
    clock: Clock,
    counters: Counters,
    events: RigEvents,
    /// Rig time up to which the physics has run, ns.
    sim_ns: u64,
    duration: Option<Duration>,
    /// The authorized keys and the last stamp per sender.
    verifier: Verifier,
    /// The replay guard on disk.
    replay: Option<ReplayStore>,
    /// The full key expression of each command kind (what the signatures cover).
    command_keys: [String; 5],
}

impl RigNode {
    /// Checks the configuration, builds the physics and opens the Zenoh side.
    pub fn open(zenoh: &ZenohArgs, cfg: &RigConfig) -> Result<Self, RigError> {
        if !(cfg.telemetry_hz.is_finite() && (1.0..=10_000.0).contains(&cfg.telemetry_hz)) {
            return Err(RigError::InvalidOption {
                name: "rate",
                value: cfg.telemetry_hz,
                allowed: "1 to 10000 Hz",
            });
        }
        let keys = RigKeys::new(&cfg.id)?;
        let rig = VirtualRig::new(cfg.params)?;
        let (replay, guard) = match &cfg.replay_state {
            Some(path) => {
                let (store, guard) = ReplayStore::open(path)?;
                (Some(store), guard)
            }
            None => (None, Default::default()),
        };
        let links = Links::open(zenoh, &keys)?;
        let mut events = RigEvents::start()?;
        events.report(
            0,
            Event::Up {
                telemetry_hz: cfg.telemetry_hz,
            },
        );
        let period = Duration::from_secs_f64(1.0 / cfg.telemetry_hz);
        let start = Instant::now();
        Ok(Self {
            rig,
            safety: Safety::new(cfg.limits, 0),
            dropped: DropCounters::default(),
            info: rig_info(cfg),
            links,
            clock: Clock {
                start,
                period,
                next_tick: start + period,
                schedule_resets: 0,
                last_pass: start,
            },
            counters: Counters::default(),
            events,
            sim_ns: 0,
            duration: cfg.duration,
            verifier: Verifier {
                keys: cfg.keys.clone(),
                guard,
            },
            replay,
            command_keys: CommandKind::ALL
                .iter()
                .map(|&k| keys.key(command_key(k)))
                .collect::<Vec<_>>()
                .try_into()
                .unwrap_or_default(),
        })
    }

    /// Runs until `stop` is set or the duration ends; closes the session.
    pub fn run(mut self, stop: &AtomicBool) -> Result<RigSummary, RigError> {
        while !stop.load(Ordering::Relaxed)
            && self.duration.is_none_or(|d| self.clock.start.elapsed() < d)
        {
            if !self.step()? {
                break;
            }
        }
        let summary = self.summary();
        let _ = self.links.session.close().wait();
        if let Some(store) = self.replay.take() {
            store.close();
        }
        self.events.close(Duration::from_millis(500));
        Ok(summary)
    }

    /// One tick: waits for a command until the next period, then handles it or runs the
    /// period. False when the subscribers are gone.
    pub fn step(&mut self) -> Result<bool, RigError> {
        let timeout = self
            .clock
            .next_tick
            .saturating_duration_since(Instant::now());
        let received = self.links.inbox.recv_timeout(timeout);
        self.excuse_stall();
        match received {
            Ok((kind, bytes)) => self.on_message(kind, &bytes)?,
            Err(RecvTimeoutError::Timeout) => self.on_period()?,
            Err(RecvTimeoutError::Disconnected) => return Ok(false),
        }
        self.clock.last_pass = Instant::now();
        Ok(true)
    }

    /// A pass that comes more than [`STALL`] after the previous one means the rig itself
    /// was not running: that time is not the link's silence.
    fn excuse_stall(&mut self) {
        let gap = self
            .clock
            .last_pass
            .elapsed()
            .saturating_sub(self.clock.period);
        if gap > STALL {
            let excused = self.safety.excuse(gap.as_nanos() as u64);
            let now = self.clock.ns(Instant::now());
            self.events.report(
                now,
                Event::Stalled {
                    stall_ms: gap.as_millis() as u64,
                    excused_ms: excused / 1_000_000,
                },
            );
        }
    }

    /// Advances the physics to rig time `to_ns` under the current set points.
    fn advance_to(&mut self, to_ns: u64) {
        while self.sim_ns < to_ns {
            let step_ns = (to_ns - self.sim_ns).min((PHYSICS_STEP * 1e9) as u64);
            self.rig
                .step(step_ns as f64 * 1e-9, self.safety.setpoints());
            self.sim_ns += step_ns;
        }
    }

    /// A payload on a command key: decode it and hand it to the safety contract. A command
    /// is answered by an echo sample; a heartbeat or a dropped payload runs the watchdog.
    fn on_message(&mut self, kind: CommandKind, bytes: &[u8]) -> Result<(), RigError> {
        let now = self.clock.ns(Instant::now()).max(self.sim_ns);
        self.advance_to(now);
        let key_expr = &self.command_keys[kind as usize];
        let echo = match authenticate(&mut self.verifier, key_expr, kind, bytes) {
            Ok(input) => {
                if let Some(store) = &self.replay {
                    store.save(&self.verifier.guard);
                }
                self.handle(now, input)
            }
            Err(e) => {
                self.drop_payload(kind, bytes.len(), &e);
                false
            }
        };
        if echo {
            self.publish_sample(now, true)?;
        } else {
            self.tick_watchdog(now);
        }
        self.maybe_status(now)
    }

    /// Applies a decoded message; true when it is to be echoed: a command (not a
    /// heartbeat) that was not refused as another controller's or as stale, so that the
    /// echo stream shows the owner's commands only.
    fn handle(&mut self, now: u64, input: Input) -> bool {
        let (kind, seq) = input.kind_seq();
        let (owner, release) = (self.safety.owner(), self.safety.last_release);
        let result = self.safety.handle(now, input);
        if let Err(reason) = result {
            self.events
                .report(now, Event::Refused { kind, seq, reason });
        }
        if self.safety.last_release != release {
            if let Some(r) = self.safety.last_release {
                self.events.report(
                    now,
                    Event::Released {
                        by: r.by,
                        by_owner: r.by_owner,
                    },
                );
            }
        }
        if self.safety.owner() != owner {
            self.events.report(now, Event::Owner(self.safety.owner()));
        }
        let foreign_or_stale = matches!(
            result,
            Err(RejectReason::NotOwner(_) | RejectReason::StaleSeq { .. })
        );
        if matches!(input, Input::Heartbeat(_)) || foreign_or_stale {
            return false;
        }
        self.counters.last_command_seq = seq;
        true
    }

    fn drop_payload(&mut self, kind: CommandKind, len: usize, e: &DropReason) {
        match e {
            DropReason::Decode(d) => self.dropped.count(d),
            DropReason::Auth(a) => self.dropped.count_auth(a),
        }
        self.counters.published_revision = None;
        let now = self.clock.ns(Instant::now());
        self.events.report(
            now,
            Event::Dropped {
                kind,
                len,
                reason: *e,
                total: self.dropped.total(),
            },
        );
    }

    /// The periodic tick: every message already received first, then physics to the
    /// tick's time, the watchdog, a telemetry sample.
    fn on_period(&mut self) -> Result<(), RigError> {
        while let Ok((kind, bytes)) = self.links.inbox.try_recv() {
            self.on_message(kind, &bytes)?;
        }
        let t = self.clock.ns(self.clock.next_tick).max(self.sim_ns);
        self.advance_to(t);
        self.tick_watchdog(t);
        if self.clock.advance() {
            self.events.report(t, Event::FellBehind);
        }
        self.events.flush(t);
        self.publish_sample(t, false)?;
        self.maybe_status(t)
    }

    /// Runs the watchdog at rig time `t_ns` and logs a trip.
    fn tick_watchdog(&mut self, t_ns: u64) {
        let owner = self.safety.owner();
        if self.safety.tick(t_ns) {
            self.events.report(
                t_ns,
                Event::WatchdogTripped {
                    last_contact_ns: self.safety.last_contact_ns(),
                },
            );
            if owner.is_some() {
                self.events.report(t_ns, Event::Owner(None));
            }
        }
    }

    /// Publishes the telemetry sample at rig time `t_ns` (an echo of the last command, or
    /// periodic).
    fn publish_sample(&mut self, t_ns: u64, echo: bool) -> Result<(), RigError> {
        let m = self.rig.measure();
        let sample = Telemetry {
            seq: self.counters.telemetry_seq,
            rig_time_ns: t_ns,
            crank_angle: m.crank_angle as f32,
            crank_rate: m.crank_rate as f32,
            flap_angle: m.flap_angle as f32,
            motor_current: m.motor_current as f32,
            bus_voltage: m.bus_voltage as f32,
            servo_angle: m.servo_angle as f32,
            balance: m.balance.map(|x| x as f32),
            flags: self.flags(&m, echo),
            command_seq: self.counters.last_command_seq,
        };
        let publisher = if echo {
            &self.links.echo
        } else {
            &self.links.telemetry
        };
        put(publisher, &sample)?;
        self.counters.telemetry_seq += 1;
        Ok(())
    }

    /// The telemetry flags of the state now.
    fn flags(&self, m: &Measurements, echo: bool) -> u16 {
        let state = self.safety.state();
        [
            (
                matches!(state, RigState::Armed | RigState::Running),
                flags::ARMED,
            ),
            (state == RigState::Running, flags::RUNNING),
            (state == RigState::EStopped, flags::ESTOP_LATCHED),
            (self.safety.watchdog_tripped(), flags::WATCHDOG_TRIPPED),
            (m.ramping, flags::RAMPING),
            (m.servo_saturated, flags::SERVO_SATURATED),
            (m.current_limited, flags::CURRENT_LIMIT),
            (echo, flags::COMMAND_ECHO),
        ]
        .into_iter()
        .filter(|(on, _)| *on)
        .fold(0, |f, (_, bit)| f | bit)
    }

    /// Publishes a status when something changed or the status period has passed.
    fn maybe_status(&mut self, now_ns: u64) -> Result<(), RigError> {
        let c = &self.counters;
        let changed = c.published_revision != Some(self.safety.revision());
        if !changed && now_ns < c.last_status_ns + STATUS_PERIOD_NS {
            return Ok(());
        }
        put(&self.links.status, &self.status(now_ns))?;
        let c = &mut self.counters;
        c.status_seq += 1;
        c.published_revision = Some(self.safety.revision());
        c.last_status_ns = now_ns;
        Ok(())
    }

    /// The status at rig time `now_ns`.
    fn status(&self, now_ns: u64) -> RigStatus {
        let s = &self.safety;
        RigStatus {
            seq: self.counters.status_seq,
            rig_time_ns: now_ns,
            state: s.state(),
            last_rejection: s.last_rejection,
            accepted: s.accepted,
            rejected: s.rejected,
            dropped: self.dropped,
            sequence_gaps: s.sequence_gaps,
            owner: s.owner(),
            foreign: s.foreign,
            stale_seq: s.stale_seq,
            last_release: s.last_release,
            watchdog_trips: s.watchdog_trips,
            last_contact_ns: s.last_contact_ns(),
            watchdog_ns: s.limits().watchdog_ns,
            info: self.info,
        }
    }

    /// What the run did so far.
    pub fn summary(&self) -> RigSummary {
        RigSummary {
            telemetry: self.counters.telemetry_seq,
            accepted: self.safety.accepted,
            rejected: self.safety.rejected,
            dropped: self.dropped.total(),
            watchdog_trips: self.safety.watchdog_trips,
            schedule_resets: self.clock.schedule_resets,
        }
    }
}

/// The fixed configuration a rig reports in every status.
fn rig_info(cfg: &RigConfig) -> RigInfo {
    RigInfo {
        telemetry_hz: cfg.telemetry_hz as f32,
        wind_speed: cfg.params.wind_speed as f32,
        flap_amplitude: cfg.params.flap_amplitude as f32,
        fold_amplitude: cfg.params.fold_amplitude as f32,
        crank_torque_per_amp: cfg.params.torque_per_amp as f32,
        max_frequency_hz: cfg.limits.max_frequency_hz,
        max_ramp_hz_per_s: cfg.limits.max_ramp_hz_per_s,
        servo_travel: cfg.limits.servo_travel,
    }
}
