//! `batwing-bridge`: the bridge crate's own front end (the same commands the `batwing`
//! CLI mounts as `rig`, `bridge` and `tail`), used by the crate's process tests.

use batwing_bridge::cli::{BridgeArgs, RigArgs, TailArgs};
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "batwing-bridge", about = "BatWing rig bridge and virtual rig")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Rig controllers (the virtual rig).
    Rig(RigArgs),
    /// The bridge.
    Bridge(BridgeArgs),
    /// Live telemetry and status.
    Tail(TailArgs),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().command {
        Command::Rig(a) => a.run(),
        Command::Bridge(a) => a.run(),
        Command::Tail(a) => a.run(),
    }
}
