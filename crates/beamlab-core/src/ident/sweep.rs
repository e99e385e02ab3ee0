//! Whether a record is a frequency sweep, as a printer's resonance test
//! is: its dominant frequency, window by window, rises across a wide band
//! while it carries energy. A free decay rings at one frequency and fades;
//! a sweep's shaking follows its drive up through the band. So a record
//! with no hub column can be told for what it is before a free-decay fit
//! is tried on it, which would explain none of a sweep.

use rustfft::{FftPlanner, num_complex::Complex64};

/// The windows a record is cut into.
const WINDOWS: usize = 16;

/// The fewest samples in a window: below this (a short record) no
/// record is called a sweep.
const MIN_WINDOW_SAMPLES: usize = 256;

/// A window counts while its energy is at least this share of the most
/// energetic window's (30 dB under it): a resonance test's shaking grows
/// with its frequency and peaks at the resonance, so its first seconds are
/// quieter by 20 dB and more, yet they sweep as the rest does.
const ENERGETIC: f64 = 1e-3;

/// The fewest energetic windows a sweep shows.
const MIN_ENERGETIC: usize = 6;

/// The share of consecutive energetic windows whose dominant frequency
/// does not fall (by more than `FALL_TOLERANCE`) in a sweep.
const RISING_SHARE: f64 = 0.8;

/// A window's dominant frequency may fall by this fraction and still
/// count as not falling (one bin's quantisation, a resonance's ringing).
const FALL_TOLERANCE: f64 = 0.05;

/// The least ratio from the highest dominant frequency to the lowest.
const MIN_SPAN_RATIO: f64 = 2.5;

/// The band (Hz) a record sweeps, lowest and highest dominant frequency
/// of its energetic windows, if it is a sweep: `signal` sampled at
/// `rate_hz`, cut into equal windows, each one's dominant frequency (the
/// peak of its Hann-windowed spectrum, above 1 Hz) kept where it carries
/// energy; a sweep's rise through at least a 2.5-fold band in most steps.
pub fn swept_band(signal: &[f64], rate_hz: f64) -> Option<(f64, f64)> {
    let n = signal.len() / WINDOWS;
    if n < MIN_WINDOW_SAMPLES || !(rate_hz.is_finite() && rate_hz > 0.0) {
        return None;
    }
    let fft = FftPlanner::<f64>::new().plan_fft_forward(n);
    let hann: Vec<f64> = (0..n)
        .map(|k| 0.5 - 0.5 * (std::f64::consts::TAU * k as f64 / n as f64).cos())
        .collect();
    let lowest_bin = ((1.0 * n as f64 / rate_hz).ceil() as usize).max(1);
    let windows: Vec<(f64, f64)> = signal
        .chunks_exact(n)
        .map(|w| {
            let mean = w.iter().sum::<f64>() / n as f64;
            let mut buf: Vec<Complex64> = w
                .iter()
                .zip(&hann)
                .map(|(x, h)| Complex64::new((x - mean) * h, 0.0))
                .collect();
            fft.process(&mut buf);
            let energy = w.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>();
            let peak = (lowest_bin..n / 2)
                .max_by(|a, b| buf[*a].norm_sqr().total_cmp(&buf[*b].norm_sqr()))
                .unwrap_or(lowest_bin);
            (peak as f64 * rate_hz / n as f64, energy)
        })
        .collect();
    let most = windows.iter().map(|w| w.1).fold(0.0, f64::max);
    if !(most > 0.0 && most.is_finite()) {
        return None;
    }
    let freqs: Vec<f64> = windows
        .iter()
        .filter(|w| w.1 >= ENERGETIC * most)
        .map(|w| w.0)
        .collect();
    if freqs.len() < MIN_ENERGETIC {
        return None;
    }
    let steps = freqs.len() - 1;
    let rising = freqs
        .windows(2)
        .filter(|p| p[1] >= (1.0 - FALL_TOLERANCE) * p[0])
        .count();
    let lo = freqs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = freqs.iter().copied().fold(0.0, f64::max);
    let rises = freqs[steps] > freqs[0];
    (rises && rising as f64 >= RISING_SHARE * steps as f64 && hi >= MIN_SPAN_RATIO * lo)
        .then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn a_chirp_sweeps_and_a_decay_or_a_tone_does_not() {
        let rate = 1000.0;
        let t: Vec<f64> = (0..20_000).map(|k| k as f64 / rate).collect();
        // 5 → 105 Hz over 20 s
        let chirp: Vec<f64> = t
            .iter()
            .map(|t| (TAU * (5.0 * t + 2.5 * t * t)).sin())
            .collect();
        let (lo, hi) = swept_band(&chirp, rate).expect("a sweep");
        assert!(
            (5.0..12.0).contains(&lo) && (95.0..106.0).contains(&hi),
            "{lo}–{hi}"
        );
        let decay: Vec<f64> = t
            .iter()
            .map(|t| (-0.3 * t).exp() * (TAU * 12.0 * t).sin())
            .collect();
        assert_eq!(swept_band(&decay, rate), None);
        let falling: Vec<f64> = chirp.iter().rev().copied().collect();
        assert_eq!(
            swept_band(&falling, rate),
            None,
            "a falling sweep is not a test"
        );
        assert_eq!(swept_band(&chirp[..2000], rate), None, "too short to tell");
        assert_eq!(swept_band(&vec![0.0; 20_000], rate), None);
    }
}
