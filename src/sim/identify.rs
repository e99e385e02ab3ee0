//! The identification workflow behind `beamlab identify`: given a record
//! (hub input, one deflection output), choose the methods that apply and run
//! them side by side. A moving hub gives a frequency response and a modal fit,
//! and, when the record ends with the hub at rest long enough, a logarithmic
//! decrement on that free-decay tail; a hub at rest gives the decrement of
//! each spectral peak (band-passed around it). Every method reports its own
//! f and ζ, so the two can be compared as in the thesis.

use rustfft::num_complex::Complex64;

use crate::ident::decay::{DecayFit, decay_fit};
use crate::ident::fit::{FittedMode, fit_modes};
use crate::ident::frf::{Frf, InputKind, h1};
use crate::ident::spectrum::{magnitude_spectrum, spectral_peaks};
use crate::ident::{IdentError, IdentifiedMode};

/// What to identify.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyOptions {
    /// Modes wanted.
    pub modes: usize,
    /// Frequency band (Hz); default 0.2 Hz to 30 Hz or 45 % of the sample rate.
    pub band_hz: Option<(f64, f64)>,
    /// What the input column is.
    pub input_kind: InputKind,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            modes: 2,
            band_hz: None,
            input_kind: InputKind::Position,
        }
    }
}

/// Everything identified, for reports and figures.
#[derive(Debug, Clone)]
pub struct Identification {
    /// Modes, per method, in frequency order within each method.
    pub modes: Vec<IdentifiedMode>,
    /// The decay fit of mode 1 (for the figure), if a decay was analysed.
    pub decay: Option<DecayFit>,
    /// When the decay starts (s) and its samples, for the figure.
    pub decay_record: Option<(f64, Vec<f64>)>,
    /// FRF, fitted modes and constant, and the averaged coherence.
    pub frf: Option<(Frf, Vec<FittedMode>, Complex64, Vec<f64>)>,
    /// The band used (Hz).
    pub band_hz: (f64, f64),
}

/// Runs the methods that apply to the record.
pub fn identify(
    t_s: &[f64],
    input: &[f64],
    output: &[f64],
    rate_hz: f64,
    opts: &IdentifyOptions,
) -> Result<Identification, IdentError> {
    let nyquist = 0.5 * rate_hz;
    let band = match opts.band_hz {
        Some((lo, hi)) => {
            if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) {
                return Err(IdentError::Band(format!(
                    "band {lo}–{hi} Hz: expected 0 ≤ low < high"
                )));
            }
            if hi > nyquist {
                return Err(IdentError::Band(format!(
                    "band {lo}–{hi} Hz: its top is above the Nyquist frequency {nyquist} Hz of a record sampled at {rate_hz} Hz"
                )));
            }
            (lo, hi)
        }
        None => (0.2, 30.0f64.min(0.45 * rate_hz)),
    };
    let k = opts.modes.max(1);
    let span = input.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - input.iter().cloned().fold(f64::INFINITY, f64::min);
    let mut modes = Vec::new();
    let mut decay = None;
    let mut decay_record = None;
    let mut frf_out = None;
    let t0 = t_s.first().copied().unwrap_or(0.0);
    if span > 1e-12 {
        let frf = h1(input, output, rate_hz, opts.input_kind, 1)?;
        let coherence = h1(input, output, rate_hz, opts.input_kind, 8)
            .map(|f| f.coherence)
            .unwrap_or_default();
        // fit only where the input excites the beam (above 2 % of its peak level)
        let top = frf.input_level.iter().cloned().fold(0.0, f64::max);
        let excited: Vec<f64> = frf
            .freqs_hz
            .iter()
            .zip(&frf.input_level)
            .filter(|(f, l)| **f >= band.0 && **f <= band.1 && **l >= 0.02 * top)
            .map(|(f, _)| *f)
            .collect();
        let (lo, hi) = match (excited.first(), excited.last()) {
            (Some(a), Some(b)) => (*a, *b),
            _ => {
                return Err(IdentError::NoSignal(
                    "the input does not excite the band".into(),
                ));
            }
        };
        let (fitted, c) = fit_modes(&frf.freqs_hz, &frf.h, lo, hi, k)?;
        for (i, m) in fitted.iter().enumerate() {
            modes.push(IdentifiedMode {
                mode: i + 1,
                freq_hz: m.freq_hz,
                damping_ratio: m.damping_ratio,
                method: "modal-fit",
            });
        }
        // a free-decay tail after the hub stops: the decrement of mode 1 there
        let tol = 1e-9 * span;
        let last_move = (1..input.len())
            .rev()
            .find(|&i| (input[i] - input[i - 1]).abs() > tol)
            .unwrap_or(0);
        if let Some(f1) = fitted.first().map(|m| m.freq_hz) {
            let start = last_move + 1;
            let tail = &output[start.min(output.len())..];
            if tail.len() as f64 / rate_hz * f1 >= 10.0
                && let Ok(d) = decay_fit(t0 + start as f64 / rate_hz, rate_hz, tail, Some(f1), 400)
                // only a clean exponential: a tail lost in noise says nothing
                && d.quality > 0.98
            {
                modes.push(IdentifiedMode {
                    mode: 1,
                    freq_hz: d.freq_hz,
                    damping_ratio: d.damping_ratio,
                    method: "log-decrement",
                });
                decay_record = Some((t0 + start as f64 / rate_hz, tail.to_vec()));
                decay = Some(d);
            }
        }
        frf_out = Some((frf, fitted, c, coherence));
    } else {
        let (f, m) = magnitude_spectrum(output, rate_hz, 4);
        let mut peaks = spectral_peaks(&f, &m, band.0, band.1, 0.002);
        peaks.truncate(k);
        peaks.sort_by(|a, b| a.0.total_cmp(&b.0));
        if peaks.is_empty() {
            return Err(IdentError::NoSignal(format!(
                "no spectral peak between {} and {} Hz",
                band.0, band.1
            )));
        }
        for (i, (fp, _)) in peaks.iter().enumerate() {
            let d = decay_fit(t0, rate_hz, output, Some(*fp), 400)?;
            modes.push(IdentifiedMode {
                mode: i + 1,
                freq_hz: d.freq_hz,
                damping_ratio: d.damping_ratio,
                method: "log-decrement",
            });
            if i == 0 {
                decay = Some(d);
                decay_record = Some((t0, output.to_vec()));
            }
        }
    }
    Ok(Identification {
        modes,
        decay,
        decay_record,
        frf: frf_out,
        band_hz: band,
    })
}
