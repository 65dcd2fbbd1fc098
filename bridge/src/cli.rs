//! The command-line front ends: `batwing rig sim`, `batwing bridge run|estop`,
//! `batwing tail`. Each is a clap struct with `run(self) -> anyhow::Result<()>`.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context;
use batwing_protocol::{EStopAction, RigState};
use clap::{Args, Subcommand};

use crate::bridge::{run_bridge, trim_plan, Plan, RunOptions};
use crate::client::RigClient;
use crate::local::LocalLink;
pub use crate::log::LogArgs;
use crate::rig::{run_rig, RigConfig};
use crate::rig_sim::RigParams;
use crate::safety::Limits;
use crate::session::{RigKeys, Role, ZenohArgs};
use crate::tail::{run_tail, TailOptions};

/// Default rig id.
pub const DEFAULT_ID: &str = "rig1";

fn ctrl_c() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    if let Err(e) = ctrlc::set_handler(move || s.store(true, Ordering::Relaxed)) {
        tracing::warn!(%e, "no Ctrl-C handler");
    }
    stop
}

/// Initialises tracing to stderr (RUST_LOG, default `info`), once.
pub fn init_logging() {
    let _ = tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| "info,zenoh=warn".into()),
        )
        .with_writer(std::io::stderr)
        .try_init();
}

/// `batwing rig ...`: rig controllers.
#[derive(Debug, Args)]
pub struct RigArgs {
    /// What to run.
    #[command(subcommand)]
    pub command: RigCommand,
}

/// Rig subcommands.
#[derive(Debug, Subcommand)]
pub enum RigCommand {
    /// The virtual rig: motor, linkage, servo, balance from the model's clamped mode.
    Sim(SimArgs),
}

/// `batwing rig sim`.
#[derive(Debug, Args)]
pub struct SimArgs {
    /// Rig id (the `<id>` of `batwing/rig/<id>/...`).
    #[arg(long, default_value = DEFAULT_ID)]
    pub id: String,
    /// Telemetry rate, Hz.
    #[arg(long, default_value_t = 1000.0)]
    pub rate: f64,
    /// Tunnel wind speed, m/s.
    #[arg(long, default_value_t = 5.0)]
    pub wind: f64,
    /// Amplitude Σ of the passive fold joint, degrees.
    #[arg(long, default_value_t = 45.0)]
    pub fold: f64,
    /// Flap amplitude of the linkage, degrees.
    #[arg(long, default_value_t = 45.0)]
    pub flap_amplitude: f64,
    /// Watchdog time, ms.
    #[arg(long, default_value_t = 100)]
    pub watchdog_ms: u64,
    /// Stop after this many seconds.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Zenoh options.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

impl RigArgs {
    /// Runs the rig command.
    pub fn run(self) -> anyhow::Result<()> {
        match self.command {
            RigCommand::Sim(a) => a.run(),
        }
    }
}

impl SimArgs {
    /// Runs the virtual rig until Ctrl-C or the duration.
    pub fn run(self) -> anyhow::Result<()> {
        init_logging();
        let params = RigParams {
            wind_speed: self.wind,
            fold_amplitude: self.fold.to_radians(),
            flap_amplitude: self.flap_amplitude.to_radians(),
            ..RigParams::default()
        };
        let limits = Limits {
            watchdog_ns: self.watchdog_ms * 1_000_000,
            ..Limits::default()
        };
        let cfg = RigConfig {
            id: self.id,
            rate_hz: self.rate,
            params,
            limits,
            duration: self.duration.map(Duration::from_secs_f64),
        };
        let summary = run_rig(&self.zenoh, &cfg, ctrl_c())?;
        eprintln!("rig stopped: {}", serde_json::to_string(&summary)?);
        Ok(())
    }
}

/// `batwing bridge ...`.
#[derive(Debug, Args)]
pub struct BridgeArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: BridgeCommand,
}

/// Bridge subcommands.
#[derive(Debug, Subcommand)]
pub enum BridgeCommand {
    /// Arm the rig and fly the model's trimmed kinematics on it.
    Run(RunArgs),
    /// Press (or with --reset, release) the rig's e-stop.
    Estop(EStopArgs),
}

impl BridgeArgs {
    /// Runs the bridge command.
    pub fn run(self) -> anyhow::Result<()> {
        match self.command {
            BridgeCommand::Run(a) => a.run(),
            BridgeCommand::Estop(a) => a.run(),
        }
    }
}

/// `batwing bridge run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Rig id.
    #[arg(long, default_value = DEFAULT_ID)]
    pub id: String,
    /// Flight speed of the trim, m/s.
    #[arg(long, default_value_t = 5.0, conflicts_with = "plan")]
    pub speed: f64,
    /// Twist ratio ξ of the trim.
    #[arg(long, default_value_t = 2.0, conflicts_with = "plan")]
    pub twist: f64,
    /// Fold amplitude Σ of the trim, degrees.
    #[arg(long, default_value_t = 45.0, conflicts_with = "plan")]
    pub fold: f64,
    /// Motor ramp, Hz/s.
    #[arg(long, default_value_t = 10.0)]
    pub ramp: f64,
    /// A plan of kinematics over time (TOML `[[step]]` tables: at, speed, twist, fold, ramp).
    #[arg(long)]
    pub plan: Option<PathBuf>,
    /// Stop (and disarm) after this many seconds.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Heartbeat period, ms.
    #[arg(long, default_value_t = 25)]
    pub heartbeat_ms: u64,
    /// How long to wait for the rig's liveliness token, s.
    #[arg(long, default_value_t = 10.0)]
    pub rig_timeout: f64,
    /// Print the final summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// iceoryx2 service prefix of the local streams: `<prefix>/<id>/telemetry`, ...
    #[arg(long, default_value = batwing_local::DEFAULT_PREFIX)]
    pub iox_prefix: String,
    /// Do not republish over iceoryx2 nor take local commands.
    #[arg(long)]
    pub no_local: bool,
    /// Zenoh options.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

