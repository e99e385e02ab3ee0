//! Faults real sensors add to a record, found and repaired before the
//! methods see it, each said with its time span:
//!
//! - saturation: a sensor driven past its range writes flat tops at the
//!   range, peak after peak; one that saturates before its converter
//!   writes noisy tops, which are not flat but pile up at the record's
//!   extremes, each far wider than a free crest would be there. The
//!   clipped part is left out: the record is used from after the last
//!   clipped sample (a pluck too hard for the sensor saturates only its
//!   first cycles), or, where clipping is spread through it, only its
//!   longest clean stretch.
//! - a re-zeroed sensor: a step in the offset mid-record. The mean over two
//!   periods of the strongest oscillation cancels the oscillation and keeps
//!   the step; a jump there well above its own noise is a step, and the
//!   record after it is shifted back.

use super::spectrum::median;

/// At least this many separate peaks flat at the record's extreme make
/// saturation: a decay's own largest peak (or two, with a coarse
/// quantiser) reaches its extreme once; a rail is met cycle after cycle.
const MIN_CLIPPED_PEAKS: usize = 4;

/// Samples within this fraction of the range of the extreme are at it.
const AT_EXTREME: f64 = 1e-9;

/// A span of the record, in samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    /// First sample.
    pub from: usize,
    /// One past the last.
    pub to: usize,
}

/// What saturation left: the samples to keep and what was found, in words.
#[derive(Debug, Clone, PartialEq)]
pub struct Clipping {
    /// The clean part kept.
    pub kept: Span,
    /// What was found and done, with its times.
    pub said: String,
}

/// The flat runs (of two samples or more) at `y`'s maximum and minimum.
fn flat_runs_at_extremes(y: &[f64]) -> Vec<Span> {
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let tol = AT_EXTREME * (hi - lo).max(f64::MIN_POSITIVE);
    let mut runs = Vec::new();
    for rail in [hi, lo] {
        let mut k = 0;
        while k < y.len() {
            if (y[k] - rail).abs() <= tol {
                let start = k;
                while k < y.len() && (y[k] - rail).abs() <= tol {
                    k += 1;
                }
                if k - start >= 2 {
                    runs.push(Span { from: start, to: k });
                }
            } else {
                k += 1;
            }
        }
    }
    runs.sort_by_key(|r| r.from);
    runs
}

/// A channel spanning fewer quantiser steps than this is noise on a
/// coarse converter (gravity's axis in 1 mg steps), whose extremes repeat
/// by chance: never taken for saturation.
const MIN_LEVELS: f64 = 32.0;

/// How many of its quantiser's steps `y` spans: its range over the least
/// gap between two of its distinct values.
fn levels(y: &[f64]) -> f64 {
    let mut v: Vec<f64> = y.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    let step = v
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    match (v.first(), v.last()) {
        (Some(lo), Some(hi)) if step.is_finite() && step > 0.0 => (hi - lo) / step,
        _ => 0.0,
    }
}

/// A sample this many noise deviations from the extreme is piled at it.
const PILE_SIGMAS: f64 = 3.0;

/// A swing this many noise deviations from the record's middle, at
/// least, can pile at a rail: a channel of noise alone never does.
const PILE_MIN_SWING: f64 = 30.0;

/// A visit to the extreme this many times as long as the free crest of
/// the record's largest swing stays there is a clipped top.
const PILE_OVER_CREST: f64 = 3.0;

/// The noise's deviation in `y`: from its second differences (which a
/// signal slow against the sampling hardly has), by their median.
fn noise_sigma(y: &[f64]) -> f64 {
    let d2: Vec<f64> = y
        .windows(3)
        .map(|w| (w[0] - 2.0 * w[1] + w[2]).abs())
        .collect();
    // a second difference of white noise has 6σ² of variance
    1.4826 * median(d2) / 6f64.sqrt()
}

