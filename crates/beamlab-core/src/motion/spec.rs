//! The hub command a scene asks for, as plain data (`MotionSpec`), and the
//! planner that turns it into a `Trajectory`. Every kind of docs/formats.md's
//! `[motion]` table is here: hold, move (four profiles), path, circle,
//! figure8, drawn, chirp and multisine.

use super::curve::{Curve, CurveShape};
use super::error::{MotionError, MotionField};
use super::excitation::{Excitation, Signal};
use super::path::{Corner, Path};
use super::profile::Profile;
use super::scalar::{Limits, plan_limited};
use super::trajectory::{Hold, Move, PiecewiseJerk, Trajectory};

/// The time shape of a straight move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MoveProfile {
    /// Minimum jerk (quintic polynomial).
    #[default]
    Quintic,
    /// Cycloidal (sine acceleration).
    Cycloidal,
    /// Trapezoidal velocity (acceleration jumps).
    Trapezoid,
    /// Jerk-limited S-curve (seven constant-jerk phases).
    Scurve,
}

impl MoveProfile {
    /// Parses the scene name.
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "quintic" => Self::Quintic,
            "cycloidal" => Self::Cycloidal,
            "trapezoid" => Self::Trapezoid,
            "scurve" => Self::Scurve,
            _ => return None,
        })
    }

    /// The scene name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Quintic => "quintic",
            Self::Cycloidal => "cycloidal",
            Self::Trapezoid => "trapezoid",
            Self::Scurve => "scurve",
        }
    }

    /// (peak v·T/D, peak a·T²/D, peak j·T³/D) of the normalised smooth profiles.
    fn peaks(self) -> (f64, f64, f64) {
        match self {
            Self::Cycloidal => (
                2.0,
                2.0 * std::f64::consts::PI,
                4.0 * std::f64::consts::PI.powi(2),
            ),
            _ => (1.875, 10.0 / 3f64.sqrt(), 60.0),
        }
    }
}

/// A planar hub command.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionSpec {
    /// The hub stays at `at_m`.
    Hold {
        /// m
        at_m: [f64; 2],
    },
    /// A straight rest-to-rest move.
    Move {
        /// m
        from_m: [f64; 2],
        /// m
        to_m: [f64; 2],
        /// s
        start_s: f64,
        /// s; derived from the limits when absent.
        duration_s: Option<f64>,
        /// Time shape.
        profile: MoveProfile,
        /// Optional limits.
        limits: Limits,
    },
    /// Through waypoints under limits.
    Path {
        /// m
        points_m: Vec<[f64; 2]>,
        /// s
        start_s: f64,
        /// Velocity and acceleration required.
        limits: Limits,
        /// Stop or blend.
        corner: Corner,
    },
    /// Hand-drawn points, resampled, smoothed and timed.
    Drawn {
        /// m, as drawn.
        points_m: Vec<[f64; 2]>,
        /// s
        start_s: f64,
        /// Velocity and acceleration required.
        limits: Limits,
    },
    /// Circle or figure-eight.
    Curve {
        /// m
        center_m: [f64; 2],
        /// Which curve.
        shape: CurveShape,
        /// s per lap.
        lap_s: f64,
        /// Laps.
        laps: f64,
        /// s
        start_s: f64,
    },
    /// Chirp or multisine along one axis.
    Excitation {
        /// m
        from_m: [f64; 2],
        /// 0 = X, 1 = Y.
        axis: usize,
        /// m
        amplitude_m: f64,
        /// s
        start_s: f64,
        /// s
        duration_s: f64,
        /// What is played.
        signal: Signal,
    },
}

impl MotionSpec {
    /// When the motion begins (s).
    pub fn start_s(&self) -> f64 {
        match self {
            Self::Hold { .. } => 0.0,
            Self::Move { start_s, .. }
            | Self::Path { start_s, .. }
            | Self::Drawn { start_s, .. }
            | Self::Curve { start_s, .. }
            | Self::Excitation { start_s, .. } => *start_s,
        }
    }

