//! `[motion]` resolved: the kind, its keys and their defaults, the limits,
//! and the motion planning's refusals placed at their keys.

use super::context::Ctx;
use super::error::SceneError;
use super::file::{MotionFile, SceneFile};
use super::schema;
use super::schema::word_or_default;
use crate::motion::{
    Corner, CurveShape, Limits, MotionField, MotionSpec, MoveProfile, Signal, Sweep, check_limit,
};

pub(crate) fn resolve_motion(cx: &Ctx, f: &SceneFile) -> Result<MotionSpec, SceneError> {
    let mo = &f.motion;
    let kind = word_or_default("motion.kind", mo.kind.as_deref());
    let from = cx.point("motion.from", &mo.from, [0.0, 0.0])?;
    let start_s = cx.number("motion.start", mo.start)?;
    let limit = |field, v| check_limit(field, v).map_err(|e| cx.motion(e));
    let limits = Limits {
        velocity: limit(MotionField::MaxVelocity, mo.max_velocity)?,
        acceleration: limit(MotionField::MaxAcceleration, mo.max_acceleration)?,
        jerk: limit(MotionField::MaxJerk, mo.max_jerk)?,
    };
    let points = |key: &str| -> Result<Vec<[f64; 2]>, SceneError> {
        let list = mo
            .points
            .as_ref()
            .ok_or_else(|| cx.invalid(key, "missing", "a list of points [[x, y], ...] in m"))?;
        list.iter()
            .map(|p| match p.as_slice() {
                [x, y] => Ok([*x, *y]),
                _ => Err(cx.invalid(key, format!("{p:?}"), "points of two numbers [x, y] in m")),
            })
            .collect()
    };
    check_kind_keys(cx, mo, kind)?;
    let axis = || match word_or_default("motion.axis", mo.axis.as_deref()) {
        "x" => Ok(0),
        "y" => Ok(1),
        other => Err(cx.invalid("motion.axis", other, "\"x\" or \"y\"")),
    };
    Ok(match kind {
        "hold" => MotionSpec::Hold { at_m: from },
        "move" => {
            let name = word_or_default("motion.profile", mo.profile.as_deref());
            let profile = MoveProfile::parse(name).ok_or_else(|| {
                cx.invalid(
                    "motion.profile",
                    name,
                    "\"quintic\", \"cycloidal\", \"trapezoid\" or \"scurve\"",
                )
            })?;
            MotionSpec::Move {
                from_m: from,
                to_m: cx.point("motion.to", &mo.to, [0.05, 0.0])?,
                start_s,
                duration_s: mo.duration,
                profile,
                limits,
            }
        }
        "path" => {
            let corner = corner(cx, &mo.corner)?;
            MotionSpec::Path {
                points_m: points("motion.points")?,
                start_s,
                limits,
                corner,
            }
        }
        "drawn" => MotionSpec::Drawn {
            points_m: points("motion.points")?,
            start_s,
            limits,
        },
        "circle" | "figure8" => {
            let shape = if kind == "circle" {
                CurveShape::Circle {
                    radius_m: cx.number("motion.radius", mo.radius)?,
                }
            } else {
                let size = cx.point("motion.size", &mo.size, [0.1, 0.05])?;
                CurveShape::Figure8 { size_m: size }
            };
            MotionSpec::Curve {
                center_m: cx.point("motion.center", &mo.center, from)?,
                shape,
                lap_s: cx.positive(
                    "motion.duration",
                    mo.duration,
                    if kind == "circle" { 1.0 } else { 2.0 },
                )?,
                laps: cx.number("motion.laps", mo.laps)?,
                start_s,
            }
        }
        "chirp" | "multisine" => {
            let signal = signal(cx, mo, kind)?;
            MotionSpec::Excitation {
                from_m: from,
                axis: axis()?,
                amplitude_m: cx.number("motion.amplitude", mo.amplitude)?,
                start_s,
                duration_s: cx.positive("motion.duration", mo.duration, 20.0)?,
                signal,
            }
        }
        _ => unreachable!("kinds checked above"),
    })
}

/// Refuses a motion kind that is none, and the keys of other kinds
/// (`schema::MOTION_KEYS`), so a typo'd kind does not go unnoticed; a kind
/// switched by --set may leave the old kind's keys behind.
fn check_kind_keys(cx: &Ctx, mo: &MotionFile, kind: &str) -> Result<(), SceneError> {
    let allowed = schema::motion_keys(kind).ok_or_else(|| {
        cx.invalid(
            "motion.kind",
            kind,
            format!("one of {}", schema::MOTION_KINDS.join(", ")),
        )
    })?;
    let kind_overridden = cx.overridden
        && cx
            .overrides
            .iter()
            .any(|o| o.trim_start().starts_with("motion.kind="));
    for key in mo.given_keys() {
        if !kind_overridden && key != "kind" && !allowed.contains(&key) {
            return Err(cx.invalid(
                &format!("motion.{key}"),
                "given",
                format!("only {} with kind = \"{kind}\"", allowed.join(", ")),
            ));
        }
    }
    Ok(())
}

/// A path's corners: stopped at ("stop", the default), or blended with
/// arcs of a radius (m).
fn corner(cx: &Ctx, given: &Option<toml::Value>) -> Result<Corner, SceneError> {
    Ok(match given {
        None => Corner::Stop,
        Some(toml::Value::String(s)) if s == "stop" => Corner::Stop,
        Some(toml::Value::Float(r)) => Corner::Blend(*r),
        Some(toml::Value::Integer(r)) => Corner::Blend(*r as f64),
        Some(other) => {
            return Err(cx.invalid("motion.corner", other, "\"stop\" or a blend radius > 0 m"));
        }
    })
}

/// An excitation's signal: a chirp's sweep from f0 to f1, or a multisine's
/// frequencies.
fn signal(cx: &Ctx, mo: &MotionFile, kind: &str) -> Result<Signal, SceneError> {
    if kind == "chirp" {
        let sweep = match word_or_default("motion.sweep", mo.sweep.as_deref()) {
            "linear" => Sweep::Linear,
            "exponential" => Sweep::Exponential,
            other => {
                return Err(cx.invalid("motion.sweep", other, "\"linear\" or \"exponential\""));
            }
        };
        Ok(Signal::Chirp {
            f0_hz: cx.number("motion.f0", mo.f0)?,
            f1_hz: cx.number("motion.f1", mo.f1)?,
            sweep,
        })
    } else {
        Ok(Signal::Multisine {
            freqs_hz: mo.freqs.clone().ok_or_else(|| {
                cx.invalid("motion.freqs", "missing", "a list of frequencies in Hz")
            })?,
        })
    }
}
