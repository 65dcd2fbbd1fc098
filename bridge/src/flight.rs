//! The flight loop: finds the rig by its liveliness token, arms it, commands the model's
//! trimmed kinematics (one case or a plan over time), sends heartbeats, receives telemetry
//! and compares its wingbeat averages with the model's clamped-body prediction.
//!
//! [`run_bridge`] owns the run: the heartbeat thread, the [`Flight`] and the safe stop
//! afterwards. A [`Flight`] is one pass of the loop per [`Flight::tick`]: command the plan
//! steps that are due, take a telemetry sample, serve local requests, watch the status.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use batwing_model::clamped::ClampedWingbeat;
use batwing_protocol::safety::Limits;
use batwing_protocol::{CommandKind, RejectReason, RigInfo, RigState, RigStatus, Telemetry};
use serde::Serialize;

use crate::client::{LinkCounters, RigClient};
use crate::error::BridgeError;
use crate::local_link::{limits_of, LocalLink, LocalSummary};
use crate::plan::{servo_wave, TrimmedStep};
use crate::watch::{RigEvent, RigWatch, RIG_SILENCE};
use crate::wingbeat::{predict, MeasuredWingbeat, WingbeatAverager};

/// What a bridge run saw, printed as JSON at the end with `--json`.
#[derive(Debug, Clone, Serialize)]
pub struct BridgeSummary {
    /// This bridge's owner id (its Zenoh id in hex), the owner the rig reports while it
    /// flies.
    pub owner: String,
    /// Telemetry link counters.
    pub link: LinkCounters,
    /// Commands the rig accepted (its last status).
    pub rig_accepted: u32,
    /// Commands the rig refused.
    pub rig_rejected: u32,
    /// Payloads the rig dropped.
    pub rig_dropped: u32,
    /// Sequence gaps the rig saw on its command keys.
    pub rig_sequence_gaps: u32,
    /// Watchdog trips.
    pub watchdog_trips: u32,
    /// Completed crank revolutions.
    pub wingbeats: u64,
    /// Last measured wingbeat.
    pub last_wingbeat: Option<MeasuredWingbeat>,
    /// Predicted lift for the last step, N.
    pub predicted_lift: f64,
    /// Predicted thrust, N.
    pub predicted_thrust: f64,
    /// Predicted mean positive power, W.
    pub predicted_power: f64,
    /// State the rig was left in.
    pub final_state: Option<String>,
    /// The iceoryx2 side (None when it is off).
    pub local: Option<LocalSummary>,
}

/// Options of a bridge run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Heartbeat period.
    pub heartbeat: Duration,
    /// How long to wait for the rig.
    pub rig_timeout: Duration,
    /// Stop after this long (None: until `stop`).
    pub duration: Option<Duration>,
    /// Print a live line every this long (None: quiet).
    pub report: Option<Duration>,
    /// Republish on the local machine over iceoryx2 and take local requests (None: off).
    pub local: Option<Arc<LocalLink>>,
}

/// What the flight measured and predicted.
#[derive(Debug, Clone, Copy, Default)]
struct Outcome {
    wingbeats: u64,
    last_wingbeat: Option<MeasuredWingbeat>,
    prediction: Option<ClampedWingbeat>,
}

