//! Paths through waypoints in the hub's plane, timed under velocity and
//! acceleration limits: stopping at every corner (each leg a rest-to-rest
//! move), or blending corners with circular arcs of a radius. On a blended
//! path the arcs run at constant speed (centripetal acceleration v²/r ≤ a_max)
//! and all speed changes happen on the straight pieces (tangential
//! acceleration ≤ a_max), so |v| ≤ v_max and |a| ≤ a_max hold everywhere.
//! Drawn paths (raw mouse points) are resampled, smoothed and timed the same way.

use super::error::{MotionError, MotionField};
use super::scalar::{Limits, Piece, SpeedProfile, plan_limited, speed_change};
use super::trajectory::{Kinematics, Trajectory};

/// How a path takes its corners.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Corner {
    /// Come to rest at every waypoint.
    Stop,
    /// Blend with a circular arc of this radius (m), smaller where the legs are short.
    Blend(f64),
}

/// The shape of one piece of a path.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    /// From `start` along the unit vector `dir`.
    Line { start: [f64; 2], dir: [f64; 2] },
    /// Around `center` with `radius`, from angle `theta0`, turning with `sign` (+1 counter-clockwise).
    Arc {
        center: [f64; 2],
        radius: f64,
        theta0: f64,
        sign: f64,
    },
}

/// One timed piece.
#[derive(Debug, Clone, PartialEq)]
struct Segment {
    t0_s: f64,
    shape: Shape,
    speed: SpeedProfile,
}

/// A timed planar path.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    start_s: f64,
    segments: Vec<Segment>,
    first_m: [f64; 2],
    last_m: [f64; 2],
    end_s: f64,
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}
fn unit(a: [f64; 2]) -> [f64; 2] {
    let n = norm(a);
    [a[0] / n, a[1] / n]
}
fn add_scaled(a: [f64; 2], d: [f64; 2], s: f64) -> [f64; 2] {
    [a[0] + d[0] * s, a[1] + d[1] * s]
}

/// Removes repeated points (closer than `tol_m`) and interior points on a straight line.
fn clean(points: &[[f64; 2]], tol_m: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    for &p in points {
        if out.last().is_none_or(|q| norm(sub(p, *q)) > tol_m) {
            out.push(p);
        }
    }
    let mut i = 1;
    while i + 1 < out.len() {
        let d1 = unit(sub(out[i], out[i - 1]));
        let d2 = unit(sub(out[i + 1], out[i]));
        let cross = d1[0] * d2[1] - d1[1] * d2[0];
        let dot = d1[0] * d2[0] + d1[1] * d2[1];
        if cross.abs() < 1e-12 && dot > 0.0 {
            out.remove(i);
        } else {
            i += 1;
        }
    }
    out
}

/// Checks the points: at least two distinct ones, all finite.
fn check_points(points: &[[f64; 2]]) -> Result<Vec<[f64; 2]>, MotionError> {
    if let Some(p) = points
        .iter()
        .find(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(MotionError::new(
            MotionField::Points,
            format!("{p:?}"),
            "finite points [x, y] in m",
        ));
    }
    let pts = clean(points, 1e-9);
    if pts.len() < 2 {
        return Err(MotionError::new(
            MotionField::Points,
            format!("{} distinct point(s)", pts.len()),
            "at least two distinct points [x, y] (m)",
        ));
    }
    Ok(pts)
}

impl Path {
    /// A path through `points`, starting at `start_s`, under `limits`
    /// (velocity and acceleration required; jerk only with `Corner::Stop`,
    /// where each leg becomes an S-curve).
    pub fn through(
        points: &[[f64; 2]],
        start_s: f64,
        limits: Limits,
        corner: Corner,
    ) -> Result<Self, MotionError> {
        Self::through_with(points, start_s, limits, corner, 0.5)
    }

