//! Specified-insensitivity (SI) shapers: the shortest shaper with positive
//! amplitudes whose residual vibration V stays at or under a tolerance over a
//! whole frequency range [f_lo, f_hi] at a given damping.
//!
//! For n impulses equally spaced over a duration T, the amplitudes come from
//! a linear programme: V(ω) = |Σ A_i e^{ζω(t_i − T)} e^{iω_d t_i}| ≤ V_tol at
//! frequencies across the range, each modulus bound written as J half-planes
//! (a polygon inside the circle), Σ A_i = 1, A_i ≥ 0. T is found by
//! bisection, for each n from 3 impulses up, and the shortest wins (a
//! duration is first tried on every fourth frequency, which refuses most
//! of those that fail at a quarter of the cost). The
//! result is checked at 400 frequencies; where the check fails (between the
//! programme's frequencies) it is designed again on a denser set.
//!
//! Several bands (one per mode) go into one programme, so a two-mode SI
//! shaper is designed as one list rather than two convolved.

use rayon::prelude::*;

use super::ops::duration_s;

use super::analysis::residual_vibration;

use super::impulse::{Impulse, ShaperError};

/// Half-planes per modulus bound: the polygon's inradius is cos(π/J) of the
/// circle's, so the programme's V is at most 2 % under the true bound.
const DIRECTIONS: usize = 16;
/// Frequencies the final check visits across the range.
pub const CHECK_POINTS: usize = 400;
/// Impulse counts tried for one band (odd: a centre impulse).
const COUNTS: [usize; 6] = [3, 5, 7, 9, 11, 13];
/// Impulse counts tried for several bands: a higher band needs a finer
/// spacing than its period.
const COUNTS_BANDS: [usize; 10] = [3, 5, 7, 9, 11, 13, 17, 21, 25, 31];

/// Maximises cᵀx subject to A x ≤ b, x ≥ 0, with b ≥ 0 (the origin is
/// feasible): the condensed-tableau simplex with Bland's rule (no cycling).
/// Returns x, or None when unbounded.
fn simplex_max(a: &[Vec<f64>], b: &[f64], c: &[f64]) -> Option<Vec<f64>> {
    let (m, n) = (a.len(), c.len());
    // rows 0..m: [A | b]; row m: [−c | 0]
    let mut t: Vec<Vec<f64>> = a
        .iter()
        .zip(b)
        .map(|(row, &bi)| row.iter().copied().chain(std::iter::once(bi)).collect())
        .collect();
    t.push(c.iter().map(|v| -v).chain(std::iter::once(0.0)).collect());
    // labels: structural 0..n, slacks n..n+m
    let mut nonbasic: Vec<usize> = (0..n).collect();
    let mut basic: Vec<usize> = (n..n + m).collect();
    const EPS: f64 = 1e-12;
    for _ in 0..50 * (m + n) {
        // entering: the smallest label with a negative reduced cost
        let Some(q) = (0..n)
            .filter(|&j| t[m][j] < -EPS)
            .min_by_key(|&j| nonbasic[j])
        else {
            break;
        };
        // leaving: the minimum ratio, ties to the smallest label
        let mut p: Option<usize> = None;
        for i in 0..m {
            if t[i][q] > EPS {
                let r = t[i][n] / t[i][q];
                p = match p {
                    None => Some(i),
                    Some(k) => {
                        let rk = t[k][n] / t[k][q];
                        if r < rk - 1e-15 || (r <= rk + 1e-15 && basic[i] < basic[k]) {
                            Some(i)
                        } else {
                            Some(k)
                        }
                    }
                };
            }
        }
        let p = p?;
        let piv = t[p][q];
        let prow: Vec<f64> = t[p].clone();
        for (i, row) in t.iter_mut().enumerate() {
            if i == p {
                continue;
            }
            let f = row[q] / piv;
            if f != 0.0 {
                for j in 0..=n {
                    if j != q {
                        row[j] -= f * prow[j];
                    }
                }
            }
            row[q] = -f;
        }
        for j in 0..=n {
            if j != q {
                t[p][j] /= piv;
            }
        }
        t[p][q] = 1.0 / piv;
        std::mem::swap(&mut nonbasic[q], &mut basic[p]);
    }
    let mut x = vec![0.0; n];
    for (i, &lbl) in basic.iter().enumerate() {
        if lbl < n {
            x[lbl] = t[i][n];
        }
    }
    Some(x)
}

