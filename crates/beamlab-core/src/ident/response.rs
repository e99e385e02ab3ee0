//! The forced part of a record: its frequency response (the whole record as
//! one transient, with Welch coherence when the hub moves to the end) fitted
//! by the modal model on the bins where the input has energy, in the output's
//! terms with the ringing the record cut off (`fit`), candidates added one
//! at a time and kept only if the joint fit passes the quality test for every
//! mode and the candidate explains most of the misfit near it.

use rustfft::num_complex::Complex64;

use super::fit::{FittedMode, ModalFit, Ringing, candidate_modes, fit_modal, model_at};
use super::frf::{Frf, InputKind, h1};
use super::options::{IdentifyOptions, MAX_MODES_SEARCHED, MIN_FRF_R2, OutputKind, snr_failure};
use super::spectrum::median;
use super::{IdentifiedMode, LeftOut};

/// The most of the misfit near a candidate that may be left once it is
/// added, for it to count as a mode.
const MAX_MISFIT_LEFT: f64 = 0.5;

/// How many bins either side a bin's input level is compared with: wider
/// than the line spacing of a multisine an experimenter uses (a few bins of
/// the whole record), narrower than a resonance's reach.
const LOCAL_INPUT_BINS: usize = 8;

/// The frequency-response part of an identification.
#[derive(Debug, Clone)]
pub struct FrfAnalysis {
    /// The estimate (deflection per hub acceleration).
    pub frf: Frf,
    /// The modal fit that passed (modes, constant, the cut-off ringing).
    pub model: ModalFit,
    /// Which bins were fitted (in the band, with input energy).
    pub keep: Vec<bool>,
    /// Whether the coherence comes from Welch averages (the hub moves to
    /// the end); else the record is one transient and has none.
    pub averaged: bool,
    /// NRMSE of the modal fit over the fitted bins.
    pub nrmse: f64,
}

impl FrfAnalysis {
    /// The H the fit predicts at bin `i` (ω = `w` rad/s): the modal model
    /// plus the ringing the record cut off, as this bin's input sees it.
    fn predicted(&self, i: usize, w: f64) -> Complex64 {
        predicted_h(&self.model, &self.frf, i, w)
    }

    /// (f Hz, measured H, fitted H, coherence) on the fitted bins, for
    /// figures: the measured H less the fitted ringing the record cut off
    /// (which is not the beam's response to its input), against the modal
    /// model alone.
    pub fn points(&self) -> Vec<(f64, Complex64, Complex64, f64)> {
        (0..self.frf.freqs_hz.len())
            .filter(|&i| self.keep[i])
            .map(|i| {
                let f = self.frf.freqs_hz[i];
                let w = 2.0 * std::f64::consts::PI * f;
                let modal = model_at(&self.model.modes, self.model.constant, w);
                let ringing = self.predicted(i, w) - modal;
                (f, self.frf.h[i] - ringing, modal, self.frf.coherence[i])
            })
            .collect()
    }

    /// (f Hz, measured |H|, fitted |H|) on the fitted bins, for figures.
    pub fn magnitude_points(&self) -> Vec<(f64, f64, f64)> {
        self.points()
            .into_iter()
            .map(|(f, h, fit, _)| (f, h.norm(), fit.norm()))
            .collect()
    }
}

/// A modal fit of the response with its quality per mode (SNR dB, R²,
/// coherence) and its NRMSE.
struct QualifiedFit {
    model: ModalFit,
    quality: Vec<(f64, f64, f64)>,
    nrmse: f64,
}

/// Σ |A|²·|H − Ĥ|² over the kept bins within ±25 % of `f_hz`, the misfit
/// in the output's terms near a frequency (Ĥ = 0 without a model).
fn region_misfit(frf: &Frf, model: Option<&ModalFit>, keep: &[bool], f_hz: f64) -> f64 {
    (0..frf.freqs_hz.len())
        .filter(|&i| keep[i] && (frf.freqs_hz[i] - f_hz).abs() <= 0.25 * f_hz)
        .map(|i| {
            let w = 2.0 * std::f64::consts::PI * frf.freqs_hz[i];
            let h = model.map_or(Complex64::new(0.0, 0.0), |m| predicted_h(m, frf, i, w));
            let a = frf.input_accel.get(i).map_or(1.0, |a| a.norm_sqr());
            a * (frf.h[i] - h).norm_sqr()
        })
        .sum()
}

