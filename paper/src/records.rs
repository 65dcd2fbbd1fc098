//! The records the command line writes: the trim record of a case (`trim --json`,
//! sweep.csv), one wingbeat as CSV, and an atlas as CSV, JSON and PNG. Degrees at this
//! edge; SI units in the model.

use std::path::Path;

use batwing_model::atlas::Atlas;
use batwing_model::orbit::Orbit;
use batwing_model::sweep::CaseResult;
use batwing_model::trim::{TrimMethod, TrimResult};
use batwing_model::wingbeat::WingbeatSample;
use serde::Serialize;

use crate::atlas_plot::atlas_plot;
use crate::error::PaperError;

/// The error of writing `path` as a CSV file.
fn csv_error(path: &Path) -> impl Fn(csv::Error) -> PaperError + '_ {
    move |source| PaperError::Csv {
        path: path.to_path_buf(),
        source,
    }
}

/// The error of writing `path`.
fn write_error(path: &Path) -> impl Fn(std::io::Error) -> PaperError + '_ {
    move |source| PaperError::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// An angle in degrees as given at the command line: radians converted and rounded to
/// 1e-9° (so 30° reads 30, not 29.999999999999996).
pub fn degrees(rad: f64) -> f64 {
    (rad.to_degrees() * 1e9).round() / 1e9
}

/// The `k`-th Floquet multiplier of `orbit` as (modulus, argument in degrees); NaN if none.
fn multiplier(orbit: Option<&Orbit>, k: usize) -> (f64, f64) {
    orbit
        .and_then(|o| o.multipliers.get(k))
        .map_or((f64::NAN, f64::NAN), |m| {
            (m.modulus, m.argument.to_degrees())
        })
}

/// The trim record of one case as the command line prints it (`--json`, sweep.csv):
/// angles in degrees, with the exact Θ_p, Θ_o and initial state in SI units.
#[derive(Debug, Clone, Serialize)]
pub struct TrimRecord {
    /// Mean forward speed U_x, m/s.
    pub speed: f64,
    /// Twist ratio ξ.
    pub twist: f64,
    /// Fold amplitude Σ, degrees.
    pub fold_deg: f64,
    /// The trim met df/dΘp = 0 at a converged (flyable, for the atlas) orbit.
    pub converged: bool,
    /// Flapping frequency f, Hz.
    pub frequency_hz: f64,
    /// Pitch phase Θp, degrees.
    pub pitch_phase_deg: f64,
    /// Pitch offset Θo, degrees.
    pub pitch_offset_deg: f64,
    /// Mean body pitch over the wingbeat, degrees.
    pub body_pitch_mean_deg: f64,
    /// Peak-to-peak body pitch over the wingbeat, degrees.
    pub body_pitch_range_deg: f64,
    /// Cost of transport P̄ / (m g U_x).
    pub cot: f64,
    /// P̄, the mean of max(P_tot, 0), W.
    pub mean_power_w: f64,
    /// The mean of P_tot, W.
    pub mean_power_unclamped_w: f64,
    /// Peak of P_tot, W.
    pub peak_power_w: f64,
    /// Mean positive fold-hinge power, W.
    pub fold_power_w: f64,
    /// Largest residual of the periodic equations (rad, m/s, rad/s).
    pub residual: f64,
    /// Start guesses tried.
    pub starts: usize,
    /// Start guesses whose Newton solve converged.
    pub starts_converged: usize,
    /// Wall-clock time of the trim and its figures, s.
    pub wall_s: f64,
    /// The search that ran: "atlas" or "local".
    pub method: &'static str,
    /// Exact Θ_p and Θ_o (rad) and the reduced state at ψ = 0 (rad, m/s, m/s, rad/s),
    /// enough to re-integrate the orbit.
    ///
    /// Θp, rad.
    pub pitch_phase_rad: f64,
    /// Θo, rad.
    pub pitch_offset_rad: f64,
    /// θ_b(0), rad.
    pub initial_body_pitch_rad: f64,
    /// Ẋ(0), m/s.
    pub initial_vx_m_s: f64,
    /// Ż(0), m/s.
    pub initial_vz_m_s: f64,
    /// θ̇_b(0), rad/s.
    pub initial_pitch_rate_rad_s: f64,
    /// Lowest body pitch over the wingbeat (atlas trim), degrees.
    pub body_pitch_min_deg: f64,
    /// Highest body pitch over the wingbeat (atlas trim), degrees.
    pub body_pitch_max_deg: f64,
    /// Branches found.
    pub branches: usize,
    /// Minima of f found.
    pub minima: usize,
    /// f of the next-lowest flyable minimum, Hz.
    pub runner_up_frequency_hz: f64,
    /// Θp of the next-lowest flyable minimum, degrees.
    pub runner_up_pitch_phase_deg: f64,
    /// f of the lowest unflyable minimum below the choice, Hz.
    pub lowest_unflyable_frequency_hz: f64,
    /// Its Θp, degrees.
    pub lowest_unflyable_pitch_phase_deg: f64,
    /// Its largest |θ_b|, degrees.
    pub lowest_unflyable_max_abs_body_pitch_deg: f64,
    /// Floquet multipliers by falling modulus: modulus and argument (degrees).
    ///
    /// |μ1|.
    pub mu1_modulus: f64,
    /// arg μ1, degrees.
    pub mu1_argument_deg: f64,
    /// |μ2|.
    pub mu2_modulus: f64,
    /// arg μ2, degrees.
    pub mu2_argument_deg: f64,
    /// |μ3|.
    pub mu3_modulus: f64,
    /// arg μ3, degrees.
    pub mu3_argument_deg: f64,
    /// |μ4|.
    pub mu4_modulus: f64,
    /// arg μ4, degrees.
    pub mu4_argument_deg: f64,
    /// Largest |μ|.
    pub max_multiplier: f64,
    /// Wingbeats integrated by the search.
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
                TrimMethod::Atlas => "atlas",
                TrimMethod::Local => "local",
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

/// One CSV row of a wingbeat; angles in degrees, forces normalised by the weight.
#[derive(Debug, Serialize)]
pub struct WingbeatRow {
    t_over_period: f64,
    flap_deg: f64,
    pitch_deg: f64,
    fold_deg: f64,
    lift_quarter: f64,
    thrust_quarter: f64,
    eaoa_quarter_deg: f64,
    lift_three_quarter: f64,
    thrust_three_quarter: f64,
    eaoa_three_quarter_deg: f64,
    lift_total: f64,
    thrust_total: f64,
    power_w: f64,
    fold_power_w: f64,
    flap_torque_nm: f64,
    x_m: f64,
    z_m: f64,
    body_pitch_deg: f64,
    vx_mps: f64,
    vz_mps: f64,
    body_pitch_rate_dps: f64,
}

impl WingbeatRow {
    /// The row of sample `s`.
    pub fn new(s: &WingbeatSample) -> Self {
        let b = &s.state.body;
        Self {
            t_over_period: s.t_over_period,
            flap_deg: s.flap.to_degrees(),
            pitch_deg: s.pitch.to_degrees(),
            fold_deg: s.fold.to_degrees(),
            lift_quarter: s.quarter.lift,
            thrust_quarter: s.quarter.thrust,
            eaoa_quarter_deg: s.quarter.alpha.to_degrees(),
            lift_three_quarter: s.three_quarter.lift,
            thrust_three_quarter: s.three_quarter.thrust,
            eaoa_three_quarter_deg: s.three_quarter.alpha.to_degrees(),
            lift_total: s.lift,
            thrust_total: s.thrust,
            power_w: s.power,
            fold_power_w: s.fold_power,
            flap_torque_nm: s.flap_torque,
            x_m: b.x,
            z_m: b.z,
            body_pitch_deg: b.pitch.to_degrees(),
            vx_mps: b.vx,
            vz_mps: b.vz,
            body_pitch_rate_dps: b.pitch_rate.to_degrees(),
        }
    }
}

/// Writes one wingbeat as CSV (angles in degrees, forces normalised by the weight).
pub fn write_wingbeat_csv(path: &Path, samples: &[WingbeatSample]) -> Result<(), PaperError> {
    let mut w = csv::Writer::from_path(path).map_err(csv_error(path))?;
    for s in samples {
        w.serialize(WingbeatRow::new(s)).map_err(csv_error(path))?;
    }
    w.flush().map_err(write_error(path))
}

/// One traced point as a CSV row (degrees at the edge).
#[derive(Debug, Serialize)]
struct PointRow {
    branch: usize,
    pitch_phase_deg: f64,
    frequency_hz: f64,
    pitch_offset_deg: f64,
    body_pitch_min_deg: f64,
    body_pitch_mean_deg: f64,
    body_pitch_max_deg: f64,
    cot: f64,
    flyable: bool,
}

/// atlas.json: the atlas (SI units) and the trim chosen from it.
#[derive(Debug, Serialize)]
struct AtlasFile<'a> {
    atlas: &'a Atlas,
    trim: &'a TrimResult,
}

