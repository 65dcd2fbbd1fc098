//! The paper's findings (MODEL.md §8) checked against a sweep of this model.

use serde::{Deserialize, Serialize};

use crate::cycle::CycleSample;
use crate::sweep::CaseResult;

/// One finding of the paper and whether this model reproduces it, with the numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// What the paper reports.
    pub statement: String,
    /// True when reproduced, false when not, None when the sweep lacks the cases.
    pub reproduced: Option<bool>,
    /// The numbers behind the verdict.
    pub evidence: String,
}

/// Converged cases at one speed.
fn at_speed(results: &[CaseResult], speed: f64) -> Vec<&CaseResult> {
    results
        .iter()
        .filter(|r| (r.trim.case.speed - speed).abs() < 1e-9 && r.cot().is_some())
        .collect()
}

/// The converged case nearest to (speed, ξ, Σ°), within 1e-6.
pub fn find_case(
    results: &[CaseResult],
    speed: f64,
    twist: f64,
    fold_deg: f64,
) -> Option<&CaseResult> {
    results.iter().find(|r| {
        let c = &r.trim.case;
        (c.speed - speed).abs() < 1e-9
            && (c.twist_ratio - twist).abs() < 1e-6
            && (c.fold_amplitude.to_degrees() - fold_deg).abs() < 1e-6
            && r.cot().is_some()
    })
}

/// The lowest-COT converged case at `speed`.
pub fn best_case(results: &[CaseResult], speed: f64) -> Option<&CaseResult> {
    at_speed(results, speed)
        .into_iter()
        .min_by(|a, b| a.cot().unwrap().total_cmp(&b.cot().unwrap()))
}

fn describe(r: &CaseResult) -> String {
    format!(
        "ξ = {:.2}, Σ = {:.0}°: COT {:.3}",
        r.trim.case.twist_ratio,
        r.trim.case.fold_amplitude.to_degrees(),
        r.cot().unwrap_or(f64::NAN)
    )
}

/// Upstroke extremes of one wingbeat: (min total lift, min total thrust, min thrust of
/// the 3/4-semispan (handwing) segment over the whole cycle), all / (m g).
pub fn upstroke_extremes(samples: &[CycleSample]) -> (f64, f64, f64) {
    let up = samples
        .iter()
        .filter(|s| s.state.phase.rem_euclid(std::f64::consts::TAU) >= std::f64::consts::PI);
    let min_lift = up.clone().map(|s| s.lift).fold(f64::INFINITY, f64::min);
    let min_thrust = up.map(|s| s.thrust).fold(f64::INFINITY, f64::min);
    let hand_min = samples
        .iter()
        .map(|s| s.three_quarter.thrust)
        .fold(f64::INFINITY, f64::min);
    (min_lift, min_thrust, hand_min)
}

