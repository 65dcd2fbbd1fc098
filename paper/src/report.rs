//! report.md: the study's set-up, each finding of the paper with its verdict, the
//! numbers and why, the cases without a flyable orbit, the figures and the best case
//! per speed.

use std::fmt::Write as _;
use std::path::Path;

use batwing_model::orbit::FLYABLE_BODY_PITCH_LIMIT;
use batwing_model::trim::{TrimMethod, TrimOptions};
use batwing_model::Params;

use crate::error::PaperError;
use crate::findings::{in_upstroke, Finding, Verdict, TOLERANCES};
use crate::model_vs_paper::{model_vs_paper_section, ShoulderPoint};
use crate::plots::case_colour;
use batwing_model::wingbeat::WingbeatSample;
use plotters::style::RGBColor;

use crate::study::{max_body_pitch, orbit_warning, Study};

/// How the study ran, as the report states it.
#[derive(Debug, Clone, Copy)]
pub struct StudySetup<'a> {
    /// The speeds as given (m/s, "start:stop:step" or a list).
    pub speeds: &'a str,
    /// The twist ratios as given.
    pub twist: &'a str,
    /// The fold amplitudes as given, degrees.
    pub fold: &'a str,
    /// The model parameters.
    pub params: &'a Params,
    /// The trim options.
    pub options: &'a TrimOptions,
}

/// One comparison figure of the paper at 5 m/s: file, title and its cases (name, ξ, Σ°).
pub(crate) struct Figure {
    pub(crate) file: &'static str,
    pub(crate) paper: &'static str,
    pub(crate) title: &'static str,
    pub(crate) cases: Vec<(&'static str, f64, f64)>,
}

/// The case name with its ξ and Σ: "flat (ξ = 1, Σ = 0°)", or "ξ = 3, Σ = 45°" unnamed.
pub(crate) fn case_name(name: &str, xi: f64, fold: f64) -> String {
    if name.is_empty() {
        format!("ξ = {xi}, Σ = {fold:.0}°")
    } else {
        format!("{name} (ξ = {xi}, Σ = {fold:.0}°)")
    }
}

/// One curve of a comparison figure: legend name, the case's colour, its wingbeat.
pub(crate) type Curve<'s> = (String, RGBColor, &'s [WingbeatSample]);

/// What a figure's legend says of a case's trim: "f 9.12 Hz, Θp 13°, θb −1…11°" (the
/// frequency, the pitch phase that names its branch and the body-pitch range over the
/// wingbeat `samples`).
pub(crate) fn trim_legend(
    frequency_hz: f64,
    pitch_phase_deg: f64,
    samples: &[WingbeatSample],
) -> String {
    let (lo, hi) = samples
        .iter()
        .map(|s| s.state.body.pitch.to_degrees())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    format!("f {frequency_hz:.2} Hz, Θp {pitch_phase_deg:.0}°, θb {lo:.0}…{hi:.0}°")
}

/// The curves a figure can draw and the warnings it must carry.
pub(crate) fn figure_cases<'s>(
    study: &'s Study<'_>,
    cases: &[(String, f64, f64)],
) -> (Vec<Curve<'s>>, Vec<String>) {
    let mut curves = Vec::new();
    let mut warnings = Vec::new();
    for (name, xi, fold) in cases {
        let label = case_name(name, *xi, *fold);
        match study.case(5.0, *xi, *fold) {
            None => warnings.push(format!("{label} is not in this grid; not drawn")),
            Some(c) => match c.samples.as_deref() {
                None => warnings.push(format!("{label}: {}; not drawn", c.failure())),
                Some(s) => {
                    if let Some(w) = orbit_warning(c.result, c.status, s) {
                        warnings.push(format!("{label}: {w}"));
                    }
                    let label = format!(
                        "{label} · {}",
                        trim_legend(c.frequency(), c.pitch_phase_deg(), s)
                    );
                    curves.push((label, case_colour(*xi, *fold), s));
                }
            },
        }
    }
    (curves, warnings)
}

/// A figure of the report: drawn or not, and the warnings it carries.
pub(crate) type DrawnFigure<'f> = (&'f Figure, bool, Vec<String>);

/// File stem of a figure case's CSV: "flat (ξ = 1, Σ = 0°)" → "wingbeat_5ms_xi1_fold0".
pub(crate) fn stem_of(name: &str) -> String {
    let num = |key: &str| -> String {
        name.split(key)
            .nth(1)
            .map(|t| {
                t.chars()
                    .take_while(|c| c.is_ascii_digit() || *c == '.')
                    .collect::<String>()
            })
            .unwrap_or_default()
    };
    format!("wingbeat_5ms_xi{}_fold{}", num("ξ = "), num("Σ = "))
}

