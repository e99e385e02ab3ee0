//! One-dimensional motion along a line or a path: a progress s(t) made of
//! constant-jerk pieces (the acceleration may jump between pieces, as in a
//! trapezoidal velocity profile), exact at every breakpoint, and the planners
//! that build one from a distance, a duration and velocity / acceleration /
//! jerk limits.

use super::error::{MotionError, MotionField};

/// One piece: `dur_s` long, starting with acceleration `a0`, constant jerk `j`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// s
    pub dur_s: f64,
    /// Acceleration at the piece's start (m/s²).
    pub a0: f64,
    /// Jerk (m/s³).
    pub jerk: f64,
}

/// s(t) from pieces, starting at progress 0 with velocity `v0`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    pieces: Vec<Piece>,
    /// (t, s, v) at each piece start, and one after the last.
    knots: Vec<(f64, f64, f64)>,
}

impl SpeedProfile {
    /// Builds a profile from its pieces (zero-length pieces dropped).
    pub fn new(v0: f64, pieces: Vec<Piece>) -> Self {
        let pieces: Vec<Piece> = pieces.into_iter().filter(|p| p.dur_s > 0.0).collect();
        let mut knots = Vec::with_capacity(pieces.len() + 1);
        let (mut t, mut s, mut v) = (0.0, 0.0, v0);
        knots.push((t, s, v));
        for p in &pieces {
            let d = p.dur_s;
            s += v * d + 0.5 * p.a0 * d * d + p.jerk * d * d * d / 6.0;
            v += p.a0 * d + 0.5 * p.jerk * d * d;
            t += d;
            knots.push((t, s, v));
        }
        Self { pieces, knots }
    }

    /// Total time (s).
    pub fn duration_s(&self) -> f64 {
        self.knots.last().map(|k| k.0).unwrap_or(0.0)
    }

    /// Total progress (m).
    pub fn distance_m(&self) -> f64 {
        self.knots.last().map(|k| k.1).unwrap_or(0.0)
    }

    /// Velocity at the end (m/s).
    pub fn end_velocity(&self) -> f64 {
        self.knots.last().map(|k| k.2).unwrap_or(0.0)
    }

    /// The piece boundaries, relative to the start (s).
    pub fn breakpoints_s(&self) -> impl Iterator<Item = f64> + '_ {
        self.knots.iter().map(|k| k.0)
    }

    /// (s, v, a) at time `t` from the start; before it at rest at 0 with v0,
    /// after the end coasting at the final velocity.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (_, _, v0) = self.knots[0];
        if t <= 0.0 {
            return (v0 * t, v0, 0.0);
        }
        // pieces are few (≤ 8) in moves; a binary search keeps long paths fast
        let i = self.knots.partition_point(|k| k.0 <= t).saturating_sub(1);
        if i >= self.pieces.len() {
            let (te, se, ve) = *self.knots.last().expect("knots are never empty");
            return (se + ve * (t - te), ve, 0.0);
        }
        let (t0, s0, v0) = self.knots[i];
        let p = self.pieces[i];
        let u = t - t0;
        (
            s0 + v0 * u + 0.5 * p.a0 * u * u + p.jerk * u * u * u / 6.0,
            v0 + p.a0 * u + 0.5 * p.jerk * u * u,
            p.a0 + p.jerk * u,
        )
    }
}

/// Velocity, acceleration and jerk limits; `None` is unlimited.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Limits {
    /// m/s
    pub velocity: Option<f64>,
    /// m/s²
    pub acceleration: Option<f64>,
    /// m/s³
    pub jerk: Option<f64>,
}

/// Acceleration phase from rest to `vp` with peak acceleration ≤ `a` and jerk
/// `j` (infinite: a trapezoid): (jerk time, constant-acceleration time, peak acceleration).
fn accel_phase(vp: f64, a: f64, j: f64) -> (f64, f64, f64) {
    if j.is_infinite() {
        return (0.0, vp / a, a);
    }
    let tj = (a / j).min((vp / j).sqrt());
    let ap = j * tj;
    (tj, (vp / ap - tj).max(0.0), ap)
}

/// Time to accelerate from rest to `vp`.
fn accel_time(vp: f64, a: f64, j: f64) -> f64 {
    let (tj, tc, _) = accel_phase(vp, a, j);
    2.0 * tj + tc
}

/// Rest-to-rest duration over `d` with peak velocity `vp` (symmetric phases).
fn total_time(d: f64, vp: f64, a: f64, j: f64) -> f64 {
    accel_time(vp, a, j) + d / vp
}

/// The symmetric rest-to-rest profile over `d` with peak velocity `vp`.
fn rest_to_rest(d: f64, vp: f64, a: f64, j: f64) -> SpeedProfile {
    let (tj, tc, ap) = accel_phase(vp, a, j);
    let ta = 2.0 * tj + tc;
    let cruise = (d / vp - ta).max(0.0);
    let jj = if j.is_infinite() { 0.0 } else { j };
    SpeedProfile::new(
        0.0,
        vec![
            Piece {
                dur_s: tj,
                a0: 0.0,
                jerk: jj,
            },
            Piece {
                dur_s: tc,
                a0: ap,
                jerk: 0.0,
            },
            Piece {
                dur_s: tj,
                a0: ap,
                jerk: -jj,
            },
            Piece {
                dur_s: cruise,
                a0: 0.0,
                jerk: 0.0,
            },
            Piece {
                dur_s: tj,
                a0: 0.0,
                jerk: -jj,
            },
            Piece {
                dur_s: tc,
                a0: -ap,
                jerk: 0.0,
            },
            Piece {
                dur_s: tj,
                a0: -ap,
                jerk: jj,
            },
        ],
    )
}

