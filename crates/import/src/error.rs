//! The one error type of the importer.

/// Why an import failed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ImportError {
    /// Input the user can fix: the message names the file (with line:column where it
    /// applies) or the flag, what is wrong and what is allowed.
    #[error("{0}")]
    Input(String),
    /// The importer broke one of its own guarantees (a bug): the map was fine.
    #[error("internal error: {0}")]
    Internal(String),
}

impl ImportError {
    pub fn input(message: impl Into<String>) -> Self {
        ImportError::Input(message.into())
    }
}
