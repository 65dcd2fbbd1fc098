//! `batwing paper`: the paper's study. COT maps over ξ and Σ at each speed (Fig. 8),
//! the comparison figures at 5 m/s (Fig. 4–7), and `report.md`, which embeds them and
//! states each finding of the paper with a verdict, the numbers and why.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Result;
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
        let params = self.search.params(self.model.params()?)?;
        let opts = self.search.options()?;
        let grid = self.grid.grid()?;
        prepare_out_dir(&self.out)?;
        let model = WingBody::new(params.clone());
        eprintln!("paper: trimming {} cases", grid.len());
        let results = run_sweep_with(&model, &grid, &opts)?;
        let setup = StudySetup {
            speeds: &self.grid.speeds,
            twist: &self.grid.twist,
            fold: &self.grid.fold,
            params: &params,
            options: &opts,
        };
        let summary = write_study(&self.out, &model, &grid, &results, &setup, started)?;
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
