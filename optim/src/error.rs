//! The crate's one error type.

use std::fmt;
use std::path::PathBuf;

/// Everything that can go wrong in this crate. Problems never produce an error: a failed or
/// non-finite evaluation becomes an infeasible point (see [`crate::problem::sanitize`]).
#[derive(Debug)]
#[non_exhaustive]
pub enum OptimError {
    /// A configuration value is out of range (the message names it).
    Config(String),
    /// The problem's bounds are malformed (wrong length, not finite, `xl > xu`).
    Bounds(String),
    /// A checkpoint does not belong to this problem or configuration, or is malformed.
    Checkpoint(String),
    /// Reading or writing a file failed.
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A checkpoint could not be (de)serialised.
    Json {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: serde_json::Error,
    },
}

impl fmt::Display for OptimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Config(m) => write!(f, "invalid configuration: {m}"),
            Self::Bounds(m) => write!(f, "invalid bounds: {m}"),
            Self::Checkpoint(m) => write!(f, "checkpoint mismatch: {m}"),
            Self::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Self::Json { path, source } => write!(f, "{}: {source}", path.display()),
        }
    }
}

impl std::error::Error for OptimError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Json { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Shorthand for `Result<T, OptimError>`.
pub type Result<T> = std::result::Result<T, OptimError>;
