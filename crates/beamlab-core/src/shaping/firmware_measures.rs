//! The printer firmware's measures of a shaper, as its
//! `klippy/extras/shaper_calibrate.py` takes them (both the git master and
//! v0.13.0): its response over a spectrum's bins for a system of some
//! damping, the share of the spectrum's vibration it leaves, and the
//! acceleration at which its smoothing reaches the firmware's target.
//! `shaping::firmware` fits by them.

use super::analysis::smoothing;
use super::impulse::Impulse;
use crate::ident::psd::Spectrum;

/// Bins up to this (Hz) count in the remaining vibration.
pub const MAX_FREQ_HZ: f64 = 200.0;

/// A shaper reduces vibration at most this many times: what lies under
/// psd_max over it is ignored.
pub const VIBRATION_REDUCTION: f64 = 20.0;

/// max_accel is where the smoothing reaches this.
pub const TARGET_SMOOTHING: f64 = 0.12;

/// The shaper's response at each of `freqs` for a system of damping `dr`:
/// the firmware's `_estimate_shaper` (the residual after the last impulse).
///
/// On evenly spaced bins (a spectrum's) each impulse's phasor and decay
/// are carried from bin to bin by one complex product, as
/// e^{(−ζ(T−tᵢ) + i√(1−ζ²)tᵢ)ω} is geometric in ω: the fit evaluates this
/// millions of times, and a product is several times cheaper than a sine
/// and a cosine. The phasor is set afresh every 64 bins, so rounding
/// cannot build up (it stays under 1e-13).
pub fn response(imp: &[Impulse], dr: f64, freqs: &[f64]) -> Vec<f64> {
    let sum_a: f64 = imp.iter().map(|i| i.amplitude).sum();
    let t_end = imp.last().map_or(0.0, |i| i.t_s);
    let root = (1.0 - dr * dr).sqrt();
    let tau = std::f64::consts::TAU;
    let even = freqs.len() > 2 && {
        let df = freqs[1] - freqs[0];
        df > 0.0
            && freqs
                .windows(2)
                .all(|w| ((w[1] - w[0]) - df).abs() <= 1e-9 * df.max(w[1].abs()))
    };
    // each impulse's phasor at ω: amplitude · e^{−ζω(T−t)} · e^{iω√(1−ζ²)t}
    let phasor = |i: &Impulse, w: f64| {
        let weight = i.amplitude * (-dr * w * (t_end - i.t_s)).exp();
        let (s, c) = (w * root * i.t_s).sin_cos();
        (weight * c, weight * s)
    };
    if !even {
        return freqs
            .iter()
            .map(|f| {
                let w = tau * f;
                let (c, s) = imp.iter().fold((0.0, 0.0), |(c, s), i| {
                    let (pc, ps) = phasor(i, w);
                    (c + pc, s + ps)
                });
                (s * s + c * c).sqrt() / sum_a
            })
            .collect();
    }
    const RESET: usize = 64;
    let dw = tau * (freqs[1] - freqs[0]);
    // the per-bin step of each impulse's phasor
    let steps: Vec<(f64, f64)> = imp
        .iter()
        .map(|i| {
            let m = (-dr * dw * (t_end - i.t_s)).exp();
            let (s, c) = (dw * root * i.t_s).sin_cos();
            (m * c, m * s)
        })
        .collect();
    let mut now: Vec<(f64, f64)> = vec![(0.0, 0.0); imp.len()];
    let mut out = Vec::with_capacity(freqs.len());
    for (k, f) in freqs.iter().enumerate() {
        let (mut c, mut s) = (0.0, 0.0);
        for ((p, i), st) in now.iter_mut().zip(imp).zip(&steps) {
            *p = if k % RESET == 0 {
                phasor(i, tau * f)
            } else {
                (p.0 * st.0 - p.1 * st.1, p.0 * st.1 + p.1 * st.0)
            };
            c += p.0;
            s += p.1;
        }
        out.push((s * s + c * c).sqrt() / sum_a);
    }
    out
}

/// A normalised spectrum as the remaining vibration weighs it: its bins up
/// to 200 Hz, a twentieth of its peak (what lies under it is ignored), and
/// all its density above that. Worked out once a record, not once a
/// candidate and damping ratio.
pub(super) struct Weighed<'a> {
    /// Bins (Hz), up to `MAX_FREQ_HZ`.
    pub freqs: &'a [f64],
    /// Density at each.
    pub psd: &'a [f64],
    /// psd_max / 20.
    threshold: f64,
    /// Σ max(psd − threshold, 0).
    above: f64,
}

impl<'a> Weighed<'a> {
    /// `s`'s bins up to `MAX_FREQ_HZ`, weighed; None where it holds no
    /// vibration (a peak that is not finite and above 0).
    pub fn new(s: &'a Spectrum) -> Option<Self> {
        let keep = s.freq_hz.iter().filter(|f| **f <= MAX_FREQ_HZ).count();
        let (freqs, psd) = (&s.freq_hz[..keep], &s.psd[..keep]);
        let max = psd.iter().copied().fold(0.0f64, f64::max);
        if !(max > 0.0 && max.is_finite()) {
            return None;
        }
        let threshold = max / VIBRATION_REDUCTION;
        let above = psd.iter().map(|p| (p - threshold).max(0.0)).sum();
        Some(Self {
            freqs,
            psd,
            threshold,
            above,
        })
    }

    /// The share of the spectrum's vibration above its threshold that the
    /// shaper leaves for a system of damping `dr`, with its response.
    pub fn remaining(&self, imp: &[Impulse], dr: f64) -> (f64, Vec<f64>) {
        let vals = response(imp, dr, self.freqs);
        let left: f64 = vals
            .iter()
            .zip(self.psd)
            .map(|(v, p)| (v * p - self.threshold).max(0.0))
            .sum();
        (left / self.above, vals)
    }
}

/// The firmware's remaining vibration of `imp` on the normalised spectrum
/// `s` (bins up to 200 Hz), the worst over `test_damping_ratios`: the
/// measure `tune` fits by, for any shaper (beamlab's own too); 0 on a
/// spectrum with no vibration.
pub fn vibrations(imp: &[Impulse], s: &Spectrum, test_damping_ratios: &[f64]) -> f64 {
    let Some(w) = Weighed::new(s) else {
        return 0.0;
    };
    test_damping_ratios
        .iter()
        .map(|&dr| w.remaining(imp, dr).0)
        .fold(0.0, f64::max)
}

/// The acceleration (mm/s²) at which the smoothing reaches 0.12, by the
/// firmware's bisection (to 1e-8 of a doubling bracket).
pub fn max_accel(imp: &[Impulse], scv: f64) -> f64 {
    let ok = |a: f64| smoothing(imp, a, scv) <= TARGET_SMOOTHING;
    let (mut left, mut right) = (1.0f64, 1.0f64);
    if !ok(1e-9) {
        return 0.0;
    }
    while !ok(left) {
        right = left;
        left *= 0.5;
    }
    if right == left {
        while ok(right) {
            right *= 2.0;
        }
    }
    while right - left > 1e-8 {
        let middle = 0.5 * (left + right);
        if ok(middle) {
            left = middle;
        } else {
            right = middle;
        }
    }
    left
}
