//! The JSON form of a telemetry sample: the one declaration of the telemetry fields as
//! outside tools see them. The MCAP logger writes it (its JSON Schema is derived from this
//! type, descriptions and units from these doc comments), `batwing log export` flattens it
//! into CSV columns, and `batwing tail --json` prints it.

use batwing_protocol::{flags, Telemetry};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::payload::LocalTelemetry;

/// Balance channels, N and N m.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, JsonSchema)]
#[schemars(inline)]
pub struct Balance {
    /// Force along x (forward, thrust), N.
    pub fx: f32,
    /// Force along y (left), N.
    pub fy: f32,
    /// Force along z (up, lift), N.
    pub fz: f32,
    /// Moment about x, N m.
    pub mx: f32,
    /// Moment about y, nose-up positive, N m.
    pub my: f32,
    /// Moment about z, N m.
    pub mz: f32,
}

/// One telemetry sample as JSON (MCAP channel `/telemetry`, `tail --json`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, JsonSchema)]
#[schemars(title = "batwing.Telemetry")]
pub struct TelemetryJson {
    /// Local stream sequence number: the bridge's iceoryx2 stream in a log (its gap
    /// detection uses it), the tail's own count in `tail --json`.
    pub local_seq: u64,
    /// The rig's telemetry sequence number.
    pub seq: u64,
    /// Rig time, ns since rig start.
    pub rig_time_ns: u64,
    /// Rig time, s since rig start.
    pub rig_time_s: f64,
    /// Crank angle, rad, [0, 2π), 0 at the top of the stroke.
    pub crank_angle: f32,
    /// Crank rate, rad/s.
    pub crank_rate: f32,
    /// Crank (flapping) frequency, Hz (crank rate / 2π).
    pub crank_hz: f32,
    /// Flap angle at the root, rad, positive wing down.
    pub flap_angle: f32,
    /// Motor current, A.
    pub motor_current: f32,
    /// Bus voltage, V.
    pub bus_voltage: f32,
    /// Servo (root pitch) angle, rad, positive leading edge up.
    pub servo_angle: f32,
    /// Six-axis balance: x forward, y left, z up.
    pub balance: Balance,
    /// State flags: 1 armed, 2 running, 4 e-stop, 8 watchdog, 16 ramping, 32 servo slew,
    /// 64 echo, 128 current limit.
    pub flags: u16,
    /// Flag: armed.
    pub armed: bool,
    /// Flag: running.
    pub running: bool,
    /// Flag: e-stop latched.
    pub estop: bool,
    /// Flag: watchdog tripped.
    pub watchdog_tripped: bool,
    /// Last command handled by the rig.
    pub command_seq: u32,
}

impl TelemetryJson {
    /// The JSON form of rig sample `t`, numbered `local_seq`.
    pub fn from_sample(local_seq: u64, t: &Telemetry) -> Self {
        // Field by field, so that a field added to `Telemetry` fails to compile here.
        let Telemetry {
            seq,
            rig_time_ns,
            crank_angle,
            crank_rate,
            flap_angle,
            motor_current,
            bus_voltage,
            servo_angle,
            balance: b,
            flags: f,
            command_seq,
        } = *t;
        Self {
            local_seq,
            seq,
            rig_time_ns,
            rig_time_s: rig_time_ns as f64 * 1e-9,
            crank_angle,
            crank_rate,
            crank_hz: crank_rate / std::f32::consts::TAU,
            flap_angle,
            motor_current,
            bus_voltage,
            servo_angle,
            balance: Balance {
                fx: b[0],
                fy: b[1],
                fz: b[2],
                mx: b[3],
                my: b[4],
                mz: b[5],
            },
            flags: f,
            armed: f & flags::ARMED != 0,
            running: f & flags::RUNNING != 0,
            estop: f & flags::ESTOP_LATCHED != 0,
            watchdog_tripped: f & flags::WATCHDOG_TRIPPED != 0,
            command_seq,
        }
    }
}

impl From<&LocalTelemetry> for TelemetryJson {
    fn from(t: &LocalTelemetry) -> Self {
        Self::from_sample(t.header.seq, &t.to_protocol())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_schema_lists_every_field_with_its_unit() {
        let schema = serde_json::to_value(schemars::schema_for!(TelemetryJson)).unwrap();
        assert_eq!(schema["title"], "batwing.Telemetry");
        let props = schema["properties"].as_object().unwrap();
        let sample = serde_json::to_value(TelemetryJson::from_sample(
            0,
            &Telemetry {
                seq: 0,
                rig_time_ns: 0,
                crank_angle: 0.0,
                crank_rate: 0.0,
                flap_angle: 0.0,
                motor_current: 0.0,
                bus_voltage: 0.0,
                servo_angle: 0.0,
                balance: [0.0; 6],
                flags: 0,
                command_seq: 0,
            },
        ))
        .unwrap();
        let keys: Vec<&String> = sample.as_object().unwrap().keys().collect();
        assert_eq!(props.keys().collect::<Vec<_>>(), keys);
        assert!(props["motor_current"]["description"]
            .as_str()
            .unwrap()
            .ends_with(", A."));
        assert!(props["balance"]["properties"]["fz"].is_object(), "inlined");
    }
}
