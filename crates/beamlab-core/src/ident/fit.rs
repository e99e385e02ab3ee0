//! A modal model fitted to a frequency response: H(ω) = Σ_r R_r / (ω_r² − ω² +
//! 2iζ_r ω_r ω) + C, real residues (proportional damping), a complex constant
//! for the modes outside the band. Each mode starts from its peak (frequency),
//! half-power width (damping) and peak height (residue); then all modes are
//! refined together by Levenberg–Marquardt over the frequency points near the
//! peaks, with ω and ζ carried as logarithms so they stay positive. On data
//! that is exactly such a sum the fit returns its parameters.
//!
//! A record that does not begin and end at rest (a persistent multisine, a
//! beam still ringing when the record stops) has Y = H·A + T: T is the
//! spectrum of the free ringing the record cut off, a sum over the modes of
//! (α + iωβ + e^{−iωT}(γ + iωδ)) / (ω_r² − ω² + 2iζ_rω_rω), with the same
//! poles as H. With a [`Ringing`] the fit works in the output's terms
//! (‖ĤA + T̂ − Y‖, each bin weighted by its input) and carries T's four
//! coefficients per mode, so that ringing is not read as a mode of its own.

use nalgebra::{DMatrix, DVector};
use rustfft::num_complex::Complex64;

use super::IdentError;

/// One fitted mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FittedMode {
    /// Hz
    pub freq_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Residue R (per (rad/s)² scale of H).
    pub residue: f64,
}

/// The input a fit in the output's terms needs: the hub acceleration's
/// spectrum on the same bins as H, and the record's length.
#[derive(Debug, Clone, Copy)]
pub struct Ringing<'a> {
    /// Hub acceleration spectrum per bin (the A of Y = H·A).
    pub input: &'a [Complex64],
    /// Record length (s): where the cut-off ringing begins.
    pub duration_s: f64,
}

/// A modal fit: the modes, the constant for the modes outside the band, and
/// per mode the coefficients (α, β, γ, δ) of the ringing the record cut off
/// (all zero for a fit without a [`Ringing`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalFit {
    /// The modes, in frequency order.
    pub modes: Vec<FittedMode>,
    /// H's constant term.
    pub constant: Complex64,
    /// Per mode: (α, β, γ, δ) of its ringing term, in the output's units.
    pub ringing: Vec<[f64; 4]>,
    /// Record length (s) the ringing terms refer to.
    pub duration_s: f64,
}

impl ModalFit {
    /// The output the fit predicts at ω (rad/s) for an input A: Ĥ·A + T̂.
    pub fn output_at(&self, w: f64, input: Complex64) -> Complex64 {
        model_at(&self.modes, self.constant, w) * input + self.ringing_at(w)
    }

    /// The ringing term T̂(ω) alone.
    pub fn ringing_at(&self, w: f64) -> Complex64 {
        let end = Complex64::from_polar(1.0, -w * self.duration_s);
        self.modes
            .iter()
            .zip(&self.ringing)
            .map(|(m, c)| {
                let wr = 2.0 * std::f64::consts::PI * m.freq_hz;
                let num = Complex64::new(c[0], w * c[1]) + end * Complex64::new(c[2], w * c[3]);
                num / Complex64::new(wr * wr - w * w, 2.0 * m.damping_ratio * wr * w)
            })
            .sum()
    }
}

/// The model at one frequency (rad/s).
pub fn model_at(modes: &[FittedMode], constant: Complex64, w: f64) -> Complex64 {
    let mut h = constant;
    for m in modes {
        let wr = 2.0 * std::f64::consts::PI * m.freq_hz;
        h += m.residue / Complex64::new(wr * wr - w * w, 2.0 * m.damping_ratio * wr * w);
    }
    h
}

