//! Why a live source cannot be opened or stopped streaming, in words with
//! what to check.

/// Why a source cannot be opened or stopped streaming, in words with what
/// to check.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LiveError {
    /// The address is not one a source takes.
    #[error("{0}")]
    Address(String),
    /// The source would not open (its file, its device).
    #[error("{0}")]
    Open(String),
}
