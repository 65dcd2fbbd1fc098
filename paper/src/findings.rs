//! The paper's findings checked against a study of this model: for each a verdict, the
//! numbers, and a sentence saying why (which quantity moved, on which Θ_p branch, against
//! which neighbours). Verdicts rest on flyable orbits only.

use std::f64::consts::{PI, TAU};

use batwing_model::wingbeat::WingbeatSample;
use serde::{Deserialize, Serialize};

use crate::study::{Flyable, Study, StudyCase};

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

/// Upstroke extremes of one wingbeat: (min total lift, min total thrust, min thrust of
/// the 3/4-semispan (handwing) segment over the whole wingbeat), all / (m g). Lift and thrust
/// are both wings'; the segment is one wing's.
pub fn upstroke_extremes(samples: &[WingbeatSample]) -> (f64, f64, f64) {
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
pub fn in_upstroke(s: &WingbeatSample) -> bool {
    s.state.wingbeat_phase.rem_euclid(TAU) >= PI
}

/// Mean of `g` over the upstroke samples.
fn upstroke_mean(samples: &[WingbeatSample], g: impl Fn(&WingbeatSample) -> f64) -> f64 {
    let v: Vec<f64> = samples.iter().filter(|s| in_upstroke(s)).map(g).collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// The sample where P_tot peaks.
fn peak_sample(samples: &[WingbeatSample]) -> Option<&WingbeatSample> {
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
        let (sa, sb) = (a.samples, b.samples);
        let (ea, eb) = (upstroke_extremes(sa), upstroke_extremes(sb));
        let alpha = |s: &[WingbeatSample]| upstroke_mean(s, |x| x.three_quarter.alpha.to_degrees());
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
                branch_sentence(&a, &b)
            ),
        });
    }
    let statement = "The handwing can give positive thrust throughout the cycle (5 m/s, Σ = 45°)";
    let (Some(a), Some(b)) = (flat, study.flyable(5.0, 1.0, 45.0)) else {
        out.push(missing(statement, "5 m/s ξ = 1, Σ = 0° or ξ = 1, Σ = 45°"));
        return;
    };
    let (sa, sb) = (a.samples, b.samples);
    let negative_share = |s: &[WingbeatSample]| {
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
                let (ca, cb) = (a.cot, b.cot);
                all &= cb < ca;
                ev.push(format!("{u} m/s: Σ = 0° {ca:.3} → Σ = 45° {cb:.3}"));
                why.push(format!(
                    "at {u} m/s P̄ {:.3} → {:.3} W ({:+.1} %) with f {:.2} → {:.2} Hz; {}",
                    a.mean_power(),
                    b.mean_power(),
                    pct(a.mean_power(), b.mean_power()),
                    a.frequency(),
                    b.frequency(),
                    branch_sentence(&a, &b)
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
        let paper = match study.case(u, pxi, ps).map(|p| (p, p.flyable())) {
            Some((_, Some(pf))) => format!(
                "the paper's case ξ = {pxi}, Σ = {ps}° has COT {:.3} ({:+.1} % above the best)",
                pf.cot,
                pct(best.cot, pf.cot)
            ),
            Some((p, None)) => format!("the paper's case ξ = {pxi}, Σ = {ps}° is {}", p.failure()),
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
            why: format!("{paper}; {}", neighbour_sentence(study, &best)),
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
    let fly: Vec<Flyable<'_>> = row.iter().filter_map(|c| c.flyable()).collect();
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
    let (Some(lo), Some(hi)) = (
        fly.iter().min_by(|a, b| a.cot.total_cmp(&b.cot)),
        fly.iter().max_by(|a, b| a.cot.total_cmp(&b.cot)),
    ) else {
        out.push(missing(
            statement,
            &format!("at ξ = {xi}, fewer than two folds above 40°"),
        ));
        return;
    };
    let (cl, ch) = (lo.cot, hi.cot);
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
    let c = best.cot;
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
    let (pa, pb) = (a.metrics.peak_power, b.metrics.peak_power);
    let ratio = pa / pb;
    let at = |c: &Flyable<'_>| {
        peak_sample(c.samples).map_or((f64::NAN, f64::NAN), |s| {
            (s.t_over_period, s.fold.to_degrees())
        })
    };
    let ((ta, _), (tb, sb)) = (at(&a), at(&b));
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
            branch_sentence(&a, &b)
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
        let cots: Vec<f64> = study.flyable_at(u).iter().map(|c| c.cot).collect();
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
                .max_by(|a, b| a.cot.total_cmp(&b.cot))
                .map_or(String::new(), |c| c.describe()),
            fast_orbits(study, 8.0),
            r2.2, r5.2, r8.2, dropped(2.0), dropped(5.0), dropped(8.0)
        ),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::tests::study_results;
    use batwing_model::params::Params;
    use batwing_model::WingBody;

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
