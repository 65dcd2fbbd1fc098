//! `batwing router`: a Zenoh router, the hub of a deployment across hosts. Peers do not
//! forward for each other; a router does, so observers see the bridge's commands and
//! heartbeats, and its TLS listener and access-control rules decide who may connect and
//! who may put what (`configs/router.json5`, docs/deployment.md).

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use anyhow::{bail, Context, Result};
use batwing_session::{Role, ZenohArgs};
use clap::Args;
use zenoh::{Config, Wait};

/// `batwing router`.
#[derive(Debug, Args)]
pub struct RouterArgs {
    /// Zenoh options: `--zenoh-config configs/router.json5` for TLS and access control.
    /// Without a file, a router on `tcp/127.0.0.1:<port>` (one machine, no TLS).
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// The TLS settings that name files, checked before the session opens.
const TLS_FILES: [&str; 5] = [
    "root_ca_certificate",
    "listen_certificate",
    "listen_private_key",
    "connect_certificate",
    "connect_private_key",
];

impl RouterArgs {
    /// Runs the router until `stop` (Ctrl-C) is set.
    pub fn run(self, stop: &AtomicBool) -> Result<()> {
        let config = self.config()?;
        let endpoints = config
            .get_json("listen/endpoints")
            .unwrap_or_else(|_| "[]".into());
        let acl = config
            .get_json("access_control/enabled")
            .is_ok_and(|v| v == "true");
        let mtls = config
            .get_json("transport/link/tls/enable_mtls")
            .is_ok_and(|v| v == "true");
        let session = zenoh::open(config)
            .wait()
            .map_err(|e| anyhow::anyhow!("opening the Zenoh router: {e}"))?;
        eprintln!(
            "router {} listening on {endpoints}; client certificates {}; access control {}",
            session.zid(),
            if mtls { "required" } else { "not required" },
            if acl { "on" } else { "off" },
        );
        while !stop.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(100));
        }
        session
            .close()
            .wait()
            .map_err(|e| anyhow::anyhow!("closing the Zenoh router: {e}"))?;
        eprintln!("router stopped");
        Ok(())
    }

    /// The configuration: the file's (its mode must be router or unset), or the embedded
    /// loopback default, in router mode; the TLS files it names must exist.
    pub fn config(&self) -> Result<Config> {
        let mut config = self.zenoh.config(Role::Listen)?;
        if let Some(path) = &self.zenoh.zenoh_config {
            let mode = config.get_json("mode").unwrap_or_default();
            if !matches!(mode.as_str(), "\"router\"" | "null" | "") {
                bail!(
                    "{} sets mode {mode}; `batwing router` runs mode \"router\"",
                    path.display()
                );
            }
            check_tls_files(&config, path)?;
        }
        config
            .insert_json5("mode", "\"router\"")
            .map_err(|e| anyhow::anyhow!("Zenoh configuration mode: {e}"))?;
        Ok(config)
    }
}

/// Every file that `transport/link/tls` names exists (paths relative to the working
/// directory, as Zenoh reads them).
fn check_tls_files(config: &Config, source: &Path) -> Result<()> {
    for key in TLS_FILES {
        let Ok(value) = config.get_json(&format!("transport/link/tls/{key}")) else {
            continue;
        };
        let Ok(Some(file)) = serde_json::from_str::<Option<String>>(&value) else {
            continue;
        };
        if !Path::new(&file).is_file() {
            let cwd = std::env::current_dir().context("the working directory")?;
            bail!(
                "{}: transport/link/tls/{key} = {file:?} is not a file (relative paths are \
                 taken from the working directory, {})",
                source.display(),
                cwd.display()
            );
        }
    }
    Ok(())
}
