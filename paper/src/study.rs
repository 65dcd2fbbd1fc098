//! The study of a sweep: every case with its status (flyable, unflyable, not converged)
//! and its wingbeat, looked up by speed, twist and fold. Flyability is decided here.

use std::ops::Deref;

use batwing_model::orbit::{wrap_phase, Orbit, FLYABLE_BODY_PITCH_LIMIT};
use batwing_model::power::WingbeatMetrics;
use batwing_model::sweep::CaseResult;
use batwing_model::wingbeat::{wingbeat, WingbeatSample};
use batwing_model::WingBody;
use serde::{Deserialize, Serialize};

/// What a trimmed case offers the findings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CaseStatus {
    /// A converged periodic orbit with |θ_b(t)| < [`FLYABLE_BODY_PITCH_LIMIT`] over the
    /// whole wingbeat.
    Flyable,
    /// A converged orbit whose body pitch reaches `max_body_pitch` (rad) ≥ the limit.
    Unflyable {
        /// Largest |θ_b| over the wingbeat, rad.
        max_body_pitch: f64,
    },
    /// The trim did not converge (see its stop reason).
    NotConverged,
}

/// Largest |θ_b| over one wingbeat's samples, rad.
pub fn max_body_pitch(samples: &[WingbeatSample]) -> f64 {
    samples
        .iter()
        .map(|s| s.state.body.pitch.abs())
        .fold(0.0, f64::max)
}

/// The status of a converged case whose largest |θ_b| over the wingbeat is `max_pitch` (rad).
fn status_of(converged: bool, max_pitch: Option<f64>) -> CaseStatus {
    match (converged, max_pitch) {
        (true, Some(m)) if m < FLYABLE_BODY_PITCH_LIMIT => CaseStatus::Flyable,
        (true, Some(m)) => CaseStatus::Unflyable { max_body_pitch: m },
        _ => CaseStatus::NotConverged,
    }
}

/// The status of a case: the trim's own body-pitch range where it carries one (the atlas
/// measures it at every RK4 step of the orbit), else the largest |θ_b| of `samples`, the
/// wingbeat of its orbit.
fn status_from(r: &CaseResult, samples: Option<&[WingbeatSample]>) -> CaseStatus {
    let max_pitch = r
        .trim
        .profile
        .map(|p| p.max_abs_body_pitch())
        .or_else(|| samples.map(max_body_pitch));
    status_of(r.trim.converged, max_pitch)
}

/// Whether a case has a flyable orbit: converged, and |θ_b(t)| < 90° over its wingbeat.
/// The one place flyability is decided; a trim without a body-pitch range (the local
/// search) has its wingbeat integrated here.
pub fn case_status(model: &WingBody, r: &CaseResult) -> CaseStatus {
    let samples = match (&r.trim.profile, &r.trim.orbit) {
        (None, Some(o)) => Some(wingbeat(model, o)),
        _ => None,
    };
    status_from(r, samples.as_deref())
}

/// One case of a study with its status and (for converged cases) its wingbeat.
#[derive(Debug, Clone)]
pub struct StudyCase<'a> {
    /// The trim and its wingbeat figures.
    pub result: &'a CaseResult,
    /// Flyable, unflyable or not converged.
    pub status: CaseStatus,
    /// The wingbeat of the orbit, when one was found.
    pub samples: Option<Vec<WingbeatSample>>,
}

impl StudyCase<'_> {
    /// Speed (m/s), ξ and Σ (degrees) of the case.
    pub fn key(&self) -> (f64, f64, f64) {
        let c = &self.result.trim.case;
        (c.speed, c.twist_ratio, c.fold_amplitude.to_degrees())
    }
    /// The case with the figures a verdict reads, when it is flyable (None when it is
    /// not flyable, or when its orbit, figures or wingbeat are missing).
    pub fn flyable(&self) -> Option<Flyable<'_>> {
        if self.status != CaseStatus::Flyable {
            return None;
        }
        let cot = self.result.cot()?;
        Some(Flyable {
            case: self,
            orbit: self.result.trim.orbit.as_ref()?,
            metrics: self.result.metrics.as_ref()?,
            samples: self.samples.as_deref()?,
            cot,
        })
    }
    /// COT of a flyable case.
    pub fn cot(&self) -> Option<f64> {
        (self.status == CaseStatus::Flyable)
            .then(|| self.result.cot())
            .flatten()
    }
    /// Flapping frequency of the orbit, Hz (NaN without one).
    pub fn frequency(&self) -> f64 {
        self.result
            .trim
            .orbit
            .as_ref()
            .map_or(f64::NAN, |o| o.command.frequency_hz)
    }
    /// Pitch phase Θ_p of the orbit (the branch), degrees in (−180, 180] (NaN without one).
    pub fn pitch_phase_deg(&self) -> f64 {
        self.result
            .trim
            .orbit
            .as_ref()
            .map_or(f64::NAN, |o| wrap_phase(o.command.pitch_phase).to_degrees())
    }
    /// P̄ of the orbit, W (NaN without one).
    pub fn mean_power(&self) -> f64 {
        self.result
            .metrics
            .map_or(f64::NAN, |m| m.mean_positive_power)
    }
    /// "ξ = 2, Σ = 45°".
    pub fn label(&self) -> String {
        let (_, xi, s) = self.key();
        format!("ξ = {xi}, Σ = {s:.0}°")
    }
    /// "ξ = 2, Σ = 45°: COT 0.853 (f 9.12 Hz, Θp 41°)".
    pub fn describe(&self) -> String {
        format!(
            "{}: COT {:.3} (f {:.2} Hz, Θp {:.0}°)",
            self.label(),
            self.result.cot().unwrap_or(f64::NAN),
            self.frequency(),
            self.pitch_phase_deg()
        )
    }
    /// Why the case is not usable, in words ("" when flyable).
    pub fn failure(&self) -> String {
        match self.status {
            CaseStatus::Flyable => String::new(),
            CaseStatus::Unflyable { max_body_pitch } => format!(
                "unflyable: |θ_b| reaches {:.0}° (f {:.2} Hz, Θp {:.0}°)",
                max_body_pitch.to_degrees(),
                self.frequency(),
                self.pitch_phase_deg()
            ),
            CaseStatus::NotConverged => format!(
                "not converged: {} ({} of {} starts converged)",
                self.result.trim.stop_reason.describe(),
                self.result.trim.starts_converged,
                self.result.trim.starts
            ),
        }
    }
}

