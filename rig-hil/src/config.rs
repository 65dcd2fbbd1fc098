//! BatWingRig.fmu's settings: the numeric parameters of its variable table and its three
//! String parameters (rig id, Zenoh configuration file, key file).

use std::path::PathBuf;

use batwing_session::DEFAULT_PORT;
use serde::{Deserialize, Serialize};

/// The rig id by default (the virtual rig's default).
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
    /// The rig's id: its key expressions are `batwing/rig/<id>/…`.
    pub rig_id: String,
    /// A Zenoh configuration file (JSON5) for the session; empty: the loopback default on
    /// 127.0.0.1:`rig_port`.
    pub zenoh_config: String,
    /// This controller's key file (one key, mode 0600); empty: the user's default key,
    /// `<config dir>/batwing/key`.
    pub rig_key: String,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            rig_port: DEFAULT_PORT,
            watchdog_period: 0.2,
            real_time_factor: 1.0,
            pitch_amplitude: batwing_model::Params::default().pitch_amplitude,
            connect_timeout: 20.0,
            rig_id: DEFAULT_RIG_ID.into(),
            zenoh_config: String::new(),
            rig_key: String::new(),
        }
    }
}

impl Config {
    /// The Zenoh configuration file, if one is given.
    pub fn zenoh_config_file(&self) -> Option<PathBuf> {
        (!self.zenoh_config.is_empty()).then(|| PathBuf::from(&self.zenoh_config))
    }

    /// The key file, if one is given.
    pub fn key_file(&self) -> Option<PathBuf> {
        (!self.rig_key.is_empty()).then(|| PathBuf::from(&self.rig_key))
    }
}
