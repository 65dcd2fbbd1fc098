//! The bridge loop: finds the rig by its liveliness token, arms it, commands the model's
//! trimmed kinematics (one case or a plan over time), sends heartbeats, receives telemetry
//! and compares its cycle averages with the model's clamped-body prediction.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use batwing_model::clamped::{cycle_average, ClampedCycle, Mount};
use batwing_model::trim::{trim, TrimCase};
use batwing_model::{Params, WingBody, WingCommand};
use batwing_protocol::{RigState, RigStatus, Telemetry};
use serde::{Deserialize, Serialize};

use crate::client::{LinkStats, RigClient};
use crate::error::BridgeError;
use crate::local::{limits_of, LocalLink, LocalSummary};
use crate::safety::ServoWave;

/// One step of a plan: from `at` seconds on, fly the trim of (speed, twist, fold).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanStep {
    /// Start of the step, s from the start of the run.
    pub at: f64,
    /// Flight speed of the trim, m/s.
    pub speed: f64,
    /// Twist ratio ξ.
    pub twist: f64,
    /// Fold amplitude Σ, degrees.
    pub fold: f64,
    /// Motor ramp to the step's frequency, Hz/s.
    #[serde(default = "default_ramp")]
    pub ramp: f64,
}

fn default_ramp() -> f64 {
    10.0
}

/// A schedule of kinematics over time (TOML: `[[step]]` tables).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The steps, in time order.
    pub step: Vec<PlanStep>,
}

impl Plan {
    /// One step at t = 0.
    pub fn single(speed: f64, twist: f64, fold_deg: f64, ramp: f64) -> Self {
        Self {
            step: vec![PlanStep {
                at: 0.0,
                speed,
                twist,
                fold: fold_deg,
                ramp,
            }],
        }
    }

    /// Reads a TOML plan.
    pub fn from_file(path: &Path) -> Result<Self, BridgeError> {
        let err = |m: String| BridgeError::Plan {
            path: path.display().to_string(),
            message: m,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        let mut plan: Plan = toml::from_str(&text).map_err(|e| err(e.to_string()))?;
        if plan.step.is_empty() {
            return Err(err("no [[step]]".into()));
        }
        plan.step.sort_by(|a, b| a.at.total_cmp(&b.at));
        Ok(plan)
    }
}

/// A plan step with its trimmed command and prediction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrimmedStep {
    /// The step.
    pub step: PlanStep,
    /// The trimmed command.
    #[serde(skip)]
    pub command: WingCommand,
    /// Flapping frequency of the trim, Hz.
    pub frequency_hz: f64,
    /// Pitch phase Θ_p, rad.
    pub pitch_phase: f64,
    /// Pitch offset Θ_o, rad.
    pub pitch_offset: f64,
}

/// Trims every step of a plan with the default model parameters.
pub fn trim_plan(plan: &Plan) -> Result<Vec<TrimmedStep>, BridgeError> {
    let params = Params::default();
    plan.step
        .iter()
        .map(|s| {
            let r = trim(
                &params,
                &TrimCase::level(s.speed, s.twist, s.fold.to_radians()),
            )?;
            let cmd = r.command().ok_or(BridgeError::NoTrim {
                speed: s.speed,
                twist: s.twist,
                fold_deg: s.fold,
            })?;
            Ok(TrimmedStep {
                step: *s,
                command: cmd,
                frequency_hz: cmd.frequency_hz,
                pitch_phase: cmd.pitch_phase,
                pitch_offset: cmd.pitch_offset,
            })
        })
        .collect()
}

/// The servo waveform of a trimmed command (root pitch amplitude from the model's Θ_r).
pub fn servo_wave(cmd: &WingCommand) -> ServoWave {
    ServoWave {
        amplitude: Params::default().pitch_amplitude as f32,
        phase: cmd.pitch_phase as f32,
        offset: cmd.pitch_offset as f32,
        twist_ratio: cmd.twist_ratio as f32,
    }
}

/// Cycle averages measured from telemetry over one crank revolution.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct MeasuredCycle {
    /// Flapping frequency, Hz (mean crank rate over the revolution / 2π).
    pub frequency_hz: f64,
    /// Mean balance force along X (thrust), N.
    pub mean_thrust: f64,
    /// Mean balance force along Z (lift), N.
    pub mean_lift: f64,
    /// Mean positive shaft power (crank torque × rate, clamped at 0), W.
    pub mean_positive_power: f64,
}

/// Splits telemetry into crank revolutions (at the wrap of the crank phase) and averages
/// each, weighting every sample by the time to the next one.
#[derive(Debug, Clone, Default)]
pub struct CycleAverager {
    torque_per_amp: f64,
    start_ns: Option<u64>,
    last: Option<Telemetry>,
    acc: [f64; 4],
    dur: f64,
}

impl CycleAverager {
    /// An averager for a rig with `torque_per_amp` N m/A at the crank.
    pub fn new(torque_per_amp: f64) -> Self {
        Self {
            torque_per_amp,
            ..Self::default()
        }
    }

