//! `batwing-log`: the MCAP logger as a program of its own (the commands the `batwing` CLI
//! mounts as `log`).

use batwing_log::LogArgs;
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
    let log = batwing_process::init_logging();
    let result = Cli::parse().log.run(&batwing_process::stop_flag());
    drop(log);
    result
}
