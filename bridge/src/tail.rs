//! The tail: decodes everything published under a rig's keys and prints it, as text or
//! as one JSON object per sample.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::channel;
use std::time::{Duration, Instant};

use batwing_local::TelemetryJson;

use batwing_protocol::{
    decode, decode_command, keys, ArmCommand, DecodeError, EStop, Heartbeat, MotorCommand,
    RigStatus, ServoCommand, Telemetry, KEY_ROOT,
};
use zenoh::Wait;

use batwing_session::{RigKeys, Role, ZenohArgs};

use crate::error::BridgeError;

/// One decoded sample of any type.
#[derive(Debug, Clone, serde::Serialize)]
#[serde(tag = "type", content = "message", rename_all = "snake_case")]
pub enum AnyMessage {
    /// Telemetry.
    Telemetry(Telemetry),
    /// Telemetry in its JSON form (what `--json` prints).
    #[serde(rename = "telemetry")]
    TelemetryJson(TelemetryJson),
    /// Status.
    Status(RigStatus),
    /// Motor command.
    Motor(MotorCommand),
    /// Servo command.
    Servo(ServoCommand),
    /// Arm command.
    Arm(ArmCommand),
    /// E-stop.
    Estop(EStop),
    /// Heartbeat.
    Heartbeat(Heartbeat),
}

/// Decodes a payload by the last chunks of its key; None for keys that are not ours.
pub fn decode_by_key(key: &str, bytes: &[u8]) -> Option<Result<AnyMessage, DecodeError>> {
    let rest = key.strip_prefix(KEY_ROOT)?.strip_prefix('/')?;
    let (_, suffix) = rest.split_once('/')?;
    Some(match suffix {
        keys::TELEMETRY => decode(bytes).map(AnyMessage::Telemetry),
        keys::STATUS => decode(bytes).map(AnyMessage::Status),
        // Commands decode signed or not; the tail shows them, it does not judge signatures.
        keys::MOTOR => decode_command(bytes).map(|f| AnyMessage::Motor(f.msg)),
        keys::SERVO => decode_command(bytes).map(|f| AnyMessage::Servo(f.msg)),
        keys::ARM => decode_command(bytes).map(|f| AnyMessage::Arm(f.msg)),
        keys::ESTOP => decode_command(bytes).map(|f| AnyMessage::Estop(f.msg)),
        keys::HEARTBEAT => decode_command(bytes).map(|f| AnyMessage::Heartbeat(f.msg)),
        _ => return None,
    })
}

/// Options of a tail.
#[derive(Debug, Clone)]
pub struct TailOptions {
    /// Rig id, or `*` for every rig.
    pub id: String,
    /// One JSON object per sample on stdout.
    pub json: bool,
    /// Stop after this many telemetry samples.
    pub count: Option<u64>,
    /// Stop after this long.
    pub duration: Option<Duration>,
}

/// Runs the tail until `stop`, the count or the duration.
pub fn run_tail(
    zenoh: &ZenohArgs,
    opts: &TailOptions,
    stop: &AtomicBool,
) -> Result<(), BridgeError> {
    if opts.id != "*" {
        RigKeys::new(&opts.id)?;
    }
    let session = zenoh.open(Role::Connect)?;
    let (tx, rx) = channel::<(String, String, Vec<u8>)>();
    let selector = format!("{KEY_ROOT}/{}/**", opts.id);
    let _sub = session
        .declare_subscriber(selector.clone())
        .callback(move |s| {
            let _ = tx.send((
                s.key_expr().to_string(),
                s.encoding().to_string(),
                s.payload().to_bytes().into_owned(),
            ));
        })
        .wait()
        .map_err(|e| {
            batwing_session::SessionError::Zenoh(format!("subscribing {selector}: {e}"))
        })?;
    let start = Instant::now();
    let mut printer = Printer {
        json: opts.json,
        telemetry: 0,
        last_line: Instant::now() - Duration::from_secs(1),
    };
    let mut out = std::io::stdout().lock();
    while !stop.load(Ordering::Relaxed) && opts.duration.is_none_or(|d| start.elapsed() < d) {
        let Ok((key, encoding, bytes)) = rx.recv_timeout(Duration::from_millis(50)) else {
            continue;
        };
        let Some(line) = printer.line(&key, &encoding, &bytes) else {
            continue;
        };
        // A closed pipe (`tail --json | head`) ends the tail; it is not an error.
        if writeln!(out, "{line}").is_err() {
            break;
        }
        if opts.count.is_some_and(|c| printer.telemetry >= c) {
            break;
        }
    }
    let _ = out.flush();
    let _ = session.close().wait();
    Ok(())
}

