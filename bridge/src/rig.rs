//! The virtual rig's I/O loop: Zenoh subscribers feed the safety state machine, the
//! physics advances on the rig's own monotonic clock, telemetry goes out at the rig's rate
//! (plus one echo sample per handled command) and the status on every change and at 10 Hz.
//!
//! The loop never blocks on the network: telemetry and status are published with
//! congestion control Drop, so a frozen subscriber cannot stall the control loop.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::sync::Arc;
use std::time::{Duration, Instant};

use batwing_protocol::{
    decode, encode, flags, keys, ArmCommand, DecodeError, DropCounters, EStop, Heartbeat, Message,
    MotorCommand, RigInfo, RigState, RigStatus, ServoCommand, Telemetry, MAX_MESSAGE_LEN,
};
use zenoh::Wait;

use crate::error::BridgeError;
use crate::rig_sim::{RigParams, VirtualRig};
use crate::safety::{Input, Limits, Safety};
use crate::session::{publisher, RigKeys, Role, ZenohArgs, TELEMETRY_ECHO_QOS, TELEMETRY_QOS};

/// Physics step of the virtual rig, s.
pub const PHYSICS_STEP: f64 = 2.5e-4;

/// Configuration of a virtual rig run.
#[derive(Debug, Clone)]
pub struct RigConfig {
    /// Rig id (key chunk).
    pub id: String,
    /// Telemetry rate, Hz.
    pub rate_hz: f64,
    /// Physical parameters.
    pub params: RigParams,
    /// Safety limits.
    pub limits: Limits,
    /// Stop after this long (None: until `stop`).
    pub duration: Option<Duration>,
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

#[derive(Debug, Clone, Copy)]
enum Kind {
    Motor,
    Servo,
    Arm,
    EStop,
    Heartbeat,
}

fn decode_input(kind: Kind, bytes: &[u8]) -> Result<Input, DecodeError> {
    Ok(match kind {
        Kind::Motor => Input::Motor(decode::<MotorCommand>(bytes)?),
        Kind::Servo => Input::Servo(decode::<ServoCommand>(bytes)?),
        Kind::Arm => Input::Arm(decode::<ArmCommand>(bytes)?),
        Kind::EStop => Input::EStop(decode::<EStop>(bytes)?),
        Kind::Heartbeat => Input::Heartbeat(decode::<Heartbeat>(bytes)?),
    })
}

/// Runs the virtual rig until `stop` is set or the duration ends.
pub fn run_rig(
    zenoh: &ZenohArgs,
    cfg: &RigConfig,
    stop: Arc<AtomicBool>,
) -> Result<RigSummary, BridgeError> {
    if !(cfg.rate_hz.is_finite() && (1.0..=10_000.0).contains(&cfg.rate_hz)) {
        return Err(BridgeError::InvalidOption {
            name: "rate",
            value: cfg.rate_hz,
            allowed: "1 to 10000 Hz",
        });
    }
    let keys = RigKeys::new(&cfg.id)?;
    let mut rig = VirtualRig::new(cfg.params)?;
    let session = zenoh.open(Role::Listen)?;
    let (tx, rx) = channel::<(Kind, Vec<u8>)>();
    let mut subscribers = Vec::new();
    for (kind, suffix) in [
        (Kind::Motor, keys::MOTOR),
        (Kind::Servo, keys::SERVO),
        (Kind::Arm, keys::ARM),
        (Kind::EStop, keys::ESTOP),
        (Kind::Heartbeat, keys::HEARTBEAT),
    ] {
        let tx = tx.clone();
        let key = keys.key(suffix);
        let sub = session
            .declare_subscriber(key.clone())
            .callback(move |sample| {
                let _ = tx.send((kind, sample.payload().to_bytes().into_owned()));
            })
            .wait()
            .map_err(|e| BridgeError::Zenoh(format!("subscribing {key}: {e}")))?;
        subscribers.push(sub);
    }
    let telemetry_pub = publisher::<Telemetry>(&session, keys.key(keys::TELEMETRY), TELEMETRY_QOS)?;
    let echo_pub = publisher::<Telemetry>(&session, keys.key(keys::TELEMETRY), TELEMETRY_ECHO_QOS)?;
    let status_pub = publisher::<RigStatus>(&session, keys.key(keys::STATUS), TELEMETRY_QOS)?;
    let _token = session
        .liveliness()
        .declare_token(keys.alive_rig())
        .wait()
        .map_err(|e| BridgeError::Zenoh(format!("liveliness token: {e}")))?;
    tracing::info!(id = %cfg.id, rate = cfg.rate_hz, "virtual rig up");

    let info = RigInfo {
        telemetry_hz: cfg.rate_hz as f32,
        wind_speed: cfg.params.wind_speed as f32,
        flap_amplitude: cfg.params.flap_amplitude as f32,
        fold_amplitude: cfg.params.fold_amplitude as f32,
        crank_torque_per_amp: cfg.params.torque_per_amp as f32,
        max_frequency_hz: cfg.limits.max_frequency_hz,
        max_ramp_hz_per_s: cfg.limits.max_ramp_hz_per_s,
        servo_travel: cfg.limits.servo_travel,
    };
    let period = Duration::from_secs_f64(1.0 / cfg.rate_hz);
    let start = Instant::now();
    let ns = |t: Instant| t.duration_since(start).as_nanos() as u64;
    let mut safety = Safety::new(cfg.limits, 0);
    let mut dropped = DropCounters::default();
    let mut sim_ns: u64 = 0;
    let mut seq: u64 = 0;
    let mut status_seq: u64 = 0;
    let mut last_command_seq: u32 = 0;
    let mut published_revision = u64::MAX;
    let mut last_status_ns: u64 = 0;
    let mut schedule_resets = 0u32;
    let mut next_tick = start + period;
    let mut buf = [0u8; MAX_MESSAGE_LEN];

    let advance = |rig: &mut VirtualRig, sim_ns: &mut u64, to_ns: u64, safety: &Safety| {
        while *sim_ns < to_ns {
            let step_ns = (to_ns - *sim_ns).min((PHYSICS_STEP * 1e9) as u64);
            rig.step(step_ns as f64 * 1e-9, safety.setpoints());
            *sim_ns += step_ns;
        }
    };

    loop {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        if let Some(d) = cfg.duration {
            if start.elapsed() >= d {
                break;
            }
        }
        let timeout = next_tick.saturating_duration_since(Instant::now());
        let mut echo = false;
        let sample_ns;
        match rx.recv_timeout(timeout) {
            Ok((kind, bytes)) => {
                let now = ns(Instant::now()).max(sim_ns);
                advance(&mut rig, &mut sim_ns, now, &safety);
                match decode_input(kind, &bytes) {
                    Ok(input) => {
                        let (k, s) = input.kind_seq();
                        if let Err(reason) = safety.handle(now, input) {
                            tracing::warn!(?k, seq = s, %reason, "command refused");
                        }
                        if !matches!(input, Input::Heartbeat(_)) {
                            last_command_seq = s;
                            echo = true;
                        }
                    }
                    Err(e) => {
                        dropped.count(&e);
                        published_revision = u64::MAX; // force a status
                        if dropped.total() <= 20 || dropped.total() % 1000 == 0 {
                            tracing::warn!(?kind, len = bytes.len(), reason = %e, total = dropped.total(), "payload dropped");
                        }
                    }
                }
                if !echo {
                    // A heartbeat or a dropped payload: no sample, but the watchdog runs.
                    safety.tick(now);
                    maybe_status(
                        &status_pub,
                        &mut buf,
                        &safety,
                        &dropped,
                        &info,
                        now,
                        &mut status_seq,
                        &mut published_revision,
                        &mut last_status_ns,
                    )?;
                    continue;
                }
                sample_ns = now;
            }
            Err(RecvTimeoutError::Timeout) => {
                let t = ns(next_tick).max(sim_ns);
                advance(&mut rig, &mut sim_ns, t, &safety);
                if safety.tick(t) {
                    tracing::warn!(
                        last_contact_ns = safety.last_contact_ns(),
                        "watchdog tripped: ramping down, servo centred, disarmed"
                    );
                }
                sample_ns = t;
                next_tick += period;
                let now = Instant::now();
                if now > next_tick + period * 100 {
                    schedule_resets += 1;
                    tracing::warn!("rig loop fell behind; re-anchoring its schedule");
                    next_tick = now + period;
                }
            }
            Err(RecvTimeoutError::Disconnected) => break,
        }
        let m = rig.measure();
        let state = safety.state();
        let mut f = 0u16;
        if matches!(state, RigState::Armed | RigState::Running) {
            f |= flags::ARMED;
        }
        if state == RigState::Running {
            f |= flags::RUNNING;
        }
        if state == RigState::EStopped {
            f |= flags::ESTOP_LATCHED;
        }
        if safety.watchdog_tripped() {
            f |= flags::WATCHDOG_TRIPPED;
        }
        if m.ramping {
            f |= flags::RAMPING;
        }
        if m.servo_saturated {
            f |= flags::SERVO_SATURATED;
        }
        if m.current_limited {
            f |= flags::CURRENT_LIMIT;
        }
        if echo {
            f |= flags::COMMAND_ECHO;
        }
        let t = Telemetry {
            seq,
            rig_time_ns: sample_ns,
            crank_angle: m.crank_angle as f32,
            crank_rate: m.crank_rate as f32,
            flap_angle: m.flap_angle as f32,
            motor_current: m.motor_current as f32,
            bus_voltage: m.bus_voltage as f32,
            servo_angle: m.servo_angle as f32,
            balance: m.balance.map(|x| x as f32),
            flags: f,
            command_seq: last_command_seq,
        };
        put(if echo { &echo_pub } else { &telemetry_pub }, &t, &mut buf)?;
        seq += 1;
        maybe_status(
            &status_pub,
            &mut buf,
            &safety,
            &dropped,
            &info,
            sample_ns,
            &mut status_seq,
            &mut published_revision,
            &mut last_status_ns,
        )?;
    }
    drop(subscribers);
    let _ = session.close().wait();
    Ok(RigSummary {
        telemetry: seq,
        accepted: safety.accepted,
        rejected: safety.rejected,
        dropped: dropped.total(),
        watchdog_trips: safety.watchdog_trips,
        schedule_resets,
    })
}

fn put<M: Message>(
    publisher: &zenoh::pubsub::Publisher<'_>,
    msg: &M,
    buf: &mut [u8],
) -> Result<(), BridgeError> {
    let bytes = encode(msg, buf).map_err(|e| BridgeError::Zenoh(format!("encoding: {e}")))?;
    publisher
        .put(bytes.to_vec())
        .wait()
        .map_err(|e| BridgeError::Zenoh(format!("publishing {}: {e}", M::TYPE_NAME)))
}

#[allow(clippy::too_many_arguments)]
fn maybe_status(
    status_pub: &zenoh::pubsub::Publisher<'_>,
    buf: &mut [u8],
    safety: &Safety,
    dropped: &DropCounters,
    info: &RigInfo,
    now_ns: u64,
    status_seq: &mut u64,
    published_revision: &mut u64,
    last_status_ns: &mut u64,
) -> Result<(), BridgeError> {
    if safety.revision() == *published_revision && now_ns < *last_status_ns + 100_000_000 {
        return Ok(());
    }
    let s = RigStatus {
        seq: *status_seq,
        rig_time_ns: now_ns,
        state: safety.state(),
        last_rejection: safety.last_rejection,
        accepted: safety.accepted,
        rejected: safety.rejected,
        dropped: *dropped,
        sequence_gaps: safety.sequence_gaps,
        watchdog_trips: safety.watchdog_trips,
        last_contact_ns: safety.last_contact_ns(),
        watchdog_ns: safety.limits().watchdog_ns,
        info: *info,
    };
    put(status_pub, &s, buf)?;
    *status_seq += 1;
    *published_revision = safety.revision();
    *last_status_ns = now_ns;
    Ok(())
}