/// Candidate modes from the peaks of |H| on the kept bins: the `k` most
/// prominent local maxima, most prominent first, damping from the
/// half-power width, residue from the peak.
pub fn candidate_modes(freqs: &[f64], h: &[Complex64], keep: &[bool], k: usize) -> Vec<FittedMode> {
    // |H| smoothed over 9 bins: a resonance spans many bins, a noise spike one or two
    let raw: Vec<f64> = h.iter().map(|c| c.norm()).collect();
    let mag: Vec<f64> = (0..raw.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(4), (i + 4).min(raw.len() - 1));
            raw[a..=b].iter().sum::<f64>() / (b - a + 1) as f64
        })
        .collect();
    let mut peaks: Vec<usize> = (1..mag.len() - 1)
        .filter(|&i| keep[i] && mag[i] > mag[i - 1] && mag[i] >= mag[i + 1])
        .collect();
    // rank by prominence, the peak over the lowest |H| within ±20 % in
    // frequency: a resonance stands ~1/(2ζ) above its surroundings, a ripple
    // of a smooth response barely above them, however large it is
    let prominence = |i: usize| -> f64 {
        let f = freqs[i];
        let floor = (0..mag.len())
            .filter(|&j| (freqs[j] - f).abs() <= 0.2 * f)
            .map(|j| mag[j])
            .fold(f64::INFINITY, f64::min);
        mag[i] / floor.max(1e-300)
    };
    let mut ranked: Vec<(usize, f64)> = peaks
        .drain(..)
        .map(|p| (p, prominence(p)))
        .filter(|p| p.1 > 3.0)
        .collect();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut chosen: Vec<usize> = Vec::new();
    for (p, _) in ranked {
        if chosen
            .iter()
            .all(|&c| (freqs[c] - freqs[p]).abs() > 0.1 * freqs[c].max(freqs[p]))
        {
            chosen.push(p);
        }
        if chosen.len() == k {
            break;
        }
    }
    chosen
        .iter()
        .map(|&i| {
            let f = freqs[i];
            let target = mag[i] / std::f64::consts::SQRT_2;
            let mut lo = i;
            while lo > 0 && mag[lo] > target {
                lo -= 1;
            }
            let mut hi = i;
            while hi + 1 < mag.len() && mag[hi] > target {
                hi += 1;
            }
            let df = freqs[1] - freqs[0];
            let zeta = ((freqs[hi] - freqs[lo]).max(df) / (2.0 * f)).clamp(1e-4, 0.3);
            let w = 2.0 * std::f64::consts::PI * f;
            FittedMode {
                freq_hz: f,
                damping_ratio: zeta,
                residue: -2.0 * zeta * w * w * h[i].im,
            }
        })
        .collect()
}

/// Fits `k` modes to `h` over [f_lo, f_hi] (Hz).
pub fn fit_modes(
    freqs: &[f64],
    h: &[Complex64],
    f_lo: f64,
    f_hi: f64,
    k: usize,
) -> Result<(Vec<FittedMode>, Complex64), IdentError> {
    let keep: Vec<bool> = freqs.iter().map(|f| *f >= f_lo && *f <= f_hi).collect();
    fit_modes_where(freqs, h, &keep, k)
}

/// Fits at most `k` modes (the most prominent peaks) to `h` on the bins
/// where `keep` is true: a band, less the bins where the input had no
/// energy and H is only noise divided by nearly nothing.
pub fn fit_modes_where(
    freqs: &[f64],
    h: &[Complex64],
    keep: &[bool],
    k: usize,
) -> Result<(Vec<FittedMode>, Complex64), IdentError> {
    fit_modes_from(freqs, h, keep, &candidate_modes(freqs, h, keep, k))
}

/// Refines the modes `init` together on the bins where `keep` is true.
pub fn fit_modes_from(
    freqs: &[f64],
    h: &[Complex64],
    keep: &[bool],
    init: &[FittedMode],
) -> Result<(Vec<FittedMode>, Complex64), IdentError> {
    fit_modal(freqs, h, keep, init, None).map(|f| (f.modes, f.constant))
}