/// A sweep with every case's status and wingbeat: what the findings and figures read.
#[derive(Debug, Clone)]
pub struct Study<'a> {
    /// Every case, in the sweep's order.
    pub cases: Vec<StudyCase<'a>>,
}

impl<'a> Study<'a> {
    /// Integrates every orbit's wingbeat and decides each case's status.
    pub fn new(model: &WingBody, results: &'a [CaseResult]) -> Self {
        let cases = results
            .iter()
            .map(|r| {
                let samples = r.trim.orbit.as_ref().map(|o| wingbeat(model, o));
                StudyCase {
                    result: r,
                    status: status_from(r, samples.as_deref()),
                    samples,
                }
            })
            .collect();
        Self { cases }
    }

    /// The case (speed m/s, ξ, Σ°) of the grid, whatever its status.
    pub fn case(&self, speed: f64, twist: f64, fold_deg: f64) -> Option<&StudyCase<'a>> {
        self.cases.iter().find(|c| {
            let (u, xi, s) = c.key();
            (u - speed).abs() < 1e-9 && (xi - twist).abs() < 1e-6 && (s - fold_deg).abs() < 1e-6
        })
    }

    /// The case (speed, ξ, Σ°) when it is flyable.
    pub fn flyable(&self, speed: f64, twist: f64, fold_deg: f64) -> Option<Flyable<'_>> {
        self.case(speed, twist, fold_deg)
            .and_then(StudyCase::flyable)
    }

    /// Flyable cases at one speed.
    pub fn flyable_at(&self, speed: f64) -> Vec<Flyable<'_>> {
        self.cases
            .iter()
            .filter(|c| (c.key().0 - speed).abs() < 1e-9)
            .filter_map(StudyCase::flyable)
            .collect()
    }

    /// The lowest-COT flyable case at `speed`.
    pub fn best(&self, speed: f64) -> Option<Flyable<'_>> {
        self.flyable_at(speed)
            .into_iter()
            .min_by(|a, b| a.cot.total_cmp(&b.cot))
    }

    /// Cases without a flyable orbit.
    pub fn failures(&self) -> Vec<&StudyCase<'a>> {
        self.cases
            .iter()
            .filter(|c| c.status != CaseStatus::Flyable)
            .collect()
    }

    /// The speeds of the grid, in order of first appearance.
    pub fn speeds(&self) -> Vec<f64> {
        let mut v: Vec<f64> = Vec::new();
        for c in &self.cases {
            let u = c.key().0;
            if !v.iter().any(|x| (x - u).abs() < 1e-9) {
                v.push(u);
            }
        }
        v
    }

    /// The grid neighbours of a case at the same speed (one step in ξ or in Σ), sorted
    /// by ξ then Σ.
    pub fn neighbours(&self, of: &StudyCase<'_>) -> Vec<&StudyCase<'a>> {
        let (u, xi, s) = of.key();
        let mut xis: Vec<f64> = Vec::new();
        let mut sigmas: Vec<f64> = Vec::new();
        for c in &self.cases {
            let (cu, cx, cs) = c.key();
            if (cu - u).abs() < 1e-9 {
                if !xis.iter().any(|v| (v - cx).abs() < 1e-9) {
                    xis.push(cx);
                }
                if !sigmas.iter().any(|v| (v - cs).abs() < 1e-9) {
                    sigmas.push(cs);
                }
            }
        }
        xis.sort_by(f64::total_cmp);
        sigmas.sort_by(f64::total_cmp);
        let ix = xis.iter().position(|v| (v - xi).abs() < 1e-9);
        let is = sigmas.iter().position(|v| (v - s).abs() < 1e-9);
        let (Some(ix), Some(is)) = (ix, is) else {
            return Vec::new();
        };
        let mut keys = Vec::new();
        if ix > 0 {
            keys.push((xis[ix - 1], s));
        }
        if ix + 1 < xis.len() {
            keys.push((xis[ix + 1], s));
        }
        if is > 0 {
            keys.push((xi, sigmas[is - 1]));
        }
        if is + 1 < sigmas.len() {
            keys.push((xi, sigmas[is + 1]));
        }
        keys.into_iter()
            .filter_map(|(x, f)| self.case(u, x, f))
            .collect()
    }
}

