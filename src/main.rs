//! `batwing`: the command line of the BatWing tool set. Thin: it parses arguments and
//! calls into the crates and prints; degrees appear only here and in batwing-paper, at
//! the edge.

mod args;
mod commands;
mod common;
#[cfg(test)]
mod doc_examples;

use std::process::ExitCode;

use batwing_process::stop_flag;
use clap::{Parser, Subcommand};

/// Simulation and test tooling for bat-scale flapping-wing robots with wing twist and fold.
#[derive(Debug, Parser)]
#[command(name = "batwing", version, about, after_help = common::EXIT_CODES_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Trim one flight condition: the minimum-frequency periodic flight.
    Trim(commands::trim::TrimArgs),
    /// Trim a grid of speeds × twists × folds in parallel; CSV and COT maps.
    Sweep(commands::sweep::SweepArgs),
    /// Every periodic-orbit branch of one case, its minima and the trim's choice (CSV, JSON, PNG).
    Atlas(commands::atlas::AtlasArgs),
    /// One trimmed wingbeat's time series as CSV and plots.
    #[command(alias = "cycle")]
    Wingbeat(commands::wingbeat::WingbeatArgs),
    /// The paper's study: maps, time-series plots and a findings report.
    Paper(commands::paper::PaperArgs),
    /// The paper's unstated set-up: `study shoulder` (shoulder position × armwing mass).
    Study(commands::study::StudyArgs),
    /// The FMU: `fmu build [--out PATH]` packs BatWing.fmu, `fmu describe` writes its XML.
    Fmu(batwing_fmu_pack::cli::FmuArgs),
    /// The autopilot: `autopilot design` (an LQR on the once-per-wingbeat map about a trim).
    Autopilot(commands::autopilot::AutopilotArgs),
    /// The closed loop as a system: `ssp build` writes an SSP 1.0 package of both FMUs.
    Ssp(commands::ssp::SspArgs),
    /// Rig controllers: `rig sim`, the virtual wind-tunnel rig over Zenoh.
    Rig(batwing_rig_sim::cli::RigArgs),
    /// The rig bridge: `bridge run` flies the trim on the rig, `bridge estop [--reset]`.
    Bridge(batwing_bridge::cli::BridgeArgs),
    /// Live telemetry and status of a rig (`--json`: one object per sample).
    Tail(batwing_bridge::cli::TailArgs),
    /// A Zenoh router for a deployment across hosts (TLS, access control), until Ctrl-C.
    Router(commands::router::RouterArgs),
    /// A CA and a TLS certificate and key per role (router, rig, bridge, operator, observer).
    Certs(commands::certs::CertsArgs),
    /// The keys that sign rig commands: `keys new [--out FILE]`, `keys id [--key FILE]`.
    Keys(commands::keys::KeysArgs),
    /// MCAP logging of the bridge's local iceoryx2 streams: `log record|info|export|plot`.
    Log(batwing_log::LogArgs),
}

fn main() -> ExitCode {
    let log = batwing_process::init_logging();
    // Usage errors exit 2 (clap's convention), --help and --version 0.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() {
                common::EXIT_USAGE
            } else {
                common::EXIT_SUCCESS
            });
        }
    };
    let result = match cli.command {
        Command::Trim(a) => a.run(),
        Command::Sweep(a) => a.run(),
        Command::Atlas(a) => a.run(),
        Command::Wingbeat(a) => a.run(),
        Command::Paper(a) => a.run(),
        Command::Study(a) => a.run(),
        Command::Fmu(a) => a.run().map(|()| ExitCode::SUCCESS),
        Command::Autopilot(a) => a.run().map(|()| ExitCode::SUCCESS),
        Command::Ssp(a) => a.run().map(|()| ExitCode::SUCCESS),
        Command::Rig(a) => a.run(&stop_flag()).map(|()| ExitCode::SUCCESS),
        Command::Bridge(a) => a.run(&stop_flag()).map(|()| ExitCode::SUCCESS),
        Command::Tail(a) => a.run(&stop_flag()).map(|()| ExitCode::SUCCESS),
        Command::Router(a) => a.run(&stop_flag()).map(|()| ExitCode::SUCCESS),
        Command::Certs(a) => a.run().map(|()| ExitCode::SUCCESS),
        Command::Keys(a) => a.run().map(|()| ExitCode::SUCCESS),
        Command::Log(a) => a.run(&stop_flag()).map(|()| ExitCode::SUCCESS),
    };
    // Queued log lines first, then the error line last.
    drop(log);
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("batwing: error: {e:#}");
            ExitCode::from(common::exit_code(&e))
        }
    }
}
