//! The command-line front ends of the bridge: `batwing bridge run|estop` and `batwing tail`.
//! Each is a clap struct with `run(self, stop) -> anyhow::Result<()>`; the binary that mounts
//! them owns Ctrl-C and logging.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context;
use batwing_protocol::auth::Signer;
use batwing_protocol::{EStopAction, RigState};
use batwing_session::signing::KeyArgs;
use batwing_session::{RigKeys, Role, ZenohArgs};
use clap::{Args, Subcommand};

use crate::client::RigClient;
use crate::flight::{run_bridge, RunOptions};
use crate::local_link::LocalLink;
use crate::plan::{trim_plan, Plan};
use crate::stamps::StampReserve;
use crate::tail::{run_tail, TailOptions};

/// Default rig id.
pub const DEFAULT_ID: &str = "rig1";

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
    /// Runs the bridge command until `stop` is set.
    pub fn run(self, stop: &AtomicBool) -> anyhow::Result<()> {
        match self.command {
            BridgeCommand::Run(a) => a.run(stop),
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
    /// The key to sign the commands with.
    #[command(flatten)]
    pub keys: KeyArgs,
    /// File of this key's reserved signature stamps on this link, so that a later run signs
    /// above them whatever the wall clock did. Default:
    /// `<config dir>/batwing/stamps/<key id>.0`.
    #[arg(long, value_name = "FILE")]
    pub stamp_state: Option<PathBuf>,
    /// Zenoh options.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

impl RunArgs {
    /// Trims, connects, flies; `stop` (Ctrl-C) disarms the rig before exiting.
    pub fn run(self, stop: &AtomicBool) -> anyhow::Result<()> {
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
        let key = self.keys.signing_key()?;
        let stamps = StampReserve::for_key(self.stamp_state.as_deref(), key.id(), LINK_RUN)?;
        let signer = Signer::new(key, LINK_RUN, stamps.floor());
        let session = self.zenoh.open(Role::Connect)?;
        let client = Arc::new(RigClient::new(session, RigKeys::new(&self.id)?, signer)?);
        client.keep_stamps(stamps);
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
        close_within(client, CLOSE_WAIT);
        let summary = result?;
        Ok(batwing_process::print_summary(self.json, &summary)?)
    }
}

/// The link id of `bridge run`'s signatures.
pub const LINK_RUN: u8 = 0;

/// The link id of `bridge estop`'s signatures: its own stamp sequence, so that an e-stop
/// sent with the key of a running bridge never collides with the bridge's stamps.
pub const LINK_ESTOP: u8 = 1;

/// A random key no rig knows (a Stop without a key of one's own).
fn throwaway_key() -> anyhow::Result<batwing_protocol::auth::Key> {
    let mut secret = [0u8; batwing_protocol::auth::SECRET_LEN];
    getrandom::fill(&mut secret).map_err(|e| anyhow::anyhow!("random generator: {e}"))?;
    Ok(batwing_protocol::auth::Key::new(secret))
}

/// How long a command waits for its Zenoh session to close before it exits anyway. A
/// session whose peer is frozen takes Zenoh's own close timeout (10 s) to close; nothing
/// is lost by not waiting: every command has been sent by then, and the process exit ends the
/// session (the rig sees the bridge's token go within its lease).
pub const CLOSE_WAIT: Duration = Duration::from_millis(300);

/// Closes `client`'s session on a helper thread and waits for it at most `limit`; the
/// helper keeps the client alive until the close ends, so nothing here blocks longer.
pub fn close_within(client: Arc<RigClient>, limit: Duration) {
    let (done, finished) = std::sync::mpsc::channel();
    let spawned = std::thread::Builder::new()
        .name("zenoh-close".into())
        .spawn(move || {
            client.close();
            let _ = done.send(());
        });
    if spawned.is_err() || finished.recv_timeout(limit).is_err() {
        tracing::warn!(
            limit_ms = limit.as_millis() as u64,
            "the Zenoh session did not close in time (peer frozen or gone); exiting without waiting"
        );
    }
}

/// `batwing bridge estop`.
#[derive(Debug, Args)]
pub struct EStopArgs {
    /// Rig id.
    #[arg(long, default_value = DEFAULT_ID)]
    pub id: String,
    /// Release the latched e-stop instead (the rig goes to Disarmed); needs a key the rig
    /// accepts.
    #[arg(long)]
    pub reset: bool,
    /// The key to sign with.
    #[command(flatten)]
    pub keys: KeyArgs,
    /// File of this key's reserved signature stamps on the e-stop's link. Default:
    /// `<config dir>/batwing/stamps/<key id>.1`.
    #[arg(long, value_name = "FILE")]
    pub stamp_state: Option<PathBuf>,
    /// Zenoh options.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

impl EStopArgs {
    /// Sends the e-stop (or reset) and waits for the rig to confirm.
    pub fn run(self) -> anyhow::Result<()> {
        // A Stop is taken from anyone: without a key of its own it goes out under a
        // throwaway one. A reset must be signed by a key the rig accepts.
        let (key, stamps) = match self.keys.signing_key() {
            Ok(k) => {
                let id = k.id();
                let stamps = StampReserve::for_key(self.stamp_state.as_deref(), id, LINK_ESTOP)?;
                (k, Some(stamps))
            }
            Err(e) if !self.reset => {
                tracing::warn!(%e, "no key; sending the stop unsigned-equivalent");
                (throwaway_key()?, None)
            }
            Err(e) => return Err(e.into()),
        };
        let floor = stamps.as_ref().map_or(0, StampReserve::floor);
        let signer = Signer::new(key, LINK_ESTOP, floor);
        let session = self.zenoh.open(Role::Connect)?;
        let client = Arc::new(RigClient::new(session, RigKeys::new(&self.id)?, signer)?);
        if let Some(stamps) = stamps {
            client.keep_stamps(stamps);
        }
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
                close_within(client, CLOSE_WAIT);
                return Ok(());
            }
        }
        let status = client.status();
        close_within(client, CLOSE_WAIT);
        anyhow::bail!("rig {} did not confirm {want:?}: {status:?}", self.id)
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
    /// Prints samples until `stop`, the count or the duration.
    pub fn run(self, stop: &AtomicBool) -> anyhow::Result<()> {
        let opts = TailOptions {
            id: self.id,
            json: self.json,
            count: self.count,
            duration: self.duration.map(Duration::from_secs_f64),
        };
        run_tail(&self.zenoh, &opts, stop)?;
        Ok(())
    }
}
