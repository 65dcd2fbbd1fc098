//! The whole study of a finished sweep: sweep.csv, the COT maps, the comparison figures
//! at 5 m/s with their CSVs, the best case of every speed, and report.md.

use std::path::{Path, PathBuf};
use std::time::Instant;

use batwing_model::sweep::{CaseResult, SweepGrid};
use batwing_model::WingBody;

use crate::cot_map::cot_map;
use crate::error::PaperError;
use crate::figures::{compare_power, compare_segments, limit_cycle, wingbeat_plots};
use crate::findings::evaluate;
use crate::model_vs_paper::shoulder_probe;
use crate::records::{write_sweep_csv, write_wingbeat_csv};
use crate::report::{figure_cases, report, stem_of, DrawnFigure, Figure, StudySetup};
use crate::study::Study;

/// What [`write_study`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySummary {
    /// The report's path.
    pub report: PathBuf,
    /// Number of findings evaluated.
    pub findings: usize,
    /// Cases with a flyable orbit.
    pub flyable: usize,
    /// Cases in the grid.
    pub cases: usize,
    /// Figures not drawn because no case of them has an orbit.
    pub not_drawn: Vec<&'static str>,
}

/// Writes the study of `results` (the sweep of `grid` with `model`) into `out`: sweep.csv,
/// one COT map per speed, the paper's Fig. 4–7 with their wingbeat CSVs, the best case of
/// every speed as six panels, and report.md stating each finding with its verdict.
/// `started` is when the study began (the report gives the wall time).
pub fn write_study(
    out: &Path,
    model: &WingBody,
    grid: &SweepGrid,
    results: &[CaseResult],
    setup: &StudySetup<'_>,
    started: Instant,
) -> Result<StudySummary, PaperError> {
    write_sweep_csv(&out.join("sweep.csv"), results)?;
    let study = Study::new(model, results);
    let maps = write_maps(out, grid, &study)?;
    let figures = paper_figures(&study);
    let drawn = write_figures(out, &study, &figures)?;
    let best_files = write_best(out, grid, &study)?;
    let found = evaluate(&study);
    let shoulder = shoulder_probe(setup.params, setup.options);
    let md = report(
        setup,
        &study,
        &found,
        &shoulder,
        &maps,
        &drawn,
        &best_files,
        started.elapsed().as_secs_f64(),
    )?;
    let path = out.join("report.md");
    std::fs::write(&path, md).map_err(|source| PaperError::Write {
        path: path.clone(),
        source,
    })?;
    Ok(StudySummary {
        report: path,
        findings: found.len(),
        flyable: results.len() - study.failures().len(),
        cases: results.len(),
        not_drawn: drawn
            .iter()
            .filter(|(_, ok, _)| !ok)
            .map(|(f, _, _)| f.file)
            .collect(),
    })
}

/// One COT map per speed (PNG and SVG); returns (speed, PNG file name).
fn write_maps(
    out: &Path,
    grid: &SweepGrid,
    study: &Study<'_>,
) -> Result<Vec<(f64, String)>, PaperError> {
    let mut maps = Vec::new();
    for &u in &grid.speeds {
        let file = format!("cot_map_{u}ms.png");
        cot_map(&out.join(&file), u, grid, study)?;
        maps.push((u, file));
    }
    Ok(maps)
}

/// The paper's Fig. 3–7 at 5 m/s; Fig. 6 also draws the best case at 5 m/s.
fn paper_figures(study: &Study<'_>) -> Vec<Figure> {
    let best5 = study.best(5.0).map(|b| (b.key().1, b.key().2));
    let mut figures = vec![
        Figure {
            file: "fig3_limit_cycle.png",
            paper: "Fig. 3",
            title: "The body's limit cycle at 5 m/s: pitch against pitch rate, vertical against forward velocity",
            cases: vec![
                ("flat", 1.0, 0.0),
                ("twist", 3.0, 0.0),
                ("fold", 1.0, 45.0),
                ("", 3.0, 90.0),
            ],
        },
        Figure {
            file: "fig4_twist.png",
            paper: "Fig. 4",
            title: "Twist at 5 m/s: flat wing against ξ = 2 and 3",
            cases: vec![("flat", 1.0, 0.0), ("", 2.0, 0.0), ("twist", 3.0, 0.0)],
        },
        Figure {
            file: "fig5_fold.png",
            paper: "Fig. 5",
            title: "Fold at 5 m/s: flat wing against Σ = 45° and 90°",
            cases: vec![("flat", 1.0, 0.0), ("fold", 1.0, 45.0), ("", 1.0, 90.0)],
        },
        Figure {
            file: "fig6_power.png",
            paper: "Fig. 6",
            title: "P_tot over the wingbeat at 5 m/s",
            cases: vec![
                ("flat", 1.0, 0.0),
                ("", 2.0, 0.0),
                ("twist", 3.0, 0.0),
                ("fold", 1.0, 45.0),
                ("", 1.0, 90.0),
            ],
        },
        Figure {
            file: "fig7_fold_twist.png",
            paper: "Fig. 7",
            title: "Fold with twist at 5 m/s: ξ = 3 with Σ = 45° against Σ = 90°",
            cases: vec![("", 3.0, 45.0), ("", 3.0, 90.0)],
        },
    ];
    if let Some((xi, s)) = best5 {
        figures[3].cases.push(("best", xi, s));
    }
    figures
}

/// Draws every figure with a case that has an orbit, and writes each drawn case's
/// wingbeat as CSV; returns each figure, whether it was drawn, and its warnings.
fn write_figures<'f>(
    out: &Path,
    study: &Study<'_>,
    figures: &'f [Figure],
) -> Result<Vec<DrawnFigure<'f>>, PaperError> {
    let mut drawn = Vec::new();
    for f in figures {
        let cases: Vec<(String, f64, f64)> = f
            .cases
            .iter()
            .map(|(n, xi, s)| (n.to_string(), *xi, *s))
            .collect();
        let (curves, warnings) = figure_cases(study, &cases);
        if curves.is_empty() {
            drawn.push((f, false, warnings));
            continue;
        }
        let path = out.join(f.file);
        if f.file == "fig6_power.png" {
            compare_power(&path, f.title, &curves, &warnings)?;
        } else if f.file == "fig3_limit_cycle.png" {
            limit_cycle(&path, f.title, &curves, &warnings)?;
        } else {
            compare_segments(&path, f.title, &curves, &warnings)?;
        }
        for (name, _, samples) in &curves {
            let stem = stem_of(name);
            write_wingbeat_csv(&out.join(format!("{stem}.csv")), samples)?;
        }
        drawn.push((f, true, warnings));
    }
    Ok(drawn)
}

/// The best case of every speed as a six-panel wingbeat with its CSV; returns the PNG
/// file names.
fn write_best(out: &Path, grid: &SweepGrid, study: &Study<'_>) -> Result<Vec<String>, PaperError> {
    let mut best_files = Vec::new();
    for &u in &grid.speeds {
        if let Some(b) = study.best(u) {
            let stem = format!("wingbeat_{u}ms_best");
            let title = format!(
                "best at {u} m/s: {}, f = {:.3} Hz, Θp = {:.1}°, COT {:.3}",
                b.label(),
                b.orbit.command.frequency_hz,
                b.orbit.command.pitch_phase.to_degrees(),
                b.cot
            );
            write_wingbeat_csv(&out.join(format!("{stem}.csv")), b.samples)?;
            wingbeat_plots(&out.join(format!("{stem}.png")), &title, b.samples, None)?;
            best_files.push(format!("{stem}.png"));
        }
    }
    Ok(best_files)
}
