//! Operations on impulse sequences: convolution (shaping several modes at
//! once), rounding of impulse times to a controller's sample period, custom
//! user lists, and the duration a shaper adds to a move.

use super::impulse::{Impulse, ShaperError};

/// Times closer than this (s) are one impulse.
const MERGE_TOL_S: f64 = 1e-12;

/// Sorts by time and merges coincident impulses.
fn merge(mut list: Vec<Impulse>) -> Vec<Impulse> {
    list.sort_by(|p, q| p.t_s.total_cmp(&q.t_s));
    let mut merged: Vec<Impulse> = Vec::with_capacity(list.len());
    for i in list {
        match merged.last_mut() {
            Some(last) if (last.t_s - i.t_s).abs() < MERGE_TOL_S => last.amplitude += i.amplitude,
            _ => merged.push(i),
        }
    }
    merged
}

/// Convolution of two shapers, coincident times merged (multi-mode shaping):
/// {(A_i B_j, t_i + s_j)}.
pub fn convolve(a: &[Impulse], b: &[Impulse]) -> Vec<Impulse> {
    let mut out = Vec::with_capacity(a.len() * b.len());
    for x in a {
        for y in b {
            out.push(Impulse {
                t_s: x.t_s + y.t_s,
                amplitude: x.amplitude * y.amplitude,
            });
        }
    }
    merge(out)
}

/// Rounds every impulse time to the nearest multiple of `period_s` (a real
/// controller applies impulses on its sample grid) and merges impulses that
/// land on the same sample. The amplitudes still sum to 1.
pub fn round_to_period(impulses: &[Impulse], period_s: f64) -> Result<Vec<Impulse>, ShaperError> {
    if !(period_s.is_finite() && period_s > 0.0) {
        return Err(ShaperError::Parameter {
            name: "rounding".into(),
            value: period_s.to_string(),
            allowed: "a controller period > 0 s".into(),
        });
    }
    Ok(merge(
        impulses
            .iter()
            .map(|i| Impulse {
                t_s: (i.t_s / period_s).round() * period_s,
                amplitude: i.amplitude,
            })
            .collect(),
    ))
}

/// A user's impulse list, checked: times finite and ≥ 0, amplitudes finite and
/// summing to 1 (within 1e-6). Returned sorted, merged, starting at the first time.
pub fn custom(times_s: &[f64], amplitudes: &[f64]) -> Result<Vec<Impulse>, ShaperError> {
    let bad = |name: &str, value: String, allowed: &str| ShaperError::Parameter {
        name: name.into(),
        value,
        allowed: allowed.into(),
    };
    if times_s.is_empty() || times_s.len() != amplitudes.len() {
        return Err(bad(
            "impulses",
            format!(
                "{} times and {} amplitudes",
                times_s.len(),
                amplitudes.len()
            ),
            "at least one impulse, as many times as amplitudes",
        ));
    }
    if let Some(t) = times_s.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
        return Err(bad("times", t.to_string(), "finite times ≥ 0 s"));
    }
    if let Some(a) = amplitudes.iter().find(|a| !a.is_finite()) {
        return Err(bad("amplitudes", a.to_string(), "finite amplitudes"));
    }
    let sum: f64 = amplitudes.iter().sum();
    if (sum - 1.0).abs() > 1e-6 {
        return Err(bad(
            "amplitudes",
            format!("{amplitudes:?} (sum {sum})"),
            "amplitudes that sum to 1",
        ));
    }
    let list = merge(
        times_s
            .iter()
            .zip(amplitudes)
            .map(|(&t_s, &amplitude)| Impulse { t_s, amplitude })
            .collect(),
    );
    // a shaper starts with its first impulse: shifting the list changes nothing but delay
    let t0 = list[0].t_s;
    Ok(list
        .into_iter()
        .map(|i| Impulse {
            t_s: i.t_s - t0,
            ..i
        })
        .collect())
}

/// Duration t_N of a shaper: the delay it adds to a move.
pub fn duration_s(impulses: &[Impulse]) -> f64 {
    impulses.iter().map(|i| i.t_s).fold(0.0, f64::max)
}
