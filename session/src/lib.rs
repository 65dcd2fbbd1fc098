#![doc = include_str!("../README.md")]
//! `batwing-session`: Zenoh sessions for every BatWing program that opens one (the virtual
//! rig, the bridge, the tail, the benchmarks): the one set of connection options every
//! command flattens in, the embedded default configuration, the key space of a rig and the
//! QoS of each stream.

pub mod signing;

use std::path::PathBuf;

use batwing_protocol::auth::Signer;
use batwing_protocol::{encode, encode_signed, keys, Command, Message, KEY_ROOT, MAX_MESSAGE_LEN};
use clap::Args;
use zenoh::bytes::Encoding;
use zenoh::qos::{CongestionControl, Priority};
use zenoh::{Config, Session, Wait};

/// What can go wrong opening a session or naming a rig.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// A Zenoh operation failed (the message says which).
    #[error("zenoh: {0}")]
    Zenoh(String),
    /// A rig id that is not a single key chunk.
    #[error("rig id {0:?} must be a non-empty key chunk without '/', '*', '$', '?', '#'")]
    BadId(String),
}

/// Default TCP port on 127.0.0.1 of the embedded configuration.
pub const DEFAULT_PORT: u16 = 7448;

/// Lease of the embedded configuration, ms: a frozen peer is noticed within about this
/// time (~0.8 s measured), against ~10 s with Zenoh's default.
pub const LEASE_MS: u64 = 1000;

/// Zenoh connection options, flattened into every command that opens a session.
#[derive(Debug, Clone, Args, Default)]
pub struct ZenohArgs {
    /// Zenoh configuration file (JSON5). Replaces the embedded default entirely
    /// (peer mode, no multicast scouting, loopback only); `--listen`/`--connect` still add
    /// endpoints to it.
    #[arg(long, value_name = "FILE")]
    pub zenoh_config: Option<PathBuf>,
    /// Endpoint to connect to (repeatable), e.g. `tcp/192.168.1.20:7448`.
    #[arg(long, value_name = "ENDPOINT")]
    pub connect: Vec<String>,
    /// Endpoint to listen on (repeatable), e.g. `tcp/0.0.0.0:7448`.
    #[arg(long, value_name = "ENDPOINT")]
    pub listen: Vec<String>,
    /// Port on 127.0.0.1 of the embedded default: the rig listens on it, the bridge and the
    /// tail connect to it.
    #[arg(long, default_value_t = DEFAULT_PORT)]
    pub port: u16,
}

/// Which side of the default loopback link a process takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Listens on `tcp/127.0.0.1:<port>` (the rig controller).
    Listen,
    /// Connects to `tcp/127.0.0.1:<port>` (bridge, tail, benchmarks).
    Connect,
}

impl ZenohArgs {
    /// Options for the embedded default on `port`.
    pub fn loopback(port: u16) -> Self {
        Self {
            port,
            ..Self::default()
        }
    }

    /// Builds the Zenoh configuration: the file if one is given, else the embedded default
    /// (peer, multicast scouting off, one loopback endpoint by `role`, lease 1 s), plus any
    /// `--listen`/`--connect` endpoints.
    pub fn config(&self, role: Role) -> Result<Config, SessionError> {
        let mut config = match &self.zenoh_config {
            Some(path) => Config::from_file(path).map_err(|e| {
                SessionError::Zenoh(format!(
                    "reading Zenoh configuration {}: {e}",
                    path.display()
                ))
            })?,
            None => {
                let mut c = Config::default();
                let local = format!("tcp/127.0.0.1:{}", self.port);
                let (listen, connect): (Vec<String>, Vec<String>) = match role {
                    Role::Listen => (vec![local], vec![]),
                    Role::Connect => (vec![], vec![local]),
                };
                insert(&mut c, "mode", "\"peer\"")?;
                insert(&mut c, "scouting/multicast/enabled", "false")?;
                insert(&mut c, "scouting/gossip/enabled", "true")?;
                insert(&mut c, "listen/endpoints", &json_list(&listen))?;
                insert(&mut c, "connect/endpoints", &json_list(&connect))?;
                insert(&mut c, "transport/link/tx/lease", &LEASE_MS.to_string())?;
                insert(&mut c, "transport/link/tx/keep_alive", "4")?;
                // Express samples travel one per batch, and the default queue holds two
                // batches per priority: a tx thread that is late by two samples (a busy
                // machine) would drop telemetry. Sixteen batches ride out ~16 ms at 1 kHz.
                insert(
                    &mut c,
                    "transport/link/tx/queue/size",
                    "{control: 2, real_time: 16, interactive_high: 16, interactive_low: 2, \
                     data_high: 16, data: 4, data_low: 2, background: 2}",
                )?;
                insert(
                    &mut c,
                    "transport/link/tx/queue/congestion_control/drop/wait_before_drop",
                    "5000",
                )?;
                insert(
                    &mut c,
                    "connect/retry",
                    "{period_init_ms: 50, period_max_ms: 500, period_increase_factor: 2}",
                )?;
                c
            }
        };
        if !self.listen.is_empty() || !self.connect.is_empty() {
            // Merge the extra endpoints with those already configured.
            let mut listen = endpoints(&config, "listen/endpoints");
            listen.extend(self.listen.iter().cloned());
            let mut connect = endpoints(&config, "connect/endpoints");
            connect.extend(self.connect.iter().cloned());
            insert(&mut config, "listen/endpoints", &json_list(&listen))?;
            insert(&mut config, "connect/endpoints", &json_list(&connect))?;
        }
        Ok(config)
    }

