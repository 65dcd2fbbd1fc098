//! `batwing study shoulder`: the paper's unstated set-up measured. Every set-up (shoulder
//! offset Δx, Δz and armwing mass) trims one grid of flight cases and is graded on every
//! finding of `batwing paper`; writes setups.csv, the set-up map, the verdict matrix and
//! report.md.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use batwing_paper::setup_report::{write_setup_study, SetupStudyRun};
use batwing_paper::setups::{run_setups, SetupGrid};
use clap::{Args, Subcommand};

use crate::args::{grid, parse_list, ModelArgs, SearchArgs};
use crate::common::prepare_out_dir;

/// Arguments of `batwing study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    #[command(subcommand)]
    what: StudyCommand,
}

/// The studies.
#[derive(Debug, Subcommand)]
enum StudyCommand {
    /// The shoulder position and the armwing/body mass split: every finding's verdict,
    /// COT, branch and body pitch over a grid of set-ups.
    Shoulder(ShoulderArgs),
}

/// Arguments of `batwing study shoulder`.
#[derive(Debug, Args)]
struct ShoulderArgs {
    /// Output folder for setups.csv, setup_map.png, verdicts.png and report.md.
    #[arg(long, default_value = "out/study")]
    out: PathBuf,
    /// Shoulder offsets forward of the base shoulder, cm: a list.
    #[arg(long, default_value = "-2,0,2", allow_hyphen_values = true)]
    dx: String,
    /// Shoulder offsets dorsal of the base shoulder, cm: a list.
    #[arg(long, default_value = "-2,0,2", allow_hyphen_values = true)]
    dz: String,
    /// Armwing masses (both wings), g: a list; the body takes the rest of the total mass.
    #[arg(long, default_value = "3,6,12")]
    wing_mass: String,
    /// Forward speeds of every set-up's cases, m/s: a list or "start:stop:step".
    #[arg(long, default_value = "2,5,8", allow_hyphen_values = true)]
    speeds: String,
    /// Twist ratios ξ of every set-up's cases.
    #[arg(long, default_value = "1,2,3", allow_hyphen_values = true)]
    twist: String,
    /// Fold amplitudes Σ of every set-up's cases, degrees.
    #[arg(long, default_value = "0,45,90", allow_hyphen_values = true)]
    fold: String,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    search: SearchArgs,
}

impl StudyArgs {
    /// Runs the study asked for.
    pub fn run(self) -> Result<ExitCode> {
        match self.what {
            StudyCommand::Shoulder(a) => a.run(),
        }
    }
}

/// Parses a list in `scale`-units into SI (cm → m with 0.01, g → kg with 0.001).
fn si_list(name: &str, s: &str, scale: f64) -> Result<Vec<f64>> {
    let v = parse_list(s).with_context(|| format!("--{name} {s:?}"))?;
    if v.is_empty() {
        bail!("--{name}: give at least one value");
    }
    Ok(v.into_iter().map(|x| x * scale).collect())
}

impl ShoulderArgs {
    fn run(self) -> Result<ExitCode> {
        let started = Instant::now();
        let params = self.search.params(self.model.params()?)?;
        let opts = self.search.options()?;
        let cases = grid(&self.speeds, &self.twist, &self.fold)?;
        let setups = SetupGrid {
            dx: si_list("dx", &self.dx, 0.01)?,
            dz: si_list("dz", &self.dz, 0.01)?,
            wing_mass: si_list("wing-mass", &self.wing_mass, 0.001)?,
        };
        for (dx, dz, m) in setups.setups() {
            batwing_paper::setups::setup_params(&params, dx, dz, m).with_context(|| {
                format!(
                    "set-up Δx {} cm, Δz {} cm, armwing {} g",
                    100.0 * dx,
                    100.0 * dz,
                    1e3 * m
                )
            })?;
        }
        prepare_out_dir(&self.out)?;
        eprintln!(
            "study: {} set-ups × {} cases = {} trims",
            setups.len(),
            cases.len(),
            setups.len() * cases.len()
        );
        let results = run_setups(&params, &opts, &cases, &setups, &|k, n, r| {
            tracing::info!(
                "set-up {k}/{n}: Δx {:+.1} cm Δz {:+.1} cm armwing {:.1} g: {} of {} flyable, {} yes ({:.1} s)",
                100.0 * r.dx,
                100.0 * r.dz,
                1e3 * r.wing_mass,
                r.flyable,
                r.cases,
                r.count(batwing_paper::findings::Verdict::Yes),
                r.wall_s
            );
        })?;
        let run = SetupStudyRun {
            params: &params,
            cases: &cases,
            setups: &setups,
            wall_s: started.elapsed().as_secs_f64(),
            load: std::fs::read_to_string("/proc/loadavg").unwrap_or_default(),
        };
        let report = write_setup_study(&self.out, &run, &results)?;
        println!("wrote {} ({} set-ups)", report.display(), results.len());
        Ok(ExitCode::SUCCESS)
    }
}
