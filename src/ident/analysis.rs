//! The identification workflow behind `beamlab identify` and the sandbox's
//! Identify panel: a record in, the beam's modes out, each once, in order of
//! frequency, with the quality that says how far to trust it.
//!
//! The record is split where the hub stops. What follows is free decay and is
//! fitted as a sum of damped sinusoids (`sinusoids`), with the logarithmic
//! decrement of each mode beside it (`decay`). Where the hub moved, the
//! frequency response goes through the modal fit (`fit`) on the bins where
//! the input has energy: the whole record as one transient segment when it
//! ends at rest, Welch averaging with coherence when the hub moves to the
//! end. Modes found by several methods are merged and reported once with the
//! methods that found them; a mode that fails the quality test is left out
//! with the reason; a record with nothing above its noise floor is refused.

use rustfft::num_complex::Complex64;

use super::decay::{DecayFit, decay_fit};
use super::fit::{FittedMode, ModalFit, Ringing, candidate_modes, fit_modal, model_at};
use super::frf::{Frf, InputKind, h1};
use super::sinusoids::{SinusoidFit, fit_decay_modes};
use super::spectrum::{median, spectral_flatness};
use super::{IdentError, IdentifiedMode, LeftOut, MethodEstimate, format_rate};

/// A mode must stand this far above the noise floor to be reported (dB).
pub const MIN_SNR_DB: f64 = 20.0;

/// A frequency-response mode needs at least this R² of the modal fit over
/// its ±25 % band.
pub const MIN_FRF_R2: f64 = 0.8;

/// At most this many modes are searched for in one record.
const MAX_MODES_SEARCHED: usize = 8;

/// The most of the misfit near a candidate that may be left once it is
/// added, for it to count as a mode.
const MAX_MISFIT_LEFT: f64 = 0.5;

/// How many bins either side a bin's input level is compared with: wider
/// than the line spacing of a multisine an experimenter uses (a few bins of
/// the whole record), narrower than a resonance's reach.
const LOCAL_INPUT_BINS: usize = 8;

/// What the output column measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OutputKind {
    /// Deflection relative to the hub (m).
    #[default]
    Deflection,
    /// The measured point's absolute position (m); the hub is subtracted.
    Absolute,
    /// The measured point's absolute acceleration (m/s²), as an accelerometer
    /// on the beam reads it.
    Acceleration,
    /// A strain gauge (any units): frequencies and damping only.
    Strain,
}

impl OutputKind {
    /// The names the command line takes.
    pub const NAMES: &'static str = "deflection, absolute, acceleration or strain";

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "deflection" => Self::Deflection,
            "absolute" => Self::Absolute,
            "acceleration" => Self::Acceleration,
            "strain" => Self::Strain,
            _ => return None,
        })
    }
}

/// What to identify.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyOptions {
    /// Modes wanted: the lowest this many that pass the quality test.
    pub modes: usize,
    /// Frequency band (Hz); default from 3 cycles over the record to 98 % of Nyquist.
    pub band_hz: Option<(f64, f64)>,
    /// What the input column is.
    pub input_kind: InputKind,
    /// What the output column is.
    pub output_kind: OutputKind,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            modes: 2,
            band_hz: None,
            input_kind: InputKind::Position,
            output_kind: OutputKind::Deflection,
        }
    }
}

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

/// The free-decay part of an identification.
#[derive(Debug, Clone)]
pub struct DecayAnalysis {
    /// When the segment starts (s).
    pub t0_s: f64,
    /// Its sample rate (Hz).
    pub rate_hz: f64,
    /// Its samples (as analysed, after the output conversion).
    pub samples: Vec<f64>,
    /// The damped-sinusoid fit.
    pub fit: SinusoidFit,
    /// The decrement of the lowest accepted mode (peaks and envelope).
    pub decrement: Option<DecayFit>,
}

impl DecayAnalysis {
    /// (t s, value) of `values` (the samples or the fit), for figures.
    pub fn timed(&self, values: &[f64]) -> Vec<(f64, f64)> {
        values
            .iter()
            .enumerate()
            .map(|(i, v)| (self.t0_s + i as f64 / self.rate_hz, *v))
            .collect()
    }
}