    /// Adds a sample; returns the averages when it closes a revolution.
    pub fn push(&mut self, t: &Telemetry) -> Option<MeasuredCycle> {
        let mut out = None;
        if let Some(prev) = self.last {
            if t.rig_time_ns <= prev.rig_time_ns {
                return None;
            }
            let dt = (t.rig_time_ns - prev.rig_time_ns) as f64 * 1e-9;
            let p =
                (prev.motor_current as f64 * self.torque_per_amp * prev.crank_rate as f64).max(0.0);
            self.acc[0] += prev.balance[0] as f64 * dt;
            self.acc[1] += prev.balance[2] as f64 * dt;
            self.acc[2] += p * dt;
            self.acc[3] += prev.crank_rate as f64 * dt;
            self.dur += dt;
            let wrapped =
                prev.crank_rate > 0.0 && t.crank_angle < prev.crank_angle - std::f32::consts::PI;
            if wrapped {
                if self.start_ns.is_some() && self.dur > 0.0 {
                    out = Some(MeasuredCycle {
                        frequency_hz: self.acc[3] / self.dur / std::f64::consts::TAU,
                        mean_thrust: self.acc[0] / self.dur,
                        mean_lift: self.acc[1] / self.dur,
                        mean_positive_power: self.acc[2] / self.dur,
                    });
                }
                self.start_ns = Some(t.rig_time_ns);
                self.acc = [0.0; 4];
                self.dur = 0.0;
            }
        }
        self.last = Some(*t);
        out
    }
}

