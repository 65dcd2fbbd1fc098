//! Arguments and conversions shared by the commands: parameters, flight cases, ranges,
//! output folders and the exit-code contract.

use std::fmt;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use batwing_bridge::BridgeError;
use batwing_model::findings::{case_status, CaseStatus, FLYABLE_BODY_PITCH_LIMIT};
use batwing_model::sweep::CaseResult;
use batwing_model::trim::TrimCase;
use batwing_model::{Params, WingBody};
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

/// An angle in degrees as given at the command line: radians converted and rounded to
/// 1e-9° (so 30° reads 30, not 29.999999999999996).
pub fn degrees(rad: f64) -> f64 {
    (rad.to_degrees() * 1e9).round() / 1e9
}

/// The `k`-th Floquet multiplier of `orbit` as (modulus, argument in degrees); NaN if none.
fn multiplier(orbit: Option<&batwing_model::trim::Orbit>, k: usize) -> (f64, f64) {
    orbit
        .and_then(|o| o.multipliers.get(k))
        .map_or((f64::NAN, f64::NAN), |m| {
            (m.modulus, m.argument.to_degrees())
        })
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
    /// The search that ran: "atlas" or "local".
    pub method: &'static str,
    /// Exact Θ_p and Θ_o (rad) and the reduced state at ψ = 0 (rad, m/s, m/s, rad/s),
    /// enough to re-integrate the orbit.
    pub pitch_phase_rad: f64,
    pub pitch_offset_rad: f64,
    pub initial_body_pitch_rad: f64,
    pub initial_vx_m_s: f64,
    pub initial_vz_m_s: f64,
    pub initial_pitch_rate_rad_s: f64,
    pub body_pitch_min_deg: f64,
    pub body_pitch_max_deg: f64,
    pub branches: usize,
    pub minima: usize,
    pub runner_up_frequency_hz: f64,
    pub runner_up_pitch_phase_deg: f64,
    pub lowest_unflyable_frequency_hz: f64,
    pub lowest_unflyable_pitch_phase_deg: f64,
    pub lowest_unflyable_max_abs_body_pitch_deg: f64,
    /// Floquet multipliers by falling modulus: modulus and argument (degrees).
    pub mu1_modulus: f64,
    pub mu1_argument_deg: f64,
    pub mu2_modulus: f64,
    pub mu2_argument_deg: f64,
    pub mu3_modulus: f64,
    pub mu3_argument_deg: f64,
    pub mu4_modulus: f64,
    pub mu4_argument_deg: f64,
    pub max_multiplier: f64,
    pub wingbeats: f64,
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
            fold_deg: degrees(c.fold_amplitude),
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
            method: match r.trim.method {
                batwing_model::trim::TrimMethod::Atlas => "atlas",
                batwing_model::trim::TrimMethod::Local => "local",
            },
            pitch_phase_rad: o.map_or(nan, |o| o.command.pitch_phase),
            pitch_offset_rad: o.map_or(nan, |o| o.command.pitch_offset),
            initial_body_pitch_rad: o.map_or(nan, |o| o.initial_reduced()[0]),
            initial_vx_m_s: o.map_or(nan, |o| o.initial_reduced()[1]),
            initial_vz_m_s: o.map_or(nan, |o| o.initial_reduced()[2]),
            initial_pitch_rate_rad_s: o.map_or(nan, |o| o.initial_reduced()[3]),
            body_pitch_min_deg: r
                .trim
                .profile
                .map_or(nan, |p| p.body_pitch_min.to_degrees()),
            body_pitch_max_deg: r
                .trim
                .profile
                .map_or(nan, |p| p.body_pitch_max.to_degrees()),
            branches: r.trim.branches,
            minima: r.trim.minima,
            runner_up_frequency_hz: r.trim.runner_up.map_or(nan, |m| m.frequency_hz),
            runner_up_pitch_phase_deg: r.trim.runner_up.map_or(nan, |m| m.pitch_phase.to_degrees()),
            lowest_unflyable_frequency_hz: r.trim.lowest_unflyable.map_or(nan, |m| m.frequency_hz),
            lowest_unflyable_pitch_phase_deg: r
                .trim
                .lowest_unflyable
                .map_or(nan, |m| m.pitch_phase.to_degrees()),
            lowest_unflyable_max_abs_body_pitch_deg: r
                .trim
                .lowest_unflyable
                .map_or(nan, |m| m.max_abs_body_pitch.to_degrees()),
            mu1_modulus: multiplier(o, 0).0,
            mu1_argument_deg: multiplier(o, 0).1,
            mu2_modulus: multiplier(o, 1).0,
            mu2_argument_deg: multiplier(o, 1).1,
            mu3_modulus: multiplier(o, 2).0,
            mu3_argument_deg: multiplier(o, 2).1,
            mu4_modulus: multiplier(o, 3).0,
            mu4_argument_deg: multiplier(o, 3).1,
            max_multiplier: o.map_or(nan, |o| o.max_multiplier()),
            wingbeats: r.trim.wingbeats.total(),
        }
    }
}