/// Refines the modes `init` together on the bins where `keep` is true; with
/// `ringing`, in the output's terms and with the cut-off ringing carried
/// (see the module doc).
pub fn fit_modal(
    freqs: &[f64],
    h: &[Complex64],
    keep: &[bool],
    init: &[FittedMode],
    ringing: Option<&Ringing>,
) -> Result<ModalFit, IdentError> {
    let kept = || (0..freqs.len()).filter(|&i| keep[i]).map(|i| freqs[i]);
    let f_lo = kept().next().unwrap_or(0.0);
    let f_hi = kept().next_back().unwrap_or(0.0);
    if init.is_empty() {
        return Err(IdentError::NoSignal(format!(
            "no resonance peak between {f_lo:.3} and {f_hi:.3} Hz"
        )));
    }
    let k = init.len();
    // parameters per mode: ln ω, ln ζ, R, and with ringing its four terms
    let per = if ringing.is_some() { 7 } else { 3 };
    let n_par = per * k + 2;
    // the points that matter: within ±25 % of each peak, inside the band
    let points: Vec<usize> = (0..freqs.len())
        .filter(|&i| {
            keep[i]
                && init
                    .iter()
                    .any(|m| (freqs[i] - m.freq_hz).abs() <= 0.25 * m.freq_hz)
        })
        .collect();
    if points.len() < n_par {
        return Err(IdentError::TooShort(format!(
            "{} frequency points near the peaks for {n_par} parameters",
            points.len(),
        )));
    }
    let input = |i: usize| ringing.map_or(Complex64::new(1.0, 0.0), |r| r.input[i]);
    let (level, weights) = levels_and_weights(freqs, &points, init, &input);
    let duration_s = ringing.map_or(0.0, |r| r.duration_s);
    // the ringing terms are carried per unit of the mode's input level and
    // of its ω, so that all the parameters have the residue's scale
    let unpack = |p: &DVector<f64>| -> ModalFit {
        let modes: Vec<FittedMode> = (0..k)
            .map(|r| FittedMode {
                freq_hz: p[per * r].exp() / (2.0 * std::f64::consts::PI),
                damping_ratio: p[per * r + 1].exp(),
                residue: p[per * r + 2],
            })
            .collect();
        let ringing = (0..k)
            .map(|r| {
                if per == 3 {
                    return [0.0; 4];
                }
                let (l, w) = (level[r], p[per * r].exp());
                let q = |j: usize| p[per * r + 3 + j] * l;
                [q(0), q(1) / w, q(2), q(3) / w]
            })
            .collect();
        ModalFit {
            modes,
            constant: Complex64::new(p[per * k], p[per * k + 1]),
            ringing,
            duration_s,
        }
    };
    let mut p = DVector::zeros(n_par);
    for (r, m) in init.iter().enumerate() {
        p[per * r] = (2.0 * std::f64::consts::PI * m.freq_hz).ln();
        p[per * r + 1] = m.damping_ratio.ln();
        p[per * r + 2] = m.residue;
    }
    let residuals = |p: &DVector<f64>| -> DVector<f64> {
        let fit = unpack(p);
        let mut r = DVector::zeros(2 * points.len());
        for (j, &i) in points.iter().enumerate() {
            let w = 2.0 * std::f64::consts::PI * freqs[i];
            let a = input(i);
            let d = (fit.output_at(w, a) - h[i] * a) * weights[j];
            r[2 * j] = d.re;
            r[2 * j + 1] = d.im;
        }
        r
    };
    let p = levenberg_marquardt(p, residuals);
    in_band_modes(unpack(&p), (f_lo, f_hi))
}

