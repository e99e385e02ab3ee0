//! Identification: recovering natural frequencies and damping ratios from
//! measured or simulated records, as the seed's second paper does before it
//! designs shapers.
//!
//! `decay` finds peaks in a free decay and applies the logarithmic decrement;
//! `spectrum` has the FFT helpers (windowed spectra with peak interpolation, a
//! zero-phase band-pass); `frf` estimates the frequency response from hub
//! motion to deflection and its coherence; `fit` fits a modal model (a sum of
//! second-order modes) to a frequency response by Levenberg–Marquardt;
//! `sinusoids` fits a free decay as a sum of damped sinusoids; `analysis`
//! is the workflow that splits a record, runs the methods that apply,
//! merges their modes, lists undamped `lines` as interference and refuses
//! what is only noise; `sweep` tells a frequency sweep (a printer's
//! resonance test) from a free decay before a decay fit is tried on it.
//!
//! Records come as instruments write them: `open` takes a file through
//! `table` (text, streaming) or `stdata` (a zstd archive), `recognise`
//! (which columns, what units), `record` (missed reads, order, a counter's
//! clock, jitter resampled), `faults` (saturation, offset steps), `axis`
//! (gravity, the axis or principal direction) and `ringing`, and reports
//! each step. Everything but `open`'s file reading is pure: slices in,
//! numbers out.

pub mod analysis;
mod asks;
pub mod axis;
pub mod bundle;
mod cells;
pub mod decay;
pub mod faults;
pub mod fit;
pub mod frf;
pub mod gaps;
pub mod lines;
pub mod m956;
mod merge;
pub mod open;
pub mod options;
pub mod order;
pub mod psd;
pub mod recognise;
pub mod record;
pub mod resample;
mod response;
pub mod ringing;
mod rows;
pub mod sinusoids;
pub mod spectrum;
pub mod spectrum_csv;
pub mod stdata;
pub mod sweep;
pub mod table;

use thiserror::Error;

/// One method's estimate of a mode.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MethodEstimate {
    /// "damped-sinusoids", "log-decrement" or "modal-fit".
    pub method: &'static str,
    /// Undamped natural frequency (Hz).
    pub freq_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
}

/// An identified mode: the values in use (from the most reliable method that
/// found it) and every method's own estimate beside them.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IdentifiedMode {
    /// Mode number (1-based, in frequency order).
    pub mode: usize,
    /// Undamped natural frequency (Hz).
    pub freq_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// The method the values come from.
    pub method: &'static str,
    /// Every method that found the mode.
    pub methods: Vec<&'static str>,
    /// Each method's own f and ζ.
    pub estimates: Vec<MethodEstimate>,
    /// The mode over the noise floor (dB): for a free decay, the mode's
    /// energy over the residual's variance per sample; for a frequency
    /// response, the fitted peak over the median misfit.
    pub snr_db: f64,
    /// R² of the fit the mode comes from (the whole decay, or the response
    /// within ±25 % of the mode).
    pub r2: Option<f64>,
    /// Coherence at the peak, where the response was averaged.
    pub coherence: Option<f64>,
}

impl IdentifiedMode {
    /// A mode found by one method.
    pub fn new(freq_hz: f64, damping_ratio: f64, method: &'static str) -> Self {
        Self {
            mode: 0,
            freq_hz,
            damping_ratio,
            method,
            methods: vec![method],
            estimates: vec![MethodEstimate {
                method,
                freq_hz,
                damping_ratio,
            }],
            snr_db: f64::NAN,
            r2: None,
            coherence: None,
        }
    }

    /// Takes in the same mode as found by other methods: their estimates
    /// join this one's; the values in use stay this one's (the caller keeps
    /// the preferred estimate in front).
    pub fn absorb(&mut self, other: IdentifiedMode) {
        for m in other.methods {
            if !self.methods.contains(&m) {
                self.methods.push(m);
            }
        }
        self.estimates.extend(other.estimates);
        if self.coherence.is_none() {
            self.coherence = other.coherence;
        }
    }

    /// One method's estimate, if that method found the mode.
    pub fn estimate(&self, method: &str) -> Option<&MethodEstimate> {
        self.estimates.iter().find(|e| e.method == method)
    }
}

/// A candidate mode that failed the quality test.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LeftOut {
    /// Its frequency (Hz).
    pub freq_hz: f64,
    /// The method that proposed it.
    pub method: &'static str,
    /// Why it was left out.
    pub reason: String,
}

/// A sample rate as a person writes it: 200, not 200.00000000000003
/// (six significant digits, trailing zeros dropped).
pub fn format_rate(rate_hz: f64) -> String {
    if !rate_hz.is_finite() {
        return format!("{rate_hz}");
    }
    let digits = (5 - rate_hz.abs().max(1e-12).log10().floor() as i32).max(0) as usize;
    let s = format!("{rate_hz:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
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
    /// A record that reads once a setting says what it cannot infer (its
    /// time column, its rate).
    #[error(transparent)]
    Refused(#[from] crate::setting::Refusal),
    /// A setting the record does not allow (an axis it lacks).
    #[error(transparent)]
    Setting(#[from] crate::setting::BadSetting),
}

impl crate::setting::SaidAs for IdentError {
    fn said_as(&self, speaker: &dyn crate::setting::Speaker) -> String {
        match self {
            Self::Refused(r) => r.said_as(speaker),
            Self::Setting(s) => crate::setting::SaidAs::said_as(s, speaker),
            _ => self.to_string(),
        }
    }
}