fn verdict(r: Option<Verdict>) -> &'static str {
    match r {
        Some(Verdict::No) => "**no**",
        Some(v) => v.label(),
        None => "n/a",
    }
}

/// The whole report.md of a study; `shoulder` is the shoulder probe of the
/// model-vs-paper section.
#[allow(
    clippy::too_many_arguments,
    reason = "the report's sections each need their part"
)]
pub(crate) fn report(
    setup: &StudySetup<'_>,
    study: &Study<'_>,
    found: &[Finding],
    shoulder: &[ShoulderPoint],
    maps: &[(f64, String)],
    figures: &[DrawnFigure<'_>],
    best_files: &[String],
    wall_s: f64,
) -> Result<String, PaperError> {
    let mut md = String::new();
    setup_section(&mut md, setup, study, wall_s)?;
    findings_section(&mut md, found)?;
    fig5_eaoa_note(&mut md, study)?;
    model_vs_paper_section(&mut md, study, setup.params, shoulder)?;
    failures_section(&mut md, study)?;
    figures_section(&mut md, study, maps, figures)?;
    best_section(&mut md, study)?;
    files_section(&mut md, maps, figures, best_files)?;
    Ok(md)
}

/// The title, the grid and the set-up of the run.
fn setup_section(
    md: &mut String,
    setup: &StudySetup<'_>,
    study: &Study<'_>,
    wall_s: f64,
) -> Result<(), PaperError> {
    let n = study.cases.len();
    let failures = study.failures();
    writeln!(md, "# BatWing: the paper's study with this model\n")?;
    writeln!(
        md,
        "Grid: speeds {} m/s × ξ {} × Σ {}° ({n} cases; {} with a flyable orbit, {} without). Wall time {wall_s:.1} s.\n",
        setup.speeds,
        setup.twist,
        setup.fold,
        n - failures.len(),
        failures.len()
    )?;
    writeln!(md, "Set-up of this run:\n")?;
    writeln!(
        md,
        "- shoulder (wing root hinge) at x = {} m, z = {} m in the body frame (x forward, z dorsal, from the centre of mass); the paper does not state it, and the body pitch depends strongly on it;",
        setup.params.shoulder_x, setup.params.shoulder_z
    )?;
    writeln!(
        md,
        "- discretisation: {} blade elements per wing (wrist after element {}), RK4 with {} steps per wingbeat, {} shooting intervals, periodic residual ≤ {:.0e};",
        setup.params.segments,
        setup.params.armwing_segments(),
        setup.params.steps_per_wingbeat,
        setup.params.shooting_intervals,
        setup.options.tolerances.tolerance
    )?;
    writeln!(
        md,
        "- trim: {}; the branches and minima of each case are in sweep.csv (`branches`, `minima`, `runner_up_*`), and `batwing atlas` draws them;",
        match setup.options.method {
            TrimMethod::Atlas => "the lowest flyable frequency minimum over an atlas of periodic-orbit branches traced from starts over the whole Θp circle (global over the branches found)",
            TrimMethod::Local => "the local search from six fixed starts (`--local`: a local minimum, not the global one)",
        }
    )?;
    writeln!(
        md,
        "- masses: total {} kg, wings {} kg (Table I); COT = P̄ / (m g U) with P̄ the mean of max(P_tot, 0) of both wings;",
        setup.params.total_mass, setup.params.wing_mass
    )?;
    writeln!(
        md,
        "- a case counts only if its trim converged and its orbit is flyable: |θ_b(t)| < {:.0}° over the whole wingbeat. Verdicts use flyable orbits only.\n",
        FLYABLE_BODY_PITCH_LIMIT.to_degrees()
    )?;
    Ok(())
}

/// The table of verdicts and each finding with its numbers and why.
fn findings_section(md: &mut String, found: &[Finding]) -> Result<(), PaperError> {
    writeln!(md, "## Claims of the paper\n")?;
    writeln!(md, "Every verdict is graded against this one table:\n")?;
    writeln!(md, "| kind of claim | yes | partly | direction only | no |")?;
    writeln!(md, "|---|---|---|---|---|")?;
    for row in TOLERANCES {
        writeln!(md, "| {} |", row.join(" | "))?;
    }
    writeln!(md)?;
    let count = |v: Verdict| found.iter().filter(|f| f.verdict == Some(v)).count();
    writeln!(
        md,
        "Of {} claims: {} yes, {} partly, {} direction only, {} no, {} without a verdict on this grid.\n",
        found.len(),
        count(Verdict::Yes),
        count(Verdict::Partly),
        count(Verdict::DirectionOnly),
        count(Verdict::No),
        found.iter().filter(|f| f.verdict.is_none()).count()
    )?;
    writeln!(md, "| # | claim (paper) | reproduced |")?;
    writeln!(md, "|---|---|---|")?;
    for (i, f) in found.iter().enumerate() {
        writeln!(
            md,
            "| {} | {} | {} |",
            i + 1,
            f.statement,
            verdict(f.verdict)
        )?;
    }
    writeln!(md)?;
    for (i, f) in found.iter().enumerate() {
        writeln!(md, "### {}. {}\n", i + 1, f.statement)?;
        let plain = f
            .verdict
            .map_or("n/a (no flyable cases for it)", |v| v.label());
        writeln!(md, "**Reproduced: {plain}.** {}.\n", f.evidence)?;
        writeln!(md, "*Why:* {}.\n", f.why)?;
    }
    Ok(())
}

/// Fig. 5's eAoA claim, measured but not graded: the eAoA range of each Fig. 5 case at
/// 1/4 and 3/4 semispan over the down- and upstroke, and why there is no verdict.
fn fig5_eaoa_note(md: &mut String, study: &Study<'_>) -> Result<(), PaperError> {
    writeln!(md, "### Fig. 5's eAoA claim (not graded)\n")?;
    writeln!(md, "The project's summary of the paper names what Fig. 5 plots (segment lift, thrust and eAoA at 1/4 and 3/4 semispan for the flat wing and the folded ones) but not what the paper says of the eAoA, and the paper's text is not part of this build; a verdict would grade a sentence nobody here can quote. The measured eAoA, for a reader who has the paper at hand (degrees, min…max):\n")?;
    writeln!(
        md,
        "| case | 1/4 downstroke | 1/4 upstroke | 3/4 downstroke | 3/4 upstroke |"
    )?;
    writeln!(md, "|---|---|---|---|---|")?;
    for (name, xi, fold) in [("flat", 1.0, 0.0), ("fold", 1.0, 45.0), ("", 1.0, 90.0)] {
        let label = case_name(name, xi, fold);
        let Some(c) = study.flyable(5.0, xi, fold) else {
            writeln!(md, "| {label} | no flyable orbit here | | | |")?;
            continue;
        };
        let range = |up: bool, outer: bool| {
            let (lo, hi) = c
                .samples
                .iter()
                .filter(|s| in_upstroke(s) == up)
                .map(|s| {
                    if outer {
                        s.three_quarter.alpha
                    } else {
                        s.quarter.alpha
                    }
                    .to_degrees()
                })
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            format!("{lo:.0}…{hi:.0}")
        };
        writeln!(
            md,
            "| {label} | {} | {} | {} | {} |",
            range(false, false),
            range(true, false),
            range(false, true),
            range(true, true)
        )?;
    }
    writeln!(
        md,
        "\nMagnitudes rest on the unstated set-up (next section).\n"
    )?;
    Ok(())
}

/// The cases without a flyable orbit and why.
fn failures_section(md: &mut String, study: &Study<'_>) -> Result<(), PaperError> {
    let n = study.cases.len();
    let failures = study.failures();
    writeln!(md, "## Cases without a flyable orbit\n")?;
    if failures.is_empty() {
        writeln!(md, "None: every case converged to a flyable orbit.\n")?;
    } else {
        writeln!(
            md,
            "{} of {n} cases; they are hatched in the maps and left out of every verdict.\n",
            failures.len()
        )?;
        writeln!(md, "| speed (m/s) | ξ | Σ (deg) | why |")?;
        writeln!(md, "|---|---|---|---|")?;
        for c in &failures {
            let (u, xi, s) = c.key();
            // A pipe inside a cell would end it.
            let why = c.failure().replace('|', "\\|");
            writeln!(md, "| {u} | {xi} | {s:.0} | {why} |")?;
        }
        writeln!(md)?;
    }
    Ok(())
}

/// The COT maps and the wingbeat figures, with their warnings.
fn figures_section(
    md: &mut String,
    study: &Study<'_>,
    maps: &[(f64, String)],
    figures: &[DrawnFigure<'_>],
) -> Result<(), PaperError> {
    writeln!(md, "## COT maps (the paper's Fig. 8)\n")?;
    for (u, file) in maps {
        let svg = Path::new(file).with_extension("svg");
        writeln!(
            md,
            "![COT over twist and fold at {u} m/s]({file})\n\n(`{file}`, also as `{}`.)\n",
            svg.display()
        )?;
    }
    writeln!(md, "## Wingbeats at 5 m/s (the paper's Fig. 3–7)\n")?;
    writeln!(md, "Fig. 3 is the body's limit cycle: each case's periodic wingbeat as body pitch against pitch rate and as vertical against forward velocity. Segment loads are one wing's (the elements at 1/4 and 3/4 semispan, normalised by the weight m g); P_tot is both wings'. Each legend gives the case's f, Θp (its branch) and body-pitch range. The upstroke (ψ from π to 2π, t/T from 0.5 to 1) is shaded.\n")?;
    for (f, ok, warnings) in figures {
        if *ok {
            writeln!(
                md,
                "![{}: {}]({})\n\n({}: `{}`.)\n",
                f.paper, f.title, f.file, f.paper, f.file
            )?;
        } else {
            writeln!(
                md,
                "{} (`{}`) is not drawn: no case of it has an orbit.\n",
                f.paper, f.file
            )?;
        }
        if *ok {
            figure_case_lines(md, study, f)?;
        }
        for w in warnings {
            writeln!(md, "- Warning: {w}.")?;
        }
        if !warnings.is_empty() {
            writeln!(md)?;
        }
    }
    Ok(())
}

/// One line per drawn case of figure `f`: its f, Θp (the branch), body-pitch range, P̄
/// and peak P_tot, so that curves on different branches and attitudes are told apart.
fn figure_case_lines(md: &mut String, study: &Study<'_>, f: &Figure) -> Result<(), PaperError> {
    for (name, xi, fold) in &f.cases {
        let Some(c) = study.flyable(5.0, *xi, *fold) else {
            continue;
        };
        let m = c.metrics;
        let pitch = c.samples.iter().map(|s| s.state.body.pitch.to_degrees());
        let (lo, hi) = pitch.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        writeln!(
            md,
            "- {}: f {:.2} Hz, Θp {:.0}°, body pitch {:.0}…{:.0}°, P̄ {:.3} W, peak P_tot {:.2} W, COT {:.3}.",
            case_name(name, *xi, *fold),
            c.frequency(),
            c.pitch_phase_deg(),
            lo,
            hi,
            m.mean_positive_power,
            m.peak_power,
            c.cot
        )?;
    }
    writeln!(md)?;
    Ok(())
}

/// The best case of every speed.
fn best_section(md: &mut String, study: &Study<'_>) -> Result<(), PaperError> {
    writeln!(md, "## Best case per speed\n")?;
    writeln!(md, "| speed (m/s) | ξ | Σ (deg) | f (Hz) | Θp (deg) | COT | P̄ (W) | peak P_tot (W) | body pitch mean (deg) | max abs body pitch (deg) |")?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|")?;
    for u in study.speeds() {
        if let Some(b) = study.best(u) {
            let m = b.metrics;
            let (_, xi, s) = b.key();
            writeln!(
                md,
                "| {u} | {xi} | {s:.0} | {:.3} | {:.1} | {:.3} | {:.3} | {:.3} | {:.1} | {:.1} |",
                b.frequency(),
                b.pitch_phase_deg(),
                m.cost_of_transport,
                m.mean_positive_power,
                m.peak_power,
                m.body_pitch_mean.to_degrees(),
                max_body_pitch(b.samples).to_degrees()
            )?;
        } else {
            writeln!(
                md,
                "| {u} | – | – | – | – | no flyable case | – | – | – | – |"
            )?;
        }
    }
    Ok(())
}

/// The files the study wrote.
fn files_section(
    md: &mut String,
    maps: &[(f64, String)],
    figures: &[DrawnFigure<'_>],
    best_files: &[String],
) -> Result<(), PaperError> {
    writeln!(md, "\n## Files\n")?;
    writeln!(
        md,
        "- `sweep.csv`: every case (the fields of `batwing trim --json`)."
    )?;
    for (_, m) in maps {
        writeln!(md, "- `{m}` and its SVG: the COT map at one speed.")?;
    }
    for (f, ok, _) in figures {
        if *ok {
            writeln!(md, "- `{}`: {} ({}).", f.file, f.title, f.paper)?;
        }
    }
    writeln!(md, "- `wingbeat_5ms_xi*_fold*.csv`: the wingbeats of those figures (the columns of `batwing wingbeat`).")?;
    for b in best_files {
        writeln!(md, "- `{b}` and its CSV: the best case's wingbeat, six panels (segment loads, eAoA, P_tot, total forces, kinematics).")?;
    }
    Ok(())
}