    /// Opens a session with [`ZenohArgs::config`].
    pub fn open(&self, role: Role) -> Result<Session, SessionError> {
        let config = self.config(role)?;
        zenoh::open(config)
            .wait()
            .map_err(|e| SessionError::Zenoh(format!("opening the Zenoh session: {e}")))
    }
}

fn insert(c: &mut Config, key: &str, value: &str) -> Result<(), SessionError> {
    c.insert_json5(key, value)
        .map_err(|e| SessionError::Zenoh(format!("Zenoh configuration {key} = {value}: {e}")))
}

fn json_list(items: &[String]) -> String {
    serde_json::to_string(items).unwrap_or_else(|_| "[]".into())
}

fn endpoints(c: &Config, key: &str) -> Vec<String> {
    // Mode-dependent values are not plain lists; only plain lists are merged.
    c.get_json(key)
        .ok()
        .and_then(|s| serde_json::from_str::<Vec<String>>(&s).ok())
        .unwrap_or_default()
}

/// The keys of one rig, `batwing/rig/<id>/...`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RigKeys {
    /// The rig id.
    pub id: String,
}

impl RigKeys {
    /// Keys of rig `id` (a single key chunk: no `/`, `*`, `$`, `?`, `#`).
    pub fn new(id: &str) -> Result<Self, SessionError> {
        if id.is_empty() || id.contains(['/', '*', '$', '?', '#']) {
            return Err(SessionError::BadId(id.to_string()));
        }
        Ok(Self { id: id.to_string() })
    }

    /// `batwing/rig/<id>/<suffix>`.
    pub fn key(&self, suffix: &str) -> String {
        format!("{KEY_ROOT}/{}/{suffix}", self.id)
    }

    /// Liveliness token of the rig.
    pub fn alive_rig(&self) -> String {
        self.key(keys::ALIVE_RIG)
    }

    /// Liveliness token of the bridge with Zenoh id `zid`.
    pub fn alive_bridge(&self, zid: &str) -> String {
        format!("{}/{zid}", self.key(keys::ALIVE_BRIDGE))
    }
}

/// The Zenoh encoding of a message type: `application/octet-stream;` then its [`Message::SCHEMA`]
/// (`batwing/<type>/v<SCHEMA_VERSION>`).
pub fn encoding_of<M: Message>() -> Encoding {
    Encoding::APPLICATION_OCTET_STREAM.with_schema(M::SCHEMA)
}

/// How a stream is published.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Qos {
    /// Congestion control.
    pub congestion: CongestionControl,
    /// Priority.
    pub priority: Priority,
    /// Express (no batching).
    pub express: bool,
}

/// Motor, servo, arm and heartbeat: never dropped, real-time, not batched.
pub const COMMAND_QOS: Qos = Qos {
    congestion: CongestionControl::Block,
    priority: Priority::RealTime,
    express: true,
};

/// E-stop: Zenoh's highest application priority (RealTime), blocking, express.
pub const ESTOP_QOS: Qos = Qos {
    congestion: CongestionControl::Block,
    priority: Priority::RealTime,
    express: true,
};