/// One frequency band an SI shaper covers: V ≤ the tolerance from `lo_hz` to
/// `hi_hz` for a mode of damping ratio `zeta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Lowest frequency (Hz).
    pub lo_hz: f64,
    /// Highest frequency (Hz).
    pub hi_hz: f64,
    /// The mode's damping ratio.
    pub zeta: f64,
}

impl Band {
    /// `n` frequencies spread evenly over the band, ends included.
    fn grid(&self, n: usize) -> impl Iterator<Item = f64> + '_ {
        (0..n).map(move |k| self.lo_hz + (self.hi_hz - self.lo_hz) * k as f64 / (n - 1) as f64)
    }
}

/// The amplitudes of `count` impulses equally spaced over `duration_s` that
/// keep V ≤ `vtol` at each (frequency, damping) of `points`, if there are any.
fn amplitudes(count: usize, duration_s: f64, points: &[(f64, f64)], vtol: f64) -> Option<Vec<f64>> {
    let times: Vec<f64> = (0..count)
        .map(|i| duration_s * i as f64 / (count - 1) as f64)
        .collect();
    // A_last = 1 − Σ A_i (i < last), so the variables are A_0..A_{n−2} and
    // w = U0 − u, where u ≥ 0 is the largest excess of the bounds; the
    // origin (all weight on the last impulse, u = U0) is feasible
    let k = count - 1;
    let bound = vtol * (std::f64::consts::PI / DIRECTIONS as f64).cos();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut rhs: Vec<f64> = Vec::new();
    for &(f, zeta) in points {
        let w = std::f64::consts::TAU * f;
        let wd = w * (1.0 - zeta * zeta).max(0.0).sqrt();
        let g = |i: usize, th: f64| {
            (zeta * w * (times[i] - duration_s)).exp() * (wd * times[i] - th).cos()
        };
        for j in 0..DIRECTIONS {
            let th = std::f64::consts::TAU * j as f64 / DIRECTIONS as f64;
            let last = g(k, th);
            let mut row: Vec<f64> = (0..k).map(|i| g(i, th) - last).collect();
            row.push(1.0); // + w
            rows.push(row);
            rhs.push(bound - last); // + U0 below
        }
    }
    let u0 = rhs.iter().fold(0.0f64, |m, v| m.max(-v));
    for r in &mut rhs {
        *r += u0;
    }
    // Σ A_i ≤ 1 (the last amplitude ≥ 0) and w ≤ U0
    let mut row = vec![1.0; k];
    row.push(0.0);
    rows.push(row);
    rhs.push(1.0);
    let mut row = vec![0.0; k];
    row.push(1.0);
    rows.push(row);
    rhs.push(u0);
    let mut c = vec![0.0; k];
    c.push(1.0);
    let x = simplex_max(&rows, &rhs, &c)?;
    // feasible when the excess u = U0 − w is nil
    if u0 - x[k] > 1e-12 {
        return None;
    }
    let mut amps: Vec<f64> = x[..k].iter().map(|v| v.max(0.0)).collect();
    let last = 1.0 - amps.iter().sum::<f64>();
    amps.push(last.max(0.0));
    let sum: f64 = amps.iter().sum();
    Some(amps.iter().map(|a| a / sum).collect())
}

/// The largest V over `CHECK_POINTS` frequencies spread evenly over the range.
pub fn worst_v(impulses: &[Impulse], lo_hz: f64, hi_hz: f64, zeta: f64) -> f64 {
    let band = Band { lo_hz, hi_hz, zeta };
    band.grid(CHECK_POINTS)
        .map(|f| residual_vibration(impulses, f, zeta))
        .fold(0.0, f64::max)
}