/// Runs the bridge on `client` until `stop`, the duration, or the rig is lost; then stops
/// the motor and disarms the rig.
pub fn run_bridge(
    client: Arc<RigClient>,
    steps: &[TrimmedStep],
    opts: &RunOptions,
    stop: &AtomicBool,
) -> Result<BridgeSummary, BridgeError> {
    client.wait_for_rig(opts.rig_timeout)?;
    tracing::info!(id = %client.keys().id, "rig found");
    // A rig another bridge flies is refused before this one sends anything, heartbeats
    // included.
    if let Some(s) = client.wait_status(Duration::from_secs(2), |_| true) {
        refuse_foreign(client.as_ref(), &s)?;
    }
    let telemetry = client.take_telemetry().expect("telemetry queue taken once");
    let heartbeats = Heartbeats::start(client.clone(), opts);
    let outcome = Flight::start(&client, &telemetry, steps, opts).and_then(|mut f| {
        f.fly(stop)?;
        Ok(f.outcome)
    });
    let final_state = leave_safe(&client, opts.local.as_deref());
    heartbeats.stop();
    let outcome = outcome?;
    let status = client.status();
    let p = outcome.prediction;
    Ok(BridgeSummary {
        owner: client.owner().to_string(),
        link: client.counters(),
        rig_accepted: status.map_or(0, |s| s.accepted),
        rig_rejected: status.map_or(0, |s| s.rejected),
        rig_dropped: status.map_or(0, |s| s.dropped.total()),
        rig_sequence_gaps: status.map_or(0, |s| s.sequence_gaps),
        watchdog_trips: status.map_or(0, |s| s.watchdog_trips),
        wingbeats: outcome.wingbeats,
        last_wingbeat: outcome.last_wingbeat,
        predicted_lift: p.map_or(f64::NAN, |p| p.mean_balance_z),
        predicted_thrust: p.map_or(f64::NAN, |p| p.mean_balance_x),
        predicted_power: p.map_or(f64::NAN, |p| p.mean_positive_power),
        final_state,
        local: opts.local.as_ref().map(|l| l.summary()),
    })
}

/// The rig's owner when it is another controller: [`BridgeError::Owned`].
fn refuse_foreign(client: &RigClient, status: &RigStatus) -> Result<(), BridgeError> {
    match status.owner {
        Some(owner) if owner != client.owner() => Err(BridgeError::Owned {
            id: client.keys().id.clone(),
            owner,
        }),
        _ => Ok(()),
    }
}

/// Stops the motor and disarms the rig, whatever happened, when it is this bridge's (its
/// owner, or free after this bridge armed it); a rig another controller owns is left as it
/// is. Returns the state it was left in.
fn leave_safe(client: &RigClient, local: Option<&LocalLink>) -> Option<String> {
    let status = client.status();
    let ours = status.map_or(client.arm_sent(), |s| match s.owner {
        Some(owner) => owner == client.owner(),
        None => client.arm_sent(),
    });
    if !ours {
        tracing::info!("the rig is not this bridge's; leaving it as it is");
        return status.map(|s| format!("{:?}", s.state));
    }
    let r = client.motor(0.0, 20.0, true);
    if let Some(l) = local {
        l.motor_sent(0.0, 20.0, true, &r);
    }
    let r = client.arm(false);
    if let Some(l) = local {
        l.arm_sent(false, &r);
    }
    wait_state(client, RigState::Disarmed, Duration::from_secs(1))
        .or_else(|| client.status())
        .map(|s| format!("{:?}", s.state))
}

/// Waits up to `timeout` for a status in `state`; gives up early when the rig's token is
/// gone, it has been silent (no telemetry, no status) for [`RIG_SILENCE`], or its e-stop is
/// latched (only a reset leaves EStopped), so that the clean-up after a lost or e-stopped
/// rig does not wait for an answer that cannot come.
fn wait_state(client: &RigClient, state: RigState, timeout: Duration) -> Option<RigStatus> {
    let deadline = Instant::now() + timeout;
    let heard = |c: &RigClient| (c.counters().received, c.status().map(|s| s.seq));
    let (mut last, mut last_at) = (heard(client), Instant::now());
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        if let Some(s) =
            client.wait_status(left.min(Duration::from_millis(50)), |s| s.state == state)
        {
            return Some(s);
        }
        let now = heard(client);
        if now != last {
            (last, last_at) = (now, Instant::now());
        }
        let latched = client
            .status()
            .is_some_and(|s| s.state == RigState::EStopped && state != RigState::EStopped);
        if left.is_zero() || latched || !client.rig_alive() || last_at.elapsed() > RIG_SILENCE {
            return None;
        }
    }
}

