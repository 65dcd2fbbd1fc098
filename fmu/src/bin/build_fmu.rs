//! `batwing-fmu-build [--out PATH] [--lib PATH]`: packs BatWing.fmu without the main CLI.

use clap::Parser;

/// Packs BatWing.fmu from the built cdylib.
#[derive(Parser)]
#[command(name = "batwing-fmu-build")]
struct Cli {
    #[command(flatten)]
    build: batwing_fmu::cli::BuildArgs,
}

fn main() -> anyhow::Result<()> {
    let path = Cli::parse().build.run()?;
    println!("{}", path.display());
    Ok(())
}
