//! `batwing paper`: the paper's study — COT maps at 2, 5 and 8 m/s over ξ and Σ, the
//! wingbeat plots, and `report.md` stating each finding of MODEL.md §8 with the numbers.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use batwing_model::cycle::wingbeat;
use batwing_model::findings::{self, best_case, find_case};
use batwing_model::WingBody;
use clap::Args;

use crate::commands::cycle::write_cycle;
use crate::commands::sweep::{grid, run_sweep, write_outputs};
use crate::common::ModelArgs;

/// Arguments of `batwing paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Output folder for the maps, the plots and report.md.
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    /// Twist ratios of the maps ("start:stop:step" or a list).
    #[arg(long, default_value = "1:3:0.5")]
    twist: String,
    /// Fold amplitudes of the maps in degrees ("start:stop:step" or a list).
    #[arg(long, default_value = "0:90:15")]
    fold: String,
    #[command(flatten)]
    model: ModelArgs,
}

impl PaperArgs {
    /// Runs the study and writes its outputs.
    pub fn run(self) -> Result<ExitCode> {
        let started = Instant::now();
        let params = self.model.params()?;
        let model = WingBody::new(params.clone());
        let grid = grid("2,5,8", &self.twist, &self.fold)?;
        eprintln!("paper: trimming {} cases", grid.len());
        let results = run_sweep(&model, &grid)?;
        let maps = write_outputs(&self.out, &grid, &results)?;

        // Wingbeats: the 5 m/s comparison cases and the best case of every speed.
        let mut wanted: Vec<(f64, f64, f64, String)> = vec![
            (5.0, 1.0, 0.0, "cycle_5ms_flat".into()),
            (5.0, 1.0, 45.0, "cycle_5ms_fold45".into()),
            (5.0, 3.0, 0.0, "cycle_5ms_twist3".into()),
        ];
        for u in [2.0, 5.0, 8.0] {
            if let Some(b) = best_case(&results, u) {
                wanted.push((
                    u,
                    b.trim.case.twist_ratio,
                    b.trim.case.fold_amplitude.to_degrees(),
                    format!("cycle_{u}ms_best"),
                ));
            }
        }
        let mut cycles_5ms = Vec::new();
        let mut cycle_files = Vec::new();
        for (u, xi, fold, stem) in &wanted {
            let Some(r) = find_case(&results, *u, *xi, *fold) else {
                eprintln!("paper: {u} m/s, ξ = {xi}, Σ = {fold}° is not in the grid or did not converge; no plot");
                continue;
            };
            let orbit = r.trim.orbit.as_ref().expect("converged case has an orbit");
            let samples = wingbeat(&model, orbit);
            let title = format!(
                "U = {u} m/s, ξ = {xi}, Σ = {fold:.0}°, f = {:.3} Hz, COT {:.3}",
                orbit.command.frequency_hz,
                r.cot().unwrap_or(f64::NAN)
            );
            write_cycle(&self.out, stem, &title, &samples)?;
            cycle_files.push(format!("{stem}.png"));
            if (*u - 5.0).abs() < 1e-9 && !stem.ends_with("best") {
                cycles_5ms.push(((*xi, *fold), samples));
            }
        }

        let found = findings::evaluate(&results, &cycles_5ms);
        let mut md = String::new();
        writeln!(md, "# BatWing: the paper's study with this model\n")?;
        writeln!(md, "Grid: speeds 2, 5, 8 m/s × ξ {} × Σ {}° ({} cases, {} converged), shoulder at ({}, {}) m in the body frame, {} steps per wingbeat. Wall time {:.1} s.\n",
            self.twist, self.fold, results.len(), results.iter().filter(|r| r.trim.converged).count(), params.shoulder_x, params.shoulder_z, params.steps_per_wingbeat, started.elapsed().as_secs_f64())?;
        writeln!(md, "## Findings of MODEL.md §8\n")?;
        writeln!(
            md,
            "| finding (paper) | reproduced | numbers from this model |"
        )?;
        writeln!(md, "|---|---|---|")?;
        for f in &found {
            let verdict = match f.reproduced {
                Some(true) => "yes",
                Some(false) => "**no**",
                None => "n/a",
            };
            writeln!(md, "| {} | {} | {} |", f.statement, verdict, f.evidence)?;
        }
        writeln!(md, "\nMagnitudes are not checks (MODEL.md §8): with the Table I masses the power level is lower than the paper's. Where a trend is not reproduced, the numbers above say by how much.\n")?;
        writeln!(md, "## Best case per speed\n")?;
        writeln!(md, "| speed (m/s) | ξ | Σ (deg) | f (Hz) | COT | P̄ (W) | peak P (W) | body pitch mean (deg) |")?;
        writeln!(md, "|---|---|---|---|---|---|---|---|")?;
        for u in [2.0, 5.0, 8.0] {
            if let Some(b) = best_case(&results, u) {
                let m = b.metrics.unwrap();
                let o = b.trim.orbit.as_ref().unwrap();
                writeln!(
                    md,
                    "| {u} | {:.2} | {:.0} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1} |",
                    b.trim.case.twist_ratio,
                    b.trim.case.fold_amplitude.to_degrees(),
                    o.command.frequency_hz,
                    m.cost_of_transport,
                    m.mean_positive_power,
                    m.peak_power,
                    m.body_pitch_mean.to_degrees()
                )?;
            }
        }
        writeln!(md, "\n## Files\n")?;
        writeln!(
            md,
            "- `sweep.csv`: every case (the fields of `batwing trim --json`)."
        )?;
        for m in &maps {
            writeln!(
                md,
                "- `{}`: COT map (ξ against Σ, best case circled).",
                m.file_name().unwrap().to_string_lossy()
            )?;
        }
        for c in &cycle_files {
            writeln!(md, "- `{c}` and its CSV: one wingbeat (segment lift, thrust and eAoA at 1/4 and 3/4 semispan, P_tot, kinematics).")?;
        }
        let report = self.out.join("report.md");
        std::fs::write(&report, md)
            .with_context(|| format!("cannot write {}", report.display()))?;
        println!("wrote {} ({} findings)", report.display(), found.len());
        Ok(ExitCode::SUCCESS)
    }
}
