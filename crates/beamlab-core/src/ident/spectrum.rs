//! FFT helpers on real records sampled at a uniform rate: the one-sided
//! spectrum with a Hann window and zero padding, peak picking with quadratic
//! interpolation on the log magnitude, and a zero-phase FFT band-pass.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

/// The complex spectrum of `x` zero-padded to `n` (≥ len), no window.
pub fn fft_padded(x: &[f64], n: usize) -> Vec<Complex64> {
    let mut buf: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    buf.resize(n.max(x.len()), Complex64::new(0.0, 0.0));
    PLANNER.with(|p| p.borrow_mut().plan_fft_forward(buf.len()).process(&mut buf));
    buf
}

thread_local! {
    /// One planner per thread: it keeps the plans (twiddles, the size's
    /// factorisation) that the detection loop asks for again and again.
    static PLANNER: std::cell::RefCell<FftPlanner<f64>> = std::cell::RefCell::new(FftPlanner::new());
}

/// Hann window of length n.
pub fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / (n.max(2) - 1) as f64).cos())
        .collect()
}

/// One-sided magnitude spectrum of `x` (mean removed, Hann window, zero
/// padded ×`pad` to a power of two): (frequencies Hz, magnitudes).
pub fn magnitude_spectrum(x: &[f64], rate_hz: f64, pad: usize) -> (Vec<f64>, Vec<f64>) {
    let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
    let w = hann(x.len());
    let y: Vec<f64> = x.iter().zip(&w).map(|(v, w)| (v - mean) * w).collect();
    one_sided(&y, rate_hz, pad)
}

/// One-sided magnitude spectrum of a free decay (zero padded ×`pad` to a
/// power of two) under a half-Hann window: flat at the start, where the
/// decay is strongest and a fast mode lives, tapering to zero at the end.
/// A full Hann window would weight the first samples by nearly nothing and
/// hide a mode that has rung out in the first second.
pub fn decay_spectrum(x: &[f64], rate_hz: f64, pad: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().max(1);
    let y: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| v * 0.5 * (1.0 + (std::f64::consts::PI * i as f64 / n as f64).cos()))
        .collect();
    one_sided(&y, rate_hz, pad)
}

/// |FFT| of an already windowed `y`, zero padded ×`pad` to a power of two,
/// from 0 to Nyquist: (frequencies Hz, magnitudes).
fn one_sided(y: &[f64], rate_hz: f64, pad: usize) -> (Vec<f64>, Vec<f64>) {
    let n = (y.len() * pad.max(1)).next_power_of_two();
    let s = fft_padded(y, n);
    let half = n / 2 + 1;
    let df = rate_hz / n as f64;
    (
        (0..half).map(|k| k as f64 * df).collect(),
        s[..half].iter().map(|c| c.norm()).collect(),
    )
}

/// Local maxima of `mag` between `f_lo` and `f_hi`, strongest first, each at
/// least `rel` of the strongest, refined by a parabola through the log
/// magnitudes of the three bins around it: (frequency Hz, magnitude).
pub fn spectral_peaks(
    freqs: &[f64],
    mag: &[f64],
    f_lo: f64,
    f_hi: f64,
    rel: f64,
) -> Vec<(f64, f64)> {
    let n = mag.len();
    let mut peaks = Vec::new();
    for k in 1..n.saturating_sub(1) {
        if freqs[k] < f_lo || freqs[k] > f_hi {
            continue;
        }
        if mag[k] > mag[k - 1] && mag[k] >= mag[k + 1] && mag[k] > 0.0 {
            let (a, b, c) = (
                mag[k - 1].max(1e-300).ln(),
                mag[k].ln(),
                mag[k + 1].max(1e-300).ln(),
            );
            let denom = a - 2.0 * b + c;
            let shift = if denom.abs() > 1e-300 {
                (0.5 * (a - c) / denom).clamp(-0.5, 0.5)
            } else {
                0.0
            };
            let df = freqs[1] - freqs[0];
            peaks.push((freqs[k] + shift * df, (b - 0.25 * (a - c) * shift).exp()));
        }
    }
    peaks.sort_by(|p, q| q.1.total_cmp(&p.1));
    let top = peaks.first().map(|p| p.1).unwrap_or(0.0);
    peaks.retain(|p| p.1 >= rel * top);
    peaks
}

/// Zero-phase band-pass of `x` between `f_lo` and `f_hi` (Hz) by masking its
/// spectrum with raised-cosine edges 20 % of the band wide; the record is
/// padded to twice its length so the circular wrap does not leak.
pub fn bandpass(x: &[f64], rate_hz: f64, f_lo: f64, f_hi: f64) -> Vec<f64> {
    let n = (2 * x.len()).next_power_of_two();
    let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
    let centred: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let mut s = fft_padded(&centred, n);
    let edge = 0.2 * (f_hi - f_lo).max(1e-9);
    let gain = |f: f64| -> f64 {
        if f < f_lo - edge || f > f_hi + edge {
            0.0
        } else if f < f_lo {
            0.5 - 0.5 * (std::f64::consts::PI * (f - f_lo + edge) / edge).cos()
        } else if f > f_hi {
            0.5 + 0.5 * (std::f64::consts::PI * (f - f_hi) / edge).cos()
        } else {
            1.0
        }
    };
    for (k, c) in s.iter_mut().enumerate() {
        let kk = if k <= n / 2 { k } else { n - k };
        *c *= gain(kk as f64 * rate_hz / n as f64);
    }
    PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(n).process(&mut s));
    s[..x.len()].iter().map(|c| c.re / n as f64).collect()
}

/// The median of `v` (0 for an empty vector): a noise floor that the few
/// bins of a resonance do not move.
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, f64::total_cmp).1
}

/// Spectral flatness of `x`: the geometric over the arithmetic mean of its
/// periodogram (DC left out). White noise gives about e^−γ ≈ 0.56; a signal
/// whose power sits in a band or in lines gives far less.
pub fn spectral_flatness(x: &[f64]) -> f64 {
    let (_, mag) = magnitude_spectrum(x, 1.0, 1);
    let p: Vec<f64> = mag[1..].iter().map(|m| (m * m).max(1e-300)).collect();
    if p.is_empty() {
        return 0.0;
    }
    let n = p.len() as f64;
    let geo = (p.iter().map(|v| v.ln()).sum::<f64>() / n).exp();
    geo / (p.iter().sum::<f64>() / n)
}
