//! `batwing log export FILE --fmi-input OUT.csv`: the inputs a logged flight commanded, as
//! an FMPy input file for BatWing.fmu, so that the recorded flight plays back through the
//! model (`fmpy.simulate_fmu(..., input=fmpy.util.read_csv(OUT))`).
//!
//! Columns: `time` (s since the first motor command the bridge sent), then BatWing.fmu's
//! kinematic inputs by their FMU names and units ([`FMI_INPUTS`]): `frequency` (Hz),
//! `pitch_phase` (rad), `pitch_offset` (rad), `twist_ratio` (1), `fold_amplitude` (rad).
//!
//! - The servo values are those of the last servo command the bridge sent, changing in a
//!   step at the command's time: two rows with the same time, the old values then the new
//!   ones (FMPy takes a repeated time as a step).
//! - The frequency follows the rig's motor ramp: from its value when a motor command came,
//!   linearly at the command's `ramp_hz_per_s`, to the command's set point (0 for a stop),
//!   as the rig's motor does. A row sits at each command and at each ramp's end.
//! - The fold amplitude is the rig's (its configuration in every `/status`): the rig does
//!   not command the fold, it is built in.
//!
//! Only commands with outcome `sent` count (the bridge refused the others and never sent
//! them). Every value a command carried is written exactly: an `f32` of the log widened to
//! `f64` and printed in the shortest form that reads back to the same bits. Times are the
//! bridge's publish times (its wall clock), the same clock as the telemetry it republished.

use std::io::Write;
use std::path::Path;

use serde::Serialize;

use crate::read::{scan, Decoder, FileInfo};
use crate::schema::{CommandJson, StatusJson, COMMANDS_TOPIC, STATUS_TOPIC};
use crate::LogError;

/// BatWing.fmu's kinematic inputs, the columns after `time` in this order.
pub const FMI_INPUTS: [&str; 5] = [
    "frequency",
    "pitch_phase",
    "pitch_offset",
    "twist_ratio",
    "fold_amplitude",
];

/// The rig's parameters that BatWing.fmu takes as parameters, not inputs: what a playback
/// sets as start values.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct PlaybackParameters {
    /// `pitch_amplitude`, rad: the servo commands' pitch amplitude (the first one's; a
    /// flight that changes it cannot be played back by inputs alone).
    pub pitch_amplitude: f64,
    /// `flap_amplitude`, rad: the rig's linkage.
    pub flap_amplitude: f64,
    /// `wind_speed`, m/s: the rig's tunnel.
    pub wind_speed: f64,
}

/// What [`export_fmi_input`] wrote.
#[derive(Debug, Clone, Serialize)]
pub struct FmiInputSummary {
    /// Rows written (without the header).
    pub rows: usize,
    /// Motor commands taken.
    pub motor_commands: usize,
    /// Servo commands taken.
    pub servo_commands: usize,
    /// Time 0 of the file: the publish time of the first motor command, ns since the Unix
    /// epoch (the bridge's wall clock).
    pub t0_ns: u64,
    /// The parameters to set beside the inputs.
    pub parameters: PlaybackParameters,
}

/// One row: time, s, then the five inputs in [`FMI_INPUTS`] order.
type Row = (f64, [f64; 5]);

/// The frequency ramp under way: from (t, f) to (t, f), s and Hz.
#[derive(Debug, Clone, Copy)]
struct Ramp {
    from: (f64, f64),
    to: (f64, f64),
}

impl Ramp {
    /// The frequency at `t`, Hz.
    fn at(&self, t: f64) -> f64 {
        let ((t0, f0), (t1, f1)) = (self.from, self.to);
        if t >= t1 || t1 <= t0 {
            f1
        } else if t <= t0 {
            f0
        } else {
            f0 + (f1 - f0) * (t - t0) / (t1 - t0)
        }
    }
}

/// The sent motor and servo commands of a flight (publish time, ns, and the command), in
/// time order, and its first status.
struct Flight {
    commands: Vec<(u64, CommandJson)>,
    status: Option<StatusJson>,
}

