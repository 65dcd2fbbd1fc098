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
    /// Pack target/fmu/BatWing.fmu from the built library (`cargo build --release -p batwing-fmu`).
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
    /// The built shared library to pack (default: searched next to this executable and in
    /// target/release).
    #[arg(long)]
    pub lib: Option<PathBuf>,
}

impl BuildArgs {
    /// Packs the FMU and returns its path.
    pub fn run(&self) -> anyhow::Result<PathBuf> {
        let lib = match &self.lib {
            Some(l) => l.clone(),
            None => crate::package::find_library()?,
        };
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| crate::package::default_output(&lib));
        Ok(crate::package::pack(&lib, &out)?)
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
                let xml = crate::xml::model_description();
                match out {
                    Some(p) => std::fs::write(p, xml)?,
                    None => print!("{xml}"),
                }
            }
        }
        Ok(())
    }
}
