//! Wingbeat averages: the telemetry split into crank revolutions (one wingbeat each) and averaged, and the
//! model's clamped-body prediction of the same averages.

use batwing_model::clamped::{wingbeat_average, ClampedWingbeat, Mount};
use batwing_model::{Params, WingBody, WingCommand};
use batwing_protocol::Telemetry;
use serde::Serialize;

use crate::error::BridgeError;

/// Wingbeat averages measured from telemetry over one crank revolution.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct MeasuredWingbeat {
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
pub struct WingbeatAverager {
    torque_per_amp: f64,
    start_ns: Option<u64>,
    last: Option<Telemetry>,
    acc: [f64; 4],
    dur: f64,
}

impl WingbeatAverager {
    /// An averager for a rig with `torque_per_amp` N m/A at the crank.
    pub fn new(torque_per_amp: f64) -> Self {
        Self {
            torque_per_amp,
            ..Self::default()
        }
    }

    /// Adds a sample; returns the averages when it closes a revolution.
    pub fn push(&mut self, t: &Telemetry) -> Option<MeasuredWingbeat> {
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
                    out = Some(MeasuredWingbeat {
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

/// The model's clamped-body wingbeat averages for `cmd` in a tunnel wind of `wind` m/s (body
/// level on the balance).
pub fn predict(wind: f64, cmd: &WingCommand) -> Result<ClampedWingbeat, BridgeError> {
    let model = WingBody::new(Params::default());
    Ok(wingbeat_average(
        &model,
        &Mount {
            wind_speed: wind,
            pitch: 0.0,
        },
        cmd,
        256,
    )?)
}
