//! The crate's error type.
//!
//! Every error that concerns a file names the file; the bindings map [`SynergiesError::InvalidValue`]
//! (a bad argument: shape, range, unknown id) to Python's `ValueError` and the file variants to
//! `OSError`/`ValueError` subclasses.

use std::path::PathBuf;

/// Errors of synergrasp-synergies.
#[derive(Debug, thiserror::Error)]
pub enum SynergiesError {
    /// The operating system could not read or write a file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },

    /// A file is not what it should be: not a zip/npz, not a safetensors file, truncated, a header
    /// that does not parse, a required entry missing.
    #[error("{}: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong and what is valid.
        message: String,
    },

    /// One array of a data set or model file has the wrong dtype, shape or values.
    #[error("{}: array `{array}`: {message}", path.display())]
    Array {
        /// The file.
        path: PathBuf,
        /// The array's name in the file.
        array: String,
        /// What is wrong and what is valid.
        message: String,
    },

    /// A raw recording (CSV) could not be parsed or imported.
    #[error("{}: {}{message}", path.display(), line.map(|l| format!("line {l}: ")).unwrap_or_default())]
    Recording {
        /// The file.
        path: PathBuf,
        /// The 1-based line, where the problem is on one line.
        line: Option<usize>,
        /// What is wrong and what is valid.
        message: String,
    },

    /// An argument or an in-memory value is invalid (a shape, a range, an unknown id).
    #[error("invalid {name}: {message}")]
    InvalidValue {
        /// What was given (argument or field name).
        name: String,
        /// What is wrong and what is valid.
        message: String,
    },

    /// A numerical procedure failed (e.g. a covariance that is not positive definite).
    #[error("numerical failure in {context}: {message}")]
    Numerical {
        /// Where (e.g. `gmm fit of tripod`).
        context: String,
        /// What happened.
        message: String,
    },
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, SynergiesError>;

impl SynergiesError {
    /// An [`SynergiesError::InvalidValue`].
    pub fn invalid(name: impl Into<String>, message: impl Into<String>) -> Self {
        SynergiesError::InvalidValue { name: name.into(), message: message.into() }
    }

    /// A [`SynergiesError::Format`].
    pub fn format(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        SynergiesError::Format { path: path.into(), message: message.into() }
    }

    /// An [`SynergiesError::Io`].
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        SynergiesError::Io { path: path.into(), source }
    }
}
