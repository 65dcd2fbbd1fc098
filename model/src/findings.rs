//! The paper's findings checked against a sweep of this model: for each a
//! verdict, the numbers, and a sentence saying why (which quantity moved, on which Θ_p
//! branch, against which neighbours). Verdicts rest on flyable orbits only.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use serde::{Deserialize, Serialize};

use crate::cycle::{wingbeat, CycleSample};
use crate::dynamics::WingBody;
use crate::sweep::CaseResult;

/// Largest |θ_b| a flyable orbit may reach over its wingbeat, rad (90°: the body stays upright).
pub const FLYABLE_BODY_PITCH_LIMIT: f64 = FRAC_PI_2;

/// What a trimmed case offers the findings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CaseStatus {
    /// A converged periodic orbit with |θ_b(t)| < [`FLYABLE_BODY_PITCH_LIMIT`] all cycle.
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
pub fn max_body_pitch(samples: &[CycleSample]) -> f64 {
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
fn status_from(r: &CaseResult, samples: Option<&[CycleSample]>) -> CaseStatus {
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

/// One finding of the paper and whether this model reproduces it, with the numbers and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// What the paper reports.
    pub statement: String,
    /// True when reproduced, false when not, None when the sweep lacks flyable cases for it.
    pub reproduced: Option<bool>,
    /// The numbers behind the verdict.
    pub evidence: String,
    /// Why: which quantity moved, on which branch, against which neighbours.
    pub why: String,
}

/// One case of a study with its status and (for converged cases) its wingbeat.
#[derive(Debug, Clone)]
pub struct StudyCase<'a> {
    /// The trim and its cycle figures.
    pub result: &'a CaseResult,
    /// Flyable, unflyable or not converged.
    pub status: CaseStatus,
    /// The wingbeat of the orbit, when one was found.
    pub samples: Option<Vec<CycleSample>>,
}

impl StudyCase<'_> {
    /// Speed (m/s), ξ and Σ (degrees) of the case.
    pub fn key(&self) -> (f64, f64, f64) {
        let c = &self.result.trim.case;
        (c.speed, c.twist_ratio, c.fold_amplitude.to_degrees())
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
        self.result.trim.orbit.as_ref().map_or(f64::NAN, |o| {
            crate::trim::wrap_phase(o.command.pitch_phase).to_degrees()
        })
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
    pub fn flyable(&self, speed: f64, twist: f64, fold_deg: f64) -> Option<&StudyCase<'a>> {
        self.case(speed, twist, fold_deg)
            .filter(|c| c.status == CaseStatus::Flyable)
    }

    /// Flyable cases at one speed.
    pub fn flyable_at(&self, speed: f64) -> Vec<&StudyCase<'a>> {
        self.cases
            .iter()
            .filter(|c| (c.key().0 - speed).abs() < 1e-9 && c.cot().is_some())
            .collect()
    }

    /// The lowest-COT flyable case at `speed`.
    pub fn best(&self, speed: f64) -> Option<&StudyCase<'a>> {
        self.flyable_at(speed)
            .into_iter()
            .min_by(|a, b| a.cot().unwrap().total_cmp(&b.cot().unwrap()))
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

/// Upstroke extremes of one wingbeat: (min total lift, min total thrust, min thrust of
/// the 3/4-semispan (handwing) segment over the whole cycle), all / (m g). Lift and thrust
/// are both wings'; the segment is one wing's.
pub fn upstroke_extremes(samples: &[CycleSample]) -> (f64, f64, f64) {
    let up = samples.iter().filter(|s| in_upstroke(s));
    let min_lift = up.clone().map(|s| s.lift).fold(f64::INFINITY, f64::min);
    let min_thrust = up.map(|s| s.thrust).fold(f64::INFINITY, f64::min);
    let hand_min = samples
        .iter()
        .map(|s| s.three_quarter.thrust)
        .fold(f64::INFINITY, f64::min);
    (min_lift, min_thrust, hand_min)
}

/// True in the upstroke, ψ ∈ [π, 2π).
pub fn in_upstroke(s: &CycleSample) -> bool {
    s.state.phase.rem_euclid(TAU) >= PI
}