/// The flight of a file and the file's summary.
fn read_flight(file: &Path) -> Result<(Flight, FileInfo), LogError> {
    let mut commands = Vec::new();
    let mut status: Option<StatusJson> = None;
    let mut decoder = Decoder::default();
    let mut err = None;
    let info = scan(file, |m| {
        let topic = m.channel.topic.as_str();
        if err.is_some() || (topic != COMMANDS_TOPIC && (topic != STATUS_TOPIC || status.is_some()))
        {
            return;
        }
        let parsed = decoder.value(m).and_then(|v| {
            if topic == STATUS_TOPIC {
                status = Some(
                    serde_json::from_value(v)
                        .map_err(|e| LogError::Format(format!("{topic}: {e}")))?,
                );
            } else {
                let c: CommandJson = serde_json::from_value(v)
                    .map_err(|e| LogError::Format(format!("{topic}: {e}")))?;
                if c.outcome == "sent" && (c.kind == "motor" || c.kind == "servo") {
                    commands.push((m.publish_time, c));
                }
            }
            Ok(())
        });
        if let Err(e) = parsed {
            err = Some(e);
        }
    })?;
    if let Some(e) = err {
        return Err(e);
    }
    commands.sort_by_key(|(t, _)| *t);
    Ok((Flight { commands, status }, info))
}

/// The rows of a flight's commands (sorted by time) with the rig's fold amplitude.
fn rows(commands: &[(u64, CommandJson)], fold: f64, t0_ns: u64) -> Vec<Row> {
    let seconds = |t: u64| t.saturating_sub(t0_ns) as f64 * 1e-9;
    let mut servo = [f64::NAN; 3];
    let mut ramp = Ramp {
        from: (0.0, 0.0),
        to: (0.0, 0.0),
    };
    let mut rows: Vec<Row> = Vec::new();
    let row = |t: f64, f: f64, s: [f64; 3]| (t, [f, s[0], s[1], s[2], fold]);
    for (at, c) in commands {
        let t = seconds(*at);
        // A ramp that ended before this command: its end.
        if ramp.to.0 < t && ramp.to.0 > ramp.from.0 {
            rows.push(row(ramp.to.0, ramp.to.1, servo));
            ramp.from = ramp.to;
        }
        let f = ramp.at(t);
        if c.kind == "servo" {
            let new = [
                f64::from(c.pitch_phase),
                f64::from(c.pitch_offset),
                f64::from(c.twist_ratio),
            ];
            if *at >= t0_ns {
                rows.push(row(t, f, servo));
                rows.push(row(t, f, new));
            }
            servo = new;
            continue;
        }
        // A motor command: a new ramp from the frequency now to its set point.
        let target = if c.flag {
            0.0
        } else {
            f64::from(c.frequency_hz)
        };
        let rate = f64::from(c.ramp_hz_per_s).max(f64::MIN_POSITIVE);
        rows.push(row(t, f, servo));
        ramp = Ramp {
            from: (t, f),
            to: (t + (target - f).abs() / rate, target),
        };
    }
    if ramp.to.0 > ramp.from.0 {
        rows.push(row(ramp.to.0, ramp.to.1, servo));
    }
    rows
}

/// Writes the commanded inputs of `file` as an FMPy input file `out` (see the module
/// documentation); returns what it wrote and the file summary.
pub fn export_fmi_input(file: &Path, out: &Path) -> Result<(FmiInputSummary, FileInfo), LogError> {
    let (Flight { commands, status }, info) = read_flight(file)?;
    let status = status.ok_or_else(|| {
        LogError::Format(format!(
            "{}: no /status message (the rig's configuration)",
            file.display()
        ))
    })?;
    let first_motor = commands.iter().position(|(_, c)| c.kind == "motor");
    let first_servo = commands.iter().find(|(_, c)| c.kind == "servo");
    let (Some(m), Some((servo_at, servo))) = (first_motor, first_servo) else {
        return Err(LogError::Format(format!(
            "{}: the flight has no sent motor and servo commands",
            file.display()
        )));
    };
    let t0_ns = commands[m].0;
    if *servo_at > t0_ns {
        return Err(LogError::Format(format!(
            "{}: the first motor command came before any servo command; the servo's inputs \
             before it are unknown",
            file.display()
        )));
    }
    let rows = rows(&commands, f64::from(status.info.fold_amplitude), t0_ns);
    let text = csv_text(&rows);
    let mut f =
        std::fs::File::create(out).map_err(|e| LogError::Io(out.display().to_string(), e))?;
    f.write_all(text.as_bytes())
        .map_err(|e| LogError::Io(out.display().to_string(), e))?;
    let count = |kind: &str| commands.iter().filter(|(_, c)| c.kind == kind).count();
    Ok((
        FmiInputSummary {
            rows: rows.len(),
            motor_commands: count("motor"),
            servo_commands: count("servo"),
            t0_ns,
            parameters: PlaybackParameters {
                pitch_amplitude: f64::from(servo.pitch_amplitude),
                flap_amplitude: f64::from(status.info.flap_amplitude),
                wind_speed: f64::from(status.info.wind_speed),
            },
        },
        info,
    ))
}