/// The warning a plot of this case carries, if its orbit (`samples`, one wingbeat) is
/// not a flyable trim.
pub fn orbit_warning(
    r: &CaseResult,
    status: CaseStatus,
    samples: &[WingbeatSample],
) -> Option<String> {
    let limit = FLYABLE_BODY_PITCH_LIMIT.to_degrees();
    let pitch = max_body_pitch(samples).to_degrees();
    match status {
        CaseStatus::Flyable => None,
        CaseStatus::NotConverged => Some(format!(
            "the trim did not converge ({}): the best orbit found, not a trim{}",
            r.trim.stop_reason.describe(),
            if pitch >= limit {
                format!("; its body pitch reaches {pitch:.0}° (not flyable)")
            } else {
                String::new()
            }
        )),
        CaseStatus::Unflyable { .. } => Some(format!(
            "not flyable: the body pitch reaches {pitch:.0}° (flyable: |θ_b| < {limit:.0}°)"
        )),
    }
}

/// A flyable case with what a verdict reads: its orbit, figures, wingbeat and COT.
#[derive(Debug, Clone, Copy)]
pub struct Flyable<'s> {
    /// The case (its key, label and description).
    pub case: &'s StudyCase<'s>,
    /// The trimmed orbit.
    pub orbit: &'s Orbit,
    /// Power, COT and body-pitch figures of the wingbeat.
    pub metrics: &'s WingbeatMetrics,
    /// The wingbeat's samples.
    pub samples: &'s [WingbeatSample],
    /// Cost of transport (dimensionless).
    pub cot: f64,
}

impl<'s> Deref for Flyable<'s> {
    type Target = StudyCase<'s>;
    fn deref(&self) -> &StudyCase<'s> {
        self.case
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use batwing_model::params::Params;
    use batwing_model::sweep::{sweep, SweepGrid};
    use batwing_model::trim::TrimOptions;

    /// The study's test grid: 5 m/s, ξ = 1, Σ = 0 and 45°, trimmed.
    pub(crate) fn study_results(model: &WingBody) -> Vec<CaseResult> {
        let grid = SweepGrid {
            speeds: vec![5.0],
            twists: vec![1.0],
            folds: vec![0.0, 45f64.to_radians()],
        };
        sweep(model, &grid, &TrimOptions::default(), &|_| {}).unwrap()
    }

    #[test]
    fn status_follows_convergence_and_body_pitch() {
        let model = WingBody::new(Params::default());
        let results = study_results(&model);
        let r = &results[0];
        assert!(
            r.trim.profile.is_some(),
            "the atlas trim carries its pitch range"
        );
        assert_eq!(case_status(&model, r), CaseStatus::Flyable);
        // The trim's own pitch range decides where it has one.
        let mut tumbling = r.clone();
        tumbling.trim.profile.as_mut().unwrap().body_pitch_min = -2.0;
        assert_eq!(
            case_status(&model, &tumbling),
            CaseStatus::Unflyable {
                max_body_pitch: 2.0
            }
        );
        // Without one (the local search), the wingbeat's samples decide.
        let mut bare = r.clone();
        bare.trim.profile = None;
        let r = &bare;
        let mut samples = wingbeat(&model, r.trim.orbit.as_ref().unwrap());
        assert_eq!(status_from(r, Some(&samples)), CaseStatus::Flyable);
        assert_eq!(case_status(&model, r), CaseStatus::Flyable);
        let mut failed = r.clone();
        failed.trim.converged = false;
        assert_eq!(
            status_from(&failed, Some(&samples)),
            CaseStatus::NotConverged
        );
        assert_eq!(status_from(r, None), CaseStatus::NotConverged);
        // One sample past the limit, on either side, makes the orbit unflyable.
        for pitch in [FLYABLE_BODY_PITCH_LIMIT, -1.5 * FLYABLE_BODY_PITCH_LIMIT] {
            samples[7].state.body.pitch = pitch;
            assert_eq!(
                status_from(r, Some(&samples)),
                CaseStatus::Unflyable {
                    max_body_pitch: pitch.abs()
                }
            );
        }
    }
}