/// Bisection of a decreasing function for f(x) = target on (lo, hi].
fn solve_decreasing(f: impl Fn(f64) -> f64, target: f64, lo: f64, hi: f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(m) > target {
            a = m;
        } else {
            b = m;
        }
        if b - a <= 1e-15 * b {
            break;
        }
    }
    b
}

/// The time-optimal peak velocity over `d` under the limits.
fn optimal_peak(d: f64, v: f64, a: f64, j: f64) -> f64 {
    // distance of accelerating to vp and back: vp · t_acc(vp)
    let dist = |vp: f64| vp * accel_time(vp, a, j);
    if v.is_finite() && dist(v) <= d {
        return v;
    }
    let hi = if v.is_finite() {
        v
    } else {
        (a * d).sqrt().max((d * d * j).cbrt()).max(1e-300) * 4.0
    };
    // dist is increasing in vp: find dist(vp) = d
    solve_decreasing(|x| -dist(x), -d, 0.0, hi)
}

/// A rest-to-rest trapezoidal (`jerk_limited` false) or jerk-limited S-curve
/// (true) profile over `distance_m`.
///
/// - With `duration_s` and no limits: the "thirds" shape (accelerate for a third
///   of the time, coast a third, brake a third; the S-curve spends a third of each
///   ramp on each jerk phase).
/// - With the limits (velocity and acceleration, and jerk for the S-curve; all are
///   required): the shortest move; with a duration as well, that duration,
///   reached by lowering the peak velocity, or an error naming the shortest
///   possible one if the limits cannot fit it.
pub fn plan_limited(
    distance_m: f64,
    duration_s: Option<f64>,
    limits: Limits,
    jerk_limited: bool,
) -> Result<SpeedProfile, MotionError> {
    let d = distance_m;
    let given = limits.velocity.is_some() || limits.acceleration.is_some() || limits.jerk.is_some();
    if !given {
        let t = duration_s.ok_or_else(|| {
            MotionError::new(
                MotionField::Duration,
                "missing",
                "a duration, or the limits max_velocity and max_acceleration (and max_jerk for scurve)",
            )
        })?;
        let vp = 1.5 * d / t;
        return Ok(if jerk_limited {
            rest_to_rest(d, vp, 6.75 * d / (t * t), 60.75 * d / (t * t * t))
        } else {
            rest_to_rest(d, vp, 4.5 * d / (t * t), f64::INFINITY)
        });
    }
    let need = |x: Option<f64>, field: MotionField| {
        x.ok_or_else(|| {
            MotionError::new(
                field,
                "missing",
                format!(
                    "a limit > 0: a {} move with limits needs max_velocity, max_acceleration{}",
                    if jerk_limited { "scurve" } else { "trapezoid" },
                    if jerk_limited { " and max_jerk" } else { "" }
                ),
            )
        })
    };
    let v = need(limits.velocity, MotionField::MaxVelocity)?;
    let a = need(limits.acceleration, MotionField::MaxAcceleration)?;
    let j = if jerk_limited {
        need(limits.jerk, MotionField::MaxJerk)?
    } else {
        f64::INFINITY
    };
    let vp_opt = optimal_peak(d, v, a, j);
    let t_min = total_time(d, vp_opt, a, j);
    match duration_s {
        None => Ok(rest_to_rest(d, vp_opt, a, j)),
        Some(t) if t < t_min * (1.0 - 1e-9) => Err(MotionError::too_short(t, t_min)),
        Some(t) => {
            let vp = solve_decreasing(|x| total_time(d, x, a, j), t, 0.0, vp_opt);
            Ok(rest_to_rest(d, vp, a, j))
        }
    }
}

/// A change of speed from `v_in` to `v_out` over `length_m`, never above `v_max`,
/// with tangential acceleration ±`a_max` (a trapezoid in speed). The caller
/// ensures |v_out² − v_in²| ≤ 2 a_max L.
pub fn speed_change(v_in: f64, v_out: f64, length_m: f64, v_max: f64, a_max: f64) -> SpeedProfile {
    let a = a_max;
    let vp = v_max
        .min(((2.0 * a * length_m + v_in * v_in + v_out * v_out) / 2.0).sqrt())
        .max(v_in.max(v_out));
    let t_up = (vp - v_in) / a;
    let t_down = (vp - v_out) / a;
    let d_up = (vp * vp - v_in * v_in) / (2.0 * a);
    let d_down = (vp * vp - v_out * v_out) / (2.0 * a);
    let cruise = if vp > 0.0 {
        ((length_m - d_up - d_down) / vp).max(0.0)
    } else {
        0.0
    };
    SpeedProfile::new(
        v_in,
        vec![
            Piece {
                dur_s: t_up,
                a0: a,
                jerk: 0.0,
            },
            Piece {
                dur_s: cruise,
                a0: 0.0,
                jerk: 0.0,
            },
            Piece {
                dur_s: t_down,
                a0: -a,
                jerk: 0.0,
            },
        ],
    )
}
