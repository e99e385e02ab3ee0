//! Free decay: peak picking that survives noise, and the logarithmic
//! decrement. The record is band-passed around its dominant frequency first
//! (zero phase, so peaks do not move), peaks are the largest sample within
//! each half period, refined by a parabola, and the decrement is the slope of
//! ln(peak) against time fitted over all of them, which averages the noise
//! that the two-peak formula would take at face value.

use super::IdentError;
use super::spectrum::{bandpass, magnitude_spectrum, spectral_peaks};

/// The damping ratio from two peaks `periods` periods apart (the classic
/// logarithmic decrement): δ = ln(x₀/xₙ)/n, ζ = δ/√(4π² + δ²).
pub fn log_decrement(first: f64, later: f64, periods: usize) -> f64 {
    let d = (first / later).ln() / periods.max(1) as f64;
    d / (4.0 * std::f64::consts::PI.powi(2) + d * d).sqrt()
}

/// A fitted free decay.
#[derive(Debug, Clone, PartialEq)]
pub struct DecayFit {
    /// Undamped natural frequency (Hz).
    pub freq_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// The peaks used: (time s, value).
    pub peaks: Vec<(f64, f64)>,
    /// Envelope A·e^{−σ(t − t₀)}: (A, σ 1/s, t₀ s).
    pub envelope: (f64, f64, f64),
    /// R² of the straight line through ln(peak) against time: near 1 for a
    /// clean exponential decay, low when noise or another mode dominates.
    pub quality: f64,
}

/// Least-squares line y = a + b x.
fn line_fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let b = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    (my - b * mx, b)
}

/// The dominant frequency of a record (Hz), above `f_min`.
pub fn dominant_freq_hz(x: &[f64], rate_hz: f64, f_min: f64) -> Result<f64, IdentError> {
    let (f, m) = magnitude_spectrum(x, rate_hz, 4);
    spectral_peaks(&f, &m, f_min, 0.5 * rate_hz, 0.0)
        .first()
        .map(|p| p.0)
        .ok_or_else(|| IdentError::NoSignal("the spectrum has no peak".into()))
}

/// Fits a free decay sampled at `rate_hz` starting at `t0_s`, around the
/// frequency `near_hz` (or the record's dominant one). Uses the peaks from
/// two periods after the start (the band-pass settles) down to 5 % of the
/// first one, at most `max_peaks`.
pub fn decay_fit(
    t0_s: f64,
    rate_hz: f64,
    x: &[f64],
    near_hz: Option<f64>,
    max_peaks: usize,
) -> Result<DecayFit, IdentError> {
    if x.len() < 16 {
        return Err(IdentError::TooShort(format!(
            "{} samples; a decay needs at least 16",
            x.len()
        )));
    }
    let f0 = match near_hz {
        Some(f) => f,
        None => dominant_freq_hz(x, rate_hz, 0.05)?,
    };
    let per_period = rate_hz / f0;
    if per_period < 4.0 {
        return Err(IdentError::Band(format!(
            "the mode near {f0:.3} Hz has only {per_period:.1} samples per period at {rate_hz} Hz; at least 4 are needed"
        )));
    }
    let y = bandpass(x, rate_hz, 0.6 * f0, 1.4 * f0);
    let half = (0.5 * per_period).floor().max(1.0) as usize;
    let skip = (2.0 * per_period).ceil() as usize;
    let mut peaks: Vec<(f64, f64)> = Vec::new();
    let n = y.len();
    for i in skip.max(1)..n.saturating_sub(skip.max(1)) {
        let lo = i.saturating_sub(half);
        let hi = (i + half).min(n - 1);
        if y[i] <= 0.0 || y[lo..=hi].iter().any(|&v| v > y[i]) {
            continue;
        }
        if peaks
            .last()
            .is_some_and(|p| ((i as f64 / rate_hz + t0_s) - p.0) * f0 < 0.5)
        {
            continue;
        }
        let (a, b, c) = (y[i - 1], y[i], y[i + 1]);
        let denom = a - 2.0 * b + c;
        let shift = if denom.abs() > 0.0 {
            (0.5 * (a - c) / denom).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        peaks.push((
            t0_s + (i as f64 + shift) / rate_hz,
            b - 0.25 * (a - c) * shift,
        ));
    }
    if let Some(&(_, first)) = peaks.first() {
        peaks.retain(|p| p.1 >= 0.05 * first);
    }
    peaks.truncate(max_peaks.max(2));
    if peaks.len() < 3 {
        return Err(IdentError::TooShort(format!(
            "{} usable peaks near {f0:.3} Hz; the decay needs at least 3 (record longer, or less noise)",
            peaks.len()
        )));
    }
    let t: Vec<f64> = peaks.iter().map(|p| p.0).collect();
    let ln: Vec<f64> = peaks.iter().map(|p| p.1.ln()).collect();
    let idx: Vec<f64> = (0..peaks.len()).map(|i| i as f64).collect();
    // peaks are one period apart: the slope of time against index is T_d
    let (_, td) = line_fit(&idx, &t);
    let (a, slope) = line_fit(&t, &ln);
    let sigma = -slope;
    let mean = ln.iter().sum::<f64>() / ln.len() as f64;
    let ss_tot: f64 = ln.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = t
        .iter()
        .zip(&ln)
        .map(|(x, y)| (y - a - slope * x).powi(2))
        .sum();
    let quality = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        0.0
    };
    let wd = 2.0 * std::f64::consts::PI / td;
    let wn = (sigma * sigma + wd * wd).sqrt();
    Ok(DecayFit {
        freq_hz: wn / (2.0 * std::f64::consts::PI),
        damping_ratio: sigma / wn,
        envelope: (a.exp(), sigma, 0.0),
        peaks,
        quality,
    })
}