    /// `through` with the largest share of a leg an arc's tangent may take:
    /// 0.5 lets arcs meet, smaller keeps straight room for speed changes.
    fn through_with(
        points: &[[f64; 2]],
        start_s: f64,
        limits: Limits,
        corner: Corner,
        tangent_fraction: f64,
    ) -> Result<Self, MotionError> {
        let pts = check_points(points)?;
        let v_max = limits.velocity.ok_or_else(|| {
            MotionError::new(
                MotionField::MaxVelocity,
                "missing",
                "a velocity limit > 0 m/s for a path",
            )
        })?;
        let a_max = limits.acceleration.ok_or_else(|| {
            MotionError::new(
                MotionField::MaxAcceleration,
                "missing",
                "an acceleration limit > 0 m/s² for a path",
            )
        })?;
        let mut segments = Vec::new();
        let mut t = 0.0;
        let mut push = |segments: &mut Vec<Segment>, shape: Shape, speed: SpeedProfile| {
            let d = speed.duration_s();
            if d > 0.0 {
                segments.push(Segment {
                    t0_s: t,
                    shape,
                    speed,
                });
                t += d;
            }
        };
        match corner {
            Corner::Stop => {
                for w in pts.windows(2) {
                    let delta = sub(w[1], w[0]);
                    let speed = plan_limited(norm(delta), None, limits, limits.jerk.is_some())?;
                    push(
                        &mut segments,
                        Shape::Line {
                            start: w[0],
                            dir: unit(delta),
                        },
                        speed,
                    );
                }
            }
            Corner::Blend(radius) => {
                if !(radius.is_finite() && radius > 0.0) {
                    return Err(MotionError::new(
                        MotionField::Corner,
                        radius,
                        "\"stop\" or a blend radius > 0 m",
                    ));
                }
                if limits.jerk.is_some() {
                    return Err(MotionError::new(
                        MotionField::MaxJerk,
                        limits.jerk.unwrap_or_default(),
                        "no jerk limit on a blended path (it applies with corner = \"stop\")",
                    ));
                }
                Self::blend(
                    &pts,
                    radius,
                    tangent_fraction,
                    v_max,
                    a_max,
                    &mut |shape, speed| push(&mut segments, shape, speed),
                );
            }
        }
        let end_s = start_s + t;
        Ok(Self {
            start_s,
            segments,
            first_m: pts[0],
            last_m: *pts.last().expect("two points at least"),
            end_s,
        })
    }

    /// Lays out lines and arcs for a blended path and times them.
    fn blend(
        pts: &[[f64; 2]],
        radius: f64,
        tangent_fraction: f64,
        v_max: f64,
        a_max: f64,
        emit: &mut dyn FnMut(Shape, SpeedProfile),
    ) {
        let n = pts.len();
        let legs: Vec<f64> = pts.windows(2).map(|w| norm(sub(w[1], w[0]))).collect();
        let dirs: Vec<[f64; 2]> = pts.windows(2).map(|w| unit(sub(w[1], w[0]))).collect();
        let bends = corner_bends(&dirs, &legs, radius, tangent_fraction, (v_max, a_max));
        // straight lengths between bends (node 0 = start, node n-1 = end)
        let straight: Vec<f64> = (0..n - 1)
            .map(|i| {
                let before = if i >= 1 { bends[i - 1].tangent_m } else { 0.0 };
                let after = if i + 1 < n - 1 {
                    bends[i].tangent_m
                } else {
                    0.0
                };
                (legs[i] - before - after).max(0.0)
            })
            .collect();
        let v = node_speeds(&bends, &straight, a_max);
        for i in 0..n - 1 {
            let before = if i >= 1 { bends[i - 1].tangent_m } else { 0.0 };
            let start = add_scaled(pts[i], dirs[i], before);
            emit(
                Shape::Line {
                    start,
                    dir: dirs[i],
                },
                speed_change(v[i], v[i + 1], straight[i], v_max, a_max),
            );
            if i + 1 < n - 1 {
                let b = &bends[i];
                if b.radius_m > 0.0 && v[i + 1] > 0.0 {
                    let d = dirs[i];
                    let at = add_scaled(start, d, straight[i]);
                    // the center lies to the left (sign +1) or right of the travel direction
                    let normal = [-d[1] * b.sign, d[0] * b.sign];
                    let center = add_scaled(at, normal, b.radius_m);
                    let theta0 = (at[1] - center[1]).atan2(at[0] - center[0]);
                    let length = b.radius_m * b.angle;
                    emit(
                        Shape::Arc {
                            center,
                            radius: b.radius_m,
                            theta0,
                            sign: b.sign,
                        },
                        SpeedProfile::new(
                            v[i + 1],
                            vec![Piece {
                                dur_s: length / v[i + 1],
                                a0: 0.0,
                                jerk: 0.0,
                            }],
                        ),
                    );
                }
            }
        }
    }

