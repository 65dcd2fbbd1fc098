//! Errors of the bridge crate.

/// What can go wrong in the bridge or the tail.
#[derive(Debug, thiserror::Error)]
pub enum BridgeError {
    /// The Zenoh session, a publication or a key.
    #[error(transparent)]
    Session(#[from] batwing_session::SessionError),
    /// The model refused the request or found no trim.
    #[error("model: {0}")]
    Model(#[from] batwing_model::ModelError),
    /// No trimmed orbit for the plan step.
    #[error("no trimmed orbit for speed {speed} m/s, twist {twist}, fold {fold_deg}°")]
    NoTrim {
        /// Speed, m/s.
        speed: f64,
        /// Twist ratio.
        twist: f64,
        /// Fold amplitude, degrees.
        fold_deg: f64,
    },
    /// A plan file could not be read.
    #[error("plan {path}: {message}")]
    Plan {
        /// File path.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// No rig answered in time.
    #[error("no rig {0} found (no liveliness token within the timeout)")]
    RigNotFound(String),
    /// The rig refused a command the bridge needs.
    #[error("rig refused: {0}")]
    Refused(String),
    /// Another controller owns the rig: this bridge leaves it alone.
    #[error("rig {id} is owned by key {owner} (another controller flies it); not touching it")]
    Owned {
        /// Rig id.
        id: String,
        /// The owner's key id.
        owner: batwing_protocol::OwnerId,
    },
    /// The rig went away.
    #[error("rig {0} lost (liveliness token gone)")]
    RigLost(String),
    /// The rig did something the bridge did not command, or was lost during the flight.
    #[error(transparent)]
    Rig(#[from] crate::watch::RigEvent),
    /// The file of the controller's signature stamps could not be read or made.
    #[error("stamp file {path}: {message}")]
    Stamps {
        /// File path.
        path: std::path::PathBuf,
        /// What went wrong.
        message: String,
    },
    /// I/O.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}