/// A heartbeat later than its period by this much is reported (half the rig's default
/// watchdog time): it tells a starved bridge from a stalled link when the watchdog trips.
const HEARTBEAT_LATE: Duration = Duration::from_millis(50);

/// Heartbeats from their own thread, so that a slow display never starves the watchdog.
struct Heartbeats {
    stop: Arc<AtomicBool>,
    thread: JoinHandle<()>,
}

impl Heartbeats {
    fn start(client: Arc<RigClient>, opts: &RunOptions) -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let (s, period, local) = (stop.clone(), opts.heartbeat, opts.local.clone());
        let thread = std::thread::spawn(move || {
            let t0 = Instant::now();
            let mut last: Option<Instant> = None;
            while !s.load(Ordering::Relaxed) {
                let now = Instant::now();
                if let Some(late) = last.map(|l| now.duration_since(l).saturating_sub(period)) {
                    if late > HEARTBEAT_LATE {
                        tracing::warn!(
                            late_ms = late.as_millis() as u64,
                            "the heartbeat thread ran late (this machine is overloaded): the rig's watchdog may trip"
                        );
                    }
                }
                last = Some(now);
                let t = t0.elapsed().as_nanos() as u64;
                let r = client.heartbeat(t);
                if let Some(l) = &local {
                    l.heartbeat_sent(t, &r);
                }
                if let Err(e) = r {
                    tracing::warn!(%e, "heartbeat failed");
                }
                std::thread::sleep(period);
            }
        });
        Self { stop, thread }
    }

    fn stop(self) {
        self.stop.store(true, Ordering::Relaxed);
        let _ = self.thread.join();
    }
}

/// One flight: the armed rig, the plan, and what has been measured.
pub struct Flight<'a> {
    client: &'a RigClient,
    telemetry: &'a Receiver<(Instant, Telemetry)>,
    steps: &'a [TrimmedStep],
    opts: &'a RunOptions,
    info: RigInfo,
    limits: Limits,
    /// The status the rig had when the flight started.
    initial: RigStatus,
    t0: Instant,
    next_step: usize,
    averager: WingbeatAverager,
    outcome: Outcome,
    last_report: Instant,
    last_rejection: Option<batwing_protocol::Rejection>,
    /// The last revolution measured while the rig was running (None once it stops).
    fresh_wingbeat: Option<MeasuredWingbeat>,
}

impl<'a> Flight<'a> {
    /// Reads the rig's status, refuses a latched e-stop or a rig another controller owns,
    /// arms the rig and waits until it is Armed by this bridge.
    pub fn start(
        client: &'a RigClient,
        telemetry: &'a Receiver<(Instant, Telemetry)>,
        steps: &'a [TrimmedStep],
        opts: &'a RunOptions,
    ) -> Result<Self, BridgeError> {
        let status = client
            .wait_status(Duration::from_secs(2), |_| true)
            .ok_or_else(|| BridgeError::RigNotFound(client.keys().id.clone()))?;
        if status.state == RigState::EStopped {
            return Err(BridgeError::Refused(
                "the rig's e-stop is latched; reset it first (batwing bridge estop --reset)".into(),
            ));
        }
        refuse_foreign(client, &status)?;
        let local = opts.local.as_deref();
        if let Some(l) = local {
            l.status(&status);
        }
        let r = client.arm(true);
        if let Some(l) = local {
            l.arm_sent(true, &r);
        }
        let seq = r?;
        let me = client.owner();
        let refused = |s: &RigStatus| {
            s.last_rejection
                .filter(|r| r.kind == CommandKind::Arm && r.seq == seq)
                .filter(|_| s.last_rejection != status.last_rejection)
        };
        let answer = client.wait_status(Duration::from_secs(2), |s| {
            (s.state == RigState::Armed && s.owner == Some(me)) || refused(s).is_some()
        });
        match answer.as_ref().and_then(refused).map(|r| r.reason) {
            Some(RejectReason::NotOwner(owner)) => {
                return Err(BridgeError::Owned {
                    id: client.keys().id.clone(),
                    owner,
                })
            }
            Some(reason) => return Err(BridgeError::Refused(format!("arming: {reason}"))),
            None if answer.is_none() => {
                return Err(BridgeError::Refused(format!(
                    "arming: no answer within 2 s (last refusal: {:?})",
                    client.status().and_then(|s| s.last_rejection)
                )))
            }
            None => {}
        }
        tracing::info!("rig armed");
        Ok(Self {
            client,
            telemetry,
            steps,
            opts,
            info: status.info,
            limits: limits_of(&status.info),
            initial: status,
            t0: Instant::now(),
            next_step: 0,
            averager: WingbeatAverager::new(status.info.crank_torque_per_amp as f64),
            outcome: Outcome::default(),
            last_report: Instant::now(),
            last_rejection: status.last_rejection,
            fresh_wingbeat: None,
        })
    }

