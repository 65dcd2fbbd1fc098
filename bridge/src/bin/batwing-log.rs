//! `batwing-log`: the MCAP logger's own front end (the commands the `batwing` CLI mounts as
//! `log`), used by the crate's process tests and the benchmark.

use batwing_bridge::log::LogArgs;
use clap::Parser;

#[derive(Parser)]
#[command(
    name = "batwing-log",
    about = "Record a BatWing bridge's iceoryx2 streams to MCAP, and read the files"
)]
struct Cli {
    #[command(flatten)]
    log: LogArgs,
}

fn main() -> anyhow::Result<()> {
    Cli::parse().log.run()
}