/// Exit code: the command did what it was asked.
pub const EXIT_SUCCESS: u8 = 0;
/// Exit code: a value was refused (a speed out of range, a bad parameter file) or an I/O
/// error (an output folder that cannot be written).
pub const EXIT_FAILURE: u8 = 1;
/// Exit code: the command line did not parse (clap's convention: unknown or missing flag,
/// a value of the wrong type).
pub const EXIT_USAGE: u8 = 2;
/// Exit code: the trim found no periodic orbit, or none that is flyable.
pub const EXIT_NO_ORBIT: u8 = 3;
/// Exit code: `bridge run` ended because the rig did something the bridge did not command
/// (a disarm, an e-stop, a watchdog trip, a command from someone else) or was lost.
pub const EXIT_RIG_EVENT: u8 = 4;

/// The exit-code contract as `batwing --help` prints it (also in docs/cli.md).
pub const EXIT_CODES_HELP: &str = "\
Exit codes (the same for every command):
  0  success
  1  a value was refused (out of range, bad parameter file) or an I/O error
     (an output folder that cannot be created or written)
  2  usage error: the command line did not parse (clap's convention)
  3  no (flyable) periodic orbit: the trim did not converge, or its orbit turns the
     body over (|θ_b| ≥ 90°); `trim` and `cycle` still print and write what they found,
     `sweep` writes every case and exits 3 if any case has no flyable orbit, `paper`
     exits 0 once its report (which lists such cases) is written
  4  `bridge run` stopped the flight because the rig did something the bridge did not
     command (a disarm, an e-stop, a watchdog trip, a command from someone else) or was
     lost (its liveliness token gone, or no telemetry and no status for 0.5 s)";

/// The error of a command that found no (flyable) periodic orbit; `main` exits with
/// [`EXIT_NO_ORBIT`] for it and with [`EXIT_FAILURE`] for every other error.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoOrbit(pub String);

impl fmt::Display for NoOrbit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NoOrbit {}

/// The exit code for a command's error: [`EXIT_NO_ORBIT`] when it is (or wraps) a
/// [`NoOrbit`], [`EXIT_RIG_EVENT`] for a rig event that ended a flight, else
/// [`EXIT_FAILURE`].
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if e.chain().any(|c| c.downcast_ref::<NoOrbit>().is_some()) {
        EXIT_NO_ORBIT
    } else if e.chain().any(|c| {
        matches!(
            c.downcast_ref::<BridgeError>(),
            Some(BridgeError::Rig(_) | BridgeError::RigLost(_))
        )
    }) {
        EXIT_RIG_EVENT
    } else {
        EXIT_FAILURE
    }
}

/// Makes sure `out` is a folder this process can write into, before any computation:
/// creates it (and its parents) when missing, and names what is in the way otherwise
/// (a file at `out` or at one of its parents, a read-only folder).
pub fn prepare_out_dir(out: &Path) -> Result<()> {
    // A file at the path itself or at one of its ancestors.
    for a in out.ancestors().filter(|a| !a.as_os_str().is_empty()) {
        if a.exists() && !a.is_dir() {
            if a == out {
                bail!(
                    "--out {}: a file is in the way (the output must be a folder)",
                    out.display()
                );
            }
            bail!(
                "--out {}: {} is a file, not a folder",
                out.display(),
                a.display()
            );
        }
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("--out {}: cannot create the folder", out.display()))?;
    let probe = out.join(format!(".batwing-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("--out {}: the folder is not writable", out.display()))?;
    std::fs::remove_file(&probe)
        .with_context(|| format!("--out {}: cannot remove {}", out.display(), probe.display()))?;
    Ok(())
}

/// Ok when the case has a flyable periodic orbit; else a [`NoOrbit`] error saying why
/// (the trim's stop reason, or how far the body pitch goes).
pub fn require_flyable(model: &WingBody, r: &CaseResult) -> Result<()> {
    let c = &r.trim.case;
    let what = format!(
        "{} m/s, ξ = {}, Σ = {}°",
        c.speed,
        c.twist_ratio,
        degrees(c.fold_amplitude)
    );
    match case_status(model, r) {
        CaseStatus::Flyable => Ok(()),
        CaseStatus::NotConverged => Err(NoOrbit(format!(
            "no periodic orbit at {what}: the trim did not converge ({})",
            r.trim.stop_reason.describe()
        ))
        .into()),
        CaseStatus::Unflyable { max_body_pitch } => Err(NoOrbit(format!(
            "no flyable orbit at {what}: the trimmed orbit's body pitch reaches {:.0}° (flyable: |θ_b| < {:.0}°)",
            max_body_pitch.to_degrees(),
            FLYABLE_BODY_PITCH_LIMIT.to_degrees()
        ))
        .into()),
    }
}
