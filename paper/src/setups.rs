//! The paper's unstated set-up measured: a grid of set-ups (shoulder offset Δx, Δz and
//! the armwing's share of the total mass), each trimmed over one grid of flight cases and
//! graded on every finding of the paper. What each set-up yields: its verdicts, the flat
//! wing at 5 m/s (COT, branch, body pitch) and the best case at 5 m/s.

use std::time::Instant;

use batwing_model::orbit::wrap_phase;
use batwing_model::sweep::{sweep, SweepGrid};
use batwing_model::trim::TrimOptions;
use batwing_model::{ModelError, Params, WingBody};

use crate::findings::{evaluate, Finding, Verdict};
use crate::study::{CaseStatus, Study};

/// The set-ups to try: every (Δx, Δz, m_w) of the three lists.
#[derive(Debug, Clone, PartialEq)]
pub struct SetupGrid {
    /// Shoulder offsets forward of the base parameters' shoulder, m.
    pub dx: Vec<f64>,
    /// Shoulder offsets dorsal of the base parameters' shoulder, m.
    pub dz: Vec<f64>,
    /// Armwing mass of both wings, kg; the body takes the rest of the total mass.
    pub wing_mass: Vec<f64>,
}

impl SetupGrid {
    /// Number of set-ups.
    pub fn len(&self) -> usize {
        self.dx.len() * self.dz.len() * self.wing_mass.len()
    }
    /// True when the grid has no set-up.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The set-ups in order: wing mass outermost, then Δz, then Δx.
    pub fn setups(&self) -> Vec<(f64, f64, f64)> {
        let mut v = Vec::with_capacity(self.len());
        for &m in &self.wing_mass {
            for &dz in &self.dz {
                for &dx in &self.dx {
                    v.push((dx, dz, m));
                }
            }
        }
        v
    }
}

/// One trimmed case of a set-up, reduced to what the set-up maps show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetupTrim {
    /// Flapping frequency, Hz.
    pub frequency_hz: f64,
    /// Pitch phase Θ_p, degrees in (−180, 180] (the branch).
    pub pitch_phase_deg: f64,
    /// Cost of transport.
    pub cot: f64,
    /// Largest |θ_b| over the wingbeat, degrees.
    pub max_body_pitch_deg: f64,
}

/// What one set-up yields.
#[derive(Debug, Clone)]
pub struct SetupResult {
    /// Shoulder offset forward, m.
    pub dx: f64,
    /// Shoulder offset dorsal, m.
    pub dz: f64,
    /// Armwing mass of both wings, kg.
    pub wing_mass: f64,
    /// Every finding, in the order of [`evaluate`].
    pub findings: Vec<Finding>,
    /// The flat wing (ξ 1, Σ 0°) at 5 m/s when it is flyable.
    pub flat5: Option<SetupTrim>,
    /// Why the flat wing at 5 m/s has no flyable trim ("" when it has, or is not in the grid).
    pub flat5_failure: String,
    /// The best flyable case at 5 m/s: its label ("ξ = 2, Σ = 45°") and trim.
    pub best5: Option<(String, SetupTrim)>,
    /// Flyable cases of the set-up's grid.
    pub flyable: usize,
    /// Cases in the grid.
    pub cases: usize,
    /// Wall time of the set-up, s.
    pub wall_s: f64,
}

impl SetupResult {
    /// How many findings have the verdict `v`.
    pub fn count(&self, v: Verdict) -> usize {
        self.findings
            .iter()
            .filter(|f| f.verdict == Some(v))
            .count()
    }
    /// The ranking key of "reproduces the most findings": yes, then partly, then direction
    /// only (more is better).
    pub fn score(&self) -> (usize, usize, usize) {
        (
            self.count(Verdict::Yes),
            self.count(Verdict::Partly),
            self.count(Verdict::DirectionOnly),
        )
    }
}

/// `base` with the shoulder moved by (dx, dz) m and an armwing mass of `wing_mass` kg
/// (the total mass kept), checked.
pub fn setup_params(base: &Params, dx: f64, dz: f64, wing_mass: f64) -> Result<Params, ModelError> {
    let p = Params {
        shoulder_x: base.shoulder_x + dx,
        shoulder_z: base.shoulder_z + dz,
        wing_mass,
        ..base.clone()
    };
    p.validate()?;
    Ok(p)
}

/// Trims `cases` with one set-up of `base` and grades the findings on it.
pub fn run_setup(
    base: &Params,
    options: &TrimOptions,
    cases: &SweepGrid,
    (dx, dz, wing_mass): (f64, f64, f64),
) -> Result<SetupResult, ModelError> {
    let started = Instant::now();
    let model = WingBody::new(setup_params(base, dx, dz, wing_mass)?);
    let results = sweep(&model, cases, options, &|_| {})?;
    let study = Study::new(&model, &results);
    let trim_of = |c: &crate::study::Flyable<'_>| SetupTrim {
        frequency_hz: c.orbit.command.frequency_hz,
        pitch_phase_deg: wrap_phase(c.orbit.command.pitch_phase).to_degrees(),
        cot: c.cot,
        max_body_pitch_deg: crate::study::max_body_pitch(c.samples).to_degrees(),
    };
    let flat = study.case(5.0, 1.0, 0.0);
    let flat5 = flat.and_then(|c| c.flyable()).map(|c| trim_of(&c));
    let flat5_failure = match flat {
        Some(c) if c.status != CaseStatus::Flyable => c.failure(),
        _ => String::new(),
    };
    let best5 = study.best(5.0).map(|b| (b.label(), trim_of(&b)));
    Ok(SetupResult {
        dx,
        dz,
        wing_mass,
        findings: evaluate(&study),
        flat5,
        flat5_failure,
        best5,
        flyable: results.len() - study.failures().len(),
        cases: results.len(),
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Runs every set-up of `setups` in order, calling `progress` after each (k of n).
pub fn run_setups(
    base: &Params,
    options: &TrimOptions,
    cases: &SweepGrid,
    setups: &SetupGrid,
    progress: &dyn Fn(usize, usize, &SetupResult),
) -> Result<Vec<SetupResult>, ModelError> {
    let all = setups.setups();
    let n = all.len();
    let mut out = Vec::with_capacity(n);
    for (k, s) in all.into_iter().enumerate() {
        let r = run_setup(base, options, cases, s)?;
        progress(k + 1, n, &r);
        out.push(r);
    }
    Ok(out)
}

/// The set-up that reproduces the most findings ([`SetupResult::score`]); on a tie the
/// one nearest the base set-up (smallest |Δx| + |Δz|, then the first).
pub fn best_setup(results: &[SetupResult], base_wing_mass: f64) -> Option<&SetupResult> {
    results.iter().max_by(|a, b| {
        a.score().cmp(&b.score()).then_with(|| {
            let d =
                |r: &SetupResult| r.dx.abs() + r.dz.abs() + (r.wing_mass - base_wing_mass).abs();
            d(b).total_cmp(&d(a))
        })
    })
}

/// For finding `k`: the best verdict any set-up reaches, and the first set-up reaching it.
pub fn best_for_finding(results: &[SetupResult], k: usize) -> Option<(Verdict, &SetupResult)> {
    results
        .iter()
        .filter_map(|r| r.findings.get(k).and_then(|f| f.verdict).map(|v| (v, r)))
        .min_by_key(|(v, _)| *v)
}