/// Periodic telemetry and status: dropped under congestion so that a slow or frozen
/// subscriber never stalls the rig's control loop; batched (not express), so that a rig loop
/// that catches up after a stall sends its burst in a few batches instead of one batch per
/// sample, which overflowed the transmit queue and dropped tens of samples at a time.
pub const TELEMETRY_QOS: Qos = Qos {
    congestion: CongestionControl::Drop,
    priority: Priority::DataHigh,
    express: false,
};

/// The telemetry sample that answers a command (flag `COMMAND_ECHO`): the same key and
/// priority as [`TELEMETRY_QOS`] (so it stays in order with the periodic samples) but
/// express, so the command → telemetry round trip is not held by batching.
pub const TELEMETRY_ECHO_QOS: Qos = Qos {
    congestion: CongestionControl::Drop,
    priority: Priority::DataHigh,
    express: true,
};

/// Declares a publisher of message type `M` on `key` with `qos`.
pub fn publisher<M: Message>(
    session: &Session,
    key: String,
    qos: Qos,
) -> Result<zenoh::pubsub::Publisher<'static>, SessionError> {
    session
        .declare_publisher(key.clone())
        .encoding(encoding_of::<M>())
        .congestion_control(qos.congestion)
        .priority(qos.priority)
        .express(qos.express)
        .wait()
        .map_err(|e| SessionError::Zenoh(format!("declaring publisher {key}: {e}")))
}

/// Encodes `msg` and publishes it on `publisher`.
pub fn put<M: Message>(
    publisher: &zenoh::pubsub::Publisher<'_>,
    msg: &M,
) -> Result<(), SessionError> {
    let mut buf = [0u8; MAX_MESSAGE_LEN];
    let bytes = encode(msg, &mut buf).map_err(|e| SessionError::Zenoh(format!("encoding: {e}")))?;
    publisher
        .put(bytes.to_vec())
        .wait()
        .map_err(|e| SessionError::Zenoh(format!("publishing {}: {e}", M::TYPE_NAME)))
}

/// Encodes `msg` signed by `signer` for the publisher's key expression, stamped with the
/// wall clock now ([`signing::stamp_now`]), and publishes it.
pub fn put_signed<M: Command>(
    publisher: &zenoh::pubsub::Publisher<'_>,
    msg: &M,
    signer: &mut Signer,
) -> Result<(), SessionError> {
    let mut buf = [0u8; MAX_MESSAGE_LEN];
    let key_expr = publisher.key_expr().as_str();
    let bytes = encode_signed(msg, signer, key_expr, signing::stamp_now(), &mut buf)
        .map_err(|e| SessionError::Zenoh(format!("encoding: {e}")))?;
    publisher
        .put(bytes.to_vec())
        .wait()
        .map_err(|e| SessionError::Zenoh(format!("publishing {}: {e}", M::TYPE_NAME)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_config_is_loopback_peer_without_scouting() {
        let c = ZenohArgs::loopback(17001).config(Role::Listen).unwrap();
        assert_eq!(c.get_json("mode").unwrap(), "\"peer\"");
        assert_eq!(c.get_json("scouting/multicast/enabled").unwrap(), "false");
        assert_eq!(
            c.get_json("listen/endpoints").unwrap(),
            "[\"tcp/127.0.0.1:17001\"]"
        );
        assert_eq!(c.get_json("transport/link/tx/lease").unwrap(), "1000");
        let c = ZenohArgs::loopback(17001).config(Role::Connect).unwrap();
        assert_eq!(
            c.get_json("connect/endpoints").unwrap(),
            "[\"tcp/127.0.0.1:17001\"]"
        );
    }

    #[test]
    fn extra_endpoints_are_added() {
        let mut a = ZenohArgs::loopback(17002);
        a.connect.push("tcp/10.0.0.2:7448".into());
        let c = a.config(Role::Connect).unwrap();
        let eps: Vec<String> =
            serde_json::from_str(&c.get_json("connect/endpoints").unwrap()).unwrap();
        assert_eq!(eps, vec!["tcp/127.0.0.1:17002", "tcp/10.0.0.2:7448"]);
    }

    #[test]
    fn ids_are_single_chunks() {
        assert!(RigKeys::new("rig1").is_ok());
        assert!(RigKeys::new("a/b").is_err());
        assert!(RigKeys::new("*").is_err());
        assert!(RigKeys::new("").is_err());
        assert_eq!(
            RigKeys::new("r").unwrap().key("telemetry"),
            "batwing/rig/r/telemetry"
        );
    }
}