    /// A path drawn by hand: `points` as recorded (any spacing, repeats and
    /// jitter allowed) are resampled at even arc length, smoothed by a moving
    /// average that keeps the end points, and timed as a blended path under
    /// the limits. It passes within a fraction of a millimetre of a smooth
    /// drawing (the tests state the bound).
    pub fn drawn(points: &[[f64; 2]], start_s: f64, limits: Limits) -> Result<Self, MotionError> {
        let pts = check_points(points)?;
        let mut cum = vec![0.0];
        for w in pts.windows(2) {
            cum.push(cum.last().copied().unwrap_or(0.0) + norm(sub(w[1], w[0])));
        }
        let total = *cum.last().unwrap_or(&0.0);
        // even spacing: fine enough to follow the drawing, coarse enough to stay cheap
        let count = ((total / 5e-4).ceil() as usize).clamp(8, 2000);
        let mut resampled = Vec::with_capacity(count + 1);
        let mut j = 0;
        for k in 0..=count {
            let s = total * k as f64 / count as f64;
            while j + 2 < cum.len() && cum[j + 1] < s {
                j += 1;
            }
            let seg = (cum[j + 1] - cum[j]).max(1e-300);
            let u = ((s - cum[j]) / seg).clamp(0.0, 1.0);
            resampled.push([
                pts[j][0] + (pts[j + 1][0] - pts[j][0]) * u,
                pts[j][1] + (pts[j + 1][1] - pts[j][1]) * u,
            ]);
        }
        // a moving average over ±3 samples removes the hand's jitter
        let half = 3usize;
        let m = resampled.len();
        let smooth: Vec<[f64; 2]> = (0..m)
            .map(|i| {
                let w = half.min(i).min(m - 1 - i);
                let (mut x, mut y) = (0.0, 0.0);
                for p in &resampled[i - w..=i + w] {
                    x += p[0];
                    y += p[1];
                }
                let c = (2 * w + 1) as f64;
                [x / c, y / c]
            })
            .collect();
        let spacing = total / count as f64;
        // arcs take a quarter of each leg, leaving half of it straight so the
        // speed can change along the drawing
        Self::through_with(
            &smooth,
            start_s,
            limits,
            Corner::Blend(100.0 * spacing.max(1e-6)),
            0.25,
        )
    }

    /// The path's length along its pieces (m).
    pub fn length_m(&self) -> f64 {
        self.segments.iter().map(|s| s.speed.distance_m()).sum()
    }
}