/// The CSV text: a header, then each row with every number in its shortest exact form.
fn csv_text(rows: &[Row]) -> String {
    let mut text = format!("time,{}\n", FMI_INPUTS.join(","));
    for (t, v) in rows {
        text.push_str(&format!("{t:?}"));
        for x in v {
            text.push_str(&format!(",{x:?}"));
        }
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn command(kind: &str, f: f32, ramp: f32, servo: [f32; 3]) -> CommandJson {
        CommandJson {
            local_seq: 0,
            kind: kind.into(),
            source: "bridge".into(),
            outcome: "sent".into(),
            reason: String::new(),
            wire_seq: 1,
            request_seq: 0,
            frequency_hz: f,
            ramp_hz_per_s: ramp,
            pitch_amplitude: 0.26,
            pitch_phase: servo[0],
            pitch_offset: servo[1],
            twist_ratio: servo[2],
            flag: false,
            sender_time_ns: 0,
        }
    }

    #[test]
    fn servo_steps_and_motor_ramps_carry_the_commanded_values_exactly() {
        let s = 1_000_000_000u64;
        let servo = [0.1f32, 0.05, 2.0];
        let commands = vec![
            (s / 2, command("servo", 0.0, 0.0, servo)),
            (s, command("motor", 9.09, 10.0, [0.0; 3])),
            // Half way up the ramp: 4.545 Hz at 1.4545 s.
            (s + 454_500_000, command("servo", 0.0, 0.0, [0.2, 0.0, 1.0])),
            (3 * s, command("motor", 8.0, 5.0, [0.0; 3])),
        ];
        let r = rows(&commands, 0.75, s);
        let f = |i: usize| r[i].1[0];
        assert_eq!(r[0], (0.0, [0.0, 0.1f32 as f64, 0.05f32 as f64, 2.0, 0.75]));
        // The servo step at 0.4545 s after t0, mid-ramp.
        assert_eq!(r[1].0, r[2].0);
        assert!((f(1) - 4.545).abs() < 1e-3, "{}", f(1));
        assert_eq!(r[1].1[1..4], [0.1f32 as f64, 0.05f32 as f64, 2.0]);
        assert_eq!(r[2].1[1..4], [0.2f32 as f64, 0.0, 1.0]);
        // The ramp's end at |9.09 − 0| / 10 s: exactly the commanded f32.
        assert!((r[3].0 - 0.909).abs() < 1e-6, "{}", r[3].0);
        assert_eq!(f(3), f64::from(9.09f32));
        // The second motor command at 2 s, its ramp down to 8 Hz ending 0.218 s later.
        assert_eq!((r[4].0, f(4)), (2.0, f64::from(9.09f32)));
        assert_eq!(f(5), 8.0);
        assert!((r[5].0 - (2.0 + (f64::from(9.09f32) - 8.0) / 5.0)).abs() < 1e-12);
        assert_eq!(r.len(), 6);
        let text = csv_text(&r);
        assert!(text.starts_with(
            "time,frequency,pitch_phase,pitch_offset,twist_ratio,fold_amplitude\n0.0,0.0,"
        ));
        let back: f64 = text
            .lines()
            .nth(4)
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(
            back.to_bits(),
            f64::from(9.09f32).to_bits(),
            "read back bit for bit"
        );
    }
}
