//! Errors of the writers and readers.

use std::path::PathBuf;

/// What can go wrong while writing or reading output files.
#[derive(Debug, thiserror::Error)]
pub enum PostError {
    /// An operating-system error on a named file.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file that does not have the expected structure.
    #[error("{path}: {message}")]
    Format { path: PathBuf, message: String },
    /// JSON encoding failed.
    #[error("{path}: {source}")]
    Json {
        path: PathBuf,
        #[source]
        source: serde_json::Error,
    },
    /// Something not implemented yet.
    #[error("not supported yet: {0}")]
    NotSupported(String),
}

impl PostError {
    /// Wraps an I/O error with its path.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        PostError::Io {
            path: path.into(),
            source,
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = PostError> = std::result::Result<T, E>;
