//! `batwing cycle`: one trimmed wingbeat as CSV and plots (the paper's Fig. 4–7).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use batwing_model::cycle::{wingbeat, CycleSample};
use batwing_model::sweep::{solve_case, CaseResult};
use batwing_model::trim::TrimOptions;
use batwing_model::WingBody;
use clap::Args;
use serde::Serialize;

use crate::common::{level_case, CaseArgs, ModelArgs};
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

/// Writes `cycle.csv` and the plots of one wingbeat into `out` under the file stem `stem`.
pub fn write_cycle(out: &Path, stem: &str, title: &str, samples: &[CycleSample]) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let path = out.join(format!("{stem}.csv"));
    let mut w = csv::Writer::from_path(&path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    for s in samples {
        w.serialize(Row::new(s))?;
    }
    w.flush()?;
    plots::cycle_plots(&out.join(format!("{stem}.png")), title, samples)?;
    Ok(())
}

/// Trims a case and returns it with its wingbeat samples.
pub fn trimmed_wingbeat(
    model: &WingBody,
    speed: f64,
    twist: f64,
    fold_deg: f64,
) -> Result<(CaseResult, Vec<CycleSample>)> {
    let case = level_case(speed, twist, fold_deg)?;
    let r = solve_case(model, &case, &TrimOptions::default(), &[])?;
    let Some(orbit) = r.trim.orbit.as_ref() else {
        bail!("no periodic flight found at {speed} m/s, ξ = {twist}, Σ = {fold_deg}°");
    };
    let samples = wingbeat(model, orbit);
    Ok((r, samples))
}

impl CycleArgs {
    /// Trims, then writes the wingbeat's CSV and plots.
    pub fn run(self) -> Result<ExitCode> {
        let model = WingBody::new(self.model.params()?);
        let c = &self.case;
        let (r, samples) = trimmed_wingbeat(&model, c.speed, c.twist, c.fold)?;
        let title = format!(
            "U = {} m/s, ξ = {}, Σ = {}°, f = {:.3} Hz",
            c.speed,
            c.twist,
            c.fold,
            r.trim.orbit.as_ref().unwrap().command.frequency_hz
        );
        write_cycle(&self.out, "cycle", &title, &samples)?;
        println!(
            "wrote {}/cycle.csv and cycle.png ({title})",
            self.out.display()
        );
        if !r.trim.converged {
            eprintln!(
                "batwing: the trim did not converge: {}",
                r.trim.stop_reason.describe()
            );
            return Ok(ExitCode::from(2));
        }
        Ok(ExitCode::SUCCESS)
    }
}