/// The H a modal fit predicts at bin `i` of `frf` (ω = `w` rad/s).
fn predicted_h(model: &ModalFit, frf: &Frf, i: usize, w: f64) -> Complex64 {
    let h = model_at(&model.modes, model.constant, w);
    match frf.input_accel.get(i) {
        Some(a) if a.norm() > 0.0 => h + model.ringing_at(w) / a,
        _ => h,
    }
}

/// Why a mode of the modal fit is not reported, if it is not: narrower than
/// the record resolves, below the SNR, or poorly fitted near its peak.
fn frf_failure(m: &FittedMode, snr_db: f64, r2: f64, resolution_hz: f64) -> Option<String> {
    let width_hz = 2.0 * m.damping_ratio * m.freq_hz;
    if width_hz < resolution_hz {
        Some(format!(
            "its half-power width {width_hz:.4} Hz is narrower than the response's resolution {resolution_hz:.4} Hz: a spike, not a resolved mode"
        ))
    } else if let Some(reason) = snr_failure(snr_db) {
        Some(reason)
    } else if r2 < MIN_FRF_R2 {
        Some(format!(
            "the modal fit explains {:.0} % of the response near it, below {:.0} %",
            100.0 * r2,
            100.0 * MIN_FRF_R2
        ))
    } else {
        None
    }
}

/// The frequency response of the whole record, its modal fit on the bins
/// where the input has energy, each mode that
/// passes the quality test pushed to `candidates`, the others to
/// `left_out`. `averaged`: the hub moves to the end,
/// so Welch segments give a coherence.
#[allow(clippy::too_many_arguments)]
pub(super) fn analyse_frf(
    x: &[f64],
    y: &[f64],
    rate_hz: f64,
    opts: &IdentifyOptions,
    band: (f64, f64),
    averaged: bool,
    resolution_hz: f64,
    candidates: &mut Vec<IdentifiedMode>,
    left_out: &mut Vec<LeftOut>,
) -> Option<FrfAnalysis> {
    let frf = response_of(x, y, rate_hz, opts, averaged)?;
    let keep = bins_with_input(&frf, band);
    // forward selection: the candidates in order of prominence, each kept
    // only if the joint fit with it passes the quality test for every mode,
    // so a ripple or a spike beside a mode never becomes one
    let ringing = (!frf.input_accel.is_empty()).then(|| Ringing {
        input: &frf.input_accel,
        duration_s: frf.duration_s,
    });
    let mut best: Option<QualifiedFit> = None;
    for candidate in candidate_modes(&frf.freqs_hz, &frf.h, &keep, MAX_MODES_SEARCHED) {
        let mut init = best
            .as_ref()
            .map_or_else(Vec::new, |b| b.model.modes.clone());
        init.push(candidate);
        let Ok(model) = fit_modal(&frf.freqs_hz, &frf.h, &keep, &init, ringing.as_ref()) else {
            continue;
        };
        let (quality, nrmse) = frf_quality(&frf, opts.input_kind, &model, &keep);
        // what the fit without the candidate left unexplained near it, and
        // what the fit with it leaves: a mode explains most of its
        // neighbourhood, a ripple beside a mode (or the noise) next to nothing
        let before = region_misfit(
            &frf,
            best.as_ref().map(|b| &b.model),
            &keep,
            candidate.freq_hz,
        );
        let after = region_misfit(&frf, Some(&model), &keep, candidate.freq_hz);
        let failure = (model.modes.len() < init.len())
            .then(|| "the joint fit pushed it out of the band".to_string())
            .or_else(|| {
                (after > MAX_MISFIT_LEFT * before).then(|| {
                    format!(
                        "adding it explains only {:.0} % of the misfit near it (a mode explains over {:.0} %)",
                        100.0 * (1.0 - after / before.max(1e-300)).max(0.0),
                        100.0 * (1.0 - MAX_MISFIT_LEFT)
                    )
                })
            })
            .or_else(|| {
                model
                    .modes
                    .iter()
                    .zip(&quality)
                    .find_map(|(m, &(snr_db, r2, _))| frf_failure(m, snr_db, r2, resolution_hz))
            });
        match failure {
            Some(reason) => left_out.push(LeftOut {
                freq_hz: candidate.freq_hz,
                method: "modal-fit",
                reason,
            }),
            None => {
                best = Some(QualifiedFit {
                    model,
                    quality,
                    nrmse,
                })
            }
        }
    }
    let QualifiedFit {
        model,
        quality,
        nrmse,
    } = best?;
    for (m, (snr_db, r2, coherence)) in model.modes.iter().zip(quality) {
        let mut im = IdentifiedMode::new(m.freq_hz, m.damping_ratio, "modal-fit");
        im.snr_db = snr_db;
        im.r2 = Some(r2);
        im.coherence = averaged.then_some(coherence);
        candidates.push(im);
    }
    Some(FrfAnalysis {
        frf,
        model,
        keep,
        averaged,
        nrmse,
    })
}

