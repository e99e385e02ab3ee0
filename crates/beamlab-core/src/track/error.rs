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
    /// A clip that tracks once a setting says what the tracker cannot
    /// infer (the capture rate, where the marker is).
    #[error(transparent)]
    Refused(#[from] crate::setting::Refusal),
    /// A setting the clip does not allow (a region outside the frame).
    #[error(transparent)]
    Setting(#[from] crate::setting::BadSetting),
}

impl crate::setting::SaidAs for TrackError {
    fn said_as(&self, speaker: &dyn crate::setting::Speaker) -> String {
        match self {
            Self::Refused(r) => r.said_as(speaker),
            Self::Setting(s) => crate::setting::SaidAs::said_as(s, speaker),
            _ => self.to_string(),
        }
    }
}

/// The capture rate, given (frames per second).
pub(crate) const ASK_FPS: crate::setting::Ask = crate::setting::Ask {
    setting: "fps",
    value: "FPS",
};

/// The region to look in, given (px).
pub(crate) const ASK_ROI: crate::setting::Ask = crate::setting::Ask {
    setting: "roi",
    value: "X,Y,W,H",
};

/// What the marker is, said.
pub(crate) const ASK_MARKER: crate::setting::Ask = crate::setting::Ask {
    setting: "marker",
    value: "KIND",
};
