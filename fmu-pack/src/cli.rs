//! The `batwing fmu …` command line: a clap struct the CLI flattens in.

use std::path::PathBuf;

use clap::{Args, Subcommand};

/// `batwing fmu`: build the FMU or write its model description.
#[derive(Debug, Clone, Args)]
pub struct FmuArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: FmuCommand,
}

/// Subcommands of `batwing fmu`.
#[derive(Debug, Clone, Subcommand)]
pub enum FmuCommand {
    /// Build the portable library (cargo zigbuild, glibc 2.17 floor, stripped; debug info
    /// in target/fmu/BatWing.so.debug) and pack target/fmu/BatWing.fmu.
    Build(BuildArgs),
    /// Write modelDescription.xml (to stdout, or to --out).
    Describe {
        /// Output file.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Options of `batwing fmu build`.
#[derive(Debug, Clone, Args)]
pub struct BuildArgs {
    /// Where to write the FMU (default: target/fmu/BatWing.fmu).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Pack this built shared library instead of building the portable one.
    #[arg(long, conflicts_with = "native")]
    pub lib: Option<PathBuf>,
    /// Pack the library of the host build (`cargo build --release -p batwing-fmu`, searched
    /// next to this executable and in target/release) instead of building the portable one:
    /// it loads only where glibc is as new as this machine's.
    #[arg(long)]
    pub native: bool,
}

impl BuildArgs {
    /// Packs the FMU and returns its path.
    pub fn run(&self) -> anyhow::Result<PathBuf> {
        use crate::locate::{default_output, find_library, target_dir};
        use crate::pack::pack;
        use crate::zigbuild::build_portable;
        let lib = match (&self.lib, self.native) {
            (Some(l), _) => l.clone(),
            (None, true) => find_library()?,
            (None, false) => build_portable(&target_dir().join("fmu"))?,
        };
        let out = match (&self.out, self.native || self.lib.is_some()) {
            (Some(o), _) => o.clone(),
            (None, true) => default_output(&lib),
            (None, false) => target_dir().join("fmu").join("BatWing.fmu"),
        };
        Ok(pack(&lib, &out)?)
    }
}

impl FmuArgs {
    /// Runs the subcommand, printing what it wrote.
    pub fn run(&self) -> anyhow::Result<()> {
        match &self.command {
            FmuCommand::Build(b) => {
                let path = b.run()?;
                println!("{}", path.display());
            }
            FmuCommand::Describe { out } => {
                let xml = batwing_fmu::model_description();
                match out {
                    Some(p) => std::fs::write(p, xml)?,
                    None => print!("{xml}"),
                }
            }
        }
        Ok(())
    }
}