/// The noisy tops piled at `y`'s maximum and minimum: the runs of samples
/// within `PILE_SIGMAS` of the noise (or 1 % of the range) from an
/// extreme, gaps of a noise dip closed. Saturation is `MIN_CLIPPED_PEAKS`
/// of them at least `PILE_OVER_CREST` times as long as a free crest of
/// the largest swing is in that band; then every visit to the band is a
/// clipped top (as the swing decays to the range, its tops shorten to
/// nothing). None piled: empty.
fn piled_tops(y: &[f64]) -> Vec<Span> {
    let n = y.len();
    let Some(period) = dominant_period(y) else {
        return Vec::new();
    };
    let centre = median(y.to_vec());
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let sigma = noise_sigma(y);
    let band = (PILE_SIGMAS * sigma).max(0.01 * (hi - lo));
    // gaps shorter than a twentieth of a period are the noise's dips
    let gap = ((period / 20.0).round() as usize).max(2);
    let mut tops = Vec::new();
    for (rail, sign) in [(hi, 1.0), (lo, -1.0)] {
        let swing = sign * (rail - centre);
        // a channel of noise alone (gravity's axis) piles at nothing
        if swing <= band || swing < PILE_MIN_SWING * sigma {
            continue;
        }
        // how long a free crest of this swing stays within the band
        let crest = period / std::f64::consts::PI * (1.0 - band / swing).acos();
        let long = (PILE_OVER_CREST * crest).max(4.0) as usize;
        let at = |k: usize| sign * (y[k] - rail) >= -band;
        let mut k = 0;
        while k < n {
            if !at(k) {
                k += 1;
                continue;
            }
            let (from, mut last) = (k, k);
            while k < n && k <= last + gap {
                if at(k) {
                    last = k;
                }
                k += 1;
            }
            tops.push((Span { from, to: last + 1 }, last + 1 - from >= long));
        }
    }
    if tops.iter().filter(|t| t.1).count() < MIN_CLIPPED_PEAKS {
        return Vec::new();
    }
    let mut spans: Vec<Span> = tops.into_iter().map(|t| t.0).collect();
    spans.sort_by_key(|r| r.from);
    spans
}

/// Saturation in any of `channels` (names and samples), with the part of
/// the record to keep; None when nothing is clipped. Noisy tops are looked
/// for only in a free decay (`free`: no hub column), where a long stay at
/// the extreme has no motion to explain it.
pub fn clipping(
    channels: &[(String, Vec<f64>)],
    t0_s: f64,
    rate_hz: f64,
    free: bool,
) -> Option<Clipping> {
    let n = channels.first()?.1.len();
    let mut clipped: Vec<(Span, &str)> = Vec::new();
    let mut noisy = false;
    for (name, y) in channels {
        if levels(y) < MIN_LEVELS {
            continue;
        }
        let mut runs = flat_runs_at_extremes(y);
        if runs.len() < MIN_CLIPPED_PEAKS && free {
            // not flat: a sensor that saturates before its converter
            runs = piled_tops(y);
            noisy |= runs.len() >= MIN_CLIPPED_PEAKS;
        }
        if runs.len() >= MIN_CLIPPED_PEAKS {
            clipped.extend(runs.into_iter().map(|r| (r, name.as_str())));
        }
    }
    if clipped.is_empty() {
        return None;
    }
    clipped.sort_by_key(|(r, _)| r.from);
    let count: usize = clipped.iter().map(|(r, _)| r.to - r.from).sum();
    let mut names: Vec<&str> = clipped.iter().map(|c| c.1).collect();
    names.sort_unstable();
    names.dedup();
    // the longest stretch between clipped runs
    let mut best = Span { from: 0, to: 0 };
    let mut start = 0;
    for (r, _) in clipped.iter().chain([(Span { from: n, to: n }, "")].iter()) {
        if r.from > start && r.from - start > best.to - best.from {
            best = Span {
                from: start,
                to: r.from,
            };
        }
        start = start.max(r.to);
    }
    // a margin of two samples either side of the rails
    let kept = Span {
        from: if best.from > 0 {
            (best.from + 2).min(best.to)
        } else {
            0
        },
        to: if best.to < n {
            best.to.saturating_sub(2).max(best.from)
        } else {
            n
        },
    };
    let at = |k: usize| t0_s + k as f64 / rate_hz;
    let first = clipped[0].0.from;
    let last = clipped.iter().map(|c| c.0.to).max().unwrap_or(n);
    Some(Clipping {
        kept,
        said: format!(
            "saturation: {count} samples {} at the sensor's range in {} between {:.3} and {:.3} s ({} {} tops); the record is used from {:.3} to {:.3} s",
            if noisy {
                "piled (noisy, not flat)"
            } else {
                "flat"
            },
            names.join(", "),
            at(first),
            at(last.saturating_sub(1)),
            clipped.len(),
            if noisy { "piled" } else { "flat" },
            at(kept.from),
            at(kept.to.saturating_sub(1))
        ),
    })
}

