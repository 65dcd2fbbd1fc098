//! Arguments and conversions shared by the commands: parameters, flight cases, ranges.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use batwing_model::sweep::CaseResult;
use batwing_model::trim::TrimCase;
use batwing_model::Params;
use clap::Args;
use serde::Serialize;

/// `--params FILE` and `--shoulder X,Z`, taken by every command.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// TOML file of model parameters (SI units; unknown keys are refused).
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Shoulder position in the body frame, x forward and z dorsal, in metres: "X,Z".
    #[arg(long, value_name = "X,Z", allow_hyphen_values = true)]
    pub shoulder: Option<String>,
}

impl ModelArgs {
    /// Loads and validates the parameters.
    pub fn params(&self) -> Result<Params> {
        let mut p = match &self.params {
            Some(path) => Params::from_toml_file(path)?,
            None => Params::default(),
        };
        if let Some(s) = &self.shoulder {
            let v = parse_list(s).with_context(|| format!("--shoulder {s:?}"))?;
            if v.len() != 2 {
                bail!("--shoulder takes two numbers X,Z in metres, got {s:?}");
            }
            p.shoulder_x = v[0];
            p.shoulder_z = v[1];
        }
        p.validate()?;
        Ok(p)
    }
}

/// `--speed`, `--twist`, `--fold`: one level-flight case (fold in degrees).
#[derive(Debug, Clone, Args)]
pub struct CaseArgs {
    /// Mean forward speed, m/s.
    #[arg(long, allow_hyphen_values = true)]
    pub speed: f64,
    /// Twist ratio ξ (tip/root pitch; 1 = flat wing).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub twist: f64,
    /// Fold amplitude Σ, degrees (0…180).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub fold: f64,
}

impl CaseArgs {
    /// The checked case.
    pub fn case(&self) -> Result<TrimCase> {
        level_case(self.speed, self.twist, self.fold)
    }
}

/// Parses "a,b,c" into numbers, refusing NaN and infinities.
pub fn parse_list(s: &str) -> Result<Vec<f64>> {
    s.split(',')
        .map(|t| {
            let v: f64 = t
                .trim()
                .parse()
                .with_context(|| format!("{t:?} is not a number"))?;
            if !v.is_finite() {
                bail!("{t:?} is not a finite number");
            }
            Ok(v)
        })
        .collect()
}

/// Parses "start:stop:step" (inclusive) or a list "a,b,c" into values.
pub fn parse_range(s: &str) -> Result<Vec<f64>> {
    if !s.contains(':') {
        return parse_list(s);
    }
    let parts = s
        .split(':')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<Vec<_>, _>>()
        .with_context(|| format!("{s:?} is not start:stop:step"))?;
    if parts.len() != 3 || parts.iter().any(|v| !v.is_finite()) {
        bail!("{s:?} is not start:stop:step with finite numbers");
    }
    let (a, b, h) = (parts[0], parts[1], parts[2]);
    if h <= 0.0 || b < a {
        bail!("{s:?}: need step > 0 and stop ≥ start");
    }
    let n = ((b - a) / h + 1e-9).floor() as usize;
    if n > 10_000 {
        bail!("{s:?} has more than 10000 values");
    }
    Ok((0..=n).map(|k| a + h * k as f64).collect())
}

/// Checks a speed, twist and fold given at the command line (fold in degrees) and builds the case.
pub fn level_case(speed: f64, twist: f64, fold_deg: f64) -> Result<TrimCase> {
    if !(speed.is_finite() && speed > 0.0 && speed <= 40.0) {
        bail!("--speed {speed}: the forward speed must be a finite number > 0 and ≤ 40 m/s");
    }
    if !(twist.is_finite() && twist >= 0.0) {
        bail!("--twist {twist}: the twist ratio ξ must be a finite number ≥ 0 (1 = untwisted)");
    }
    if !(fold_deg.is_finite() && (0.0..=180.0).contains(&fold_deg)) {
        bail!("--fold {fold_deg}: the fold amplitude Σ must be from 0 to 180 degrees");
    }
    let case = TrimCase::level(speed, twist, fold_deg.to_radians());
    case.validate()?;
    Ok(case)
}

/// The trim record of one case as the command line prints it (`--json`, sweep.csv).
#[derive(Debug, Clone, Serialize)]
pub struct TrimRecord {
    pub speed: f64,
    pub twist: f64,
    pub fold_deg: f64,
    pub converged: bool,
    pub frequency_hz: f64,
    pub pitch_phase_deg: f64,
    pub pitch_offset_deg: f64,
    pub body_pitch_mean_deg: f64,
    pub body_pitch_range_deg: f64,
    pub cot: f64,
    pub mean_power_w: f64,
    pub mean_power_unclamped_w: f64,
    pub peak_power_w: f64,
    pub fold_power_w: f64,
    pub residual: f64,
    pub starts: usize,
    pub starts_converged: usize,
    pub wall_s: f64,
}

impl TrimRecord {
    /// The record of a trimmed case (NaN where no orbit was found).
    pub fn new(r: &CaseResult) -> Self {
        let c = &r.trim.case;
        let o = r.trim.orbit.as_ref();
        let m = r.metrics.as_ref();
        let nan = f64::NAN;
        Self {
            speed: c.speed,
            twist: c.twist_ratio,
            fold_deg: c.fold_amplitude.to_degrees(),
            converged: r.trim.converged,
            frequency_hz: o.map_or(nan, |o| o.command.frequency_hz),
            pitch_phase_deg: o.map_or(nan, |o| o.command.pitch_phase.to_degrees()),
            pitch_offset_deg: o.map_or(nan, |o| o.command.pitch_offset.to_degrees()),
            body_pitch_mean_deg: m.map_or(nan, |m| m.body_pitch_mean.to_degrees()),
            body_pitch_range_deg: m.map_or(nan, |m| m.body_pitch_range.to_degrees()),
            cot: m.map_or(nan, |m| m.cost_of_transport),
            mean_power_w: m.map_or(nan, |m| m.mean_positive_power),
            mean_power_unclamped_w: m.map_or(nan, |m| m.mean_power),
            peak_power_w: m.map_or(nan, |m| m.peak_power),
            fold_power_w: m.map_or(nan, |m| m.fold_power),
            residual: o.map_or(nan, |o| o.residual),
            starts: r.trim.starts,
            starts_converged: r.trim.starts_converged,
            wall_s: r.wall_s,
        }
    }
}