/// Everything identified, for reports and figures.
#[derive(Debug, Clone)]
pub struct Identification {
    /// The accepted modes, lowest first, at most the number asked for.
    pub modes: Vec<IdentifiedMode>,
    /// Accepted modes above those (not asked for).
    pub more_modes: Vec<IdentifiedMode>,
    /// Candidates that failed the quality test, and why.
    pub left_out: Vec<LeftOut>,
    /// NRMSE of the fit the modes come from (the decay's, else the FRF's).
    pub nrmse: f64,
    /// The free-decay analysis, if the record has a free decay.
    pub decay: Option<DecayAnalysis>,
    /// The frequency-response analysis, if the hub moved.
    pub frf: Option<FrfAnalysis>,
    /// The band searched (Hz).
    pub band_hz: (f64, f64),
    /// Where the hub stops (s), if it moved.
    pub hub_stops_s: Option<f64>,
    /// Notes for the report (how the record was split and treated).
    pub notes: Vec<String>,
}

/// Below this SNR (dB), mode 1 is reported but called poor: a shaper
/// designed from it should be a deliberate choice.
pub const POOR_SNR_DB: f64 = 30.0;

/// Above this NRMSE the fit is called poor.
pub const POOR_NRMSE: f64 = 0.3;

impl Identification {
    /// Why the result should not be trusted without a look, if it should not:
    /// mode 1 barely above the noise, or a fit that leaves much unexplained.
    pub fn poor_reason(&self) -> Option<String> {
        let m = self.modes.first()?;
        if m.snr_db < POOR_SNR_DB {
            Some(format!(
                "mode 1 stands only {:.1} dB above the noise floor (under {POOR_SNR_DB} dB)",
                m.snr_db
            ))
        } else if self.nrmse > POOR_NRMSE {
            Some(format!(
                "the fit leaves {:.0} % of the record unexplained (NRMSE {:.2} > {POOR_NRMSE})",
                100.0 * self.nrmse * self.nrmse,
                self.nrmse
            ))
        } else {
            None
        }
    }
}

/// The index after which the hub rests, from its last tenth: if that tail
/// is still (its robust spread under 5 % of the hub's excursion), the last
/// sample more than six tail deviations (or 0.1 % of the excursion) from
/// the tail's level; if the tail still moves, the last sample (the hub moves
/// to the end). `None` when the hub never leaves its noise band: its
/// excursion within six deviations and its spectrum as flat as white noise
/// (a low-crest multisine has the same excursion, but not that flatness).
fn hub_stops(x: &[f64]) -> Option<usize> {
    let n = x.len();
    let tail = &x[n - (n / 10).max(8).min(n)..];
    let rest = median(tail.to_vec());
    let sigma = 1.4826 * median(tail.iter().map(|v| (v - rest).abs()).collect());
    let excursion = x.iter().fold(0.0f64, |m, v| m.max((v - rest).abs()));
    if excursion <= 1e-12 * rest.abs().max(1e-300)
        || (excursion <= 6.0 * sigma && spectral_flatness(x) > 0.3)
    {
        return None;
    }
    if sigma > 0.05 * excursion {
        return Some(n - 1);
    }
    let threshold = (6.0 * sigma).max(1e-3 * excursion);
    (0..n).rev().find(|&i| (x[i] - rest).abs() > threshold)
}

