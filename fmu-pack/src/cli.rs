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
    /// Build the portable libraries (cargo zigbuild, glibc 2.17 floor, stripped; debug info
    /// in target/fmu/*.so.debug) and pack target/fmu/BatWing.fmu, target/fmu/BatWing3.fmu
    /// (FMI 3.0), target/fmu/BatWingAutopilot.fmu and target/fmu/BatWingRig.fmu.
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
    /// Where to write BatWing.fmu (default: target/fmu/BatWing.fmu); BatWing3.fmu and
    /// BatWingAutopilot.fmu and BatWingRig.fmu go beside it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Pack BatWing.fmu alone, with this built shared library, instead of building the
    /// portable ones.
    #[arg(long, conflicts_with = "native")]
    pub lib: Option<PathBuf>,
    /// Pack the libraries of the host build (`cargo build --release -p batwing-fmu -p
    /// batwing-fmu3 -p batwing-autopilot-fmu -p batwing-rig-fmu`, searched next to this executable and in target/release)
    /// instead of building the portable ones: they load only where glibc is as new as this
    /// machine's.
    #[arg(long)]
    pub native: bool,
}

impl BuildArgs {
    /// Packs the FMUs and returns their paths (BatWing.fmu first).
    pub fn run(&self) -> anyhow::Result<Vec<PathBuf>> {
        use crate::locate::{
            default_output, find_autopilot_library, find_library, find_library3, find_rig_library,
            target_dir,
        };
        use crate::pack::{pack, pack3, pack_autopilot, pack_rig};
        use crate::zigbuild::build_portable;
        let (lib, others) = match (&self.lib, self.native) {
            (Some(l), _) => (l.clone(), None),
            (None, true) => (
                find_library()?,
                Some((
                    find_library3()?,
                    find_autopilot_library()?,
                    Some(find_rig_library()?),
                )),
            ),
            (None, false) => {
                let built = build_portable(&target_dir().join("fmu"))?;
                (
                    built.batwing,
                    Some((built.batwing3, built.autopilot, Some(built.rig))),
                )
            }
        };
        let out = match (&self.out, self.native || self.lib.is_some()) {
            (Some(o), _) => o.clone(),
            (None, true) => default_output(&lib),
            (None, false) => target_dir().join("fmu").join("BatWing.fmu"),
        };
        let mut written = vec![pack(&lib, &out)?];
        if let Some((b3, a, r)) = others {
            let name3 = format!("{}.fmu", batwing_fmu::arrays::MODEL_IDENTIFIER_3);
            written.push(pack3(&b3, &out.with_file_name(name3))?);
            let name = format!("{}.fmu", batwing_autopilot::fmu::MODEL_IDENTIFIER);
            written.push(pack_autopilot(&a, &out.with_file_name(name))?);
            if let Some(r) = r {
                let name = format!("{}.fmu", batwing_rig_hil::MODEL_IDENTIFIER);
                written.push(pack_rig(&r, &out.with_file_name(name))?);
            }
        }
        Ok(written)
    }
}

impl FmuArgs {
    /// Runs the subcommand, printing what it wrote.
    pub fn run(&self) -> anyhow::Result<()> {
        match &self.command {
            FmuCommand::Build(b) => {
                for path in b.run()? {
                    println!("{}", path.display());
                }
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
