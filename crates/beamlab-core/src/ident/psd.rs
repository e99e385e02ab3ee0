//! Power spectral density by Welch's method, with the conventions of the
//! printer firmware's resonance test (Klipper v0.13.0,
//! `klippy/extras/shaper_calibrate.py`), so that a spectrum here is the
//! spectrum its users know:
//!
//! - the sample rate is the number of samples over the time they span
//!   (N / (t_last − t_first));
//! - segments of M samples, M the power of two at or above 0.5 s of samples
//!   (`1 << bit_length(int(rate · 0.5 − 1))`), overlapping by M / 2; a record
//!   of M samples or fewer has no spectrum;
//! - each segment's mean removed, then a Kaiser window with β = 6;
//! - |FFT|² scaled by 1 / (rate · Σ w²), doubled but at 0 Hz and Nyquist
//!   (one-sided), averaged over the segments.
//!
//! The resonance test's spectrum is then normalised to the frequency
//! (`normalise_to_frequency`): divided by (f + 0.1), and tapered below
//! 10 Hz by exp(1 − (10 / (f + 0.1))²).

use rayon::prelude::*;
use rustfft::{FftPlanner, num_complex::Complex64};

use super::spectrum::median;

/// The segment length the firmware takes (s): the power of two of samples
/// at or above it.
pub const WINDOW_S: f64 = 0.5;

/// The Kaiser window's β.
pub const KAISER_BETA: f64 = 6.0;

/// Below twice this (Hz) the normalised spectrum is tapered (the
/// firmware's `MIN_FREQ`).
pub const TAPER_MIN_HZ: f64 = 5.0;

/// A one-sided spectrum: bins (Hz) and densities (units² / Hz).
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Frequencies (Hz), k · rate / M.
    pub freq_hz: Vec<f64>,
    /// Density at each.
    pub psd: Vec<f64>,
}

/// The modified Bessel function I₀ by its power series (converges for
/// every x met here: β ≤ 6 gives terms that fall below 1e-17 by k = 30).
fn bessel_i0(x: f64) -> f64 {
    let mut sum = 1.0;
    let mut term = 1.0;
    let q = 0.25 * x * x;
    for k in 1..200 {
        term *= q / (k as f64 * k as f64);
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// The Kaiser window of `n` points with shape `beta`, as numpy's
/// `kaiser(n, beta)`: I₀(β √(1 − (2k/(n−1) − 1)²)) / I₀(β).
pub fn kaiser(n: usize, beta: f64) -> Vec<f64> {
    if n == 1 {
        return vec![1.0];
    }
    let d = bessel_i0(beta);
    (0..n)
        .map(|k| {
            let r = 2.0 * k as f64 / (n - 1) as f64 - 1.0;
            bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / d
        })
        .collect()
}

/// The firmware's segment length for a record at `rate_hz`.
pub fn segment_len(rate_hz: f64) -> usize {
    let m = (rate_hz * WINDOW_S - 1.0).max(0.0) as u64;
    1usize << (64 - m.leading_zeros())
}

/// The sample rate as the firmware reckons it: samples over the span.
pub fn firmware_rate(t_s: &[f64]) -> Option<f64> {
    let span = t_s.last()? - t_s.first()?;
    (span > 0.0).then(|| t_s.len() as f64 / span)
}

/// Welch's PSD of `x` sampled at `rate_hz` in segments of `m` samples;
/// None when `x` is not longer than one segment.
pub fn welch(x: &[f64], rate_hz: f64, m: usize) -> Option<Spectrum> {
    let n = x.len();
    if n <= m || m < 2 {
        return None;
    }
    let window = kaiser(m, KAISER_BETA);
    let scale = 1.0 / window.iter().map(|w| w * w).sum::<f64>();
    let overlap = m / 2;
    let step = m - overlap;
    let segments = (n - overlap) / step;
    let fft = FftPlanner::<f64>::new().plan_fft_forward(m);
    let half = m / 2 + 1;
    let mut acc = vec![0.0; half];
    let mut buf = vec![Complex64::new(0.0, 0.0); m];
    for s in 0..segments {
        let seg = &x[s * step..s * step + m];
        let mean = seg.iter().sum::<f64>() / m as f64;
        for (b, (v, w)) in buf.iter_mut().zip(seg.iter().zip(&window)) {
            *b = Complex64::new((v - mean) * w, 0.0);
        }
        fft.process(&mut buf);
        for (a, c) in acc.iter_mut().zip(&buf[..half]) {
            *a += c.norm_sqr();
        }
    }
    let psd = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            // one-sided: doubled but at 0 Hz and at Nyquist (even m)
            let twice = if k == 0 || k == half - 1 { 1.0 } else { 2.0 };
            twice * a * scale / rate_hz / segments as f64
        })
        .collect();
    Some(Spectrum {
        freq_hz: (0..half).map(|k| k as f64 * rate_hz / m as f64).collect(),
        psd,
    })
}