/// The largest V over every band, `CHECK_POINTS` frequencies in each.
pub fn worst_v_bands(impulses: &[Impulse], bands: &[Band]) -> f64 {
    bands
        .iter()
        .map(|b| worst_v(impulses, b.lo_hz, b.hi_hz, b.zeta))
        .fold(0.0, f64::max)
}

/// The SI shaper for [`lo_hz`, `hi_hz`] at damping `zeta`, V ≤ `vtol`.
pub fn design_si(
    lo_hz: f64,
    hi_hz: f64,
    zeta: f64,
    vtol: f64,
) -> Result<Vec<Impulse>, ShaperError> {
    design_si_bands(&[Band { lo_hz, hi_hz, zeta }], vtol)
}

/// The shortest positive shaper of equally spaced impulses whose V stays ≤
/// `vtol` over every band at once: one shaper for several modes, designed
/// together rather than convolved (so it is no longer than the convolution
/// of the single-band designs, and usually shorter).
pub fn design_si_bands(bands: &[Band], vtol: f64) -> Result<Vec<Impulse>, ShaperError> {
    design_si_within(bands, vtol, usize::MAX)
}

/// As [`design_si_bands`], with at most `max_impulses` impulses (at least
/// 3): the shortest SI a firmware that takes no more can run
/// (RepRapFirmware's custom shaper takes five).
pub fn design_si_within(
    bands: &[Band],
    vtol: f64,
    max_impulses: usize,
) -> Result<Vec<Impulse>, ShaperError> {
    let bad = |name: &str, value: String, allowed: &str| ShaperError::Parameter {
        name: format!("si {name}"),
        value,
        allowed: allowed.into(),
    };
    let ranges = || {
        bands
            .iter()
            .map(|b| format!("{}..{} Hz", b.lo_hz, b.hi_hz))
            .collect::<Vec<_>>()
            .join(", ")
    };
    check_bands(bands, vtol)?;
    let lowest = bands
        .iter()
        .min_by(|p, q| p.lo_hz.total_cmp(&q.lo_hz))
        .copied()
        .expect("bands checked non-empty");
    let period = 1.0 / lowest.lo_hz;
    // more bands need a finer spacing (the highest band's period)
    let allowed = counts_within(bands.len(), max_impulses)?;
    let counts = allowed.as_slice();
    // designed a hair under the tolerance, checked at the tolerance
    let target = vtol * 0.999;
    // no positive shaper shorter than half a period can reach V ≤ vtol: its
    // vectors span less than π, so V ≥ e^{−ζπ} cos(π f T) at the lowest f;
    // the scan starts at the step under that bound
    let step = 0.05 * period;
    let bound_s = (target * (lowest.zeta * std::f64::consts::PI).exp())
        .min(1.0)
        .acos()
        / (std::f64::consts::PI * lowest.lo_hz);
    let start_s = ((bound_s / step).floor() * step).max(step);
    let mut density = 24usize;
    for _ in 0..4 {
        let points: Vec<(f64, f64)> = bands
            .iter()
            .flat_map(|b| b.grid(density).map(move |f| (f, b.zeta)))
            .collect();
        let coarse = quick_points(&points);
        let scan = Scan {
            start_s,
            step_s: step,
            period_s: period,
            target,
            points: &points,
            coarse: &coarse,
        };
        // the fewest impulses first: its length bounds the others, which are
        // then tried in parallel (no longer than it: a longer one cannot win)
        let first = scan.shortest(counts[0], 6.0 * period);
        let limit_s = first.as_ref().map_or(6.0 * period, |b| duration_s(b));
        let others: Vec<Option<Vec<Impulse>>> = counts[1..]
            .par_iter()
            .map(|&c| scan.shortest(c, limit_s))
            .collect();
        // the shortest wins; a tie goes to the fewer impulses
        let mut best: Option<Vec<Impulse>> = None;
        for list in std::iter::once(first).chain(others).flatten() {
            if best
                .as_ref()
                .is_none_or(|b| duration_s(&list) < duration_s(b))
            {
                best = Some(list);
            }
        }
        let Some(list) = best else {
            return Err(bad(
                "range",
                ranges(),
                &format!(
                    "bands {} equally spaced impulses within 6 periods can cover",
                    counts[counts.len() - 1]
                ),
            ));
        };
        if worst_v_bands(&list, bands) <= vtol + 1e-6 {
            // the first impulse at t = 0
            let t0 = list[0].t_s;
            return Ok(list
                .into_iter()
                .map(|i| Impulse {
                    t_s: i.t_s - t0,
                    amplitude: i.amplitude,
                })
                .collect());
        }
        density *= 2;
    }
    Err(bad(
        "range",
        ranges(),
        "bands whose design holds between its frequencies",
    ))
}

