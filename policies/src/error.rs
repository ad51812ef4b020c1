//! The crate's error type.

use synergrasp_env::EnvError;

/// Errors of the policies crate.
#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    /// An error of the world (unknown object or grasp, a grasp the object does not afford, ...).
    #[error(transparent)]
    Env(#[from] EnvError),
    /// A setting or argument out of its valid range.
    #[error("invalid {field}: {message}")]
    InvalidValue {
        /// The setting.
        field: String,
        /// What is wrong, with the valid range.
        message: String,
    },
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, PolicyError>;