    /// Flies until `stop` or the duration; ends at once with a [`RigEvent`] when the rig
    /// does something this bridge did not command (a disarm, an e-stop, a watchdog trip, a
    /// command from elsewhere) or is lost.
    pub fn fly(&mut self, stop: &AtomicBool) -> Result<(), BridgeError> {
        let mut watch = RigWatch::new(&self.client.keys().id, &self.initial);
        while !stop.load(Ordering::Relaxed)
            && self.opts.duration.is_none_or(|d| self.t0.elapsed() < d)
        {
            if !self.tick(&mut watch)? {
                break;
            }
        }
        Ok(())
    }

    /// One pass of the loop; false when the telemetry queue has closed.
    fn tick(&mut self, watch: &mut RigWatch) -> Result<bool, BridgeError> {
        let explain = |w: &RigWatch, e: RigEvent| BridgeError::Rig(w.explain(e));
        watch
            .contact(self.client.rig_alive())
            .map_err(|e| explain(watch, e))?;
        self.command_due_steps()?;
        let open = self.receive(watch).map_err(|e| explain(watch, e))?;
        self.watch_status(watch).map_err(|e| explain(watch, e))?;
        if let Some(l) = self.local() {
            // Local requests only while the bridge flies the rig (armed), through the
            // same validation the rig applies.
            l.serve(self.client, &self.limits);
        }
        self.report(watch.running());
        Ok(open)
    }

