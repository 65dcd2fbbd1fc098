//! Service names and how every party opens the services and their ports.

use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::{event, publish_subscribe};
use iceoryx2::service::Service;

use crate::{iox, LocalError, MAX_NODES, MAX_PUBLISHERS, MAX_SUBSCRIBERS};

/// The service names of one rig under one prefix.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Names {
    /// Prefix, e.g. `batwing`.
    pub prefix: String,
    /// Rig id.
    pub id: String,
}

impl Names {
    /// Names under `prefix` for rig `id`.
    pub fn new(prefix: &str, id: &str) -> Self {
        Self {
            prefix: prefix.trim_end_matches('/').to_string(),
            id: id.to_string(),
        }
    }

    /// `<prefix>/<id>/<leaf>`.
    pub fn name(&self, leaf: &str) -> String {
        format!("{}/{}/{leaf}", self.prefix, self.id)
    }

    fn service(&self, leaf: &str) -> Result<ServiceName, LocalError> {
        let n = self.name(leaf);
        ServiceName::new(&n).map_err(|_| LocalError::BadName(n))
    }
}

/// Service leaf names.
pub mod leaf {
    /// Telemetry.
    pub const TELEMETRY: &str = "telemetry";
    /// Commands.
    pub const COMMANDS: &str = "commands";
    /// Status changes.
    pub const STATUS: &str = "status";
    /// Wake-up event.
    pub const WAKE: &str = "wake";
    /// Motor requests.
    pub const MOTOR: &str = "cmd/motor";
    /// Servo requests.
    pub const SERVO: &str = "cmd/servo";
}

/// Creates a node named `name` that leaves signals to the application, after removing the
/// stale resources of dead nodes (a killed logger, bridge or controller).
pub fn node<S: Service>(name: &str) -> Result<Node<S>, LocalError> {
    let node_name = NodeName::new(name).map_err(|_| LocalError::BadName(name.to_string()))?;
    let node = NodeBuilder::new()
        .name(&node_name)
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<S>()
        .map_err(iox("creating node"))?;
    let report = node.try_cleanup_dead_nodes();
    tracing::debug!(?report, "iceoryx2 dead-node cleanup");
    Ok(node)
}

/// Opens (or creates) the publish-subscribe service `leaf` with the attributes every party
/// uses: safe overflow, `buffer` samples per subscriber, no history.
pub fn open_stream<S: Service, T: std::fmt::Debug + ZeroCopySend>(
    node: &Node<S>,
    names: &Names,
    leaf: &str,
    buffer: usize,
) -> Result<publish_subscribe::PortFactory<S, T, ()>, LocalError> {
    node.service_builder(&names.service(leaf)?)
        .publish_subscribe::<T>()
        .enable_safe_overflow(true)
        .subscriber_max_buffer_size(buffer)
        .history_size(0)
        .subscriber_max_borrowed_samples(2)
        .max_publishers(MAX_PUBLISHERS)
        .max_subscribers(MAX_SUBSCRIBERS)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox(format!("opening {}", names.name(leaf))))
}

/// Opens (or creates) the wake-up event service.
pub fn open_wake<S: Service>(
    node: &Node<S>,
    names: &Names,
) -> Result<event::PortFactory<S>, LocalError> {
    node.service_builder(&names.service(leaf::WAKE)?)
        .event()
        .max_notifiers(MAX_PUBLISHERS)
        .max_listeners(MAX_SUBSCRIBERS)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox(format!("opening {}", names.name(leaf::WAKE))))
}

/// A subscriber of a bridge → local stream.
pub fn subscriber<S: Service, T: std::fmt::Debug + ZeroCopySend>(
    node: &Node<S>,
    names: &Names,
    leaf: &str,
    buffer: usize,
) -> Result<Subscriber<S, T, ()>, LocalError> {
    open_stream::<S, T>(node, names, leaf, buffer)?
        .subscriber_builder()
        .buffer_size(buffer)
        .create()
        .map_err(iox(format!("subscribing to {}", names.name(leaf))))
}

/// A publisher that never waits: a full subscriber loses its oldest sample.
pub fn publisher<S: Service, T: std::fmt::Debug + ZeroCopySend>(
    node: &Node<S>,
    names: &Names,
    leaf: &str,
    buffer: usize,
) -> Result<Publisher<S, T, ()>, LocalError> {
    open_stream::<S, T>(node, names, leaf, buffer)?
        .publisher_builder()
        .backpressure_strategy(BackpressureStrategy::DiscardData)
        .max_loaned_samples(4)
        .create()
        .map_err(iox(format!("publishing on {}", names.name(leaf))))
}

pub(crate) fn send<S: Service, T: std::fmt::Debug + ZeroCopySend>(
    p: &Publisher<S, T, ()>,
    value: T,
) -> Result<usize, String> {
    let s = p.loan_uninit().map_err(|e| format!("{e:?}"))?;
    s.write_payload(value).send().map_err(|e| format!("{e:?}"))
}
