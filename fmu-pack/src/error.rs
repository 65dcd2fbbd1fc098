//! What can go wrong while building or packing an FMU.

use std::path::Path;

use thiserror::Error;

/// What can go wrong while packing.
#[derive(Debug, Error)]
pub enum PackageError {
    /// The shared library was not found in any of the places searched.
    #[error("the FMU library {name} was not found; build it with `cargo build --release -p batwing-fmu -p batwing-autopilot-fmu`, or run `batwing fmu build` without --native (searched: {searched})")]
    LibraryNotFound {
        /// File name looked for.
        name: String,
        /// Directories searched.
        searched: String,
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
    /// A build tool (cargo zigbuild, pip, objcopy) could not be run or failed.
    #[error("{tool}: {why}")]
    Tool {
        /// The command.
        tool: String,
        /// What went wrong.
        why: String,
    },
}

/// The error of an I/O operation on `path`.
pub fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PackageError + '_ {
    move |source| PackageError::Io {
        path: path.display().to_string(),
        source,
    }
}
