//! Errors of the pre-processor. Every error names the file and, where there is one, the line or JSON path.

use std::path::PathBuf;

/// What can go wrong while reading inputs or building a model.
#[derive(Debug, thiserror::Error)]
pub enum PrepostError {
    /// An operating-system error on a named file.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The JSON is malformed or does not match the schema.
    #[error("{path}: at `{json_path}` (line {line}, column {column}): {message}")]
    Json {
        path: PathBuf,
        json_path: String,
        line: usize,
        column: usize,
        message: String,
    },
    /// A value is well-formed but not acceptable.
    #[error("{path}: at `{json_path}`: {message}")]
    Invalid {
        path: PathBuf,
        json_path: String,
        message: String,
    },
    /// A text input (keyword deck, CSV, VTK) could not be parsed.
    #[error("{path}:{line}: {message}")]
    Parse {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// A feature that the input asks for and sph does not have yet.
    #[error("{path}: at `{json_path}`: not supported yet: {what}")]
    NotSupported {
        path: PathBuf,
        json_path: String,
        what: String,
    },
    /// The model was rejected by the solver's checks.
    #[error("{path}: {source}")]
    Model {
        path: PathBuf,
        #[source]
        source: sph_core::CoreError,
    },
}

impl PrepostError {
    /// Wraps an I/O error with its path.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        PrepostError::Io {
            path: path.into(),
            source,
        }
    }

    /// Whether this error means "a feature is missing" rather than "the input is wrong".
    pub fn is_not_supported(&self) -> bool {
        matches!(self, PrepostError::NotSupported { .. })
            || matches!(
                self,
                PrepostError::Model {
                    source: sph_core::CoreError::NotSupported(_),
                    ..
                }
            )
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = PrepostError> = std::result::Result<T, E>;