impl Trajectory for Path {
    fn sample(&self, t_s: f64) -> Kinematics {
        let u = t_s - self.start_s;
        let at_rest = |p: [f64; 2]| Kinematics {
            pos_m: p,
            ..Default::default()
        };
        if u <= 0.0 || self.segments.is_empty() {
            return at_rest(self.first_m);
        }
        if t_s >= self.end_s {
            return at_rest(self.last_m);
        }
        let i = self
            .segments
            .partition_point(|s| s.t0_s <= u)
            .saturating_sub(1);
        let seg = &self.segments[i];
        let (s, v, a) = seg.speed.eval(u - seg.t0_s);
        match seg.shape {
            Shape::Line { start, dir } => Kinematics {
                pos_m: add_scaled(start, dir, s),
                vel_m_s: [dir[0] * v, dir[1] * v],
                acc_m_s2: [dir[0] * a, dir[1] * a],
            },
            Shape::Arc {
                center,
                radius,
                theta0,
                sign,
            } => {
                let th = theta0 + sign * s / radius;
                let (sn, cs) = th.sin_cos();
                let tan = [-sn * sign, cs * sign];
                let inward = [-cs, -sn];
                let cen = v * v / radius;
                Kinematics {
                    pos_m: [center[0] + radius * cs, center[1] + radius * sn],
                    vel_m_s: [tan[0] * v, tan[1] * v],
                    acc_m_s2: [tan[0] * a + inward[0] * cen, tan[1] * a + inward[1] * cen],
                }
            }
        }
    }
    fn end_time_s(&self) -> f64 {
        self.end_s
    }
    fn breakpoints_s(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        for s in &self.segments {
            out.extend(s.speed.breakpoints_s().map(|t| t + s.t0_s + self.start_s));
        }
        out.dedup();
        out
    }
}
/// A blended corner: its tangent length, radius, turn angle, turn sign
/// (+1 to the left) and arc speed.
struct Bend {
    tangent_m: f64,
    radius_m: f64,
    angle: f64,
    sign: f64,
    speed: f64,
}

/// The bend at each interior corner between legs of directions `dirs` and
/// lengths `legs`: an arc of `radius` (less where the tangents would take
/// more than `tangent_fraction` of a leg, so two arcs never overlap), run at
/// the speed its centripetal acceleration allows; a reversal stops, no arc.
fn corner_bends(
    dirs: &[[f64; 2]],
    legs: &[f64],
    radius: f64,
    tangent_fraction: f64,
    (v_max, a_max): (f64, f64),
) -> Vec<Bend> {
    let mut bends: Vec<Bend> = Vec::with_capacity(dirs.len().saturating_sub(1));
    for k in 1..dirs.len() {
        let (d1, d2) = (dirs[k - 1], dirs[k]);
        let dot = (d1[0] * d2[0] + d1[1] * d2[1]).clamp(-1.0, 1.0);
        let cross = d1[0] * d2[1] - d1[1] * d2[0];
        let angle = dot.acos();
        if angle > std::f64::consts::PI - 1e-6 {
            bends.push(Bend {
                tangent_m: 0.0,
                radius_m: 0.0,
                angle: 0.0,
                sign: 1.0,
                speed: 0.0,
            });
            continue;
        }
        let half = (0.5 * angle).tan();
        let tangent = (radius * half).min(tangent_fraction * legs[k - 1].min(legs[k]));
        let r = tangent / half;
        bends.push(Bend {
            tangent_m: tangent,
            radius_m: r,
            angle,
            sign: cross.signum(),
            speed: v_max.min((a_max * r).sqrt()),
        });
    }
    bends
}

/// The speeds at the nodes (start, each bend, end): 0 at the ends, the arc
/// speeds between, then lowered so every straight can make its speed change
/// at ±a_max.
fn node_speeds(bends: &[Bend], straight: &[f64], a_max: f64) -> Vec<f64> {
    let mut v: Vec<f64> = std::iter::once(0.0)
        .chain(bends.iter().map(|b| b.speed))
        .chain(std::iter::once(0.0))
        .collect();
    for i in 1..v.len() {
        v[i] = v[i].min((v[i - 1] * v[i - 1] + 2.0 * a_max * straight[i - 1]).sqrt());
    }
    for i in (0..v.len() - 1).rev() {
        v[i] = v[i].min((v[i + 1] * v[i + 1] + 2.0 * a_max * straight[i]).sqrt());
    }
    v
}
