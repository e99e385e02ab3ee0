//! Axis ticks at round values (steps of 1, 2 or 5 × 10^k, or decades on a
//! logarithmic axis) and their labels, printed with the digits the step
//! needs: the one rule for the report figures, the heat maps and the
//! sandbox's plots.

/// Axis ticks: (value in axis units, label).
pub(crate) type Ticks = Vec<(f64, String)>;

/// The smallest step of 1, 2 or 5 × 10^k that is at least `raw` (> 0): the
/// one rule for round ticks, here and in the sandbox's plots.
pub fn round_step(raw: f64) -> f64 {
    let raw = raw.abs().max(1e-300);
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0 * mag)
}

/// Round ticks within [lo, hi]: steps of 1, 2 or 5 × 10^k, four to eight, each
/// printed with the digits its step needs.
pub(crate) fn linear_ticks(lo: f64, hi: f64) -> Ticks {
    round_ticks(lo, hi, 7.0)
}

/// Ticks at round values (a `round_step` of the span over `n`) within
/// [lo, hi], each with its `tick_label`.
pub fn round_ticks(lo: f64, hi: f64, n: f64) -> Ticks {
    let step = round_step((hi - lo) / n);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            (v, tick_label(v, step))
        })
        .collect()
}

/// A tick's label with the digits its step needs (0.5, not "0" for a step
/// of 0.5), and never "-0": here, in the heatmaps and in the sandbox's plots.
pub fn tick_label(v: f64, step: f64) -> String {
    let step = step.abs();
    if step > 0.0 && step < 1e-9 {
        // a step too small for plain digits (a flat line's autoscaled
        // axis before anything moves): each tick in scientific notation
        // with the digits its step needs, so no two ticks read alike
        if v.abs() < 1e-6 * step {
            return "0".to_string();
        }
        let digits = (v.abs().log10().floor() - step.log10().floor()).max(0.0) as usize;
        return format!("{v:.digits$e}");
    }
    let digits = (-step.max(1e-12).log10().floor()).max(0.0) as usize;
    let label = format!("{v:.digits$}");
    if label
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_string()
    } else {
        label
    }
}

/// A power of ten times 1, 2 or 5 as a person writes it: 0.02, 5, 100
/// between 10⁻³ and 10⁴, else 2e-6.
fn round_label(m: f64, k: i32) -> String {
    if (-3..=4).contains(&k) {
        let digits = (-k).max(0) as usize;
        format!("{:.digits$}", m * 10f64.powi(k))
    } else {
        format!("{m}e{k}")
    }
}

/// Decade ticks within [lo, hi] in log10 units (with 2 and 5 between them
/// when the axis spans less than two decades).
pub(crate) fn log_ticks(lo: f64, hi: f64) -> Ticks {
    let (first, last) = (lo.floor() as i32, hi.ceil() as i32);
    let mantissas: &[f64] = if hi - lo < 2.0 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    (first..=last)
        .flat_map(|k| mantissas.iter().map(move |m| (*m, k)))
        .map(|(m, k)| ((m * 10f64.powi(k)).log10(), round_label(m, k)))
        .filter(|(v, _)| *v >= lo && *v <= hi)
        .collect()
}

/// `v` to `digits` significant digits, as a person writes it (2.630,
/// 16.46): a figure's marker labels.
pub fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_to_sensible_digits() {
        assert_eq!(significant(2.63004, 4), "2.630");
        assert_eq!(significant(16.4599, 4), "16.46");
        assert_eq!(significant(0.0080123, 2), "0.0080");
        assert_eq!(significant(115.96, 4), "116.0");
    }

    #[test]
    fn no_two_ticks_of_a_tiny_step_read_alike() {
        // a flat line at 0 autoscales to a span of about 1e-15
        let ticks = round_ticks(-2.1e-15, 2.1e-15, 7.0);
        assert!(ticks.len() >= 4, "{ticks:?}");
        let labels: Vec<&str> = ticks.iter().map(|t| t.1.as_str()).collect();
        let mut unique = labels.clone();
        unique.dedup();
        assert_eq!(unique.len(), labels.len(), "{labels:?}");
        assert!(labels.contains(&"0"), "{labels:?}");
        assert_eq!(tick_label(1.5e-15, 5e-16), "1.5e-15");
        // plain digits where they read
        assert_eq!(tick_label(0.25, 0.05), "0.25");
        assert_eq!(tick_label(-0.0, 0.5), "0");
        assert_eq!(tick_label(3e-6, 1e-6), "0.000003");
    }
}
