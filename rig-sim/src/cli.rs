//! `batwing rig sim`: the clap front end of the virtual rig.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use batwing_protocol::safety::Limits;
use batwing_session::signing::KeyArgs;
use batwing_session::ZenohArgs;
use clap::{Args, Subcommand};

use crate::error::RigError;
use crate::node::{RigConfig, RigNode};
use crate::physics::RigParams;

/// Default rig id.
pub const DEFAULT_ID: &str = "rig1";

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
    #[arg(long, default_value_t = Limits::default().watchdog_ns / 1_000_000)]
    pub watchdog_ms: u64,
    /// Stop after this many seconds.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Where the last signature stamp per sender is kept, so that a restarted rig refuses
    /// commands from before its restart. Default: `<config dir>/batwing/rig-<id>.stamps`.
    #[arg(long, value_name = "FILE")]
    pub replay_state: Option<std::path::PathBuf>,
    /// The keys whose signed commands the rig accepts, one per line (`<hex secret> [name]`).
    /// Default: the key of `--key`, or the user's default key.
    #[arg(long, value_name = "FILE")]
    pub authorized_keys: Option<std::path::PathBuf>,
    /// `--key`: one more accepted key (with `--authorized-keys`), or the only one.
    #[command(flatten)]
    pub keys: KeyArgs,
    /// Zenoh options.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

impl RigArgs {
    /// Runs the rig command until `stop` is set.
    pub fn run(self, stop: &AtomicBool) -> anyhow::Result<()> {
        match self.command {
            RigCommand::Sim(a) => a.run(stop),
        }
    }
}

impl SimArgs {
    /// The run's configuration (degrees and ms from the command line, SI inside), with the
    /// keys read (the default key created on first use).
    pub fn config(&self) -> Result<RigConfig, RigError> {
        let replay_state = match &self.replay_state {
            Some(p) => Some(p.clone()),
            None => dirs_replay_state(&self.id)?,
        };
        Ok(RigConfig {
            id: self.id.clone(),
            telemetry_hz: self.rate,
            params: RigParams {
                wind_speed: self.wind,
                fold_amplitude: self.fold.to_radians(),
                flap_amplitude: self.flap_amplitude.to_radians(),
                ..RigParams::default()
            },
            limits: Limits {
                watchdog_ns: self.watchdog_ms * 1_000_000,
                ..Limits::default()
            },
            duration: self.duration.map(Duration::from_secs_f64),
            keys: self.keys.keyring(self.authorized_keys.as_deref())?,
            replay_state,
        })
    }

    /// Runs the virtual rig until `stop` or the duration.
    pub fn run(self, stop: &AtomicBool) -> anyhow::Result<()> {
        let summary = RigNode::open(&self.zenoh, &self.config()?)?.run(stop)?;
        eprintln!("rig stopped: {}", serde_json::to_string(&summary)?);
        Ok(())
    }
}

/// The default replay state of rig `id`: beside the default key, `rig-<id>.stamps`.
fn dirs_replay_state(id: &str) -> Result<Option<std::path::PathBuf>, RigError> {
    let key = batwing_session::signing::default_key_path()?;
    Ok(key.parent().map(|d| d.join(format!("rig-{id}.stamps"))))
}
