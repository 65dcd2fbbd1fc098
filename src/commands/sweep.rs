//! `batwing sweep`: a grid of cases in parallel, a CSV and one COT map per speed.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use batwing_model::findings::{case_status, CaseStatus, Study};
use batwing_model::sweep::{sweep, CaseResult, SweepGrid};
use batwing_model::trim::TrimOptions;
use batwing_model::WingBody;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use crate::commands::trim::SearchArgs;
use crate::common::{level_case, parse_range, prepare_out_dir, ModelArgs, NoOrbit, TrimRecord};
use crate::plots;

/// Arguments of `batwing sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Forward speeds, m/s: a list "2,5,8" or a range "start:stop:step".
    #[arg(long, default_value = "2,5,8", allow_hyphen_values = true)]
    speeds: String,
    /// Twist ratios ξ: a list or "start:stop:step".
    #[arg(long, default_value = "1:3:0.5", allow_hyphen_values = true)]
    twist: String,
    /// Fold amplitudes Σ in degrees: a list or "start:stop:step".
    #[arg(long, default_value = "0:90:15", allow_hyphen_values = true)]
    fold: String,
    /// Output folder for sweep.csv and the COT maps.
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
    #[command(flatten)]
    search: SearchArgs,
    #[command(flatten)]
    model: ModelArgs,
}

/// Parses and checks the grid given in degrees at the command line.
pub fn grid(speeds: &str, twist: &str, fold: &str) -> Result<SweepGrid> {
    let speeds = parse_range(speeds).context("--speeds")?;
    let twists = parse_range(twist).context("--twist")?;
    let folds_deg = parse_range(fold).context("--fold")?;
    for &u in &speeds {
        for &xi in &twists {
            for &s in &folds_deg {
                level_case(u, xi, s)?;
            }
        }
    }
    Ok(SweepGrid {
        speeds,
        twists,
        folds: folds_deg.iter().map(|d| d.to_radians()).collect(),
    })
}

/// Runs a sweep with trim options `opts` and a progress bar.
pub fn run_sweep_with(
    model: &WingBody,
    grid: &SweepGrid,
    opts: &TrimOptions,
) -> Result<Vec<CaseResult>> {
    let bar = ProgressBar::new(grid.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} cases, {elapsed} (eta {eta})",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.set_prefix("trim");
    let results = sweep(model, grid, opts, &|_| bar.inc(1))?;
    bar.finish();
    Ok(results)
}

/// Writes sweep.csv (one row per case, the trim fields with the Floquet multipliers).
pub fn write_csv(path: &Path, results: &[CaseResult]) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    for r in results {
        w.serialize(TrimRecord::new(r))?;
    }
    w.flush()?;
    Ok(())
}

/// Writes sweep.csv and one COT map per speed (PNG and SVG) into `out`; returns the map paths.
pub fn write_outputs(
    out: &Path,
    grid: &SweepGrid,
    model: &WingBody,
    results: &[CaseResult],
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    write_csv(&out.join("sweep.csv"), results)?;
    let study = Study::new(model, results);
    let mut maps = Vec::new();
    for &u in &grid.speeds {
        let path = out.join(format!("cot_map_{u}ms.png"));
        plots::cot_map(&path, u, grid, &study)?;
        maps.push(path);
    }
    Ok(maps)
}

impl SweepArgs {
    /// Runs the sweep and writes its outputs; a [`NoOrbit`] error (exit 3) when some case
    /// has no flyable orbit.
    pub fn run(self) -> Result<ExitCode> {
        let grid = grid(&self.speeds, &self.twist, &self.fold)?;
        let model = WingBody::new(self.search.params(self.model.params()?)?);
        prepare_out_dir(&self.out)?;
        let results = run_sweep_with(&model, &grid, &self.search.options()?)?;
        write_outputs(&self.out, &grid, &model, &results)?;
        let failed = results
            .iter()
            .filter(|r| case_status(&model, r) != CaseStatus::Flyable)
            .count();
        println!(
            "{} cases, {} with a flyable orbit; wrote {}",
            results.len(),
            results.len() - failed,
            self.out.display()
        );
        if failed > 0 {
            return Err(NoOrbit(format!(
                "{failed} of {} cases have no flyable periodic orbit (converged = false in sweep.csv, or |θ_b| ≥ 90°)",
                results.len()
            ))
            .into());
        }
        Ok(ExitCode::SUCCESS)
    }
}
