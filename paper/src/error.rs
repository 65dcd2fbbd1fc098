//! The errors of the paper study's outputs.

use std::path::PathBuf;

use thiserror::Error;

/// What went wrong while writing the study's figures, tables or report.
#[derive(Debug, Error)]
pub enum PaperError {
    /// A figure could not be drawn.
    #[error("plot: {0}")]
    Plot(String),
    /// A file or folder could not be written.
    #[error("cannot write {}", path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A folder could not be created.
    #[error("cannot create {}", path.display())]
    Create {
        /// The folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A CSV file could not be written.
    #[error("cannot write {}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: csv::Error,
    },
    /// A record could not be serialised as JSON.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// The model refused a set-up or a case.
    #[error(transparent)]
    Model(#[from] batwing_model::ModelError),
    /// The report text could not be formatted.
    #[error(transparent)]
    Format(#[from] std::fmt::Error),
}

impl PaperError {
    /// A plotting backend's error.
    pub(crate) fn plot<E: std::fmt::Display>(e: E) -> Self {
        Self::Plot(e.to_string())
    }
}