/// Mean of `g` over the upstroke samples.
fn upstroke_mean(samples: &[CycleSample], g: impl Fn(&CycleSample) -> f64) -> f64 {
    let v: Vec<f64> = samples.iter().filter(|s| in_upstroke(s)).map(g).collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// The sample where P_tot peaks.
fn peak_sample(samples: &[CycleSample]) -> Option<&CycleSample> {
    samples.iter().max_by(|a, b| a.power.total_cmp(&b.power))
}

/// "the trim stays on the Θp ≈ 40° branch" or "the trim moves to another branch (Θp 40° → 150°)".
fn branch_sentence(a: &StudyCase<'_>, b: &StudyCase<'_>) -> String {
    let (pa, pb) = (a.pitch_phase_deg(), b.pitch_phase_deg());
    let d = (pb - pa + 540.0).rem_euclid(360.0) - 180.0;
    if d.abs() < 30.0 {
        format!("both orbits lie on the same branch (Θp {pa:.0}° → {pb:.0}°)")
    } else {
        format!("the trim moves to another branch (Θp {pa:.0}° → {pb:.0}°), so the whole stroke is timed differently")
    }
}

/// Percentage change from `a` to `b`.
fn pct(a: f64, b: f64) -> f64 {
    100.0 * (b / a - 1.0)
}

/// "ξ = 2, Σ = 30° 0.871 (+2.1 %)" for every neighbour, unusable ones named.
fn neighbour_sentence(study: &Study<'_>, best: &StudyCase<'_>) -> String {
    let cb = best.cot().unwrap_or(f64::NAN);
    let parts: Vec<String> = study
        .neighbours(best)
        .into_iter()
        .map(|n| match n.cot() {
            Some(c) => format!("{} {c:.3} ({:+.1} %)", n.label(), pct(cb, c)),
            None => format!("{} has no flyable orbit", n.label()),
        })
        .collect();
    if parts.is_empty() {
        "it has no neighbours in this grid".into()
    } else {
        format!("its neighbours: {}", parts.join("; "))
    }
}

/// A claim about where the best case lies: the speed (m/s), the statement, the paper's
/// case (ξ, Σ°) and the test the best case at that speed must pass.
type BestClaim = (f64, &'static str, (f64, f64), fn(f64, f64) -> bool);

/// Evaluates the paper's findings on a study, in the order of the report.
pub fn evaluate(study: &Study<'_>) -> Vec<Finding> {
    let mut out = Vec::new();
    upstroke_findings(study, &mut out);
    fold_cot_finding(study, &mut out);
    best_case_findings(study, &mut out);
    flat_fold_finding(study, &mut out);
    optimal_cot_finding(study, &mut out);
    peak_power_finding(study, &mut out);
    cot_range_finding(study, &mut out);
    out
}

fn missing(statement: &str, what: &str) -> Finding {
    Finding {
        statement: statement.into(),
        reproduced: None,
        evidence: format!("{what} has no flyable orbit in this study"),
        why: "a verdict needs flyable orbits; see the list of cases without one".into(),
    }
}

/// With twist or fold, negative lift and thrust in the upstroke shrink; the handwing thrust.
fn upstroke_findings(study: &Study<'_>, out: &mut Vec<Finding>) {
    let flat = study.flyable(5.0, 1.0, 0.0);
    for (name, xi, fold) in [("fold (Σ = 45°)", 1.0, 45.0), ("twist (ξ = 3)", 3.0, 0.0)] {
        let statement =
            format!("With {name}, negative lift and thrust in the upstroke shrink (5 m/s)");
        let (Some(a), Some(b)) = (flat, study.flyable(5.0, xi, fold)) else {
            out.push(missing(
                &statement,
                &format!("5 m/s ξ = 1, Σ = 0° or ξ = {xi}, Σ = {fold}°"),
            ));
            continue;
        };
        let (sa, sb) = (a.samples.as_deref().unwrap(), b.samples.as_deref().unwrap());
        let (ea, eb) = (upstroke_extremes(sa), upstroke_extremes(sb));
        let alpha = |s: &[CycleSample]| upstroke_mean(s, |x| x.three_quarter.alpha.to_degrees());
        let (aa, ab) = (alpha(sa), alpha(sb));
        let lift_shrinks = eb.0 > ea.0;
        let thrust_shrinks = eb.1 > ea.1;
        let moved = match (lift_shrinks, thrust_shrinks) {
            (true, true) => "both upstroke minima rise".to_string(),
            (true, false) => "the lift minimum rises but the thrust minimum falls".to_string(),
            (false, true) => "the thrust minimum rises but the lift minimum falls".to_string(),
            (false, false) => "both upstroke minima fall".to_string(),
        };
        out.push(Finding {
            statement,
            reproduced: Some(lift_shrinks && thrust_shrinks),
            evidence: format!(
                "upstroke minimum of total lift/weight (both wings) {:.2} → {:.2}, of total thrust/weight {:.2} → {:.2} (flat wing → {name})",
                ea.0, eb.0, ea.1, eb.1
            ),
            why: format!(
                "{moved}: the mean upstroke eAoA at 3/4 semispan goes {aa:.1}° → {ab:.1}° and f {:.2} → {:.2} Hz; {}",
                a.frequency(),
                b.frequency(),
                branch_sentence(a, b)
            ),
        });
    }
    let statement = "The handwing can give positive thrust throughout the cycle (5 m/s, Σ = 45°)";
    let (Some(a), Some(b)) = (flat, study.flyable(5.0, 1.0, 45.0)) else {
        out.push(missing(statement, "5 m/s ξ = 1, Σ = 0° or ξ = 1, Σ = 45°"));
        return;
    };
    let (sa, sb) = (a.samples.as_deref().unwrap(), b.samples.as_deref().unwrap());
    let negative_share = |s: &[CycleSample]| {
        100.0 * s.iter().filter(|x| x.three_quarter.thrust < 0.0).count() as f64 / s.len() as f64
    };
    let (ha, hb) = (upstroke_extremes(sa).2, upstroke_extremes(sb).2);
    let where_min = sb
        .iter()
        .min_by(|x, y| x.three_quarter.thrust.total_cmp(&y.three_quarter.thrust))
        .map_or(f64::NAN, |x| x.t_over_period);
    out.push(Finding {
        statement: statement.into(),
        reproduced: Some(hb > 0.0),
        evidence: format!(
            "minimum thrust/weight of the 3/4-semispan segment (one wing) over the cycle: flat {ha:.4}, Σ = 45° {hb:.4}"
        ),
        why: format!(
            "the handwing segment pushes backwards for {:.0} % of the flat wing's cycle and {:.0} % of the folded wing's; the folded wing's minimum is at t/T = {where_min:.2} ({})",
            negative_share(sa),
            negative_share(sb),
            if where_min >= 0.5 { "upstroke" } else { "downstroke" }
        ),
    });
}

/// Σ = 45° lowers COT at every speed (ξ = 1).
fn fold_cot_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let mut all = true;
    let mut any = false;
    let mut ev = Vec::new();
    let mut why = Vec::new();
    for u in study.speeds() {
        match (study.flyable(u, 1.0, 0.0), study.flyable(u, 1.0, 45.0)) {
            (Some(a), Some(b)) => {
                any = true;
                let (ca, cb) = (a.cot().unwrap(), b.cot().unwrap());
                all &= cb < ca;
                ev.push(format!("{u} m/s: Σ = 0° {ca:.3} → Σ = 45° {cb:.3}"));
                why.push(format!(
                    "at {u} m/s P̄ {:.3} → {:.3} W ({:+.1} %) with f {:.2} → {:.2} Hz; {}",
                    a.mean_power(),
                    b.mean_power(),
                    pct(a.mean_power(), b.mean_power()),
                    a.frequency(),
                    b.frequency(),
                    branch_sentence(a, b)
                ));
            }
            _ => {
                all = false;
                ev.push(format!(
                    "{u} m/s: ξ = 1 at Σ = 0° or 45° has no flyable orbit"
                ));
            }
        }
    }
    out.push(Finding {
        statement: "Fold at Σ = 45° lowers COT at every speed (ξ = 1)".into(),
        reproduced: any.then_some(all),
        evidence: ev.join("; "),
        why: if why.is_empty() {
            "no speed has both cases flyable".into()
        } else {
            format!(
                "at fixed speed COT moves with P̄ alone (COT = P̄ / (m g U)): {}",
                why.join("; ")
            )
        },
    });
}

/// Where the best case lies at 8, 2 and 5 m/s.
fn best_case_findings(study: &Study<'_>, out: &mut Vec<Finding>) {
    let claims: [BestClaim; 3] = [
        (
            8.0,
            "At 8 m/s the best is Σ ≈ 45° without twist (ξ = 1)",
            (1.0, 45.0),
            |xi, s| (xi - 1.0).abs() < 0.26 && (s - 45.0).abs() <= 15.0,
        ),
        (
            2.0,
            "At 2 m/s the best is ξ = 3 with Σ ≈ 45°",
            (3.0, 45.0),
            |xi, s| (xi - 3.0).abs() < 0.26 && (s - 45.0).abs() <= 15.0,
        ),
        (
            5.0,
            "At 5 m/s the best is Σ ≈ 45° with ξ ≈ 2",
            (2.0, 45.0),
            |xi, s| (xi - 2.0).abs() <= 0.5 && (s - 45.0).abs() <= 15.0,
        ),
    ];
    for (u, statement, (pxi, ps), ok) in claims {
        let Some(best) = study.best(u) else {
            out.push(missing(statement, &format!("no case at {u} m/s")));
            continue;
        };
        let (_, xi, s) = best.key();
        let paper = match study.case(u, pxi, ps) {
            Some(p) if p.cot().is_some() => format!(
                "the paper's case ξ = {pxi}, Σ = {ps}° has COT {:.3} ({:+.1} % above the best)",
                p.cot().unwrap(),
                pct(best.cot().unwrap(), p.cot().unwrap())
            ),
            Some(p) => format!("the paper's case ξ = {pxi}, Σ = {ps}° is {}", p.failure()),
            None => format!("the paper's case ξ = {pxi}, Σ = {ps}° is not in this grid"),
        };
        let n_fly = study.flyable_at(u).len();
        let n_all = study
            .cases
            .iter()
            .filter(|c| (c.key().0 - u).abs() < 1e-9)
            .count();
        out.push(Finding {
            statement: statement.into(),
            reproduced: Some(ok(xi, s)),
            evidence: format!(
                "best of the {n_fly} flyable cases (of {n_all}) at {u} m/s: {}",
                best.describe()
            ),
            why: format!("{paper}; {}", neighbour_sentence(study, best)),
        });
    }
}

/// At 5 m/s COT is flat for Σ > 40° (at the best twist): spread within 10 %.
fn flat_fold_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let statement = "At 5 m/s COT is flat for Σ > 40°";
    let Some(best) = study.best(5.0) else {
        out.push(missing(statement, "no case at 5 m/s"));
        return;
    };
    let xi = best.key().1;
    let row: Vec<&StudyCase<'_>> = study
        .cases
        .iter()
        .filter(|c| {
            let (u, x, s) = c.key();
            (u - 5.0).abs() < 1e-9 && (x - xi).abs() < 1e-9 && s > 40.0
        })
        .collect();
    let fly: Vec<&&StudyCase<'_>> = row.iter().filter(|c| c.cot().is_some()).collect();
    let dropped: Vec<String> = row
        .iter()
        .filter(|c| c.cot().is_none())
        .map(|c| format!("{} ({})", c.label(), c.failure()))
        .collect();
    if fly.len() < 2 {
        out.push(missing(
            statement,
            &format!("at ξ = {xi}, fewer than two folds above 40°"),
        ));
        return;
    }
    let lo = fly
        .iter()
        .min_by(|a, b| a.cot().unwrap().total_cmp(&b.cot().unwrap()))
        .unwrap();
    let hi = fly
        .iter()
        .max_by(|a, b| a.cot().unwrap().total_cmp(&b.cot().unwrap()))
        .unwrap();
    let (cl, ch) = (lo.cot().unwrap(), hi.cot().unwrap());
    let spread = pct(cl, ch);
    out.push(Finding {
        statement: statement.into(),
        reproduced: Some(spread <= 10.0),
        evidence: format!(
            "ξ = {xi} (the best twist), {} flyable folds above 40°: COT from {cl:.3} to {ch:.3} ({spread:.1} % spread; flat = within 10 %)",
            fly.len()
        ),
        why: format!(
            "the lowest is at Σ = {:.0}° and the highest at Σ = {:.0}° (P̄ {:.3} and {:.3} W, f {:.2} and {:.2} Hz){}",
            lo.key().2,
            hi.key().2,
            lo.mean_power(),
            hi.mean_power(),
            lo.frequency(),
            hi.frequency(),
            if dropped.is_empty() {
                String::new()
            } else {
                format!("; left out: {}", dropped.join(", "))
            }
        ),
    });
}