/// The period of `y`'s strongest oscillation (samples), from the peak of
/// its spectrum above three cycles over the record.
fn dominant_period(y: &[f64]) -> Option<f64> {
    let n = y.len();
    if n < 64 {
        return None;
    }
    let (freqs, mag) = super::spectrum::magnitude_spectrum(y, 1.0, 1);
    let lo = 3.0 / n as f64;
    let (k, _) = freqs
        .iter()
        .zip(&mag)
        .enumerate()
        .filter(|(_, (f, _))| **f > lo)
        .max_by(|a, b| a.1.1.total_cmp(b.1.1))?;
    Some(1.0 / freqs[k])
}

/// Removes steps of the offset from `y` (a sensor re-zeroed mid-record),
/// a free decay (with a hub, a step is the beam's own quasi-static
/// deflection): each one's time and size in words. At most three.
pub fn offset_steps(y: &mut [f64], t0_s: f64, rate_hz: f64, unit: &str) -> Vec<String> {
    let mut said = Vec::new();
    let Some(period) = dominant_period(y) else {
        return said;
    };
    let w = ((2.0 * period).round() as usize).max(4);
    let n = y.len();
    if n < 6 * w {
        return said;
    }
    for _ in 0..3 {
        // prefix sums: the mean over any window in one subtraction
        let mut cum = vec![0.0; n + 1];
        for i in 0..n {
            cum[i + 1] = cum[i] + y[i];
        }
        let mean = |a: usize, b: usize| (cum[b] - cum[a]) / (b - a) as f64;
        // the jump between the windows before and after each sample
        let d: Vec<f64> = (w..=n - w)
            .map(|k| mean(k, k + w) - mean(k - w, k))
            .collect();
        let abs: Vec<f64> = d.iter().map(|v| v.abs()).collect();
        let floor = 1.4826 * median(abs.clone());
        let (j, &peak) = match abs.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) {
            Some(p) => p,
            None => break,
        };
        // a step stands far above the windows' own wander, and is not a
        // small fraction of the signal
        let spread = {
            let mut s: Vec<f64> = y.iter().map(|v| v.abs()).collect();
            s.sort_by(f64::total_cmp);
            s[(0.99 * (n - 1) as f64) as usize]
        };
        let k = j + w;
        // and it holds: the means over four windows either side differ by
        // it too, where a transient (a pluck, a move) comes back
        let wide = (4 * w).min(k).min(n - k);
        let held = mean(k, k + wide) - mean(k - wide, k);
        let holds = (held / d[j] - 1.0).abs() < 0.3;
        if !(peak > 12.0 * floor && peak > 0.05 * spread && holds) {
            break;
        }
        let step = d[j];
        for v in &mut y[k..] {
            *v -= step;
        }
        said.push(format!(
            "offset step: the sensor's zero moved by {step:+.4} {unit} at {:.3} s (re-zeroed?): the record after it is shifted back",
            t0_s + k as f64 / rate_hz
        ));
    }
    said
}
