//! Errors of the virtual rig.

/// What can stop the virtual rig from starting or running.
#[derive(Debug, thiserror::Error)]
pub enum RigError {
    /// The Zenoh session or a key.
    #[error(transparent)]
    Session(#[from] batwing_session::SessionError),
    /// An option out of range.
    #[error("invalid option {name} = {value}: {allowed}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The log's writer thread could not start.
    #[error("starting the log writer: {0}")]
    Io(#[from] std::io::Error),
    /// The key files.
    #[error(transparent)]
    Key(#[from] batwing_session::signing::KeyError),
    /// The replay state file could not be read or is not one.
    #[error("replay state {path}: {message}")]
    ReplayState {
        /// The file.
        path: std::path::PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The model refused the mount.
    #[error("model: {0}")]
    Model(#[from] batwing_model::ModelError),
}
