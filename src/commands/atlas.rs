//! `batwing atlas`: every periodic-orbit branch of one case, its minima and the trim's choice,
//! as atlas.csv, atlas.json and atlas.png.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use batwing_model::atlas::{atlas, Atlas};
use batwing_model::trim::{choose, TrimResult};
use batwing_model::WingBody;
use batwing_paper::records::write_atlas;
use clap::Args;

use crate::args::{CaseArgs, ModelArgs, SearchArgs};
use crate::common::{prepare_out_dir, NoOrbit};

/// Arguments of `batwing atlas`.
#[derive(Debug, Args)]
pub struct AtlasArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Output folder for atlas.csv, atlas.json and atlas.png.
    #[arg(long, default_value = "out/atlas")]
    out: PathBuf,
    #[command(flatten)]
    search: SearchArgs,
    #[command(flatten)]
    model: ModelArgs,
}

impl AtlasArgs {
    /// Builds the atlas, writes its files and prints a summary; a [`NoOrbit`] error (exit 3)
    /// when no minimum is flyable.
    pub fn run(self) -> Result<ExitCode> {
        let case = self.case.case()?;
        prepare_out_dir(&self.out)?;
        let params = self.search.params(self.model.params()?)?;
        let opts = self.search.options()?;
        let model = WingBody::new(params);
        let a = atlas(
            &model,
            &case,
            &opts.tolerances,
            &opts.atlas,
            opts.parallel,
            &[],
        )?;
        let trim = choose(&a);
        write_atlas(&self.out, &a, &trim)?;
        print_summary(&a, &trim, &self.out);
        if trim.converged {
            Ok(ExitCode::SUCCESS)
        } else {
            Err(NoOrbit(format!(
                "no flyable periodic orbit: {}",
                trim.stop_reason.describe()
            ))
            .into())
        }
    }
}

/// Prints the starts, branches and minima of `a`, the trim's choice marked.
fn print_summary(a: &Atlas, trim: &TrimResult, out: &std::path::Path) {
    println!(
        "{} starts ({} converged), {} branches, {} minima, {:.0} wingbeats; wrote {}",
        a.starts,
        a.starts_converged,
        a.branches.len(),
        a.minima.len(),
        a.wingbeats.total(),
        out.display()
    );
    for b in &a.branches {
        println!(
            "  branch {}: {} points, {} starts, ends: {}{}",
            b.id,
            b.points.len(),
            b.starts,
            b.forward_end.describe(),
            b.backward_end
                .map(|e| format!(" / {}", e.describe()))
                .unwrap_or_default()
        );
    }
    for m in &a.minima {
        let chosen = trim
            .orbit
            .as_ref()
            .is_some_and(|o| o.command.frequency_hz == m.orbit.command.frequency_hz);
        println!(
            "  minimum on branch {}: f {:.6} Hz, Θp {:.2}°, Θo {:.2}°, |body pitch| ≤ {:.1}°, {}{}",
            m.branch,
            m.orbit.command.frequency_hz,
            m.orbit.command.pitch_phase.to_degrees(),
            m.orbit.command.pitch_offset.to_degrees(),
            m.profile.max_abs_body_pitch().to_degrees(),
            if m.flyable { "flyable" } else { "unflyable" },
            if chosen { "  <- trim" } else { "" }
        );
    }
}
