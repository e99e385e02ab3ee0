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

/// How well `simulated` reproduces `measured`: 100 (1 − ‖y − ŷ‖ / ‖y − ȳ‖) %,
/// the normalised-RMS fit of system identification (100 is a perfect match,
/// 0 no better than the mean).
pub fn fit_percent(measured: &[f64], simulated: &[f64]) -> f64 {
    let n = measured.len().min(simulated.len()).max(1);
    let mean = measured.iter().take(n).sum::<f64>() / n as f64;
    let err: f64 = measured
        .iter()
        .zip(simulated)
        .map(|(m, s)| (m - s).powi(2))
        .sum::<f64>()
        .sqrt();
    let spread: f64 = measured
        .iter()
        .take(n)
        .map(|m| (m - mean).powi(2))
        .sum::<f64>()
        .sqrt();
    100.0 * (1.0 - err / spread.max(1e-300))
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
