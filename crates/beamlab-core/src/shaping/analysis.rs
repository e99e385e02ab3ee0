//! What a shaper does to a mode: the residual vibration V(f, ζ) (docs/shaping.md §1),
//! the sensitivity curve V against the frequency ratio, the insensitivity band
//! at a tolerance, and the firmware smoothing estimate of §4.

use super::impulse::Impulse;
use super::ops::duration_s;
use std::f64::consts::PI;

/// Residual vibration V(f, ζ) of an impulse sequence on a mode of frequency
/// `freq_hz` and damping `zeta`, as a fraction of a single unit impulse.
pub fn residual_vibration(impulses: &[Impulse], freq_hz: f64, zeta: f64) -> f64 {
    let w = 2.0 * PI * freq_hz;
    let wd = w * (1.0 - zeta * zeta).max(0.0).sqrt();
    let tn = duration_s(impulses);
    let (mut c, mut s) = (0.0, 0.0);
    for i in impulses {
        // e^{−ζω t_N} folded into each term keeps the exponent ≤ 0 (no overflow)
        let e = (zeta * w * (i.t_s - tn)).exp();
        let (sin, cos) = (wd * i.t_s).sin_cos();
        c += i.amplitude * e * cos;
        s += i.amplitude * e * sin;
    }
    c.hypot(s)
}

/// V at `points` frequency ratios spaced evenly over [`ratio_lo`, `ratio_hi`]
/// of `design_hz`, evaluated with damping `zeta`: (ratio, V) pairs for a plot.
pub fn sensitivity_curve(
    impulses: &[Impulse],
    design_hz: f64,
    zeta: f64,
    ratio_lo: f64,
    ratio_hi: f64,
    points: usize,
) -> Vec<(f64, f64)> {
    let n = points.max(2);
    (0..n)
        .map(|k| {
            let r = ratio_lo + (ratio_hi - ratio_lo) * k as f64 / (n - 1) as f64;
            (r, residual_vibration(impulses, r * design_hz, zeta))
        })
        .collect()
}

/// Relative slack on the tolerance, so that a hump designed to touch V_tol
/// exactly (the EI family) counts as inside the band.
const TOL_SLACK: f64 = 1e-9;

/// The band edge: walks from ratio 1 in `dir` (±1) until V exceeds `vtol`,
/// then bisects. Returns the ratio of the edge.
fn band_edge(impulses: &[Impulse], design_hz: f64, zeta: f64, vtol: f64, dir: f64) -> f64 {
    let limit = vtol * (1.0 + TOL_SLACK);
    let v = |r: f64| residual_vibration(impulses, r * design_hz, zeta);
    // fine enough not to step over a hump of the EI family (their width is ~0.1)
    let step = 2e-3;
    let mut inside = 1.0;
    loop {
        let next = inside + dir * step;
        if next <= 0.0 {
            return 0.0;
        }
        if next > 20.0 {
            return 20.0;
        }
        if v(next) > limit {
            let (mut a, mut b) = (inside, next);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if v(m) > limit {
                    b = m;
                } else {
                    a = m;
                }
            }
            return 0.5 * (a + b);
        }
        inside = next;
    }
}

/// Insensitivity I(V_tol) = (ω_hi − ω_lo)/ω_design: the width of the
/// continuous band around the design frequency where V ≤ `vtol`, evaluated
/// at damping `zeta`. Zero when V already exceeds `vtol` at the design frequency.
pub fn insensitivity(impulses: &[Impulse], design_hz: f64, zeta: f64, vtol: f64) -> f64 {
    if residual_vibration(impulses, design_hz, zeta) > vtol * (1.0 + TOL_SLACK) {
        return 0.0;
    }
    band_edge(impulses, design_hz, zeta, vtol, 1.0)
        - band_edge(impulses, design_hz, zeta, vtol, -1.0)
}

/// The compact smoothing estimate of docs/shaping.md §4 (one firmware's measure of
/// how much a shaper rounds a corner): with t_s = ΣA_i t_i,
/// off90 = √2 Σ_{t_i ≥ t_s} A_i (v_c + a/2 (t_i − t_s))(t_i − t_s),
/// off180 = Σ A_i a/2 (t_i − t_s)², result max(off90, off180). Units follow
/// `accel` and `v_corner` (mm/s² and mm/s give mm).
pub fn smoothing(impulses: &[Impulse], accel: f64, v_corner: f64) -> f64 {
    let ts: f64 = impulses.iter().map(|i| i.amplitude * i.t_s).sum();
    let mut off90 = 0.0;
    let mut off180 = 0.0;
    for i in impulses {
        let d = i.t_s - ts;
        if d >= 0.0 {
            off90 += i.amplitude * (v_corner + 0.5 * accel * d) * d;
        }
        off180 += i.amplitude * 0.5 * accel * d * d;
    }
    (std::f64::consts::SQRT_2 * off90).max(off180)
}
