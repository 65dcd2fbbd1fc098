//! `batwing sweep`: a grid of cases in parallel, a CSV and one COT map per speed.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use batwing_model::WingBody;
use batwing_paper::cot_map::cot_map;
use batwing_paper::records::write_sweep_csv;
use batwing_paper::study::{case_status, CaseStatus, Study};
use clap::Args;

use crate::args::{GridArgs, ModelArgs, SearchArgs};
use crate::common::{prepare_out_dir, run_sweep_with, NoOrbit};

/// Arguments of `batwing sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    grid: GridArgs,
    /// Output folder for sweep.csv and the COT maps.
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
    #[command(flatten)]
    search: SearchArgs,
    #[command(flatten)]
    model: ModelArgs,
}

impl SweepArgs {
    /// Runs the sweep and writes sweep.csv and one COT map per speed (PNG and SVG); a
    /// [`NoOrbit`] error (exit 3) when some case has no flyable orbit.
    pub fn run(self) -> Result<ExitCode> {
        let grid = self.grid.grid()?;
        let model = WingBody::new(self.search.params(self.model.params()?)?);
        prepare_out_dir(&self.out)?;
        let results = run_sweep_with(&model, &grid, &self.search.options()?)?;
        write_sweep_csv(&self.out.join("sweep.csv"), &results)?;
        let study = Study::new(&model, &results);
        for &u in &grid.speeds {
            cot_map(
                &self.out.join(format!("cot_map_{u}ms.png")),
                u,
                &grid,
                &study,
            )?;
        }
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