    fn local(&self) -> Option<&'a LocalLink> {
        self.opts.local.as_deref()
    }

    /// Sends the servo and motor commands of every plan step whose time has come.
    fn command_due_steps(&mut self) -> Result<(), BridgeError> {
        let elapsed = self.t0.elapsed().as_secs_f64();
        while let Some(s) = self
            .steps
            .get(self.next_step)
            .filter(|s| elapsed >= s.step.at)
        {
            self.warn_on_mismatch(s);
            let wave = servo_wave(&s.command);
            let r = self.client.servo(wave);
            if let Some(l) = self.local() {
                l.servo_sent(&wave, &r);
            }
            r?;
            let (hz, ramp) = (s.frequency_hz as f32, s.step.ramp as f32);
            let r = self.client.motor(hz, ramp, false);
            if let Some(l) = self.local() {
                l.motor_sent(hz, ramp, false, &r);
            }
            r?;
            self.outcome.prediction = Some(predict(self.info.wind_speed as f64, &s.command)?);
            tracing::info!(
                f = s.frequency_hz,
                theta_p = s.pitch_phase,
                theta_o = s.pitch_offset,
                "step {} commanded",
                self.next_step
            );
            self.next_step += 1;
        }
        Ok(())
    }

    /// Warns when the rig's fixed fold or wind differ from the step's trim.
    fn warn_on_mismatch(&self, s: &TrimmedStep) {
        let wind = self.info.wind_speed as f64;
        if (s.step.fold.to_radians() - self.info.fold_amplitude as f64).abs() > 1e-3 {
            tracing::warn!(
                plan_fold_deg = s.step.fold,
                rig_fold_deg = (self.info.fold_amplitude as f64).to_degrees(),
                "the rig's passive fold differs from the plan's"
            );
        }
        if (s.step.speed - wind).abs() > 1e-6 {
            tracing::warn!(
                speed = s.step.speed,
                wind,
                "tunnel wind differs from the trim speed; predicting at the wind speed"
            );
        }
    }

    /// Takes every queued telemetry sample (waits up to 20 ms for the first) and has the
    /// watch judge each; false when the queue has closed.
    fn receive(&mut self, watch: &mut RigWatch) -> Result<bool, RigEvent> {
        let first = match self.telemetry.recv_timeout(Duration::from_millis(20)) {
            Ok(s) => s,
            Err(RecvTimeoutError::Timeout) => return Ok(true),
            Err(RecvTimeoutError::Disconnected) => return Ok(false),
        };
        let mut next = Some(first);
        while let Some((at, t)) = next {
            if let Some(l) = self.local() {
                l.telemetry(&t);
            }
            watch.telemetry(at, &t, self.client.commands_sent())?;
            if let Some(c) = self.averager.push(&t) {
                self.outcome.wingbeats += 1;
                self.outcome.last_wingbeat = Some(c);
                self.fresh_wingbeat = watch.running().then_some(c);
            }
            if !watch.running() {
                self.fresh_wingbeat = None;
            }
            next = self.telemetry.try_recv().ok();
        }
        Ok(true)
    }

    /// Republishes the latest status, prints new refusals, and has the watch judge it.
    fn watch_status(&mut self, watch: &mut RigWatch) -> Result<(), RigEvent> {
        let Some(s) = self.client.status() else {
            return Ok(());
        };
        if let Some(l) = self.local() {
            l.status(&s);
        }
        if s.last_rejection != self.last_rejection {
            match s.last_rejection {
                Some(r) if r.by == self.client.owner() => {
                    eprintln!("rig refused {:?} #{}: {}", r.kind, r.seq, r.reason);
                }
                Some(r) => eprintln!(
                    "rig refused another controller's {:?} #{} (key {}): {}",
                    r.kind, r.seq, r.by, r.reason
                ),
                None => {}
            }
            self.last_rejection = s.last_rejection;
        }
        watch.status(&s)
    }

    /// Prints the live line when one is due: the measured figures only while the rig runs
    /// and a crank revolution has completed since it started running, never stale ones.
    fn report(&mut self, running: bool) {
        let Some(period) = self.opts.report else {
            return;
        };
        if self.last_report.elapsed() < period {
            return;
        }
        self.last_report = Instant::now();
        let l = self.client.counters();
        let st = self.client.status();
        let (Some(c), true) = (self.fresh_wingbeat, running) else {
            eprintln!(
                "{:>6.1}s no figures: rig {} | rx {} gaps {} dropped {} | rejected {}",
                self.t0.elapsed().as_secs_f64(),
                st.map_or("without status".into(), |s| format!("{:?}", s.state)),
                l.received,
                l.gaps,
                l.dropped_total(),
                st.map_or(0, |s| s.rejected),
            );
            return;
        };
        let p = self.outcome.prediction;
        let model = |f: fn(&ClampedWingbeat) -> f64| p.as_ref().map_or(f64::NAN, f);
        eprintln!(
            "{:>6.1}s f {:5.2} Hz | lift {:+.4} N (model {:+.4}) | thrust {:+.4} N (model {:+.4}) | power {:.3} W (model {:.3}) | rx {} gaps {} dropped {} | rejected {} | {:?}",
            self.t0.elapsed().as_secs_f64(),
            c.frequency_hz,
            c.mean_lift,
            model(|p| p.mean_balance_z),
            c.mean_thrust,
            model(|p| p.mean_balance_x),
            c.mean_positive_power,
            model(|p| p.mean_positive_power),
            l.received,
            l.gaps,
            l.dropped_total(),
            st.map_or(0, |s| s.rejected),
            st.map(|s| s.state),
        );
    }
}
