//! `batwing paper`: the paper's study. COT maps over ξ and Σ at each speed (Fig. 8),
//! the comparison figures at 5 m/s (Fig. 4–7), and `report.md`, which embeds them and
//! states each finding of the paper with a verdict, the numbers and why.

use std::io::IsTerminal as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::Result;
use batwing_model::sweep::{sweep, CaseResult, SweepGrid};
use batwing_model::trim::TrimOptions;
use batwing_model::WingBody;
use batwing_paper::{write_study, StudySetup};
use clap::Args;

use crate::args::{GridArgs, ModelArgs, SearchArgs};
use crate::common::{prepare_out_dir, run_sweep_with};

/// Arguments of `batwing paper` (the figures of Fig. 4–7 need the speed 5 m/s).
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Output folder for the maps, the figures and report.md.
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    #[command(flatten)]
    grid: GridArgs,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    search: SearchArgs,
}

impl PaperArgs {
    /// Runs the study and writes its outputs. Exit 0 once report.md is written: the cases
    /// without a flyable orbit are results of the study, listed in the report.
    pub fn run(self) -> Result<ExitCode> {
        let started = Instant::now();
        let started_at = std::time::SystemTime::now();
        let params = self.search.params(self.model.params()?)?;
        let opts = self.search.options()?;
        let grid = self.grid.grid()?;
        prepare_out_dir(&self.out)?;
        let model = WingBody::new(params.clone());
        eprintln!("paper: trimming {} cases", grid.len());
        let results = if std::io::stdout().is_terminal() {
            run_sweep_with(&model, &grid, &opts)?
        } else {
            logged_sweep(&model, &grid, &opts)?
        };
        let setup = StudySetup {
            speeds: &self.grid.speeds,
            twist: &self.grid.twist,
            fold: &self.grid.fold,
            params: &params,
            options: &opts,
        };
        let summary = write_study(&self.out, &model, &grid, &results, &setup, started)?;
        name_stale_files(&self.out, &summary.report, started_at)?;
        for file in &summary.not_drawn {
            eprintln!("paper: {file} has no case with an orbit; not drawn");
        }
        println!(
            "wrote {} ({} findings, {} of {} cases flyable)",
            summary.report.display(),
            summary.findings,
            summary.flyable,
            summary.cases
        );
        Ok(ExitCode::SUCCESS)
    }
}

/// The sweep of `grid` with one info line per finished case (on stderr through the
/// binary's logging, whose default filter lets this module's info lines through), for runs
/// whose stdout is not a terminal (a log, CI) where a progress bar would not show.
fn logged_sweep(model: &WingBody, grid: &SweepGrid, opts: &TrimOptions) -> Result<Vec<CaseResult>> {
    let total = grid.len();
    let done = AtomicUsize::new(0);
    let results = sweep(model, grid, opts, &|r| {
        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
        let c = &r.trim.case;
        let f = r.trim.orbit.as_ref().map(|o| o.command.frequency_hz);
        tracing::info!(
            "case {k}/{total}: {} m/s ξ {} Σ {:.0}°: {} ({:.1} s)",
            c.speed,
            c.twist_ratio,
            c.fold_amplitude.to_degrees(),
            match (f, r.cot()) {
                (Some(f), Some(cot)) => format!("f {f:.3} Hz, COT {cot:.3}"),
                _ => r.trim.stop_reason.describe().to_string(),
            },
            r.wall_s
        );
    })?;
    Ok(results)
}

/// Names the files in `out` that this run did not write (older than `started`), on stderr
/// and in a last section of `report`, so that a figure of an earlier run is not taken for
/// one of this run.
fn name_stale_files(
    out: &std::path::Path,
    report: &std::path::Path,
    started: std::time::SystemTime,
) -> Result<()> {
    let mut stale: Vec<String> = std::fs::read_dir(out)?
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter(|e| {
            e.metadata()
                .and_then(|m| m.modified())
                .is_ok_and(|t| t < started)
        })
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    if stale.is_empty() {
        return Ok(());
    }
    stale.sort();
    eprintln!(
        "paper: {} files in {} are from an earlier run (not written now): {}",
        stale.len(),
        out.display(),
        stale.join(", ")
    );
    let mut md = std::fs::read_to_string(report)?;
    md.push_str(&format!(
        "\n## Files of an earlier run\n\nThese files in this folder were not written by this run and do not belong to this report: {}.\n",
        stale.iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(", ")
    ));
    std::fs::write(report, md)?;
    Ok(())
}