impl RunArgs {
    /// Trims, connects, flies; Ctrl-C disarms the rig before exiting.
    pub fn run(self) -> anyhow::Result<()> {
        init_logging();
        let plan = match &self.plan {
            Some(p) => Plan::from_file(p)?,
            None => Plan::single(self.speed, self.twist, self.fold, self.ramp),
        };
        let steps = trim_plan(&plan).context("trimming the plan")?;
        for s in &steps {
            eprintln!(
                "step at {:.1} s: {} m/s ξ {} Σ {}° → f {:.3} Hz Θp {:.3} rad Θo {:.3} rad",
                s.step.at,
                s.step.speed,
                s.step.twist,
                s.step.fold,
                s.frequency_hz,
                s.pitch_phase,
                s.pitch_offset
            );
        }
        let stop = ctrl_c();
        let session = self.zenoh.open(Role::Connect)?;
        let client = Arc::new(RigClient::new(session, RigKeys::new(&self.id)?)?);
        // The local side is an add-on: if iceoryx2 cannot start, the bridge flies without it.
        let local = if self.no_local {
            None
        } else {
            match LocalLink::open(&self.iox_prefix, &self.id) {
                Ok(l) => Some(Arc::new(l)),
                Err(e) => {
                    tracing::warn!(%e, "iceoryx2 unavailable; running without local republishing");
                    None
                }
            }
        };
        let opts = RunOptions {
            heartbeat: Duration::from_millis(self.heartbeat_ms.max(1)),
            rig_timeout: Duration::from_secs_f64(self.rig_timeout),
            duration: self.duration.map(Duration::from_secs_f64),
            report: Some(Duration::from_secs(1)),
            local,
        };
        let result = run_bridge(client.clone(), &steps, &opts, stop);
        client.close();
        let summary = result?;
        print_summary(self.json, &summary)
    }
}

/// Prints a run summary: one JSON line on stdout with `json`, else pretty JSON on stderr.
pub(crate) fn print_summary<T: serde::Serialize>(json: bool, summary: &T) -> anyhow::Result<()> {
    if json {
        println!("{}", serde_json::to_string(summary)?);
    } else {
        eprintln!("{}", serde_json::to_string_pretty(summary)?);
    }
    Ok(())
}

/// `batwing bridge estop`.
#[derive(Debug, Args)]
pub struct EStopArgs {
    /// Rig id.
    #[arg(long, default_value = DEFAULT_ID)]
    pub id: String,
    /// Release the latched e-stop instead (the rig goes to Disarmed).
    #[arg(long)]
    pub reset: bool,
    /// Zenoh options.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

impl EStopArgs {
    /// Sends the e-stop (or reset) and waits for the rig to confirm.
    pub fn run(self) -> anyhow::Result<()> {
        init_logging();
        let session = self.zenoh.open(Role::Connect)?;
        let client = RigClient::new(session, RigKeys::new(&self.id)?)?;
        client.wait_for_rig(Duration::from_secs(5))?;
        let (action, want) = if self.reset {
            (EStopAction::Reset, RigState::Disarmed)
        } else {
            (EStopAction::Stop, RigState::EStopped)
        };
        for _ in 0..10 {
            client.estop(action)?;
            if client
                .wait_status(Duration::from_millis(200), |s| s.state == want)
                .is_some()
            {
                eprintln!("rig {}: {want:?}", self.id);
                client.close();
                return Ok(());
            }
        }
        client.close();
        anyhow::bail!(
            "rig {} did not confirm {want:?}: {:?}",
            self.id,
            client.status()
        )
    }
}

/// `batwing tail`.
#[derive(Debug, Args)]
pub struct TailArgs {
    /// Rig id, or `*` for every rig.
    #[arg(long, default_value = DEFAULT_ID)]
    pub id: String,
    /// One JSON object per sample on stdout.
    #[arg(long)]
    pub json: bool,
    /// Stop after this many telemetry samples.
    #[arg(long)]
    pub count: Option<u64>,
    /// Stop after this many seconds.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Zenoh options.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

impl TailArgs {
    /// Prints samples until Ctrl-C, the count or the duration.
    pub fn run(self) -> anyhow::Result<()> {
        init_logging();
        let opts = TailOptions {
            id: self.id,
            json: self.json,
            count: self.count,
            duration: self.duration.map(Duration::from_secs_f64),
        };
        run_tail(&self.zenoh, &opts, ctrl_c())?;
        Ok(())
    }
}