/// Runs the methods that apply to the record. `input` is the hub column, if
/// the record has one.
pub fn identify(
    t_s: &[f64],
    input: Option<&[f64]>,
    output: &[f64],
    rate_hz: f64,
    opts: &IdentifyOptions,
) -> Result<Identification, IdentError> {
    let n = output.len();
    if n < 32 {
        return Err(IdentError::TooShort(format!(
            "{n} samples; at least 32 are needed"
        )));
    }
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(IdentError::Record(format!(
            "sample rate {rate_hz} Hz: expected a positive rate"
        )));
    }
    if output.iter().any(|v| !v.is_finite())
        || input.is_some_and(|x| x.iter().any(|v| !v.is_finite()))
    {
        return Err(IdentError::Record(
            "the record holds a value that is not finite".into(),
        ));
    }
    let duration_s = n as f64 / rate_hz;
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
                    "band {lo}–{hi} Hz: its top is above the Nyquist frequency {} Hz of a record sampled at {} Hz",
                    format_rate(nyquist),
                    format_rate(rate_hz)
                )));
            }
            (lo, hi)
        }
        None => ((3.0 / duration_s).max(0.05), 0.98 * nyquist),
    };
    let (ymin, ymax) = output
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if ymax - ymin <= 1e-12 * ymax.abs().max(ymin.abs()) {
        return Err(IdentError::NoSignal(format!(
            "the output is constant ({ymin}) over all {n} samples"
        )));
    }
    let mut notes = Vec::new();
    // the output as the methods take it
    let y: Vec<f64> = match (opts.output_kind, input, opts.input_kind) {
        (OutputKind::Absolute, Some(x), InputKind::Position) => {
            output.iter().zip(x).map(|(a, h)| a - h).collect()
        }
        (OutputKind::Absolute, _, _) => {
            return Err(IdentError::Record(
                "an absolute output needs the hub position (--input COL --input-kind position) to subtract".into(),
            ));
        }
        _ => output.to_vec(),
    };
    let t0_s = t_s.first().copied().unwrap_or(0.0);
    let stop = input.and_then(hub_stops);
    if input.is_some() && stop.is_none() {
        notes.push("the hub stays at rest: the whole record is a free decay".into());
    }
    // free decay: from just after the hub stops (a few samples of margin)
    let margin = ((0.01 * rate_hz).ceil() as usize).max(2);
    let decay_start = stop.map_or(0, |s| (s + 1 + margin).min(n));
    let decay_len = n - decay_start;
    if stop.is_some() && decay_len > 0 {
        notes.push(format!(
            "the hub stops at {:.3} s: {:.3} s of free decay follow",
            t0_s + (decay_start - margin) as f64 / rate_hz,
            decay_len as f64 / rate_hz
        ));
    }
    let mut left_out = Vec::new();
    let mut candidates = Vec::new();
    let decay = analyse_decay(
        &y[decay_start..],
        t0_s + decay_start as f64 / rate_hz,
        rate_hz,
        band,
        &mut candidates,
        &mut left_out,
    );
    let mut nrmse = decay.as_ref().map_or(f64::NAN, |d| d.fit.nrmse);
    // the forced part: the frequency response where the input has energy
    let mut frf = None;
    if let (Some(_), Some(x)) = (stop, input) {
        let ends_at_rest = decay_len as f64 >= 0.1 * n as f64 && decay_len >= 32;
        notes.push(if ends_at_rest {
            "frequency response: the whole record as one transient segment, bins with input energy".into()
        } else {
            "frequency response: the whole record, bins with input energy; coherence from 8 Welch segments".into()
        });
        let resolution_hz = 1.0 / duration_s;
        if let Some(analysis) = analyse_frf(
            x,
            &y,
            rate_hz,
            opts,
            band,
            !ends_at_rest,
            resolution_hz,
            &mut candidates,
            &mut left_out,
        ) {
            if decay.is_none() {
                nrmse = analysis.nrmse;
            }
            frf = Some(analysis);
        }
    }
    let mut merged = merge(candidates, 1.0 / duration_s);
    // the NRMSE of the fit mode 1's values come from
    if let (Some(m), Some(f)) = (merged.first(), &frf)
        && m.method == "modal-fit"
    {
        nrmse = f.nrmse;
    }
    if merged.is_empty() {
        let strongest = left_out
            .first()
            .map(|l| {
                format!(
                    " (the strongest candidate, {:.4} Hz: {})",
                    l.freq_hz, l.reason
                )
            })
            .unwrap_or_default();
        return Err(IdentError::NoSignal(format!(
            "no resonance stands {MIN_SNR_DB} dB above the noise floor between {:.3} and {:.3} Hz in {n} samples at {} Hz{strongest}",
            band.0,
            band.1,
            format_rate(rate_hz)
        )));
    }
    let k = opts.modes.max(1).min(merged.len());
    let more_modes = merged.split_off(k);
    Ok(Identification {
        modes: merged,
        more_modes,
        left_out,
        nrmse,
        decay,
        frf,
        band_hz: band,
        hub_stops_s: stop.map(|s| t0_s + s as f64 / rate_hz),
        notes,
    })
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

/// Why a candidate with this SNR is not reported, if it is not.
fn snr_failure(snr_db: f64) -> Option<String> {
    (snr_db < MIN_SNR_DB).then(|| format!("SNR {snr_db:.1} dB, below the {MIN_SNR_DB} dB needed"))
}