    /// Plans the trajectory; an error names the scene key at fault.
    pub fn build(&self) -> Result<Box<dyn Trajectory>, MotionError> {
        Ok(match self {
            Self::Hold { at_m } => Box::new(Hold { at_m: *at_m }),
            Self::Move {
                from_m,
                to_m,
                start_s,
                duration_s,
                profile,
                limits,
            } => plan_move(*from_m, *to_m, *start_s, *duration_s, *profile, *limits)?,
            Self::Path {
                points_m,
                start_s,
                limits,
                corner,
            } => Box::new(Path::through(points_m, *start_s, *limits, *corner)?),
            Self::Drawn {
                points_m,
                start_s,
                limits,
            } => Box::new(Path::drawn(points_m, *start_s, *limits)?),
            Self::Curve {
                center_m,
                shape,
                lap_s,
                laps,
                start_s,
            } => Box::new(Curve::new(*center_m, *shape, *lap_s, *laps, *start_s)?),
            Self::Excitation {
                from_m,
                axis,
                amplitude_m,
                start_s,
                duration_s,
                signal,
            } => Box::new(Excitation::new(
                *from_m,
                *axis,
                *amplitude_m,
                *start_s,
                *duration_s,
                signal.clone(),
            )?),
        })
    }
}

/// A straight rest-to-rest move from `from_m` to `to_m`.
///
/// Quintic and cycloidal: with a duration, that duration (an error if it
/// breaks a given limit, naming the shortest one that does not); without, the
/// shortest duration the given limits allow. Trapezoid and S-curve: see
/// `scalar::plan_limited`.
pub fn plan_move(
    from_m: [f64; 2],
    to_m: [f64; 2],
    start_s: f64,
    duration_s: Option<f64>,
    profile: MoveProfile,
    limits: Limits,
) -> Result<Box<dyn Trajectory>, MotionError> {
    let delta = [to_m[0] - from_m[0], to_m[1] - from_m[1]];
    let dist = delta[0].hypot(delta[1]);
    if !(dist.is_finite() && dist > 1e-12) {
        return Err(MotionError::new(
            MotionField::To,
            format!("{to_m:?}"),
            "a point different from the start point (a zero-length move)",
        ));
    }
    if let Some(t) = duration_s
        && !(t.is_finite() && t > 0.0)
    {
        return Err(MotionError::new(
            MotionField::Duration,
            t,
            "a duration > 0 s",
        ));
    }
    match profile {
        MoveProfile::Quintic | MoveProfile::Cycloidal => {
            let (cv, ca, cj) = profile.peaks();
            let mut t_min: f64 = 0.0;
            if let Some(v) = limits.velocity {
                t_min = t_min.max(cv * dist / v);
            }
            if let Some(a) = limits.acceleration {
                t_min = t_min.max((ca * dist / a).sqrt());
            }
            if let Some(j) = limits.jerk {
                t_min = t_min.max((cj * dist / j).cbrt());
            }
            let t = match duration_s {
                Some(t) if t < t_min * (1.0 - 1e-9) => {
                    return Err(MotionError::too_short(t, t_min));
                }
                Some(t) => t,
                None if t_min > 0.0 => t_min,
                None => {
                    return Err(MotionError::new(
                        MotionField::Duration,
                        "missing",
                        "a duration > 0 s, or limits (max_velocity, max_acceleration, max_jerk) to derive it from",
                    ));
                }
            };
            Ok(Box::new(Move {
                from_m,
                to_m,
                start_s,
                duration_s: t,
                profile: if profile == MoveProfile::Cycloidal {
                    Profile::Cycloidal
                } else {
                    Profile::Quintic
                },
            }))
        }
        MoveProfile::Trapezoid | MoveProfile::Scurve => {
            let speed = plan_limited(dist, duration_s, limits, profile == MoveProfile::Scurve)?;
            let dir = [delta[0] / dist, delta[1] / dist];
            Ok(Box::new(PiecewiseJerk::from_profile(
                from_m, dir, start_s, speed,
            )))
        }
    }
}
