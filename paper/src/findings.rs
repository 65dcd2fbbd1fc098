//! The paper's findings checked against a study of this model: for each a verdict, the
//! numbers, and a sentence saying why (which quantity moved, on which Θ_p branch, against
//! which neighbours). Verdicts rest on flyable orbits only.

use std::f64::consts::{PI, TAU};

use batwing_model::wingbeat::WingbeatSample;
use serde::{Deserialize, Serialize};

use crate::study::{Flyable, Study, StudyCase};

/// How far this model reproduces a claim of the paper, graded against [`TOLERANCES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The claim holds in the model within the tolerance of its kind.
    Yes,
    /// It holds in part (some of its parts, or outside the tolerance but inside a wider one).
    Partly,
    /// Only its direction holds (the right sign, too small or too large a size).
    DirectionOnly,
    /// It does not hold.
    No,
}

impl Verdict {
    /// "yes", "partly", "direction only" or "no".
    pub fn label(&self) -> &'static str {
        match self {
            Verdict::Yes => "yes",
            Verdict::Partly => "partly",
            Verdict::DirectionOnly => "direction only",
            Verdict::No => "no",
        }
    }
}

/// The one tolerance table every verdict is graded against: the kind of claim, then
/// what "yes", "partly", "direction only" and "no" mean for it.
pub const TOLERANCES: [[&str; 5]; 5] = [
    [
        "trend (\"A lowers / shrinks B\", each part a case pair or a speed)",
        "every part changes the claimed way by ≥ 10 %",
        "some parts by ≥ 10 %, not all",
        "every part the claimed way, none by 10 %",
        "otherwise",
    ],
    [
        "magnitude (a number or a factor the paper gives)",
        "within ±25 % of the paper's",
        "within a factor 2 of it",
        "on the paper's side of \"no change\" (a factor > 1 where the paper has one > 1)",
        "otherwise",
    ],
    [
        "location (where the best case lies)",
        "the best case is within one grid step of the paper's (ξ ± 0.5, Σ ± 15°)",
        "the paper's case is within 5 % of the best COT",
        "the paper's case is within 15 % of the best COT",
        "otherwise",
    ],
    [
        "flatness (COT flat over a range)",
        "spread ≤ 10 %",
        "spread ≤ 20 %",
        "spread ≤ 40 %",
        "spread > 40 %",
    ],
    [
        "timing or sign over the wingbeat (a peak in a half-stroke, a sign throughout)",
        "every named part holds",
        "some parts hold, or the sign holds over ≥ 90 % of the wingbeat",
        "the share with the claimed sign grows against the reference case",
        "otherwise",
    ],
];

/// The size (percent) from which a trend's change counts, [`TOLERANCES`] row 1.
const TREND_PCT: f64 = 10.0;

/// Grades a trend from its parts' signed changes in percent, each multiplied by the
/// claimed direction (positive = the claimed way).
pub fn grade_trend(parts: &[f64]) -> Verdict {
    if parts.is_empty() {
        return Verdict::No;
    }
    let strong = parts.iter().filter(|p| **p >= TREND_PCT).count();
    let with = parts.iter().filter(|p| **p > 0.0).count();
    let n = parts.len();
    if strong == n {
        Verdict::Yes
    } else if strong > 0 {
        Verdict::Partly
    } else if with == n {
        Verdict::DirectionOnly
    } else {
        Verdict::No
    }
}

/// Grades a magnitude: the model's `value` against the paper's `paper`; `direction`
/// says whether the value lies on the paper's side of "no change".
pub fn grade_magnitude(value: f64, paper: f64, direction: bool) -> Verdict {
    let ratio = value / paper;
    if (ratio - 1.0).abs() <= 0.25 {
        Verdict::Yes
    } else if (0.5..=2.0).contains(&ratio) {
        Verdict::Partly
    } else if direction {
        Verdict::DirectionOnly
    } else {
        Verdict::No
    }
}

/// Grades a location claim: `near` when the best is within one grid step of the paper's
/// case, `excess_pct` the paper's case's COT above the best (None: not flyable or absent).
pub fn grade_location(near: bool, excess_pct: Option<f64>) -> Verdict {
    match (near, excess_pct) {
        (true, _) => Verdict::Yes,
        (false, Some(e)) if e <= 5.0 => Verdict::Partly,
        (false, Some(e)) if e <= 15.0 => Verdict::DirectionOnly,
        _ => Verdict::No,
    }
}

