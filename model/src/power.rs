//! Power and cost of transport over one wingbeat (docs/model.md §7, the paper's (11)–(13)).

use serde::{Deserialize, Serialize};

use crate::params::Params;
use crate::wingbeat::WingbeatSample;

/// Power, COT and body-pitch figures of one wingbeat of a periodic orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WingbeatMetrics {
    /// P̄ = (1/T)∫max(P_tot, 0)dt, W (11)–(12).
    pub mean_positive_power: f64,
    /// (1/T)∫P_tot dt without the clamp, W.
    pub mean_power: f64,
    /// Peak of P_tot over the wingbeat, W.
    pub peak_power: f64,
    /// Mean positive fold-hinge power (1/T)∫max(−M_σσ̇, 0)dt, W (not part of P_tot).
    pub fold_power: f64,
    /// Cost of transport COT = P̄ / (m g U_x) (13).
    pub cost_of_transport: f64,
    /// Mean body pitch over the wingbeat, rad.
    pub body_pitch_mean: f64,
    /// Peak-to-peak body pitch over the wingbeat, rad.
    pub body_pitch_range: f64,
    /// Mean forward speed over the wingbeat (X(T) − X(0))/T, m/s.
    pub mean_speed: f64,
}

/// Computes the wingbeat figures from one wingbeat's samples (as from [`crate::wingbeat::wingbeat`]:
/// equally spaced, the last at t = T) of an orbit at frequency `frequency_hz`.
pub fn wingbeat_metrics(
    params: &Params,
    samples: &[WingbeatSample],
    frequency_hz: f64,
) -> WingbeatMetrics {
    let period = 1.0 / frequency_hz;
    let (first, last) = (&samples[0], &samples[samples.len() - 1]);
    // The periodic samples (the last one repeats the first): the trapezoidal rule.
    let body = &samples[..samples.len() - 1];
    let n = body.len() as f64;
    let mean = |g: &dyn Fn(&WingbeatSample) -> f64| body.iter().map(g).sum::<f64>() / n;
    let mean_positive_power = (last.state.positive_work - first.state.positive_work) / period;
    let mean_speed = (last.state.body.x - first.state.body.x) / period;
    let pitch_max = body
        .iter()
        .map(|s| s.state.body.pitch)
        .fold(f64::NEG_INFINITY, f64::max);
    let pitch_min = body
        .iter()
        .map(|s| s.state.body.pitch)
        .fold(f64::INFINITY, f64::min);
    WingbeatMetrics {
        mean_positive_power,
        mean_power: mean(&|s| s.power),
        peak_power: body
            .iter()
            .map(|s| s.power)
            .fold(f64::NEG_INFINITY, f64::max),
        fold_power: mean(&|s| s.fold_power.max(0.0)),
        cost_of_transport: mean_positive_power / (params.weight() * mean_speed.abs().max(1e-12)),
        body_pitch_mean: mean(&|s| s.state.body.pitch),
        body_pitch_range: pitch_max - pitch_min,
        mean_speed,
    }
}
