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
    /// Plot an open-loop flight against a closed-loop one (CSVs of examples/fly_by_hand.py
    /// or examples/fly_ssp.py): pitch and height at each wingbeat start and each wingbeat's
    /// mean speed, with the bands about the design's trim shaded (PNG).
    Plot(PlotArgs),
}

/// Arguments of `batwing ssp plot`.
#[derive(Debug, Args)]
struct PlotArgs {
    /// The design the flights were flown with (JSON).
    #[arg(long)]
    design: PathBuf,
    /// The open-loop flight (CSV).
    #[arg(long)]
    open: PathBuf,
    /// The closed-loop flight (CSV).
    #[arg(long)]
    closed: PathBuf,
    /// Where to write the figure (PNG).
    #[arg(long, default_value = "closed_loop.png")]
    out: PathBuf,
}

impl PlotArgs {
    fn run(self) -> Result<()> {
        use batwing_ssp::flight::{Bands, Flight};
        let d = Design::read(&self.design).map_err(|e| anyhow!(e))?;
        let bands = Bands::of_trim(d.law.trim_state[0][0], d.case.speed);
        let title = format!(
            "BatWing at {} m/s, ξ {}, Σ {:.0}°: open loop against BatWingAutopilot.fmu",
            d.case.speed,
            d.case.twist_ratio,
            d.case.fold_amplitude.to_degrees()
        );
        let open = Flight::read_csv(&self.open)?;
        let closed = Flight::read_csv(&self.closed)?;
        batwing_ssp::figure::open_closed_figure(&self.out, &title, &bands, &open, &closed)?;
        println!("{}", self.out.display());
        Ok(())
    }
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
            SspCommand::Plot(p) => p.run(),
        }
    }
}

impl BuildArgs {
    fn run(self) -> Result<()> {
        if !(self.stop_time.is_finite() && self.stop_time > 0.0) {
            anyhow::bail!(
                "--stop-time {}: must be a finite time > 0 s",
                self.stop_time
            );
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