/// Writes atlas.csv, atlas.json and atlas.png of `atlas` and its trim into `out`.
pub fn write_atlas(out: &Path, atlas: &Atlas, trim: &TrimResult) -> Result<(), PaperError> {
    std::fs::create_dir_all(out).map_err(|source| PaperError::Create {
        path: out.to_path_buf(),
        source,
    })?;
    write_atlas_csv(&out.join("atlas.csv"), atlas)?;
    let json_path = out.join("atlas.json");
    let json = serde_json::to_string_pretty(&AtlasFile { atlas, trim })?;
    std::fs::write(&json_path, json).map_err(write_error(&json_path))?;
    atlas_plot(&out.join("atlas.png"), atlas, trim)
}

/// Writes every traced point of `atlas` as a CSV row (degrees at the edge).
fn write_atlas_csv(path: &Path, atlas: &Atlas) -> Result<(), PaperError> {
    let mut w = csv::Writer::from_path(path).map_err(csv_error(path))?;
    for b in &atlas.branches {
        for p in &b.points {
            w.serialize(PointRow {
                branch: b.id,
                pitch_phase_deg: p.pitch_phase.to_degrees(),
                frequency_hz: p.frequency_hz,
                pitch_offset_deg: p.pitch_offset.to_degrees(),
                body_pitch_min_deg: p.profile.body_pitch_min.to_degrees(),
                body_pitch_mean_deg: p.profile.body_pitch_mean.to_degrees(),
                body_pitch_max_deg: p.profile.body_pitch_max.to_degrees(),
                cot: p.profile.cost_of_transport,
                flyable: p.flyable,
            })
            .map_err(csv_error(path))?;
        }
    }
    w.flush().map_err(write_error(path))
}

/// Writes sweep.csv at `path`: one [`TrimRecord`] per case.
pub fn write_sweep_csv(path: &Path, results: &[CaseResult]) -> Result<(), PaperError> {
    let mut w = csv::Writer::from_path(path).map_err(csv_error(path))?;
    for r in results {
        w.serialize(TrimRecord::new(r)).map_err(csv_error(path))?;
    }
    w.flush().map_err(write_error(path))
}
