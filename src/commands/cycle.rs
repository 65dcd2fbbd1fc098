//! `batwing cycle`: one trimmed wingbeat as CSV and plots (the paper's Fig. 4–7).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use batwing_model::cycle::{wingbeat, CycleSample};
use batwing_model::findings::{case_status, max_body_pitch, CaseStatus, FLYABLE_BODY_PITCH_LIMIT};
use batwing_model::sweep::{solve_case, CaseResult};
use batwing_model::WingBody;
use clap::Args;
use serde::Serialize;

use crate::commands::trim::SearchArgs;
use crate::common::{prepare_out_dir, require_flyable, CaseArgs, ModelArgs};
use crate::plots;

/// Arguments of `batwing cycle`.
#[derive(Debug, Args)]
pub struct CycleArgs {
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

/// One CSV row of a wingbeat; angles in degrees, forces normalised by the weight.
#[derive(Debug, Serialize)]
struct Row {
    t_over_period: f64,
    flap_deg: f64,
    pitch_deg: f64,
    fold_deg: f64,
    lift_quarter: f64,
    thrust_quarter: f64,
    eaoa_quarter_deg: f64,
    lift_three_quarter: f64,
    thrust_three_quarter: f64,
    eaoa_three_quarter_deg: f64,
    lift_total: f64,
    thrust_total: f64,
    power_w: f64,
    fold_power_w: f64,
    flap_torque_nm: f64,
    x_m: f64,
    z_m: f64,
    body_pitch_deg: f64,
    vx_mps: f64,
    vz_mps: f64,
    body_pitch_rate_dps: f64,
}

impl Row {
    fn new(s: &CycleSample) -> Self {
        let b = &s.state.body;
        Self {
            t_over_period: s.t_over_period,
            flap_deg: s.flap.to_degrees(),
            pitch_deg: s.pitch.to_degrees(),
            fold_deg: s.fold.to_degrees(),
            lift_quarter: s.quarter.lift,
            thrust_quarter: s.quarter.thrust,
            eaoa_quarter_deg: s.quarter.alpha.to_degrees(),
            lift_three_quarter: s.three_quarter.lift,
            thrust_three_quarter: s.three_quarter.thrust,
            eaoa_three_quarter_deg: s.three_quarter.alpha.to_degrees(),
            lift_total: s.lift,
            thrust_total: s.thrust,
            power_w: s.power,
            fold_power_w: s.fold_power,
            flap_torque_nm: s.flap_torque,
            x_m: b.x,
            z_m: b.z,
            body_pitch_deg: b.pitch.to_degrees(),
            vx_mps: b.vx,
            vz_mps: b.vz,
            body_pitch_rate_dps: b.pitch_rate.to_degrees(),
        }
    }
}

/// Writes `{stem}.csv` and the six-panel plot `{stem}.png` of one wingbeat into `out`;
/// `warning` (an orbit that did not converge or is not flyable) is printed on the plot.
pub fn write_cycle(
    out: &Path,
    stem: &str,
    title: &str,
    samples: &[CycleSample],
    warning: Option<&str>,
) -> Result<()> {
    write_cycle_csv(&out.join(format!("{stem}.csv")), samples)?;
    plots::cycle_plots(&out.join(format!("{stem}.png")), title, samples, warning)?;
    Ok(())
}

/// Writes one wingbeat as CSV (angles in degrees, forces normalised by the weight).
pub fn write_cycle_csv(path: &Path, samples: &[CycleSample]) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    for s in samples {
        w.serialize(Row::new(s))?;
    }
    w.flush()?;
    Ok(())
}

/// The warning a plot of this case carries, if its orbit (`samples`, one wingbeat) is
/// not a flyable trim.
pub fn orbit_warning(
    r: &CaseResult,
    status: CaseStatus,
    samples: &[CycleSample],
) -> Option<String> {
    let limit = FLYABLE_BODY_PITCH_LIMIT.to_degrees();
    let pitch = max_body_pitch(samples).to_degrees();
    match status {
        CaseStatus::Flyable => None,
        CaseStatus::NotConverged => Some(format!(
            "the trim did not converge ({}): the best orbit found, not a trim{}",
            r.trim.stop_reason.describe(),
            if pitch >= limit {
                format!("; its body pitch reaches {pitch:.0}° (not flyable)")
            } else {
                String::new()
            }
        )),
        CaseStatus::Unflyable { .. } => Some(format!(
            "not flyable: the body pitch reaches {pitch:.0}° (flyable: |θ_b| < {limit:.0}°)"
        )),
    }
}

impl CycleArgs {
    /// Trims, then writes the wingbeat's CSV and plots; a [`crate::common::NoOrbit`]
    /// error (exit 3) when the orbit is not a flyable trim (the files are still written,
    /// the plot with a warning, when an orbit was found).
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
            write_cycle(&self.out, "cycle", &title, &samples, warning.as_deref())?;
            println!(
                "wrote {}/cycle.csv and cycle.png ({title})",
                self.out.display()
            );
        }
        require_flyable(&model, &r)?;
        Ok(ExitCode::SUCCESS)
    }
}
