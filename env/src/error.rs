//! The error type of synergrasp-env.

/// Errors of the environment crate.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    /// An object name that is not in the object set.
    #[error("unknown object '{name}'; valid objects: {valid}")]
    UnknownObject {
        /// The name given.
        name: String,
        /// The valid names, comma-separated.
        valid: String,
    },
    /// A grasp type name that is not in the taxonomy.
    #[error("unknown grasp type '{name}'; valid grasp types: {valid}")]
    UnknownGrasp {
        /// The name given.
        name: String,
        /// The valid names, comma-separated.
        valid: String,
    },
    /// A grasp type that the object does not afford.
    #[error("object '{object}' does not afford grasp type '{grasp}'; it affords: {valid}")]
    NotAfforded {
        /// Object name.
        object: String,
        /// Grasp type name.
        grasp: String,
        /// The grasp types the object affords, comma-separated.
        valid: String,
    },
    /// MuJoCo refused a model.
    #[error("MuJoCo could not compile the scene of '{object}': {message}")]
    Compile {
        /// Object name.
        object: String,
        /// MuJoCo's message.
        message: String,
    },
    /// A value out of its valid range.
    #[error("invalid {field}: {message}")]
    InvalidValue {
        /// The field or argument.
        field: String,
        /// What is wrong and what is valid.
        message: String,
    },
    /// A synergy model file that is missing, corrupt or does not fit the others.
    #[error("synergy model: {message}")]
    Model {
        /// What is wrong, with the path.
        message: String,
    },
    /// An action of the wrong length or with a non-finite value.
    #[error("invalid action: {message}")]
    InvalidAction {
        /// What is wrong and what is valid.
        message: String,
    },
    /// `step` called before the first `reset`, or after the episode ended.
    #[error("{message}")]
    NeedsReset {
        /// Which of the two, and what to do.
        message: String,
    },
}

/// Result with [`EnvError`].
pub type Result<T> = std::result::Result<T, EnvError>;
