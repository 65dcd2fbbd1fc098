//! BatWingRig.fmu's settings: the numeric parameters of its variable table and the three
//! text settings (rig id, Zenoh configuration file, key file) read from the environment at
//! initialisation, because the `batwing-fmi` framework has no String variables.

use std::path::PathBuf;

use batwing_session::DEFAULT_PORT;
use serde::{Deserialize, Serialize};

/// Environment variable naming the rig id (`batwing/rig/<id>/…`); default `rig1`.
pub const ENV_RIG_ID: &str = "BATWING_RIG_ID";
/// Environment variable naming a Zenoh configuration file (JSON5) that replaces the
/// loopback default and `rig_port`.
pub const ENV_ZENOH_CONFIG: &str = "BATWING_ZENOH_CONFIG";
/// Environment variable naming this controller's key file (one key, mode 0600); default
/// the user's default key, `<config dir>/batwing/key`.
pub const ENV_KEY: &str = "BATWING_RIG_KEY";
/// The rig id when [`ENV_RIG_ID`] is unset (the virtual rig's default).
pub const DEFAULT_RIG_ID: &str = "rig1";

/// Everything a host may set before initialisation. Times in s, angles in rad.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// TCP port on 127.0.0.1 of the loopback default, where the rig listens.
    pub rig_port: u16,
    /// How long a step may wait past its end for the rig's telemetry before the rig is
    /// called lost, s; heartbeats go out every quarter of it.
    pub watchdog_period: f64,
    /// FMU seconds per rig (wall-clock) second, in (0, 1]: 1 runs the rig in step with the
    /// host, 0.1 gives the host ten rig seconds per FMU second.
    pub real_time_factor: f64,
    /// Root pitch amplitude Θ_r of the servo waveform, rad (a parameter of BatWing.fmu too).
    pub pitch_amplitude: f64,
    /// How long initialisation waits for the rig to appear, arm and spin up, s.
    pub connect_timeout: f64,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            rig_port: DEFAULT_PORT,
            watchdog_period: 0.2,
            real_time_factor: 1.0,
            pitch_amplitude: batwing_model::Params::default().pitch_amplitude,
            connect_timeout: 20.0,
        }
    }
}

/// The text settings, read from the environment when the session opens.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Environment {
    /// The rig id.
    pub rig_id: String,
    /// A Zenoh configuration file, if given.
    pub zenoh_config: Option<PathBuf>,
    /// This controller's key file, if given.
    pub key: Option<PathBuf>,
}

impl Environment {
    /// The settings of [`ENV_RIG_ID`], [`ENV_ZENOH_CONFIG`] and [`ENV_KEY`]; an empty value
    /// counts as unset.
    pub fn read() -> Self {
        let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
        Self {
            rig_id: var(ENV_RIG_ID)
                .map(|v| v.to_string_lossy().into_owned())
                .unwrap_or_else(|| DEFAULT_RIG_ID.to_string()),
            zenoh_config: var(ENV_ZENOH_CONFIG).map(PathBuf::from),
            key: var(ENV_KEY).map(PathBuf::from),
        }
    }
}
