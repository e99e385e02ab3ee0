//! Identification: recovering natural frequencies and damping ratios from
//! measured or simulated records, as the seed's second paper does before it
//! designs shapers.
//!
//! `decay` finds peaks in a free decay and applies the logarithmic decrement;
//! `spectrum` has the FFT helpers (windowed spectra with peak interpolation, a
//! zero-phase band-pass); `frf` estimates the frequency response from hub
//! motion to deflection and its coherence; `fit` fits a modal model (a sum of
//! second-order modes) to a frequency response by Levenberg–Marquardt;
//! `record` reads a measured CSV. Everything here is pure: slices in, numbers out.

pub mod decay;
pub mod fit;
pub mod frf;
pub mod record;
pub mod spectrum;

use thiserror::Error;

/// An identified mode.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IdentifiedMode {
    /// Mode number (1-based, in frequency order).
    pub mode: usize,
    /// Undamped natural frequency (Hz).
    pub freq_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// How it was found: "log-decrement", "spectrum" or "modal-fit".
    pub method: &'static str,
}

/// Why an identification could not be done.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IdentError {
    /// Too few samples or peaks for the method.
    #[error("the record is too short: {0}")]
    TooShort(String),
    /// A requested frequency band beyond what the record holds.
    #[error("{0}")]
    Band(String),
    /// The signal has no oscillation to analyse.
    #[error("no oscillation found: {0}")]
    NoSignal(String),
    /// A bad CSV record.
    #[error("{0}")]
    Record(String),
}