/// The frequency response H₁ from the whole record (the resolution a
/// lightly damped mode needs), with the coherence of 8 Welch segments when
/// `averaged`; an absolute acceleration's taken back to a deflection's.
fn response_of(
    x: &[f64],
    y: &[f64],
    rate_hz: f64,
    opts: &IdentifyOptions,
    averaged: bool,
) -> Option<Frf> {
    let mut frf = h1(x, y, rate_hz, opts.input_kind, 1).ok()?;
    if averaged {
        let welch = h1(x, y, rate_hz, opts.input_kind, 8).ok()?;
        frf.coherence = frf
            .freqs_hz
            .iter()
            .map(|f| interpolate(&welch.freqs_hz, &welch.coherence, *f))
            .collect();
    }
    if opts.output_kind == OutputKind::Acceleration {
        // absolute acceleration over hub acceleration is 1 − ω² H
        for (h, f) in frf.h.iter_mut().zip(&frf.freqs_hz) {
            let w = 2.0 * std::f64::consts::PI * f;
            *h = if w > 0.0 {
                (*h - 1.0) / (-w * w)
            } else {
                Complex64::new(0.0, 0.0)
            };
        }
    }
    Some(frf)
}

/// The bins the fit uses: in `band`, with input power above a floor 40 dB
/// under its peak, and within 20 dB of the strongest bin near it.
fn bins_with_input(frf: &Frf, band: (f64, f64)) -> Vec<bool> {
    let in_band = |f: f64| f >= band.0 && f <= band.1;
    let top = frf
        .freqs_hz
        .iter()
        .zip(&frf.input_level)
        .filter(|(f, _)| in_band(**f))
        .map(|(_, l)| *l)
        .fold(0.0, f64::max);
    // input power above a floor 40 dB under its peak, and within 20 dB of
    // the strongest bin near it: between a multisine's lines (or in a move's
    // spectral notches) the input is leakage, and the response there is the
    // record's unfinished ringing divided by almost nothing. The Welch
    // coherence is not a mask: its short segments smear a lightly damped
    // resonance and pull the coherence down exactly there
    let local = local_max(&frf.input_level, LOCAL_INPUT_BINS);
    frf.freqs_hz
        .iter()
        .zip(frf.input_level.iter().zip(&local))
        .map(|(f, (l, near))| in_band(*f) && *l >= 1e-2 * top && *l >= 0.1 * near)
        .collect()
}