/// A claim about where the best case lies: the speed (m/s), the statement, and the test
/// the best case at that speed must pass.
type BestClaim = (f64, &'static str, Box<dyn Fn(&CaseResult) -> bool>);

/// Evaluates the findings of MODEL.md §8 on a sweep (`results`) and on the wingbeats of
/// the 5 m/s cases (ξ, Σ°) = (1, 0), (1, 45) and (3, 0) given in `cycles_5ms`.
pub fn evaluate(
    results: &[CaseResult],
    cycles_5ms: &[((f64, f64), Vec<CycleSample>)],
) -> Vec<Finding> {
    let mut out = Vec::new();

    // 1. Upstroke negative lift and thrust shrink with twist or fold; handwing thrust.
    let cyc = |xi: f64, fold: f64| {
        cycles_5ms
            .iter()
            .find(|((a, b), _)| (*a - xi).abs() < 1e-9 && (*b - fold).abs() < 1e-9)
            .map(|(_, s)| upstroke_extremes(s))
    };
    match (cyc(1.0, 0.0), cyc(1.0, 45.0), cyc(3.0, 0.0)) {
        (Some(base), Some(fold), Some(twist)) => {
            for (name, case) in [("fold (Σ = 45°)", fold), ("twist (ξ = 3)", twist)] {
                out.push(Finding {
                    statement: format!("With {name}, negative lift and thrust in the upstroke shrink (5 m/s)"),
                    reproduced: Some(case.0 > base.0 && case.1 > base.1),
                    evidence: format!(
                        "upstroke minimum lift/weight {:.2} → {:.2}, thrust/weight {:.2} → {:.2} (flat wing → {name})",
                        base.0, case.0, base.1, case.1
                    ),
                });
            }
            out.push(Finding {
                statement: "The handwing can give positive thrust throughout the cycle (5 m/s, Σ = 45°)".into(),
                reproduced: Some(fold.2 > 0.0),
                evidence: format!(
                    "minimum thrust/weight of the 3/4-semispan segment over the cycle: Σ = 45° {:.4}, flat {:.4}",
                    fold.2, base.2
                ),
            });
        }
        _ => out.push(Finding {
            statement: "With twist or fold, negative lift and thrust in the upstroke shrink".into(),
            reproduced: None,
            evidence: "the 5 m/s wingbeats were not all trimmed".into(),
        }),
    }

    // 2. Σ = 45° lowers COT at every speed (against Σ = 0, same ξ = 1).
    let mut all = true;
    let mut ev = Vec::new();
    let mut any = false;
    for u in [2.0, 5.0, 8.0] {
        match (
            find_case(results, u, 1.0, 0.0),
            find_case(results, u, 1.0, 45.0),
        ) {
            (Some(a), Some(b)) => {
                any = true;
                let (ca, cb) = (a.cot().unwrap(), b.cot().unwrap());
                all &= cb < ca;
                ev.push(format!("{u} m/s: Σ = 0° {ca:.3} → Σ = 45° {cb:.3}"));
            }
            _ => {
                all = false;
                ev.push(format!("{u} m/s: a case did not converge"));
            }
        }
    }
    out.push(Finding {
        statement: "Fold at Σ = 45° lowers COT at every speed (ξ = 1)".into(),
        reproduced: any.then_some(all),
        evidence: ev.join("; "),
    });

    // 3–5. Where the best case lies at each speed.
    let best_claims: [BestClaim; 3] = [
        (
            8.0,
            "At 8 m/s the best is Σ ≈ 45° without twist (ξ = 1)",
            Box::new(|r: &CaseResult| {
                (r.trim.case.twist_ratio - 1.0).abs() < 0.26
                    && (r.trim.case.fold_amplitude.to_degrees() - 45.0).abs() <= 15.0
            }),
        ),
        (
            2.0,
            "At 2 m/s the best is ξ = 3 with Σ ≈ 45°",
            Box::new(|r: &CaseResult| {
                (r.trim.case.twist_ratio - 3.0).abs() < 0.26
                    && (r.trim.case.fold_amplitude.to_degrees() - 45.0).abs() <= 15.0
            }),
        ),
        (
            5.0,
            "At 5 m/s the best is Σ ≈ 45° with ξ ≈ 2",
            Box::new(|r: &CaseResult| {
                (r.trim.case.twist_ratio - 2.0).abs() <= 0.5
                    && (r.trim.case.fold_amplitude.to_degrees() - 45.0).abs() <= 15.0
            }),
        ),
    ];
    for (u, statement, ok) in best_claims.iter() {
        let best = best_case(results, *u);
        out.push(Finding {
            statement: (*statement).into(),
            reproduced: best.map(ok),
            evidence: best.map_or("no converged case".into(), |b| {
                format!("best here: {}", describe(b))
            }),
        });
    }

    // COT flat for Σ > 40° at 5 m/s (at the best twist): spread within 10 %.
    if let Some(best) = best_case(results, 5.0) {
        let xi = best.trim.case.twist_ratio;
        let row: Vec<f64> = at_speed(results, 5.0)
            .into_iter()
            .filter(|r| {
                (r.trim.case.twist_ratio - xi).abs() < 1e-9
                    && r.trim.case.fold_amplitude.to_degrees() > 40.0
            })
            .map(|r| r.cot().unwrap())
            .collect();
        if row.len() >= 2 {
            let (lo, hi) = row
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| {
                    (a.min(c), b.max(c))
                });
            out.push(Finding {
                statement: "At 5 m/s COT is flat for Σ > 40°".into(),
                reproduced: Some(hi / lo - 1.0 <= 0.10),
                evidence: format!("ξ = {xi:.2}, Σ > 40°: COT from {lo:.3} to {hi:.3} ({:.1} % spread; flat = within 10 %)", 100.0 * (hi / lo - 1.0)),
            });
        }
        out.push(Finding {
            statement: "Optimal COT at 5 m/s ≈ 1.3".into(),
            reproduced: Some((best.cot().unwrap() - 1.3).abs() <= 0.3),
            evidence: format!(
                "best at 5 m/s: {} (within ±0.3 of 1.3 counts)",
                describe(best)
            ),
        });
    }

    // Peak power cut by fold at 5 m/s.
    if let (Some(flat), Some(best)) = (find_case(results, 5.0, 1.0, 0.0), best_case(results, 5.0)) {
        let (pf, pb) = (
            flat.metrics.unwrap().peak_power,
            best.metrics.unwrap().peak_power,
        );
        out.push(Finding {
            statement: "Fold cuts the peak power at 5 m/s (paper: about 80 W → 10 W, 8×)".into(),
            reproduced: Some(pb < pf),
            evidence: format!(
                "peak P_tot: ξ = 1, Σ = 0° {pf:.2} W; best case ({}) {pb:.2} W; ratio {:.2}× (magnitudes are not comparable: MODEL.md §8)",
                describe(best),
                pf / pb
            ),
        });
    }

    // Range of COT at 8 m/s narrower than at 2 and 5 m/s.
    let range = |u: f64| {
        let cots: Vec<f64> = at_speed(results, u)
            .iter()
            .map(|r| r.cot().unwrap())
            .collect();
        if cots.len() < 2 {
            return None;
        }
        let lo = cots.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = cots.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        Some((lo, hi))
    };
    if let (Some(r2), Some(r5), Some(r8)) = (range(2.0), range(5.0), range(8.0)) {
        let w = |r: (f64, f64)| r.1 - r.0;
        out.push(Finding {
            statement: "The range of COT at 8 m/s is much narrower than at 2 and 5 m/s".into(),
            reproduced: Some(w(r8) < w(r2) && w(r8) < w(r5)),
            evidence: format!(
                "COT ranges: 2 m/s {:.3}–{:.3}; 5 m/s {:.3}–{:.3}; 8 m/s {:.3}–{:.3}",
                r2.0, r2.1, r5.0, r5.1, r8.0, r8.1
            ),
        });
    }
    out
}