/// What a bridge run saw, printed as JSON at the end with `--json`.
#[derive(Debug, Clone, Serialize)]
pub struct BridgeSummary {
    /// Telemetry link counters.
    pub link: LinkStats,
    /// Last rig status.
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
    pub cycles: u64,
    /// Last measured cycle.
    pub last_cycle: Option<MeasuredCycle>,
    /// Prediction for the last step.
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

fn predict(wind: f64, cmd: &WingCommand) -> Result<ClampedCycle, BridgeError> {
    let model = WingBody::new(Params::default());
    Ok(cycle_average(
        &model,
        &Mount {
            wind_speed: wind,
            pitch: 0.0,
        },
        cmd,
        256,
    )?)
}

fn wait_state(client: &RigClient, state: RigState, timeout: Duration) -> Option<RigStatus> {
    client.wait_status(timeout, |s| s.state == state)
}

/// Runs the bridge on `client` until `stop`, the duration, or the rig is lost; then stops
/// the motor and disarms the rig.
pub fn run_bridge(
    client: Arc<RigClient>,
    steps: &[TrimmedStep],
    opts: &RunOptions,
    stop: Arc<AtomicBool>,
) -> Result<BridgeSummary, BridgeError> {
    let id = client.keys().id.clone();
    client.wait_for_rig(opts.rig_timeout)?;
    tracing::info!(%id, "rig found");
    let telemetry = client.take_telemetry().expect("telemetry queue taken once");
    // Heartbeats from their own thread, so that a slow display never starves the watchdog.
    let hb_stop = Arc::new(AtomicBool::new(false));
    let hb = {
        let (client, hb_stop, period) = (client.clone(), hb_stop.clone(), opts.heartbeat);
        let local = opts.local.clone();
        std::thread::spawn(move || {
            let t0 = Instant::now();
            while !hb_stop.load(Ordering::Relaxed) {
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
        })
    };
    let result = drive(&client, &telemetry, steps, opts, &stop);
    // Leave the rig safe whatever happened: stop the motor, disarm.
    let r = client.motor(0.0, 20.0, true);
    if let Some(l) = &opts.local {
        l.motor_sent(0.0, 20.0, true, &r);
    }
    let r = client.arm(false);
    if let Some(l) = &opts.local {
        l.arm_sent(false, &r);
    }
    let final_state = wait_state(&client, RigState::Disarmed, Duration::from_secs(1))
        .or_else(|| client.status())
        .map(|s| format!("{:?}", s.state));
    hb_stop.store(true, Ordering::Relaxed);
    let _ = hb.join();
    let mut summary = result?;
    summary.final_state = final_state;
    if let Some(s) = client.status() {
        summary.rig_accepted = s.accepted;
        summary.rig_rejected = s.rejected;
        summary.rig_dropped = s.dropped.total();
        summary.rig_sequence_gaps = s.sequence_gaps;
        summary.watchdog_trips = s.watchdog_trips;
    }
    summary.link = client.stats();
    summary.local = opts.local.as_ref().map(|l| l.summary());
    Ok(summary)
}

fn drive(
    client: &RigClient,
    telemetry: &std::sync::mpsc::Receiver<(Instant, Telemetry)>,
    steps: &[TrimmedStep],
    opts: &RunOptions,
    stop: &AtomicBool,
) -> Result<BridgeSummary, BridgeError> {
    let status = client
        .wait_status(Duration::from_secs(2), |_| true)
        .ok_or_else(|| BridgeError::RigNotFound(client.keys().id.clone()))?;
    if status.state == RigState::EStopped {
        return Err(BridgeError::Refused(
            "the rig's e-stop is latched; reset it first (batwing bridge estop --reset)".into(),
        ));
    }
    let info = status.info;
    let local = opts.local.as_deref();
    let limits = limits_of(&info);
    if let Some(l) = local {
        l.status(&status);
    }
    let r = client.arm(true);
    if let Some(l) = local {
        l.arm_sent(true, &r);
    }
    r?;
    if wait_state(client, RigState::Armed, Duration::from_secs(2)).is_none() {
        return Err(BridgeError::Refused(format!(
            "arming: {:?}",
            client.status().and_then(|s| s.last_rejection)
        )));
    }
    tracing::info!("rig armed");
    let wind = info.wind_speed as f64;
    let t0 = Instant::now();
    let mut next_step = 0usize;
    let mut prediction = None;
    let mut averager = CycleAverager::new(info.crank_torque_per_amp as f64);
    let mut cycles = 0u64;
    let mut last_cycle = None;
    let mut last_report = Instant::now();
    let mut last_rejection = status.last_rejection;
    loop {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        let elapsed = t0.elapsed();
        if opts.duration.is_some_and(|d| elapsed >= d) {
            break;
        }
        if !client.rig_alive() {
            return Err(BridgeError::RigLost(client.keys().id.clone()));
        }
        while next_step < steps.len() && elapsed.as_secs_f64() >= steps[next_step].step.at {
            let s = &steps[next_step];
            if (s.step.fold.to_radians() - info.fold_amplitude as f64).abs() > 1e-3 {
                tracing::warn!(
                    plan_fold_deg = s.step.fold,
                    rig_fold_deg = (info.fold_amplitude as f64).to_degrees(),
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
            let wave = servo_wave(&s.command);
            let r = client.servo(wave);
            if let Some(l) = local {
                l.servo_sent(&wave, &r);
            }
            r?;
            let (hz, ramp) = (s.frequency_hz as f32, s.step.ramp as f32);
            let r = client.motor(hz, ramp, false);
            if let Some(l) = local {
                l.motor_sent(hz, ramp, false, &r);
            }
            r?;
            prediction = Some(predict(wind, &s.command)?);
            tracing::info!(
                f = s.frequency_hz,
                theta_p = s.pitch_phase,
                theta_o = s.pitch_offset,
                "step {next_step} commanded"
            );
            next_step += 1;
        }
        match telemetry.recv_timeout(Duration::from_millis(20)) {
            Ok((_, t)) => {
                if let Some(l) = local {
                    l.telemetry(&t);
                }
                if let Some(c) = averager.push(&t) {
                    cycles += 1;
                    last_cycle = Some(c);
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(_) => break,
        }
        if let Some(l) = local {
            // Local requests only while the bridge flies the rig (armed), through the
            // same validation the rig applies.
            l.serve(client, &limits);
        }
        if let Some(s) = client.status() {
            if let Some(l) = local {
                l.status(&s);
            }
            if s.last_rejection != last_rejection {
                if let Some(r) = s.last_rejection {
                    eprintln!("rig refused {:?} #{}: {}", r.kind, r.seq, r.reason);
                }
                last_rejection = s.last_rejection;
            }
            if s.state == RigState::EStopped {
                return Err(BridgeError::Refused("e-stop pressed".into()));
            }
            if s.state == RigState::Disarmed && s.watchdog_trips > status.watchdog_trips {
                return Err(BridgeError::Refused("the rig's watchdog tripped".into()));
            }
        }
        if let Some(period) = opts.report {
            if last_report.elapsed() >= period {
                last_report = Instant::now();
                let l = client.stats();
                let st = client.status();
                let (c, p) = (last_cycle.unwrap_or_default(), prediction);
                eprintln!(
                    "{:>6.1}s f {:5.2} Hz | lift {:+.4} N (model {:+.4}) | thrust {:+.4} N (model {:+.4}) | power {:.3} W (model {:.3}) | rx {} gaps {} dropped {} | rejected {} | {:?}",
                    elapsed.as_secs_f64(),
                    c.frequency_hz,
                    c.mean_lift,
                    p.map_or(f64::NAN, |p| p.mean_balance_z),
                    c.mean_thrust,
                    p.map_or(f64::NAN, |p| p.mean_balance_x),
                    c.mean_positive_power,
                    p.map_or(f64::NAN, |p| p.mean_positive_power),
                    l.received,
                    l.gaps,
                    l.dropped_malformed + l.dropped_wrong_version + l.dropped_trailing + l.dropped_empty,
                    st.map_or(0, |s| s.rejected),
                    st.map(|s| s.state),
                );
            }
        }
    }
    Ok(BridgeSummary {
        link: LinkStats::default(),
        rig_accepted: 0,
        rig_rejected: 0,
        rig_dropped: 0,
        rig_sequence_gaps: 0,
        watchdog_trips: 0,
        cycles,
        last_cycle,
        predicted_lift: prediction.map_or(f64::NAN, |p| p.mean_balance_z),
        predicted_thrust: prediction.map_or(f64::NAN, |p| p.mean_balance_x),
        predicted_power: prediction.map_or(f64::NAN, |p| p.mean_positive_power),
        final_state: None,
        local: None,
    })
}