/// Grades a flatness claim by its spread in percent.
pub fn grade_flatness(spread_pct: f64) -> Verdict {
    if spread_pct <= 10.0 {
        Verdict::Yes
    } else if spread_pct <= 20.0 {
        Verdict::Partly
    } else if spread_pct <= 40.0 {
        Verdict::DirectionOnly
    } else {
        Verdict::No
    }
}

/// One claim of the paper and how far this model reproduces it, with the numbers and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// What the paper reports.
    pub statement: String,
    /// The grade ([`TOLERANCES`]); None when the study lacks flyable cases for it.
    pub verdict: Option<Verdict>,
    /// The numbers behind the verdict.
    pub evidence: String,
    /// Why: which quantity moved, on which branch, against which neighbours.
    pub why: String,
}

/// Upstroke impulses of one wingbeat, / (m g): the negative parts of total lift and of total
/// thrust (both wings) integrated over the upstroke ψ ∈ [π, 2π) and divided by the period,
/// (1/T)∫_up min(L, 0) dt and (1/T)∫_up min(T_x, 0) dt (≤ 0); and the minimum thrust of the
/// 3/4-semispan (handwing) segment of one wing over the whole wingbeat.
pub fn upstroke_impulses(samples: &[WingbeatSample]) -> (f64, f64, f64) {
    // The periodic samples (the last repeats the first), equally spaced: a rectangle rule.
    let body = &samples[..samples.len().saturating_sub(1)];
    let n = body.len().max(1) as f64;
    let up = body.iter().filter(|s| in_upstroke(s));
    let lift = up.clone().map(|s| s.lift.min(0.0)).sum::<f64>() / n;
    let thrust = up.map(|s| s.thrust.min(0.0)).sum::<f64>() / n;
    let hand_min = body
        .iter()
        .map(|s| s.three_quarter.thrust)
        .fold(f64::INFINITY, f64::min);
    (lift, thrust, hand_min)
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

/// "both orbits lie on the same branch" or "the trim moves to another branch (Θp 40° → 150°)".
fn branch_sentence(a: &StudyCase<'_>, b: &StudyCase<'_>) -> String {
    let (pa, pb) = (a.pitch_phase_deg(), b.pitch_phase_deg());
    let d = (pb - pa + 540.0).rem_euclid(360.0) - 180.0;
    if d.abs() < 30.0 {
        format!("both orbits lie on the same branch (Θp {pa:.0}° → {pb:.0}°)")
    } else {
        format!("the trim moves to another branch (Θp {pa:.0}° → {pb:.0}°), so the whole stroke is timed differently")
    }
}

/// "shrinks 51 %" or "grows 29 %" for a shrink of `pct` percent.
fn shrinks(pct: f64) -> String {
    if pct >= 0.0 {
        format!("shrinks {pct:.0} %")
    } else {
        format!("grows {:.0} %", -pct)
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

/// A claim about where the best case lies: the speed (m/s), the statement and the
/// paper's case (ξ, Σ°).
type BestClaim = (f64, &'static str, (f64, f64));

/// Evaluates the paper's claims on a study, in the order of the report.
pub fn evaluate(study: &Study<'_>) -> Vec<Finding> {
    let mut out = Vec::new();
    upstroke_findings(study, &mut out);
    fold_cot_finding(study, &mut out);
    best_case_findings(study, &mut out);
    flat_fold_finding(study, &mut out);
    optimal_cot_finding(study, &mut out);
    peak_power_finding(study, &mut out);
    cot_range_finding(study, &mut out);
    twist_by_speed_finding(study, &mut out);
    synergy_finding(study, &mut out);
    fig7_finding(study, &mut out);
    out
}

/// A claim without a verdict: `what` says, as a whole clause, what the study lacks.
fn missing(statement: &str, what: &str) -> Finding {
    Finding {
        statement: statement.into(),
        verdict: None,
        evidence: what.into(),
        why: "a verdict needs flyable orbits of the cases it names".into(),
    }
}

/// Why the case (`speed`, ξ, Σ°) has no flyable orbit here, as a clause.
fn absent(study: &Study<'_>, speed: f64, xi: f64, fold: f64) -> String {
    match study.case(speed, xi, fold) {
        None => format!("{speed} m/s ξ = {xi}, Σ = {fold}° is not in this grid"),
        Some(c) => format!("{speed} m/s {} is {}", c.label(), c.failure()),
    }
}

/// Why `speed` has no flyable case here, as a clause.
fn absent_speed(study: &Study<'_>, speed: f64) -> String {
    if study.speeds().iter().any(|u| (u - speed).abs() < 1e-9) {
        format!("no case at {speed} m/s has a flyable orbit")
    } else {
        format!("{speed} m/s is not in this grid")
    }
}

/// With twist or fold, the negative lift and thrust of the upstroke shrink (impulses).
fn upstroke_findings(study: &Study<'_>, out: &mut Vec<Finding>) {
    let flat = study.flyable(5.0, 1.0, 0.0);
    for (name, xi, fold) in [("fold (Σ = 45°)", 1.0, 45.0), ("twist (ξ = 3)", 3.0, 0.0)] {
        let statement =
            format!("With {name}, negative lift and thrust in the upstroke shrink (5 m/s)");
        let (Some(a), Some(b)) = (flat, study.flyable(5.0, xi, fold)) else {
            let what = if flat.is_none() {
                absent(study, 5.0, 1.0, 0.0)
            } else {
                absent(study, 5.0, xi, fold)
            };
            out.push(missing(&statement, &what));
            continue;
        };
        let (sa, sb) = (a.samples, b.samples);
        let (ea, eb) = (upstroke_impulses(sa), upstroke_impulses(sb));
        let alpha = |s: &[WingbeatSample]| upstroke_mean(s, |x| x.three_quarter.alpha.to_degrees());
        let (aa, ab) = (alpha(sa), alpha(sb));
        // A shrink is the claimed way: −(|b| − |a|)/|a| in percent.
        let shrink = |x: f64, y: f64| {
            if x < 0.0 {
                100.0 * (1.0 - y / x)
            } else {
                -100.0 * y.abs()
            }
        };
        let parts = [shrink(ea.0, eb.0), shrink(ea.1, eb.1)];
        out.push(Finding {
            statement,
            verdict: Some(grade_trend(&parts)),
            evidence: format!(
                "negative upstroke impulse (1/T)∫ min(·, 0) dt over the upstroke, / (m g), both wings: lift {:.3} → {:.3} ({}), thrust {:.3} → {:.3} ({}) (flat wing → {name})",
                ea.0, eb.0, shrinks(parts[0]), ea.1, eb.1, shrinks(parts[1])
            ),
            why: format!(
                "the mean upstroke eAoA at 3/4 semispan goes {aa:.1}° → {ab:.1}° and f {:.2} → {:.2} Hz; {}",
                a.frequency(),
                b.frequency(),
                branch_sentence(&a, &b)
            ),
        });
    }
    handwing_finding(study, flat, out);
}

/// The handwing can give positive thrust throughout the wingbeat (5 m/s, Σ = 45°).
fn handwing_finding(study: &Study<'_>, flat: Option<Flyable<'_>>, out: &mut Vec<Finding>) {
    let statement = "The handwing can give positive thrust throughout the cycle (5 m/s, Σ = 45°)";
    let (Some(a), Some(b)) = (flat, study.flyable(5.0, 1.0, 45.0)) else {
        let what = if flat.is_none() {
            absent(study, 5.0, 1.0, 0.0)
        } else {
            absent(study, 5.0, 1.0, 45.0)
        };
        out.push(missing(statement, &what));
        return;
    };
    let (sa, sb) = (a.samples, b.samples);
    let positive_share = |s: &[WingbeatSample]| {
        100.0 * s.iter().filter(|x| x.three_quarter.thrust > 0.0).count() as f64 / s.len() as f64
    };
    let (pa, pb) = (positive_share(sa), positive_share(sb));
    let (ha, hb) = (upstroke_impulses(sa).2, upstroke_impulses(sb).2);
    let where_min = sb
        .iter()
        .min_by(|x, y| x.three_quarter.thrust.total_cmp(&y.three_quarter.thrust))
        .map_or(f64::NAN, |x| x.t_over_period);
    let verdict = if hb > 0.0 {
        Verdict::Yes
    } else if pb >= 90.0 {
        Verdict::Partly
    } else if pb > pa {
        Verdict::DirectionOnly
    } else {
        Verdict::No
    };
    out.push(Finding {
        statement: statement.into(),
        verdict: Some(verdict),
        evidence: format!(
            "thrust of the 3/4-semispan segment (one wing) is positive over {pa:.0} % of the flat wing's wingbeat and {pb:.0} % of the folded wing's; its minimum / (m g): flat {ha:.4}, Σ = 45° {hb:.4}"
        ),
        why: format!(
            "the folded wing's minimum is at t/T = {where_min:.2} ({})",
            if where_min >= 0.5 { "upstroke" } else { "downstroke" }
        ),
    });
}

/// Σ = 45° lowers COT at every speed (ξ = 1).
fn fold_cot_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let mut parts = Vec::new();
    let mut ev = Vec::new();
    let mut why = Vec::new();
    for u in study.speeds() {
        match (study.flyable(u, 1.0, 0.0), study.flyable(u, 1.0, 45.0)) {
            (Some(a), Some(b)) => {
                let (ca, cb) = (a.cot, b.cot);
                parts.push(-pct(ca, cb));
                ev.push(format!(
                    "{u} m/s: Σ = 0° {ca:.3} → Σ = 45° {cb:.3} ({:+.1} %)",
                    pct(ca, cb)
                ));
                why.push(format!(
                    "at {u} m/s P̄ {:.3} → {:.3} W with f {:.2} → {:.2} Hz; {}",
                    a.mean_power(),
                    b.mean_power(),
                    a.frequency(),
                    b.frequency(),
                    branch_sentence(&a, &b)
                ));
            }
            _ => {
                // A speed without both cases cannot count for the claim.
                parts.push(f64::NEG_INFINITY);
                ev.push(format!(
                    "{u} m/s: {} or {}",
                    absent(study, u, 1.0, 0.0),
                    absent(study, u, 1.0, 45.0)
                ));
            }
        }
    }
    out.push(Finding {
        statement: "Fold at Σ = 45° lowers COT at every speed (ξ = 1)".into(),
        verdict: (!why.is_empty()).then(|| grade_trend(&parts)),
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
        ),
        (2.0, "At 2 m/s the best is ξ = 3 with Σ ≈ 45°", (3.0, 45.0)),
        (5.0, "At 5 m/s the best is Σ ≈ 45° with ξ ≈ 2", (2.0, 45.0)),
    ];
    for (u, statement, (pxi, ps)) in claims {
        let Some(best) = study.best(u) else {
            out.push(missing(statement, &absent_speed(study, u)));
            continue;
        };
        let (_, xi, s) = best.key();
        let near = (xi - pxi).abs() <= 0.5 + 1e-9 && (s - ps).abs() <= 15.0 + 1e-9;
        let mut excess = None;
        let paper = match study.case(u, pxi, ps).map(|p| (p, p.flyable())) {
            Some((_, Some(pf))) => {
                excess = Some(pct(best.cot, pf.cot));
                format!(
                    "the paper's case ξ = {pxi}, Σ = {ps}° has COT {:.3} ({:+.1} % above the best)",
                    pf.cot,
                    pct(best.cot, pf.cot)
                )
            }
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
            verdict: Some(grade_location(near, excess)),
            evidence: format!(
                "best of the {n_fly} flyable cases (of {n_all}) at {u} m/s: {}",
                best.describe()
            ),
            why: format!("{paper}; {}", neighbour_sentence(study, &best)),
        });
    }
}

/// At 5 m/s COT is flat for Σ > 40° (at the best twist).
fn flat_fold_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let statement = "At 5 m/s COT is flat for Σ > 40°";
    let Some(best) = study.best(5.0) else {
        out.push(missing(statement, &absent_speed(study, 5.0)));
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
    let (Some(lo), Some(hi)) = (
        fly.iter().min_by(|a, b| a.cot.total_cmp(&b.cot)),
        fly.iter().max_by(|a, b| a.cot.total_cmp(&b.cot)),
    ) else {
        out.push(missing(
            statement,
            &format!("at 5 m/s ξ = {xi} no fold above 40° has a flyable orbit"),
        ));
        return;
    };
    if fly.len() < 2 {
        out.push(missing(
            statement,
            &format!("at 5 m/s ξ = {xi} fewer than two folds above 40° have a flyable orbit"),
        ));
        return;
    }
    let (cl, ch) = (lo.cot, hi.cot);
    let spread = pct(cl, ch);
    out.push(Finding {
        statement: statement.into(),
        verdict: Some(grade_flatness(spread)),
        evidence: format!(
            "ξ = {xi} (the best twist), {} flyable folds above 40°: COT from {cl:.3} to {ch:.3} ({spread:.1} % spread)",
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
        out.push(missing(statement, &absent_speed(study, 5.0)));
        return;
    };
    let c = best.cot;
    out.push(Finding {
        statement: statement.into(),
        verdict: Some(grade_magnitude(c, 1.3, true)),
        evidence: format!("best at 5 m/s: {} ({:.2}× the paper's 1.3)", best.describe(), c / 1.3),
        why: format!(
            "COT = P̄ / (m g U) with P̄ = {:.3} W at U = 5 m/s; the power level depends on the mass layout and shoulder position the paper does not state (see the model-vs-paper section)",
            best.mean_power()
        ),
    });
}

/// Fold alone (ξ = 1, Σ 0° → 45°) cuts the peak power at 5 m/s; the paper has 8×.
fn peak_power_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let statement = "Fold cuts the peak power at 5 m/s (paper: about 80 W → 10 W, 8×)";
    let (Some(a), Some(b)) = (study.flyable(5.0, 1.0, 0.0), study.flyable(5.0, 1.0, 45.0)) else {
        out.push(missing(
            statement,
            &format!(
                "{} or {}",
                absent(study, 5.0, 1.0, 0.0),
                absent(study, 5.0, 1.0, 45.0)
            ),
        ));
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
        verdict: Some(grade_magnitude(ratio, 8.0, ratio > 1.0)),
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
        return absent_speed(study, speed);
    }
    f.sort_by(f64::total_cmp);
    let median = f[f.len() / 2];
    let fast: Vec<String> = fly
        .iter()
        .filter(|c| c.frequency() > 1.5 * median)
        .map(|c| c.describe())
        .collect();
    if fast.is_empty() {
        format!("every flyable case at {speed} m/s flaps within 1.5× the median f ({median:.2} Hz)")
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
        let lacking: Vec<String> = [2.0, 5.0, 8.0]
            .into_iter()
            .filter(|u| range(*u).is_none())
            .map(|u| format!("{u} m/s"))
            .collect();
        out.push(missing(
            statement,
            &format!(
                "{} of this grid {} fewer than two flyable cases",
                lacking.join(" and "),
                if lacking.len() == 1 { "has" } else { "have" }
            ),
        ));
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
    let parts = [-pct(w(r2), w(r8)), -pct(w(r5), w(r8))];
    out.push(Finding {
        statement: statement.into(),
        verdict: Some(grade_trend(&parts)),
        evidence: format!(
            "COT ranges of the flyable cases: 2 m/s {:.3}–{:.3} (width {:.3}); 5 m/s {:.3}–{:.3} ({:.3}); 8 m/s {:.3}–{:.3} ({:.3}): against 2 m/s the 8 m/s width {}, against 5 m/s it {}",
            r2.0, r2.1, w(r2), r5.0, r5.1, w(r5), r8.0, r8.1, w(r8), shrinks(parts[0]), shrinks(parts[1])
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

/// The headline: twist (ξ 1 → 3 at Σ = 0) lowers COT at slow flight and raises it at fast
/// flight; graded at the lowest and the highest speed of the grid where both are flyable.
fn twist_by_speed_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let statement = "Headline: twist (ξ 1 → 3, Σ = 0°) is much more effective at slow flight and costly at fast flight";
    let pairs: Vec<(f64, f64)> = study
        .speeds()
        .into_iter()
        .filter_map(
            |u| match (study.flyable(u, 1.0, 0.0), study.flyable(u, 3.0, 0.0)) {
                (Some(a), Some(b)) => Some((u, pct(a.cot, b.cot))),
                _ => None,
            },
        )
        .collect();
    let (Some(&(slow, ds)), Some(&(fast, df))) = (pairs.first(), pairs.last()) else {
        out.push(missing(
            statement,
            "no speed of this grid has both ξ = 1 and ξ = 3 at Σ = 0° flyable",
        ));
        return;
    };
    if pairs.len() < 2 {
        out.push(missing(
            statement,
            &format!("only {slow} m/s has both ξ = 1 and ξ = 3 at Σ = 0° flyable; the claim needs a slow and a fast speed"),
        ));
        return;
    }
    let ev: Vec<String> = pairs
        .iter()
        .map(|(u, d)| format!("{u} m/s {d:+.0} %"))
        .collect();
    out.push(Finding {
        statement: statement.into(),
        verdict: Some(grade_trend(&[-ds, df])),
        evidence: format!("COT change from ξ = 1 to ξ = 3 at Σ = 0°: {}", ev.join(", ")),
        why: format!(
            "graded at the slowest ({slow} m/s, the claimed way is down) and the fastest ({fast} m/s, the claimed way is up) speed with both cases flyable"
        ),
    });
}

/// Synergy: fold and twist together beat either alone at low speed (the lowest speed).
fn synergy_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let statement = "Synergy: fold and twist together do better than either alone at low speed";
    let Some(&u) = study.speeds().first() else {
        out.push(missing(statement, "this grid has no speed"));
        return;
    };
    let at_u = study.flyable_at(u);
    let best_of = |keep: &dyn Fn(f64, f64) -> bool| {
        at_u.iter()
            .filter(|c| {
                let (_, xi, s) = c.key();
                keep(xi, s)
            })
            .min_by(|a, b| a.cot.total_cmp(&b.cot))
            .copied()
    };
    let both = best_of(&|xi, s| xi > 1.0 && s > 0.0);
    let twist = best_of(&|xi, s| xi > 1.0 && s == 0.0);
    let fold = best_of(&|xi, s| xi == 1.0 && s > 0.0);
    let (Some(b), Some(t), Some(f)) = (both, twist, fold) else {
        out.push(missing(
            statement,
            &format!("at {u} m/s (the slowest speed of this grid) the grid lacks a flyable case with twist only, fold only or both"),
        ));
        return;
    };
    let single = if t.cot <= f.cot { t } else { f };
    let gain = -pct(single.cot, b.cot);
    out.push(Finding {
        statement: statement.into(),
        verdict: Some(grade_trend(&[gain])),
        evidence: format!(
            "at {u} m/s (the slowest speed of this grid) the best with both is {}, the best twist only {}, the best fold only {}: both together are {gain:.1} % below the better single one",
            b.describe(),
            t.describe(),
            f.describe()
        ),
        why: format!(
            "P̄ {:.3} W with both against {:.3} W for the better single one; {}",
            b.mean_power(),
            single.mean_power(),
            branch_sentence(&single, &b)
        ),
    });
}

/// Fig. 7: with Σ = 90° and ξ = 3 at 5 m/s the armwing lift peaks in the upstroke and the
/// handwing lift in the downstroke.
fn fig7_finding(study: &Study<'_>, out: &mut Vec<Finding>) {
    let statement = "Fig. 7: at Σ = 90°, ξ = 3 (5 m/s) the armwing lift peaks in the upstroke and the handwing lift in the downstroke";
    let Some(c) = study.flyable(5.0, 3.0, 90.0) else {
        out.push(missing(statement, &absent(study, 5.0, 3.0, 90.0)));
        return;
    };
    let peak_at = |g: &dyn Fn(&WingbeatSample) -> f64| {
        c.samples
            .iter()
            .max_by(|a, b| g(a).total_cmp(&g(b)))
            .map_or(f64::NAN, |s| s.t_over_period)
    };
    let (arm, hand) = (
        peak_at(&|s| s.quarter.lift),
        peak_at(&|s| s.three_quarter.lift),
    );
    let (arm_up, hand_down) = (arm >= 0.5, hand < 0.5);
    let verdict = match (arm_up, hand_down) {
        (true, true) => Verdict::Yes,
        (false, false) => Verdict::No,
        _ => Verdict::Partly,
    };
    let half = |t: f64| if t >= 0.5 { "upstroke" } else { "downstroke" };
    out.push(Finding {
        statement: statement.into(),
        verdict: Some(verdict),
        evidence: format!(
            "lift of the 1/4-semispan (armwing) segment peaks at t/T = {arm:.2} ({}), of the 3/4-semispan (handwing) segment at t/T = {hand:.2} ({})",
            half(arm),
            half(hand)
        ),
        why: format!("the orbit flaps at f {:.2} Hz on Θp {:.0}°, which times the pitch against the stroke", c.frequency(), c.pitch_phase_deg()),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::tests::study_results;
    use batwing_model::params::Params;
    use batwing_model::WingBody;

    #[test]
    fn grades_follow_the_tolerance_table() {
        // Trends: every part by 10 % or more; some; all the claimed way but small; not.
        assert_eq!(grade_trend(&[12.0, 30.0]), Verdict::Yes);
        assert_eq!(grade_trend(&[12.0, 3.0]), Verdict::Partly);
        assert_eq!(grade_trend(&[12.0, 15.0, -3.0]), Verdict::Partly);
        assert_eq!(grade_trend(&[2.0, 3.0]), Verdict::DirectionOnly);
        assert_eq!(grade_trend(&[12.0, -30.0]), Verdict::Partly);
        assert_eq!(grade_trend(&[5.0, -3.0]), Verdict::No);
        assert_eq!(grade_trend(&[-12.0]), Verdict::No);
        assert_eq!(grade_trend(&[]), Verdict::No);
        // Magnitudes: the 1.10× peak cut against the paper's 8× is direction only; a COT
        // of 0.72 against 1.3 is within a factor 2.
        assert_eq!(grade_magnitude(1.10, 8.0, true), Verdict::DirectionOnly);
        assert_eq!(grade_magnitude(0.9, 8.0, false), Verdict::No);
        assert_eq!(grade_magnitude(0.72, 1.3, true), Verdict::Partly);
        assert_eq!(grade_magnitude(7.0, 8.0, true), Verdict::Yes);
        // Location: 2.8 % from the best is partly, not no.
        assert_eq!(grade_location(true, None), Verdict::Yes);
        assert_eq!(grade_location(false, Some(2.8)), Verdict::Partly);
        assert_eq!(grade_location(false, Some(12.0)), Verdict::DirectionOnly);
        assert_eq!(grade_location(false, Some(30.0)), Verdict::No);
        assert_eq!(grade_location(false, None), Verdict::No);
        assert_eq!(grade_flatness(8.0), Verdict::Yes);
        assert_eq!(grade_flatness(15.0), Verdict::Partly);
        assert_eq!(grade_flatness(35.0), Verdict::DirectionOnly);
        assert_eq!(grade_flatness(45.0), Verdict::No);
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
        let change = 100.0 * (1.0 - c45 / c0);
        assert_eq!(fold.verdict, Some(grade_trend(&[change])));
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
        assert_eq!(peak.verdict, Some(grade_magnitude(p0 / p45, 8.0, p0 > p45)));
        assert!(
            peak.evidence.contains(&format!("{:.2}×", p0 / p45)),
            "{peak:?}"
        );
        // No 2 or 8 m/s case, and no ξ = 3 case: no verdict.
        assert_eq!(by("At 8 m/s").verdict, None);
        assert_eq!(by("At 8 m/s").evidence, "8 m/s is not in this grid");
        assert_eq!(by("With twist (ξ = 3)").verdict, None);
        assert_eq!(by("The range of COT").verdict, None);
        assert_eq!(by("Headline").verdict, None);
        assert!(found.iter().all(|f| !f.why.is_empty()));
        // Neighbours: the only other case at 5 m/s, one fold step away.
        let n = study.neighbours(&study.cases[0]);
        assert_eq!(n.len(), 1);
        assert_eq!(n[0].key(), study.cases[1].key());
    }
}