/// The resonance test's spectrum normalised to the frequency, in place.
pub fn normalise_to_frequency(s: &mut Spectrum) {
    for (f, p) in s.freq_hz.iter().zip(s.psd.iter_mut()) {
        *p /= f + 0.1;
        if *f < 2.0 * TAPER_MIN_HZ {
            *p *= (1.0 - (2.0 * TAPER_MIN_HZ / (f + 0.1)).powi(2)).exp();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn white_noise_has_its_variance_spread_over_the_band() {
        // Parseval: the one-sided density integrates to the variance
        let mut seed = 5u64;
        let x: Vec<f64> = (0..40_000)
            .map(|_| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            })
            .collect();
        let rate = 1000.0;
        let s = welch(&x, rate, segment_len(rate)).unwrap();
        let df = s.freq_hz[1];
        let integral: f64 = s.psd.iter().sum::<f64>() * df;
        assert!((integral / (1.0 / 12.0) - 1.0).abs() < 0.02, "{integral}");
        assert_eq!(segment_len(3200.0), 2048);
        assert_eq!(segment_len(1000.0), 512);
        // numpy's kaiser(5, 6): the ends are 1/I0(6)
        let w = kaiser(5, 6.0);
        assert!((w[0] - 1.0 / 67.234_406_976_478).abs() < 1e-12);
        assert!((w[2] - 1.0).abs() < 1e-15);
    }
}

/// A resonance test's spectra, per axis, on common bins, in (mm/s²)²/Hz
/// (the firmware's unit), not yet normalised.
#[derive(Debug, Clone, PartialEq)]
pub struct AxesSpectra {
    /// Bins (Hz).
    pub freq_hz: Vec<f64>,
    /// Each axis's density (x, y, z), where the record has that axis.
    pub axes: [Option<Vec<f64>>; 3],
    /// What reading the record repaired, in words.
    pub repairs: Vec<String>,
    /// Each axis's samples (mm/s²) and their rate (Hz), for
    /// `whole_sum`: empty for a spectrum read from a file.
    pub series_mm: (Vec<Vec<f64>>, f64),
}

impl AxesSpectra {
    /// The sum over the axes again as one periodogram of the whole record,
    /// averaged over ±0.5 Hz: a sweep passes each frequency once, so the
    /// whole record holds its response at every frequency, where Welch's
    /// segments cut the passage apart. For identifying its modes, not for
    /// the firmware's fit, and worked out only when asked for (a long
    /// record's transform costs as much as reading it); None for a
    /// spectrum read from a file.
    pub fn whole_sum(&self) -> Option<Spectrum> {
        let (series, rate) = &self.series_mm;
        let n = series.first()?.len().max(2);
        let plan = FftPlanner::<f64>::new().plan_fft_forward(n);
        let mut sum: Option<Spectrum> = None;
        for x in series {
            let whole = whole_record(x, *rate, SMOOTH_HZ, plan.as_ref());
            match &mut sum {
                Some(t) => t.psd.iter_mut().zip(&whole.psd).for_each(|(a, b)| *a += b),
                None => sum = Some(whole),
            }
        }
        sum
    }

    /// One axis's spectrum ('x', 'y', 'z'), or the sum of them all ('a').
    pub fn axis(&self, which: char) -> Option<Spectrum> {
        let psd = match which {
            'x' | 'y' | 'z' => self.axes[(which as u8 - b'x') as usize].clone()?,
            _ => {
                let mut sum = vec![0.0; self.freq_hz.len()];
                for a in self.axes.iter().flatten() {
                    for (s, v) in sum.iter_mut().zip(a) {
                        *s += v;
                    }
                }
                sum
            }
        };
        Some(Spectrum {
            freq_hz: self.freq_hz.clone(),
            psd,
        })
    }

    /// The sum over the axes, normalised to the frequency: what the
    /// firmware fits its shapers to.
    pub fn normalised_sum(&self) -> Spectrum {
        let mut s = self.axis('a').unwrap_or(Spectrum {
            freq_hz: Vec::new(),
            psd: Vec::new(),
        });
        normalise_to_frequency(&mut s);
        s
    }
}

/// The spectra of a raw resonance test in `reader` (a firmware dump, or any
/// record `recognise` reads with an accelerometer's axes), as the firmware
/// computes them: the samples as recorded (their rate N / span), or, where
/// the record needed repair (missed reads, rows out of order), as
/// `record::assemble` repaired them, said in `repairs`.
pub fn resonance_spectra_of_csv<R: std::io::BufRead>(
    reader: R,
    path: &str,
) -> Result<AxesSpectra, super::IdentError> {
    resonance_spectra_at(reader, path, None)
}

/// As `resonance_spectra_of_csv`, with the sample rate (Hz) of a record
/// timed by a counter whose file does not state it (a RepRapFirmware
/// capture that broke off before its trailer).
pub fn resonance_spectra_at<R: std::io::BufRead>(
    reader: R,
    path: &str,
    rate_hz: Option<f64>,
) -> Result<AxesSpectra, super::IdentError> {
    use super::IdentError;
    if let Some(r) = rate_hz
        && !(r.is_finite() && r > 0.0)
    {
        return Err(
            crate::setting::BadSetting::new("rate", r, "expected a rate in Hz above 0").into(),
        );
    }
    let table = super::table::read_table(reader, path)?;
    let choices = super::recognise::Choices {
        rate_hz,
        ..super::recognise::Choices::default()
    };
    let layout = super::recognise::recognise(&table, &choices)?;
    if layout.output_kind != super::options::OutputKind::Acceleration {
        return Err(IdentError::Record(format!(
            "{path}: a resonance test is an accelerometer's record; this one's output is not an acceleration"
        )));
    }
    let rec = super::record::assemble(&table, &layout.selection)?;
    let (ti, time) = layout.selection.time;
    let raw_t: Vec<f64> = table.columns[ti]
        .values
        .iter()
        .map(|v| v * time.scale)
        .collect();
    let clean = rec.warnings.is_empty() && raw_t.len() == rec.t_s.len();
    let (t, repairs) = if clean {
        (raw_t, Vec::new())
    } else {
        (rec.t_s.clone(), rec.warnings.clone())
    };
    let rate = firmware_rate(&t)
        .ok_or_else(|| IdentError::Record(format!("{path}: the record spans no time")))?;
    let m = segment_len(rate);
    // each axis's spectra on a thread of its own
    let per_axis: Vec<Result<AxisRead, IdentError>> = rec
        .outputs
        .par_iter()
        .zip(layout.axes.par_iter())
        .enumerate()
        .map(|(k, ((name, values), letter))| {
            let slot = letter.map_or(k, |l| (l as u8 - b'x') as usize).min(2);
            // SI to the firmware's mm/s², from the samples as recorded
            let (col, scale) = layout.selection.outputs[k];
            let mm: Vec<f64> = if clean {
                table.columns[col]
                    .values
                    .iter()
                    .map(|v| v * scale * 1e3)
                    .collect()
            } else {
                values.iter().map(|v| v * 1e3).collect()
            };
            let s = welch(&mm, rate, m).ok_or_else(|| {
                IdentError::TooShort(format!(
                    "{path}: {} samples of \"{name}\": a spectrum needs more than one segment of {m} ({WINDOW_S} s at {} Hz)",
                    mm.len(),
                    super::format_rate(rate)
                ))
            })?;
            Ok((slot, s, mm))
        })
        .collect();
    let mut axes: [Option<Vec<f64>>; 3] = [None, None, None];
    let mut freq_hz = Vec::new();
    let mut series = Vec::new();
    for r in per_axis {
        let (slot, s, mm) = r?;
        freq_hz = s.freq_hz;
        axes[slot] = Some(s.psd);
        series.push(mm);
    }
    Ok(AxesSpectra {
        freq_hz,
        axes,
        repairs,
        series_mm: (series, rate),
    })
}

/// One axis read: its slot (x, y, z), its Welch spectrum, and its samples
/// (mm/s²).
type AxisRead = (usize, Spectrum, Vec<f64>);

/// The whole record's periodogram is averaged over ± this (Hz).
pub const SMOOTH_HZ: f64 = 0.5;

/// The one-sided periodogram of all of `x` (mean removed, no window: a
/// sweep's frequency follows its time, and a window would weigh some
/// frequencies less), each bin the mean over ± `smooth_hz`; `fft` planned
/// for its length (a long record's plan costs as much as the transform,
/// and the axes share it).
fn whole_record(x: &[f64], rate_hz: f64, smooth_hz: f64, fft: &dyn rustfft::Fft<f64>) -> Spectrum {
    let n = x.len().max(2);
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex64> = x.iter().map(|v| Complex64::new(v - mean, 0.0)).collect();
    buf.resize(n, Complex64::new(0.0, 0.0));
    fft.process(&mut buf);
    let half = n / 2 + 1;
    let raw: Vec<f64> = buf[..half]
        .iter()
        .map(|c| 2.0 * c.norm_sqr() / (rate_hz * n as f64))
        .collect();
    let df = rate_hz / n as f64;
    let w = (smooth_hz / df).round() as usize;
    let mut cum = vec![0.0; half + 1];
    for k in 0..half {
        cum[k + 1] = cum[k] + raw[k];
    }
    let psd = (0..half)
        .map(|k| {
            let (a, b) = (k.saturating_sub(w), (k + w + 1).min(half));
            (cum[b] - cum[a]) / (b - a) as f64
        })
        .collect();
    Spectrum {
        freq_hz: (0..half).map(|k| k as f64 * df).collect(),
        psd,
    }
}

/// Within this share of a peak's frequency on each side, a resonance's
/// density falls to half its peak (a mode damped up to ζ ≈ 0.2 does; a
/// flat floor, a spectrum rising to the end of a sweep, or the 1/f of
/// noise normalised to the frequency does not).
pub const HALF_POWER_WITHIN: f64 = 0.25;

/// A resonance stands this many times over the median density within
/// ±50 % of its frequency: a mode damped up to ζ ≈ 0.15 does; the largest
/// wobble of a Welch estimate's noise (tens of degrees of freedom) does not.
pub const PROMINENCE: f64 = 3.0;

/// The resonances of `s` up to 200 Hz, strongest first (at most four):
/// local maxima above a twentieth of the largest, each at least 5 Hz from
/// a stronger one, that fall to half their density within
/// [`HALF_POWER_WITHIN`] of their frequency on both sides.
pub fn resonances(s: &Spectrum) -> Vec<(f64, f64)> {
    resonances_above(s, 0.0)
}

/// As [`resonances`], counting only peaks above `min_psd` too: one axis
/// of a record beside the others (a twentieth of their sum's largest), so
/// that an axis that only carries noise shows none.
pub fn resonances_above(s: &Spectrum, min_psd: f64) -> Vec<(f64, f64)> {
    let keep = s.freq_hz.iter().filter(|f| **f <= 200.0).count();
    let (f, p) = (&s.freq_hz[..keep], &s.psd[..keep]);
    let max = p.iter().copied().fold(0.0, f64::max).max(20.0 * min_psd);
    let falls = |k: usize, dir: isize| {
        let mut j = k as isize;
        while j > 0 && (j as usize) < keep - 1 {
            j += dir;
            let ju = j as usize;
            if (f[ju] / f[k] - 1.0).abs() > HALF_POWER_WITHIN {
                return false;
            }
            if p[ju] <= 0.5 * p[k] {
                return true;
            }
        }
        false
    };
    // the local floor: the median within ±50 % of the frequency
    let floor = |k: usize| {
        let near: Vec<f64> = (0..keep)
            .filter(|&j| (f[j] / f[k] - 1.0).abs() <= 0.5)
            .map(|j| p[j])
            .collect();
        median(near)
    };
    let mut found: Vec<(f64, f64)> = (1..keep.saturating_sub(1))
        .filter(|&k| p[k] > p[k - 1] && p[k] >= p[k + 1] && p[k] > max / 20.0)
        .filter(|&k| falls(k, -1) && falls(k, 1) && p[k] >= PROMINENCE * floor(k))
        .map(|k| (f[k], p[k]))
        .collect();
    found.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for c in found {
        if out.iter().all(|o| (o.0 - c.0).abs() >= 5.0) && out.len() < 4 {
            out.push(c);
        }
    }
    out
}