/// Optimal COT at 5 m/s ≈ 1.3.
fn optimal_cot_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let statement = "Optimal COT at 5 m/s ≈ 1.3";
    let Some(best) = study.best(5.0) else {
        out.push(missing(statement, "no case at 5 m/s"));
        return;
    };
    let c = best.cot().unwrap();
    out.push(Finding {
        statement: statement.into(),
        reproduced: Some((c - 1.3).abs() <= 0.3),
        evidence: format!("best at 5 m/s: {} (within ±0.3 of 1.3 counts)", best.describe()),
        why: format!(
            "COT = P̄ / (m g U) with P̄ = {:.3} W at U = 5 m/s; the power level depends on the mass layout and shoulder position the paper does not state, so this is a magnitude, not a trend",
            best.mean_power()
        ),
    });
}

/// Fold alone (ξ = 1, Σ 0° → 45°) cuts the peak power at 5 m/s; the paper has 8×.
fn peak_power_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let statement = "Fold cuts the peak power at 5 m/s (paper: about 80 W → 10 W, 8×)";
    let (Some(a), Some(b)) = (study.flyable(5.0, 1.0, 0.0), study.flyable(5.0, 1.0, 45.0)) else {
        out.push(missing(statement, "5 m/s ξ = 1 at Σ = 0° or 45°"));
        return;
    };
    let (pa, pb) = (
        a.result.metrics.unwrap().peak_power,
        b.result.metrics.unwrap().peak_power,
    );
    let ratio = pa / pb;
    let at = |c: &StudyCase<'_>| {
        let s = peak_sample(c.samples.as_deref().unwrap()).unwrap();
        (s.t_over_period, s.fold.to_degrees())
    };
    let ((ta, _), (tb, sb)) = (at(a), at(b));
    out.push(Finding {
        statement: statement.into(),
        reproduced: Some(pb < pa),
        evidence: format!(
            "fold alone (ξ = 1, Σ 0° → 45°): peak P_tot (both wings) {pa:.2} W → {pb:.2} W, a cut of {ratio:.2}× against the paper's 8×"
        ),
        why: format!(
            "the peak comes at t/T = {ta:.2} on the flat wing and {tb:.2} on the folded one, in the downstroke where the fold angle is small (σ = {sb:.0}° there), so fold changes the peak mainly through f ({:.2} → {:.2} Hz) and the pitch timing ({}); the paper's 80 W is not reachable with these masses",
            a.frequency(),
            b.frequency(),
            branch_sentence(a, b)
        ),
    });
}

