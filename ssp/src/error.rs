//! What can go wrong while writing an SSP package.

use thiserror::Error;

/// Why an SSP package could not be written.
#[derive(Debug, Error)]
pub enum SspError {
    /// An FMU to pack is missing.
    #[error("{path}: no such FMU; build both with `batwing fmu build` (or give --plant and --autopilot)")]
    MissingFmu {
        /// The path looked at.
        path: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// The zip writer failed.
    #[error("zip: {0}")]
    Zip(#[from] zip::result::ZipError),
}
