//! Lighting flicker: a lamp on 50 or 60 Hz mains brightens and dims at
//! twice that, 100 or 120 Hz, which a camera at 240 fps sees directly and
//! one at 30 fps sees folded down (aliased). It is read off the frames'
//! mean brightness, never off the markers' track, and reported as a line
//! (the rule for every record: interference, never a mode).

use crate::ident::lines::Line;
use crate::ident::spectrum::magnitude_spectrum;

/// A brightness swing below this share of the mean is no flicker worth
/// naming.
const MIN_SWING: f64 = 0.004;

/// Mains flicker frequencies (Hz) and the mains that make them.
const FLICKER_HZ: [(f64, f64); 2] = [(100.0, 50.0), (120.0, 60.0)];

/// Where `f_hz` appears when sampled at `rate_hz` (folded into 0 to the
/// Nyquist frequency).
fn folded(f_hz: f64, rate_hz: f64) -> f64 {
    let r = f_hz.rem_euclid(rate_hz);
    r.min(rate_hz - r)
}

/// The flicker in the frames' mean brightness `luma` (one a frame, at
/// `rate_hz`), as a line: its true frequency where it is a mains one.
pub(super) fn flicker(luma: &[f64], rate_hz: f64) -> Option<Line> {
    if luma.len() < 64 {
        return None;
    }
    let mean = luma.iter().sum::<f64>() / luma.len() as f64;
    if mean.is_nan() || mean <= 1.0 {
        return None;
    }
    // relative swing, its slow drift (a cloud, auto-exposure) taken out by
    // a moving mean over about 50 ms
    let w = ((0.05 * rate_hz) as usize).clamp(3, luma.len() / 4) | 1;
    let rel: Vec<f64> = (0..luma.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(w / 2), (i + w / 2 + 1).min(luma.len()));
            let local = luma[a..b].iter().sum::<f64>() / (b - a) as f64;
            luma[i] / local - 1.0
        })
        .collect();
    let (f, m) = magnitude_spectrum(&rel, rate_hz, 4);
    let (k, peak) = m
        .iter()
        .enumerate()
        .skip(1)
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    // a Hann window's coherent gain: amplitude = 2 × peak / Σw = 4 × peak / n
    let swing = 4.0 * peak / rel.len() as f64;
    if swing < MIN_SWING {
        return None;
    }
    let seen = f[k];
    let step = rate_hz / rel.len() as f64;
    let mains = FLICKER_HZ
        .iter()
        .find(|(fl, _)| (folded(*fl, rate_hz) - seen).abs() <= 2.0 * step + 0.01 * seen);
    Some(match mains {
        Some(&(fl, hz)) => Line {
            freq_hz: fl,
            persistence: 1.0,
            source: format!(
                "lighting flicker ({hz:.0} Hz mains), in the frames' brightness (±{:.1} %){}",
                100.0 * swing,
                if (seen - fl).abs() > 1.0 {
                    format!(", seen folded to {seen:.1} Hz at this frame rate")
                } else {
                    String::new()
                }
            ),
        },
        None => Line {
            freq_hz: seen,
            persistence: 1.0,
            source: format!("the lighting's brightness swings (±{:.1} %)", 100.0 * swing),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 100 Hz flicker at 240 fps is found at 100 Hz, and at 30 fps
    /// folded to 10 Hz but still named; a steady light is none.
    #[test]
    fn mains_flicker_is_named_at_any_frame_rate() {
        for (rate, seen) in [(240.0, 100.0), (30.0, 10.0)] {
            let luma: Vec<f64> = (0..600)
                .map(|k| {
                    120.0 * (1.0 + 0.02 * (std::f64::consts::TAU * 100.0 * k as f64 / rate).sin())
                })
                .collect();
            let line = flicker(&luma, rate).expect("flicker found");
            assert_eq!(line.freq_hz, 100.0, "at {rate} fps");
            assert!(line.source.contains("50 Hz mains"), "{}", line.source);
            // the drift filter and the window's scalloping leave the swing
            // within a tenth of the 2 % drawn
            let swing: f64 = line
                .source
                .split('±')
                .nth(1)
                .and_then(|s| s.split(' ').next())
                .and_then(|s| s.parse().ok())
                .expect("the swing in %");
            assert!((swing / 2.0 - 1.0).abs() < 0.1, "{}", line.source);
            assert!((folded(100.0, rate) - seen).abs() < 1e-9);
        }
        let steady = vec![120.0; 600];
        assert!(flicker(&steady, 240.0).is_none());
    }
}
