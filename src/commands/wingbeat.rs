//! `batwing wingbeat`: one trimmed wingbeat as CSV and plots (the paper's Fig. 4–7).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use batwing_model::sweep::solve_case;
use batwing_model::wingbeat::wingbeat;
use batwing_model::WingBody;
use batwing_paper::figures::wingbeat_plots;
use batwing_paper::records::write_wingbeat_csv;
use batwing_paper::study::{case_status, orbit_warning};
use clap::Args;

use crate::args::{CaseArgs, ModelArgs, SearchArgs};
use crate::common::{prepare_out_dir, require_flyable};

/// Arguments of `batwing wingbeat`.
#[derive(Debug, Args)]
pub struct WingbeatArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Output folder.
    #[arg(long, default_value = "out/cycle")]
    out: PathBuf,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    search: SearchArgs,
}

impl WingbeatArgs {
    /// Trims, then writes the wingbeat's CSV and six-panel plot (cycle.csv, cycle.png); a
    /// [`crate::common::NoOrbit`] error (exit 3) when the orbit is not a flyable trim (the
    /// files are still written, the plot with a warning, when an orbit was found).
    pub fn run(self) -> Result<ExitCode> {
        let case = self.case.case()?;
        let model = WingBody::new(self.search.params(self.model.params()?)?);
        let opts = self.search.options()?;
        prepare_out_dir(&self.out)?;
        let r = solve_case(&model, &case, &opts, &[])?;
        if let Some(orbit) = r.trim.orbit.as_ref() {
            let samples = wingbeat(&model, orbit);
            let c = &self.case;
            let title = format!(
                "U = {} m/s, ξ = {}, Σ = {}°, f = {:.3} Hz, Θp = {:.1}°",
                c.speed,
                c.twist,
                c.fold,
                orbit.command.frequency_hz,
                orbit.command.pitch_phase.to_degrees()
            );
            let warning = orbit_warning(&r, case_status(&model, &r), &samples);
            write_wingbeat_csv(&self.out.join("cycle.csv"), &samples)?;
            wingbeat_plots(
                &self.out.join("cycle.png"),
                &title,
                &samples,
                warning.as_deref(),
            )?;
            println!(
                "wrote {}/cycle.csv and cycle.png ({title})",
                self.out.display()
            );
        }
        require_flyable(&model, &r)?;
        Ok(ExitCode::SUCCESS)
    }
}
