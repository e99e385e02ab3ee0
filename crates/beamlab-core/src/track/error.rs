//! Why a clip cannot be tracked: frames that cannot be read, markers not found or lost, a rate not known.

use thiserror::Error;

/// Why a clip or a folder of frames could not be tracked; each says what
/// to change.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TrackError {
    /// The frames cannot be read (a missing file, one ffmpeg cannot
    /// decode, an empty folder, frames of different sizes).
    #[error("{0}")]
    Source(String),
    /// The frame rate is not known.
    #[error("{0}")]
    UnknownRate(String),
    /// No marker was found where the tracker looked.
    #[error("{0}")]
    NoMarker(String),
    /// A bad option.
    #[error("{0}")]
    Options(String),
}
