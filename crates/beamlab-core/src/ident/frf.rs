//! The frequency response from hub motion to deflection, H1 = S_xy / S_xx
//! averaged over Welch segments (Hann windows, half overlap), and the
//! coherence γ² = |S_xy|² / (S_xx S_yy). With one segment the whole record is
//! transformed without a window: the transient estimate Y/A, which keeps the
//! full frequency resolution a lightly damped beam needs when the record
//! ends at rest. A position input is turned into acceleration (A = −ω²X), so
//! H is deflection per hub acceleration, the form the modal fit uses.
//!
//! A hub that moved ends somewhere else than it started, and a plain FFT
//! of its position would see the jump back to the start as part of the
//! record. The transient estimate therefore transforms the position's first
//! difference (which is zero at rest at both ends) and divides by the
//! difference's own response 1 − e^{−iωΔt}: the exact spectrum of the
//! position held at its end values before and after the record.

use rustfft::num_complex::Complex64;

use super::IdentError;
use super::spectrum::{fft_padded, hann};

/// What the input column measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// Hub position (m).
    Position,
    /// Hub acceleration (m/s²).
    Acceleration,
}

/// A frequency response estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Frf {
    /// Frequencies (Hz), from 0 to Nyquist.
    pub freqs_hz: Vec<f64>,
    /// Deflection per hub acceleration (m per m/s², i.e. s²).
    pub h: Vec<Complex64>,
    /// Coherence in [0, 1] (1 everywhere for a single segment).
    pub coherence: Vec<f64>,
    /// |input spectrum| per bin, of the input as given: where the input excites.
    pub input_level: Vec<f64>,
    /// The transient estimate's hub acceleration spectrum A per bin (Y = H·A
    /// + the ringing the record cut off); empty for Welch averages.
    pub input_accel: Vec<Complex64>,
    /// The record's length (s).
    pub duration_s: f64,
}

/// H1 and coherence from `segments` Welch segments (1: the transient estimate).
pub fn h1(
    input: &[f64],
    output: &[f64],
    rate_hz: f64,
    kind: InputKind,
    segments: usize,
) -> Result<Frf, IdentError> {
    let n = input.len().min(output.len());
    if n < 32 {
        return Err(IdentError::TooShort(format!(
            "{n} samples; an FRF needs at least 32"
        )));
    }
    let segments = segments.max(1);
    if segments == 1 {
        return Ok(transient(&input[..n], &output[..n], rate_hz, kind));
    }
    let (len, step, window) = if segments == 1 {
        (n, n, vec![1.0; n])
    } else {
        let len = (2 * n / (segments + 1)).max(32);
        (len, len / 2, hann(len))
    };
    let nfft = if segments == 1 {
        (2 * len).next_power_of_two()
    } else {
        len.next_power_of_two()
    };
    let half = nfft / 2 + 1;
    let mut sxy = vec![Complex64::new(0.0, 0.0); half];
    let mut sxx = vec![0.0; half];
    let mut syy = vec![0.0; half];
    let mut start = 0;
    while start + len <= n {
        let seg = |x: &[f64]| -> Vec<f64> {
            let s = &x[start..start + len];
            let mean = s.iter().sum::<f64>() / len as f64;
            // the transient estimate keeps the record's own zero (rest before and after)
            let m = if segments == 1 { 0.0 } else { mean };
            s.iter().zip(&window).map(|(v, w)| (v - m) * w).collect()
        };
        let x = fft_padded(&seg(input), nfft);
        let y = fft_padded(&seg(output), nfft);
        for k in 0..half {
            sxy[k] += y[k] * x[k].conj();
            sxx[k] += x[k].norm_sqr();
            syy[k] += y[k].norm_sqr();
        }
        start += step;
        if segments == 1 {
            break;
        }
    }
    let df = rate_hz / nfft as f64;
    let freqs_hz: Vec<f64> = (0..half).map(|k| k as f64 * df).collect();
    let mut h = Vec::with_capacity(half);
    let mut coherence = Vec::with_capacity(half);
    let mut input_level = Vec::with_capacity(half);
    for k in 0..half {
        let mut hk = if sxx[k] > 0.0 {
            sxy[k] / sxx[k]
        } else {
            Complex64::new(0.0, 0.0)
        };
        let w = 2.0 * std::f64::consts::PI * freqs_hz[k];
        if kind == InputKind::Position {
            // Y/X → Y/A with A = −ω² X
            hk = if w > 0.0 {
                -hk / (w * w)
            } else {
                Complex64::new(0.0, 0.0)
            };
        }
        input_level.push(sxx[k].sqrt());
        h.push(hk);
        let denom = sxx[k] * syy[k];
        coherence.push(if denom > 0.0 {
            (sxy[k].norm_sqr() / denom).min(1.0)
        } else {
            0.0
        });
    }
    Ok(Frf {
        freqs_hz,
        h,
        coherence,
        input_level,
        input_accel: Vec::new(),
        duration_s: n as f64 / rate_hz,
    })
}

/// The transient estimate over the whole record (one segment, no window):
/// H = Y / A with A the hub acceleration's spectrum (see the module doc for
/// a position input). The output's straight line from its rest value at the
/// start to its rest value at the end is removed first, so an offset or a
/// slow drift of the sensor does not leak into every bin.
fn transient(input: &[f64], output: &[f64], rate_hz: f64, kind: InputKind) -> Frf {
    let n = input.len();
    let nfft = (2 * n).next_power_of_two();
    let half = nfft / 2 + 1;
    let edge = (n / 50).clamp(1, 64);
    let y0 = output[..edge].iter().sum::<f64>() / edge as f64;
    let y1 = output[n - edge..].iter().sum::<f64>() / edge as f64;
    let y: Vec<f64> = output
        .iter()
        .enumerate()
        .map(|(i, v)| v - y0 - (y1 - y0) * i as f64 / (n - 1) as f64)
        .collect();
    let ys = fft_padded(&y, nfft);
    let dt = 1.0 / rate_hz;
    // the input's spectrum as given (its level says where it excites), and
    // as hub acceleration (what H is per)
    let (level, a): (Vec<f64>, Vec<Complex64>) = match kind {
        InputKind::Acceleration => {
            let a = fft_padded(input, nfft);
            (a.iter().map(|c| c.norm()).collect(), a)
        }
        InputKind::Position => {
            let d: Vec<f64> = std::iter::once(0.0)
                .chain(input.windows(2).map(|w| w[1] - w[0]))
                .collect();
            let ds = fft_padded(&d, nfft);
            (0..half)
                .map(|k| {
                    let w = 2.0 * std::f64::consts::PI * k as f64 * rate_hz / nfft as f64;
                    let diff = Complex64::new(1.0 - (w * dt).cos(), (w * dt).sin());
                    if k == 0 {
                        (0.0, Complex64::new(0.0, 0.0))
                    } else {
                        let x = ds[k] / diff;
                        (x.norm(), -w * w * x)
                    }
                })
                .unzip()
        }
    };
    let df = rate_hz / nfft as f64;
    let freqs_hz: Vec<f64> = (0..half).map(|k| k as f64 * df).collect();
    let h = (0..half)
        .map(|k| {
            if a[k].norm() > 0.0 {
                ys[k] / a[k]
            } else {
                Complex64::new(0.0, 0.0)
            }
        })
        .collect();
    Frf {
        freqs_hz,
        h,
        coherence: vec![1.0; half],
        input_level: level[..half].to_vec(),
        input_accel: a[..half].to_vec(),
        duration_s: n as f64 * dt,
    }
}
