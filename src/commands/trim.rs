//! `batwing trim`: one flight condition.

use std::process::ExitCode;

use anyhow::Result;
use batwing_model::sweep::solve_case;
use batwing_model::trim::TrimOptions;
use batwing_model::WingBody;
use clap::Args;

use crate::common::{CaseArgs, ModelArgs, TrimRecord};

/// Arguments of `batwing trim`.
#[derive(Debug, Args)]
pub struct TrimArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    model: ModelArgs,
}

impl TrimArgs {
    /// Trims and prints; a [`crate::common::NoOrbit`] error (exit 3) when no flyable orbit was found.
    pub fn run(self) -> Result<ExitCode> {
        let case = self.case.case()?;
        let params = self.model.params()?;
        let model = WingBody::new(params.clone());
        let result = solve_case(&model, &case, &TrimOptions::default(), &[])?;
        let rec = TrimRecord::new(&result);
        if self.json {
            println!("{}", serde_json::to_string(&rec)?);
        } else {
            println!(
                "trim at U = {} m/s, ξ = {}, Σ = {}°, shoulder ({}, {}) m",
                rec.speed, rec.twist, rec.fold_deg, params.shoulder_x, params.shoulder_z
            );
            let rows: [(&str, String); 16] = [
                ("converged", rec.converged.to_string()),
                (
                    "stop reason",
                    result.trim.stop_reason.describe().to_string(),
                ),
                ("frequency f", format!("{:.6} Hz", rec.frequency_hz)),
                ("pitch phase Θp", format!("{:.3}°", rec.pitch_phase_deg)),
                ("pitch offset Θo", format!("{:.3}°", rec.pitch_offset_deg)),
                (
                    "body pitch mean",
                    format!("{:.3}°", rec.body_pitch_mean_deg),
                ),
                (
                    "body pitch range",
                    format!("{:.3}°", rec.body_pitch_range_deg),
                ),
                ("COT", format!("{:.4}", rec.cot)),
                ("mean power P̄ (P⁺)", format!("{:.4} W", rec.mean_power_w)),
                (
                    "mean power (unclamped)",
                    format!("{:.4} W", rec.mean_power_unclamped_w),
                ),
                ("peak power", format!("{:.4} W", rec.peak_power_w)),
                ("fold hinge power", format!("{:.4} W", rec.fold_power_w)),
                ("residual", format!("{:.3e}", rec.residual)),
                (
                    "starts converged",
                    format!("{} of {}", rec.starts_converged, rec.starts),
                ),
                ("branches", result.trim.branches.to_string()),
                ("wall time", format!("{:.3} s", rec.wall_s)),
            ];
            for (k, v) in rows {
                println!("  {k:<24} {v}");
            }
        }
        crate::common::require_flyable(&model, &result)?;
        Ok(ExitCode::SUCCESS)
    }
}