/// Turns samples into lines: every one as JSON, or as text with telemetry at most 10 a
/// second.
struct Printer {
    json: bool,
    /// Telemetry samples decoded so far.
    telemetry: u64,
    last_line: Instant,
}

impl Printer {
    /// The line to print for a sample on `key`, if any.
    fn line(&mut self, key: &str, encoding: &str, bytes: &[u8]) -> Option<String> {
        let msg = match decode_by_key(key, bytes)? {
            Err(e) => {
                tracing::warn!(%key, %encoding, reason = %e, "payload dropped");
                let v = serde_json::json!({"key": key, "type": "dropped", "reason": e.to_string()});
                return self.json.then(|| v.to_string());
            }
            Ok(msg) => msg,
        };
        let is_tel = matches!(msg, AnyMessage::Telemetry(_));
        if is_tel {
            self.telemetry += 1;
        }
        if self.json {
            let msg = match msg {
                AnyMessage::Telemetry(t) => {
                    AnyMessage::TelemetryJson(TelemetryJson::from_sample(self.telemetry - 1, &t))
                }
                other => other,
            };
            let mut v = serde_json::to_value(&msg).unwrap_or_default();
            v["key"] = key.into();
            return Some(v.to_string());
        }
        if is_tel && self.last_line.elapsed() < Duration::from_millis(100) {
            return None;
        }
        if is_tel {
            self.last_line = Instant::now();
        }
        Some(format!("{key}: {}", text(&msg)))
    }
}

fn text(m: &AnyMessage) -> String {
    match m {
        AnyMessage::Telemetry(t) => format!(
            "#{} t {:.3} s crank {:6.1}° {:6.2} Hz flap {:+6.1}° servo {:+5.1}° I {:+5.2} A V {:5.2} Fx {:+.4} Fz {:+.4} N My {:+.5} N m flags {:#06x}",
            t.seq,
            t.rig_time_ns as f64 * 1e-9,
            t.crank_angle.to_degrees(),
            t.crank_rate / std::f32::consts::TAU,
            t.flap_angle.to_degrees(),
            t.servo_angle.to_degrees(),
            t.motor_current,
            t.bus_voltage,
            t.balance[0],
            t.balance[2],
            t.balance[4],
            t.flags
        ),
        AnyMessage::Status(s) => format!(
            "{:?} owner {} accepted {} rejected {} (foreign {} stale {}) dropped {} gaps {} \
             watchdog trips {}{}{}",
            s.state,
            s.owner.map_or_else(|| "none".to_string(), |o| o.to_string()),
            s.accepted,
            s.rejected,
            s.foreign,
            s.stale_seq,
            s.dropped.total(),
            s.sequence_gaps,
            s.watchdog_trips,
            s.last_release
                .map(|r| format!(
                    " | e-stop released by {} ({})",
                    r.by,
                    if r.by_owner { "owner" } else { "operator" }
                ))
                .unwrap_or_default(),
            s.last_rejection
                .map(|r| format!(" | last refused {:?} #{}: {}", r.kind, r.seq, r.reason))
                .unwrap_or_default()
        ),
        other => format!("{other:?}"),
    }
}