/// The free decay `seg` (from `t0_s`): the damped-sinusoid fit, each mode
/// that passes the quality test with its decrement beside it pushed to
/// `candidates`, the others to `left_out`. `None` when the segment is too
/// short or holds nothing above its floor.
fn analyse_decay(
    seg: &[f64],
    t0_s: f64,
    rate_hz: f64,
    band: (f64, f64),
    candidates: &mut Vec<IdentifiedMode>,
    left_out: &mut Vec<LeftOut>,
) -> Option<DecayAnalysis> {
    // at least three cycles of the lowest mode within the segment
    let band = (band.0.max(3.0 * rate_hz / seg.len().max(1) as f64), band.1);
    if seg.len() < 32 || band.1 <= band.0 {
        return None;
    }
    let fit = fit_decay_modes(seg, rate_hz, band, MAX_MODES_SEARCHED)?;
    let mut decrement = None;
    for c in &fit.components {
        let failure = if !(c.freq_hz >= band.0 && c.freq_hz <= band.1) {
            Some(format!("outside the band {:.3}–{:.3} Hz", band.0, band.1))
        } else if !(c.damping_ratio > 0.0 && c.damping_ratio < 0.5) {
            Some(format!(
                "does not decay like a mode (ζ = {:.4})",
                c.damping_ratio
            ))
        } else {
            snr_failure(c.snr_db)
        };
        if let Some(reason) = failure {
            left_out.push(LeftOut {
                freq_hz: c.freq_hz,
                method: "damped-sinusoids",
                reason,
            });
            continue;
        }
        let mut m = IdentifiedMode::new(c.freq_hz, c.damping_ratio, "damped-sinusoids");
        m.snr_db = c.snr_db;
        m.r2 = Some(fit.r2);
        // the decrement beside it, on the same segment, where it is clean
        if let Ok(d) = decay_fit(t0_s, rate_hz, seg, Some(c.freq_hz), 400)
            && d.quality > 0.95
            && (d.freq_hz / c.freq_hz - 1.0).abs() < 0.02
        {
            m.estimates.push(MethodEstimate {
                method: "log-decrement",
                freq_hz: d.freq_hz,
                damping_ratio: d.damping_ratio,
            });
            m.methods.push("log-decrement");
            decrement.get_or_insert(d);
        }
        candidates.push(m);
    }
    Some(DecayAnalysis {
        t0_s,
        rate_hz,
        samples: seg.to_vec(),
        fit,
        decrement,
    })
}

/// The frequency response of the whole record, its modal fit on the bins
/// where the input has energy, each mode that
/// passes the quality test pushed to `candidates`, the others to
/// `left_out`. `averaged`: the hub moves to the end,
/// so Welch segments give a coherence.
#[allow(clippy::too_many_arguments)]
fn analyse_frf(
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
    // H from the whole record (the resolution a lightly damped mode needs)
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
    let keep: Vec<bool> = frf
        .freqs_hz
        .iter()
        .zip(frf.input_level.iter().zip(&local))
        .map(|(f, (l, near))| in_band(*f) && *l >= 1e-2 * top && *l >= 0.1 * near)
        .collect();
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

/// One mode per frequency: candidates within max(`resolution_hz`, 1 %) of
/// each other are one mode, its values from the preferred method, numbered
/// from 1 in frequency order.
fn merge(mut candidates: Vec<IdentifiedMode>, resolution_hz: f64) -> Vec<IdentifiedMode> {
    candidates.sort_by(|a, b| a.freq_hz.total_cmp(&b.freq_hz));
    let mut merged: Vec<IdentifiedMode> = Vec::new();
    for m in candidates {
        match merged.last_mut() {
            Some(last)
                if (m.freq_hz - last.freq_hz).abs() <= resolution_hz.max(0.01 * last.freq_hz) =>
            {
                if rank(&m) < rank(last) {
                    let other = std::mem::replace(last, m);
                    last.absorb(other);
                } else {
                    last.absorb(m);
                }
            }
            _ => merged.push(m),
        }
    }
    for (i, m) in merged.iter_mut().enumerate() {
        m.mode = i + 1;
    }
    merged
}

/// Which estimate's values are used when several methods found a mode: a
/// sound one (SNR ≥ [`POOR_SNR_DB`], R² ≥ [`MIN_FRF_R2`]) before a poor one;
/// among equals, the fit of the free decay (where the beam is unforced and
/// the input's noise plays no part), then the modal fit of the response.
/// (The SNRs of the two methods are not on one scale, so past soundness
/// they do not decide.)
fn rank(m: &IdentifiedMode) -> (bool, usize) {
    let sound = m.snr_db >= POOR_SNR_DB && m.r2.is_none_or(|r2| r2 >= MIN_FRF_R2);
    (!sound, preference(m.method))
}

/// The methods in their order of preference.
fn preference(method: &str) -> usize {
    match method {
        "damped-sinusoids" => 0,
        "modal-fit" => 1,
        _ => 2,
    }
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
