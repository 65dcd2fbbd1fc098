//! `batwing ssp build`: the closed loop of a design as an SSP 1.0 package.

use std::path::PathBuf;

use anyhow::{anyhow, Result};
use batwing_autopilot::Design;
use clap::{Args, Subcommand};

/// Arguments of `batwing ssp`.
#[derive(Debug, Args)]
pub struct SspArgs {
    #[command(subcommand)]
    command: SspCommand,
}

/// Subcommands of `batwing ssp`.
#[derive(Debug, Subcommand)]
enum SspCommand {
    /// Write the SSP: SystemStructure.ssd, resources/BatWing.fmu,
    /// resources/BatWingAutopilot.fmu and the trimmed case's parameter set resources/trim.ssv.
    Build(BuildArgs),
}

/// Arguments of `batwing ssp build`.
#[derive(Debug, Args)]
struct BuildArgs {
    /// The design `batwing autopilot design` wrote (JSON).
    #[arg(long)]
    design: PathBuf,
    /// BatWing.fmu to pack (default: target/fmu/BatWing.fmu of `batwing fmu build`).
    #[arg(long)]
    plant: Option<PathBuf>,
    /// BatWingAutopilot.fmu to pack (default: beside the plant's).
    #[arg(long)]
    autopilot: Option<PathBuf>,
    /// Stop time of the default experiment, s.
    #[arg(long, default_value_t = 10.0)]
    stop_time: f64,
    /// Where to write the package.
    #[arg(long, default_value = "BatWingClosedLoop.ssp")]
    out: PathBuf,
}

impl SspArgs {
    /// Runs the subcommand.
    pub fn run(self) -> Result<()> {
        match self.command {
            SspCommand::Build(b) => b.run(),
        }
    }
}

impl BuildArgs {
    fn run(self) -> Result<()> {
        if !(self.stop_time.is_finite() && self.stop_time > 0.0) {
            anyhow::bail!("--stop-time {}: must be a finite time > 0 s", self.stop_time);
        }
        let design = Design::read(&self.design).map_err(|e| anyhow!(e))?;
        let plant = self.plant.unwrap_or_else(|| {
            batwing_fmu_pack::locate::target_dir()
                .join("fmu")
                .join("BatWing.fmu")
        });
        let autopilot = self
            .autopilot
            .unwrap_or_else(|| plant.with_file_name("BatWingAutopilot.fmu"));
        let out = batwing_ssp::write_ssp(&design, &plant, &autopilot, self.stop_time, &self.out)?;
        println!("{}", out.display());
        Ok(())
    }
}
