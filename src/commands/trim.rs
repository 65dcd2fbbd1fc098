//! `batwing trim`: one flight condition.

use std::process::ExitCode;

use anyhow::Result;
use batwing_model::sweep::{solve_case, CaseResult};
use batwing_model::{Params, WingBody};
use batwing_paper::records::TrimRecord;
use clap::Args;

use crate::args::{CaseArgs, ModelArgs, SearchArgs};

/// Arguments of `batwing trim`.
#[derive(Debug, Args)]
pub struct TrimArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    search: SearchArgs,
    #[command(flatten)]
    model: ModelArgs,
}

impl TrimArgs {
    /// Trims and prints; a [`crate::common::NoOrbit`] error (exit 3) when no flyable orbit was found.
    pub fn run(self) -> Result<ExitCode> {
        let case = self.case.case()?;
        let params = self.search.params(self.model.params()?)?;
        let opts = self.search.options()?;
        let model = WingBody::new(params.clone());
        let result = solve_case(&model, &case, &opts, &[])?;
        let rec = TrimRecord::new(&result);
        if self.json {
            println!("{}", serde_json::to_string(&rec)?);
        } else {
            print_table(&rec, &result, &params);
        }
        crate::common::require_flyable(&model, &result)?;
        Ok(ExitCode::SUCCESS)
    }
}

/// Prints the trim as a table of named rows.
fn print_table(rec: &TrimRecord, result: &CaseResult, params: &Params) {
    println!(
        "trim at U = {} m/s, ξ = {}, Σ = {}°, shoulder ({}, {}) m, {} search",
        rec.speed, rec.twist, rec.fold_deg, params.shoulder_x, params.shoulder_z, rec.method
    );
    let mu: Vec<String> = result
        .trim
        .orbit
        .iter()
        .flat_map(|o| o.multipliers.iter())
        .map(|m| format!("{:.4}∠{:.1}°", m.modulus, m.argument.to_degrees()))
        .collect();
    let rows = table_rows(rec, result, &mu);
    for (k, v) in rows {
        println!("  {k:<24} {v}");
    }
}

/// The rows of the table: name and value with its unit.
fn table_rows(rec: &TrimRecord, result: &CaseResult, mu: &[String]) -> Vec<(&'static str, String)> {
    vec![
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
            "body pitch min/max",
            format!(
                "{:.3}° / {:.3}°",
                rec.body_pitch_min_deg, rec.body_pitch_max_deg
            ),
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
        ("Floquet multipliers", mu.join(", ")),
        ("max |μ|", format!("{:.4}", rec.max_multiplier)),
        (
            "starts converged",
            format!("{} of {}", rec.starts_converged, rec.starts),
        ),
        ("branches", rec.branches.to_string()),
        ("minima", rec.minima.to_string()),
        (
            "runner-up",
            if rec.runner_up_frequency_hz.is_nan() {
                "none (one minimum)".to_string()
            } else {
                format!(
                    "{:.6} Hz at Θp {:.3}°",
                    rec.runner_up_frequency_hz, rec.runner_up_pitch_phase_deg
                )
            },
        ),
        (
            "lower unflyable minimum",
            if rec.lowest_unflyable_frequency_hz.is_nan() {
                "none".to_string()
            } else {
                format!(
                    "{:.6} Hz at Θp {:.3}°, |body pitch| up to {:.1}°",
                    rec.lowest_unflyable_frequency_hz,
                    rec.lowest_unflyable_pitch_phase_deg,
                    rec.lowest_unflyable_max_abs_body_pitch_deg
                )
            },
        ),
        ("wingbeats integrated", format!("{:.0}", rec.wingbeats)),
        ("wall time", format!("{:.3} s", rec.wall_s)),
    ]
}