/// The impulse counts tried for `bands` bands, up to `max_impulses`.
fn counts_within(bands: usize, max_impulses: usize) -> Result<Vec<usize>, ShaperError> {
    let all: &[usize] = if bands == 1 { &COUNTS } else { &COUNTS_BANDS };
    let allowed: Vec<usize> = all.iter().copied().filter(|c| *c <= max_impulses).collect();
    if allowed.is_empty() {
        return Err(ShaperError::Parameter {
            name: "si impulses".into(),
            value: max_impulses.to_string(),
            allowed: format!("at least {}", all[0]),
        });
    }
    Ok(allowed)
}

/// Refuses bands and a tolerance no SI design can take: each band finite
/// with 0 < low < high and 0 ≤ ζ < 0.5, the tolerance in (0, 1).
fn check_bands(bands: &[Band], vtol: f64) -> Result<(), ShaperError> {
    let bad = |name: &str, value: String, allowed: &str| ShaperError::Parameter {
        name: format!("si {name}"),
        value,
        allowed: allowed.into(),
    };
    if bands.is_empty() {
        return Err(bad("range", "none".into(), "at least one frequency band"));
    }
    for b in bands {
        if !(b.lo_hz.is_finite() && b.hi_hz.is_finite() && b.lo_hz > 0.0 && b.hi_hz > b.lo_hz) {
            return Err(bad(
                "range",
                format!("{}..{} Hz", b.lo_hz, b.hi_hz),
                "0 < low < high, finite",
            ));
        }
        if !(0.0..0.5).contains(&b.zeta) {
            return Err(bad("damping", b.zeta.to_string(), "0 ≤ ζ < 0.5"));
        }
    }
    if !(vtol > 0.0 && vtol < 1.0) {
        return Err(bad("tolerance", vtol.to_string(), "a fraction 0 < V < 1"));
    }
    Ok(())
}

/// Every how many of a programme's frequencies its quick refusal takes.
const COARSE_EVERY: usize = 4;

/// The frequencies a duration is first tried at (`Scan::coarse`): every
/// fourth of `points`, or none where there are too few to gain by it.
fn quick_points(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if points.len() > 4 * COARSE_EVERY {
        points.iter().step_by(COARSE_EVERY).copied().collect()
    } else {
        Vec::new()
    }
}

/// The search for the shortest equally spaced impulses that hold V under
/// `target` at `points` (frequency, damping ratio): T scanned up from
/// `start_s` in steps of `step_s`, then bisected to 1e-4 of `period_s`.
struct Scan<'a> {
    start_s: f64,
    step_s: f64,
    period_s: f64,
    target: f64,
    points: &'a [(f64, f64)],
    /// Some of `points` (`quick_points`): no amplitudes hold at all of
    /// them where none hold at these, and most durations the search tries
    /// hold nowhere, so those are refused on a programme a quarter the
    /// size. The amplitudes a duration gets are the whole programme's.
    coarse: &'a [(f64, f64)],
}