/// The largest value within `half_width` places of each place.
fn local_max(values: &[f64], half_width: usize) -> Vec<f64> {
    (0..values.len())
        .map(|i| {
            let lo = i.saturating_sub(half_width);
            let hi = (i + half_width + 1).min(values.len());
            values[lo..hi].iter().copied().fold(0.0, f64::max)
        })
        .collect()
}

/// Linear interpolation of (xs, ys) at x (xs increasing, uniform).
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let dx = xs[1] - xs[0];
    let u = ((x - xs[0]) / dx).clamp(0.0, (xs.len() - 1) as f64);
    let i = (u.floor() as usize).min(xs.len() - 2);
    let w = u - i as f64;
    ys[i] * (1.0 - w) + ys[i + 1] * w
}

/// Per fitted mode: SNR (the mode's own fitted peak over the median misfit
/// on the kept bins, dB), R² of the fit over the kept bins within ±25 % of the mode, and
/// the coherence at the peak bin; and the fit's NRMSE over all kept bins,
/// in the output's terms.
fn frf_quality(
    frf: &Frf,
    input_kind: InputKind,
    fit: &ModalFit,
    keep: &[bool],
) -> (Vec<(f64, f64, f64)>, f64) {
    let modes = &fit.modes;
    let model_i = |i: usize| predicted_h(fit, frf, i, 2.0 * std::f64::consts::PI * frf.freqs_hz[i]);
    let kept: Vec<usize> = (0..frf.freqs_hz.len()).filter(|&i| keep[i]).collect();
    let misfit: Vec<f64> = kept
        .iter()
        .map(|&i| (frf.h[i] - model_i(i)).norm())
        .collect();
    let floor = median(misfit.clone()).max(1e-300);
    // in the output's terms, ‖Y − Ĥ X‖ / ‖Y‖ over the kept bins: a bin where
    // the input is weak (H noisy) weighs as little as it says
    let weight = |i: usize| {
        let a = match input_kind {
            // the level is of the position: the acceleration is ω² larger
            InputKind::Position => (2.0 * std::f64::consts::PI * frf.freqs_hz[i]).powi(2),
            InputKind::Acceleration => 1.0,
        } * frf.input_level[i];
        a * a
    };
    let spread: f64 = kept.iter().map(|&i| weight(i) * frf.h[i].norm_sqr()).sum();
    let error: f64 = kept
        .iter()
        .zip(&misfit)
        .map(|(&i, m)| weight(i) * m * m)
        .sum();
    let nrmse = (error / spread.max(1e-300)).sqrt();
    let per_mode = modes
        .iter()
        .map(|m| {
            let near: Vec<usize> = kept
                .iter()
                .copied()
                .filter(|&i| (frf.freqs_hz[i] - m.freq_hz).abs() <= 0.25 * m.freq_hz)
                .collect();
            let mean = near.iter().map(|&i| frf.h[i]).sum::<Complex64>() / near.len().max(1) as f64;
            let tot: f64 = near.iter().map(|&i| (frf.h[i] - mean).norm_sqr()).sum();
            let res: f64 = near
                .iter()
                .map(|&i| (frf.h[i] - model_i(i)).norm_sqr())
                .sum();
            let r2 = if tot > 0.0 { 1.0 - res / tot } else { 0.0 };
            // the mode's own peak |R| / (2ζω²), not the sum at its frequency,
            // where a neighbour's skirt would lend it height
            let w = 2.0 * std::f64::consts::PI * m.freq_hz;
            let own_peak = (m.residue / (2.0 * m.damping_ratio * w * w)).abs();
            let snr = 20.0 * (own_peak / floor).log10();
            let peak = near
                .iter()
                .copied()
                .min_by(|&a, &b| {
                    (frf.freqs_hz[a] - m.freq_hz)
                        .abs()
                        .total_cmp(&(frf.freqs_hz[b] - m.freq_hz).abs())
                })
                .map_or(0.0, |i| frf.coherence[i]);
            (snr, r2, peak)
        })
        .collect();
    (per_mode, nrmse)
}
