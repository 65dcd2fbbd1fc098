//! The argument groups the commands share (parameters, one flight case, a grid, the
//! search) and the parsing of numbers, lists and ranges given at the command line.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use batwing_model::sweep::SweepGrid;
use batwing_model::trim::{TrimMethod, TrimOptions};
use batwing_model::{FlightCase, Params};
use clap::Args;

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
    pub fn case(&self) -> Result<FlightCase> {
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
pub fn level_case(speed: f64, twist: f64, fold_deg: f64) -> Result<FlightCase> {
    if !(speed.is_finite() && speed > 0.0 && speed <= 40.0) {
        bail!("--speed {speed}: the forward speed must be a finite number > 0 and ≤ 40 m/s");
    }
    if !(twist.is_finite() && twist >= 0.0) {
        bail!("--twist {twist}: the twist ratio ξ must be a finite number ≥ 0 (1 = untwisted)");
    }
    if !(fold_deg.is_finite() && (0.0..=180.0).contains(&fold_deg)) {
        bail!("--fold {fold_deg}: the fold amplitude Σ must be from 0 to 180 degrees");
    }
    let case = FlightCase::level(speed, twist, fold_deg.to_radians());
    case.validate()?;
    Ok(case)
}

/// How the trim searches, shared by `trim`, `sweep` and `atlas`.
#[derive(Debug, Clone, Args)]
pub struct SearchArgs {
    /// Fast local trim: six fixed starts, each followed to its nearest minimum of f. Finds
    /// a local minimum only and does not check flyability (the default is the lowest
    /// flyable minimum over the whole branch atlas).
    #[arg(long)]
    pub local: bool,
    /// Flyable limit on |body pitch| over the wingbeat, degrees.
    #[arg(long, default_value_t = 90.0, value_name = "DEG")]
    pub max_body_pitch: f64,
    /// RK4 steps per wingbeat (a multiple of the shooting intervals, default from the
    /// parameters: 120).
    #[arg(long, value_name = "N")]
    pub steps_per_wingbeat: Option<usize>,
}

impl SearchArgs {
    /// The trim options.
    pub fn options(&self) -> Result<TrimOptions> {
        if !(self.max_body_pitch.is_finite()
            && self.max_body_pitch > 0.0
            && self.max_body_pitch <= 180.0)
        {
            bail!(
                "--max-body-pitch {}: must be a number of degrees in (0, 180]",
                self.max_body_pitch
            );
        }
        let mut options = TrimOptions {
            method: if self.local {
                TrimMethod::Local
            } else {
                TrimMethod::Atlas
            },
            ..TrimOptions::default()
        };
        options.atlas.max_body_pitch = self.max_body_pitch.to_radians();
        Ok(options)
    }

    /// `params` with the step count set, checked.
    pub fn params(&self, mut params: Params) -> Result<Params> {
        if let Some(n) = self.steps_per_wingbeat {
            params.steps_per_wingbeat = n;
            params.validate()?;
        }
        Ok(params)
    }
}

/// `--speeds`, `--twist`, `--fold`: a grid of level-flight cases (folds in degrees).
#[derive(Debug, Clone, Args)]
pub struct GridArgs {
    /// Forward speeds, m/s: a list "2,5,8" or a range "start:stop:step".
    #[arg(long, default_value = "2,5,8", allow_hyphen_values = true)]
    pub speeds: String,
    /// Twist ratios ξ: a list or "start:stop:step".
    #[arg(long, default_value = "1:3:0.5", allow_hyphen_values = true)]
    pub twist: String,
    /// Fold amplitudes Σ in degrees: a list or "start:stop:step".
    #[arg(long, default_value = "0:90:15", allow_hyphen_values = true)]
    pub fold: String,
}

impl GridArgs {
    /// The checked grid (folds converted to radians).
    pub fn grid(&self) -> Result<SweepGrid> {
        grid(&self.speeds, &self.twist, &self.fold)
    }
}

/// Parses and checks the grid given in degrees at the command line.
pub fn grid(speeds: &str, twist: &str, fold: &str) -> Result<SweepGrid> {
    let speeds = parse_range(speeds).context("--speeds")?;
    let twists = parse_range(twist).context("--twist")?;
    let folds_deg = parse_range(fold).context("--fold")?;
    for &u in &speeds {
        for &xi in &twists {
            for &s in &folds_deg {
                level_case(u, xi, s)?;
            }
        }
    }
    Ok(SweepGrid {
        speeds,
        twists,
        folds: folds_deg.iter().map(|d| d.to_radians()).collect(),
    })
}