/// The flyable cases at `speed` that flap faster than 1.5× the speed's median frequency
/// (orbits on a far branch of the family), in words.
fn fast_orbits(study: &Study<'_>, speed: f64) -> String {
    let fly = study.flyable_at(speed);
    let mut f: Vec<f64> = fly.iter().map(|c| c.frequency()).collect();
    if f.is_empty() {
        return "no flyable case".into();
    }
    f.sort_by(f64::total_cmp);
    let median = f[f.len() / 2];
    let fast: Vec<String> = fly
        .iter()
        .filter(|c| c.frequency() > 1.5 * median)
        .map(|c| c.describe())
        .collect();
    if fast.is_empty() {
        format!(
            "no flyable case at {speed} m/s flaps faster than 1.5× the median f ({median:.2} Hz)"
        )
    } else {
        format!(
            "{} of the flyable cases at {speed} m/s flap faster than 1.5× the median f ({median:.2} Hz), on another branch of the family: {}",
            fast.len(),
            fast.join("; ")
        )
    }
}

/// The range of COT at 8 m/s is narrower than at 2 and 5 m/s.
fn cot_range_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let statement = "The range of COT at 8 m/s is much narrower than at 2 and 5 m/s";
    let range = |u: f64| {
        let cots: Vec<f64> = study
            .flyable_at(u)
            .iter()
            .map(|c| c.cot().unwrap())
            .collect();
        (cots.len() >= 2).then(|| {
            (
                cots.iter().cloned().fold(f64::INFINITY, f64::min),
                cots.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
                cots.len(),
            )
        })
    };
    let (Some(r2), Some(r5), Some(r8)) = (range(2.0), range(5.0), range(8.0)) else {
        out.push(missing(statement, "2, 5 or 8 m/s (two cases each)"));
        return;
    };
    let w = |r: (f64, f64, usize)| r.1 - r.0;
    let dropped = |u: f64| {
        study
            .cases
            .iter()
            .filter(|c| (c.key().0 - u).abs() < 1e-9 && c.cot().is_none())
            .count()
    };
    out.push(Finding {
        statement: statement.into(),
        reproduced: Some(w(r8) < w(r2) && w(r8) < w(r5)),
        evidence: format!(
            "COT ranges of the flyable cases: 2 m/s {:.3}–{:.3} (width {:.3}); 5 m/s {:.3}–{:.3} ({:.3}); 8 m/s {:.3}–{:.3} ({:.3})",
            r2.0, r2.1, w(r2), r5.0, r5.1, w(r5), r8.0, r8.1, w(r8)
        ),
        why: format!(
            "relative to each speed's best COT the range is {:.0} % at 2 m/s, {:.0} % at 5 m/s and {:.0} % at 8 m/s; the top of the 8 m/s range is {}; {}; flyable cases counted: {} at 2 m/s, {} at 5 m/s, {} at 8 m/s ({}, {} and {} without a flyable orbit left out)",
            100.0 * w(r2) / r2.0, 100.0 * w(r5) / r5.0, 100.0 * w(r8) / r8.0,
            study
                .flyable_at(8.0)
                .into_iter()
                .max_by(|a, b| a.cot().unwrap().total_cmp(&b.cot().unwrap()))
                .map_or(String::new(), |c| c.describe()),
            fast_orbits(study, 8.0),
            r2.2, r5.2, r8.2, dropped(2.0), dropped(5.0), dropped(8.0)
        ),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use crate::sweep::{sweep, SweepGrid};
    use crate::trim::TrimOptions;

    fn study_results(model: &WingBody) -> Vec<CaseResult> {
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

    #[test]
    fn findings_rest_on_the_cases_they_name() {
        let model = WingBody::new(Params::default());
        let results = study_results(&model);
        let study = Study::new(&model, &results);
        let found = evaluate(&study);
        let by = |start: &str| {
            found
                .iter()
                .find(|f| f.statement.starts_with(start))
                .unwrap()
        };
        let (c0, c45) = (results[0].cot().unwrap(), results[1].cot().unwrap());
        let fold = by("Fold at Σ = 45° lowers COT");
        assert_eq!(fold.reproduced, Some(c45 < c0));
        assert!(
            fold.evidence
                .contains(&format!("{c0:.3} → Σ = 45° {c45:.3}")),
            "{fold:?}"
        );
        assert!(fold.why.contains("P̄"), "{fold:?}");
        let (p0, p45) = (
            results[0].metrics.unwrap().peak_power,
            results[1].metrics.unwrap().peak_power,
        );
        let peak = by("Fold cuts the peak power");
        assert_eq!(peak.reproduced, Some(p45 < p0));
        assert!(
            peak.evidence.contains(&format!("{:.2}×", p0 / p45)),
            "{peak:?}"
        );
        // No 2 or 8 m/s case, and no ξ = 3 case: no verdict.
        assert_eq!(by("At 8 m/s").reproduced, None);
        assert_eq!(by("With twist (ξ = 3)").reproduced, None);
        assert_eq!(by("The range of COT").reproduced, None);
        assert!(found.iter().all(|f| !f.why.is_empty()));
        // Neighbours: the only other case at 5 m/s, one fold step away.
        let n = study.neighbours(&study.cases[0]);
        assert_eq!(n.len(), 1);
        assert_eq!(n[0].key(), study.cases[1].key());
    }
}