impl Scan<'_> {
    /// The amplitudes of `count` impulses over `duration_s` that hold at
    /// every point, if any: refused first at the coarse points.
    fn holds(&self, count: usize, duration_s: f64) -> Option<Vec<f64>> {
        if !self.coarse.is_empty() {
            amplitudes(count, duration_s, self.coarse, self.target)?;
        }
        amplitudes(count, duration_s, self.points, self.target)
    }

    /// The shortest list of `count` impulses no longer than `limit_s`.
    fn shortest(&self, count: usize, limit_s: f64) -> Option<Vec<Impulse>> {
        let step = self.step_s;
        // feasibility is not monotone in T for equally spaced impulses
        // (their spacing can alias a frequency): scan up in steps of a
        // twentieth of a period to the first feasible T, then bisect
        // between it and the step before
        let mut found = None;
        let mut t = self.start_s;
        while t <= limit_s + step {
            if let Some(a) = self.holds(count, t) {
                found = Some((t, a));
                break;
            }
            t += step;
        }
        let (mut hi, mut amps) = found?;
        let mut lo = (hi - step).max(0.0);
        while hi - lo > 1e-4 * self.period_s {
            let mid = 0.5 * (lo + hi);
            match self.holds(count, mid) {
                Some(a) => {
                    hi = mid;
                    amps = a;
                }
                None => lo = mid,
            }
        }
        Some(
            amps.iter()
                .enumerate()
                .filter(|(_, a)| **a > 1e-12)
                .map(|(i, a)| Impulse {
                    t_s: hi * i as f64 / (count - 1) as f64,
                    amplitude: *a,
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_simplex_solves_a_textbook_programme() {
        // max 3x + 5y, x ≤ 4, 2y ≤ 12, 3x + 2y ≤ 18: (2, 6), value 36
        let a = vec![vec![1.0, 0.0], vec![0.0, 2.0], vec![3.0, 2.0]];
        let x = simplex_max(&a, &[4.0, 12.0, 18.0], &[3.0, 5.0]).unwrap();
        assert!(
            (x[0] - 2.0).abs() < 1e-12 && (x[1] - 6.0).abs() < 1e-12,
            "{x:?}"
        );
        // unbounded: max x with only −x ≤ 1
        assert!(simplex_max(&[vec![-1.0]], &[1.0], &[1.0]).is_none());
    }

    #[test]
    fn the_simplex_does_not_cycle_on_beales_programme() {
        // Beale's example, on which the most negative reduced cost cycles
        // and Bland's rule does not: max ¾x₁ − 20x₂ + ½x₃ − 6x₄, whose
        // optimum is 5/4 at (1, 0, 1, 0)
        let a = vec![
            vec![0.25, -8.0, -1.0, 9.0],
            vec![0.5, -12.0, -0.5, 3.0],
            vec![0.0, 0.0, 1.0, 0.0],
        ];
        let c = [0.75, -20.0, 0.5, -6.0];
        let x = simplex_max(&a, &[0.0, 0.0, 1.0], &c).unwrap();
        let value: f64 = x.iter().zip(&c).map(|(x, c)| x * c).sum();
        assert!((value - 1.25).abs() < 1e-12, "{x:?}, value {value}");
    }

    #[test]
    fn the_quick_refusal_refuses_only_what_the_whole_programme_does() {
        // a two-band programme across durations either side of the
        // shortest that holds: the same answer, to the bit, either way
        let bands = [
            Band {
                lo_hz: 3.0,
                hi_hz: 4.1,
                zeta: 0.0075,
            },
            Band {
                lo_hz: 19.0,
                hi_hz: 25.7,
                zeta: 0.0075,
            },
        ];
        let points: Vec<(f64, f64)> = bands
            .iter()
            .flat_map(|b| b.grid(24).map(move |f| (f, b.zeta)))
            .collect();
        let coarse = quick_points(&points);
        assert!(!coarse.is_empty());
        let scan = Scan {
            start_s: 0.0,
            step_s: 0.01,
            period_s: 0.3,
            target: 0.05,
            points: &points,
            coarse: &coarse,
        };
        let mut held = 0;
        for k in 1..=120 {
            let duration_s = 0.005 * f64::from(k);
            let quick = scan.holds(11, duration_s);
            assert_eq!(quick, amplitudes(11, duration_s, &points, 0.05));
            held += usize::from(quick.is_some());
        }
        // both answers occur
        assert!(held > 0 && held < 120, "{held} of 120 durations held");
    }
}
