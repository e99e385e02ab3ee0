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

use super::decay::{DecayFit, decay_fit};
use super::frf::InputKind;
use super::merge::merge;
pub use super::options::{
    IdentifyOptions, MIN_FRF_R2, MIN_SNR_DB, OutputKind, POOR_NRMSE, POOR_SNR_DB,
};
use super::options::{MAX_MODES_SEARCHED, snr_failure};
pub use super::response::FrfAnalysis;
use super::response::analyse_frf;
use super::sinusoids::{SinusoidFit, fit_decay_modes};
use super::spectrum::{median, spectral_flatness};
use super::{IdentError, IdentifiedMode, LeftOut, MethodEstimate, format_rate};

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
    /// Undamped lines (mains hum, a fan): interference, never modes.
    pub lines: Vec<super::lines::Line>,
    /// Notes for the report (how the record was split and treated).
    pub notes: Vec<String>,
}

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
    let band = check_record(input, output, rate_hz, opts)?;
    let duration_s = n as f64 / rate_hz;
    let mut notes = Vec::new();
    let y = output_for_methods(input, output, opts)?;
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
    let mut lines = Vec::new();
    let decay = analyse_decay(
        &y[decay_start..],
        t0_s + decay_start as f64 / rate_hz,
        rate_hz,
        band,
        &mut candidates,
        (&mut left_out, &mut lines),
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
        return Err(no_resonance(&left_out, band, n, rate_hz));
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
        lines,
        notes,
    })
}

/// The output as the methods take it: relative to the hub where it is
/// absolute (which needs the hub's position), else as it is.
fn output_for_methods(
    input: Option<&[f64]>,
    output: &[f64],
    opts: &IdentifyOptions,
) -> Result<Vec<f64>, IdentError> {
    Ok(match (opts.output_kind, input, opts.input_kind) {
        (OutputKind::Absolute, Some(x), InputKind::Position) => {
            output.iter().zip(x).map(|(a, h)| a - h).collect()
        }
        (OutputKind::Absolute, _, _) => {
            return Err(crate::setting::Refusal::all(
                "an absolute output needs the hub's position to subtract, and the record has none",
                "name the hub column and say it is a position",
                &[
                    crate::setting::Ask {
                        setting: "input",
                        value: "COL",
                    },
                    crate::setting::Ask {
                        setting: "input_kind",
                        value: "position",
                    },
                ],
            )
            .into());
        }
        _ => output.to_vec(),
    })
}

/// Refuses a record the methods cannot take (too short, a bad rate, a
/// value not finite, a band outside (0, Nyquist], a constant output), and
/// gives the band to search (the one asked for, else from three cycles
/// over the record to just under Nyquist).
fn check_record(
    input: Option<&[f64]>,
    output: &[f64],
    rate_hz: f64,
    opts: &IdentifyOptions,
) -> Result<(f64, f64), IdentError> {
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
    Ok(band)
}

/// Why nothing was identified: no resonance above the noise floor in the
/// band, with the strongest candidate left out and why.
fn no_resonance(left_out: &[LeftOut], band: (f64, f64), n: usize, rate_hz: f64) -> IdentError {
    let strongest = left_out
        .first()
        .map(|l| {
            format!(
                " (the strongest candidate, {:.4} Hz: {})",
                l.freq_hz, l.reason
            )
        })
        .unwrap_or_default();
    IdentError::NoSignal(format!(
        "no resonance stands {MIN_SNR_DB} dB above the noise floor between {:.3} and {:.3} Hz in {n} samples at {} Hz{strongest}",
        band.0,
        band.1,
        format_rate(rate_hz)
    ))
}

/// The free decay `seg` (from `t0_s`): the damped-sinusoid fit, each mode
/// that passes the quality test with its decrement beside it pushed to
/// `candidates`, the others to `left_out`, an undamped line to `lines`. `None` when the segment is too
/// short or holds nothing above its floor.
fn analyse_decay(
    seg: &[f64],
    t0_s: f64,
    rate_hz: f64,
    band: (f64, f64),
    candidates: &mut Vec<IdentifiedMode>,
    (left_out, lines): (&mut Vec<LeftOut>, &mut Vec<super::lines::Line>),
) -> Option<DecayAnalysis> {
    // at least three cycles of the lowest mode within the segment
    let band = (band.0.max(3.0 * rate_hz / seg.len().max(1) as f64), band.1);
    if seg.len() < 32 || band.1 <= band.0 {
        return None;
    }
    let fit = fit_decay_modes(seg, rate_hz, band, MAX_MODES_SEARCHED)?;
    let mut decrement = None;
    for c in &fit.components {
        // an undamped line (mains hum, a fan) in the band, above the noise
        let in_band = c.freq_hz >= band.0 && c.freq_hz <= band.1;
        if in_band
            && snr_failure(c.snr_db).is_none()
            && let Some(line) =
                super::lines::as_line(seg, rate_hz, c.freq_hz, c.damping_ratio.abs())
        {
            lines.push(line);
            continue;
        }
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