/// The fit's modes within `band` (Hz), by frequency, with their ringing
/// terms: a mode the fit pushed out of the band, or to ζ ≥ 0.5, was not a
/// mode of the data.
fn in_band_modes(mut fit: ModalFit, (f_lo, f_hi): (f64, f64)) -> Result<ModalFit, IdentError> {
    let mut pairs: Vec<(FittedMode, [f64; 4])> = fit
        .modes
        .iter()
        .copied()
        .zip(fit.ringing.iter().copied())
        .filter(|(m, _)| m.freq_hz >= f_lo && m.freq_hz <= f_hi && m.damping_ratio < 0.5)
        .collect();
    pairs.sort_by(|a, b| a.0.freq_hz.total_cmp(&b.0.freq_hz));
    if pairs.is_empty() {
        return Err(IdentError::NoSignal(format!(
            "no mode fitted between {f_lo:.3} and {f_hi:.3} Hz"
        )));
    }
    (fit.modes, fit.ringing) = pairs.into_iter().unzip();
    Ok(fit)
}

/// Each mode's input level (the largest |input| over the points nearest
/// it, so a fit in the output's terms keeps the scale of one in H's), and
/// each point's weight: the inverse of its mode's peak height times that
/// level, so a weak mode counts as much as a strong one.
fn levels_and_weights(
    freqs: &[f64],
    points: &[usize],
    init: &[FittedMode],
    input: &dyn Fn(usize) -> Complex64,
) -> (Vec<f64>, Vec<f64>) {
    let k = init.len();
    let nearest = |f: f64| -> usize {
        (0..k)
            .min_by(|&a, &b| {
                (f - init[a].freq_hz)
                    .abs()
                    .total_cmp(&(f - init[b].freq_hz).abs())
            })
            .expect("at least one mode")
    };
    let owner: Vec<usize> = points.iter().map(|&i| nearest(freqs[i])).collect();
    // each mode's input level: its bins are weighed against it, so a fit in
    // the output's terms keeps the scale of one in H's
    let mut level = vec![0.0f64; k];
    for (&i, &r) in points.iter().zip(&owner) {
        level[r] = level[r].max(input(i).norm());
    }
    // each point weighted by the inverse of its mode's peak height (and its
    // input level), so a weak mode counts as much as a strong one
    let weights: Vec<f64> = owner
        .iter()
        .map(|&r| {
            let m = &init[r];
            let w = 2.0 * std::f64::consts::PI * m.freq_hz;
            let peak = (m.residue / (2.0 * m.damping_ratio * w * w)).abs();
            1.0 / (peak * level[r]).max(1e-300)
        })
        .collect();
    (level, weights)
}

/// Levenberg–Marquardt from `p` on the residual vector `residuals`, with a
/// central-difference Jacobian; stops when a step no longer lowers the cost.
fn levenberg_marquardt(
    mut p: DVector<f64>,
    residuals: impl Fn(&DVector<f64>) -> DVector<f64>,
) -> DVector<f64> {
    let mut lambda = 1e-3;
    let mut r = residuals(&p);
    let mut cost = r.norm_squared();
    for _ in 0..200 {
        let mut jac = DMatrix::zeros(r.len(), p.len());
        for c in 0..p.len() {
            let step = 1e-7 * p[c].abs().max(1e-3);
            let mut q = p.clone();
            q[c] += step;
            let rp = residuals(&q);
            q[c] -= 2.0 * step;
            let rm = residuals(&q);
            jac.set_column(c, &((rp - rm) / (2.0 * step)));
        }
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * &r;
        let mut improved = false;
        for _ in 0..20 {
            let mut a = jtj.clone();
            for d in 0..p.len() {
                a[(d, d)] += lambda * jtj[(d, d)].max(1e-12);
            }
            let Some(delta) = a.lu().solve(&(-&jtr)) else {
                lambda *= 10.0;
                continue;
            };
            let q = &p + &delta;
            let rq = residuals(&q);
            let cq = rq.norm_squared();
            if cq.is_finite() && cq < cost {
                let rel = (cost - cq) / cost.max(1e-300);
                p = q;
                r = rq;
                cost = cq;
                lambda = (lambda * 0.3).max(1e-12);
                improved = rel > 1e-14;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    p
}
