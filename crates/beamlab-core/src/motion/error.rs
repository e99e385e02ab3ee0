//! Why a motion cannot be built: the field at fault, the value given and
//! what is allowed. The motion layer names its fields, not where a scene file
//! writes them: `scene::param_keys` maps a field to its key (and the loader
//! the key to file:line:column).

use std::fmt;

use thiserror::Error;

/// One field of a motion's description.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MotionField {
    /// The move's (or lap's, or signal's) duration (s).
    Duration,
    /// A move's end point (m).
    To,
    /// A circle's radius (m).
    Radius,
    /// A figure eight's width and height (m).
    Size,
    /// How many laps a closed curve runs.
    Laps,
    /// A path's points (m).
    Points,
    /// The velocity limit (m/s).
    MaxVelocity,
    /// The acceleration limit (m/s²).
    MaxAcceleration,
    /// The jerk limit (m/s³).
    MaxJerk,
    /// How a path turns its corners.
    Corner,
    /// An excitation's amplitude (m).
    Amplitude,
    /// A sweep's start frequency (Hz).
    F0,
    /// A sweep's end frequency (Hz).
    F1,
    /// A multisine's frequencies (Hz).
    Freqs,
    /// A recorded signal's samples (not written in a scene).
    Samples,
}

impl MotionField {
    /// Every field, for tables and tests.
    pub const ALL: [MotionField; 15] = [
        MotionField::Duration,
        MotionField::To,
        MotionField::Radius,
        MotionField::Size,
        MotionField::Laps,
        MotionField::Points,
        MotionField::MaxVelocity,
        MotionField::MaxAcceleration,
        MotionField::MaxJerk,
        MotionField::Corner,
        MotionField::Amplitude,
        MotionField::F0,
        MotionField::F1,
        MotionField::Freqs,
        MotionField::Samples,
    ];

    /// The field in words, as a message outside a scene names it.
    pub fn words(self) -> &'static str {
        match self {
            MotionField::Duration => "the duration",
            MotionField::To => "the end point",
            MotionField::Radius => "the radius",
            MotionField::Size => "the size",
            MotionField::Laps => "the number of laps",
            MotionField::Points => "the points",
            MotionField::MaxVelocity => "the velocity limit",
            MotionField::MaxAcceleration => "the acceleration limit",
            MotionField::MaxJerk => "the jerk limit",
            MotionField::Corner => "the corner",
            MotionField::Amplitude => "the amplitude",
            MotionField::F0 => "the start frequency",
            MotionField::F1 => "the end frequency",
            MotionField::Freqs => "the frequencies",
            MotionField::Samples => "the recorded samples",
        }
    }
}

impl fmt::Display for MotionField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.words())
    }
}

/// A motion that cannot be planned.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{field} = {value} is not allowed: expected {allowed}")]
pub struct MotionError {
    /// The field at fault.
    pub field: MotionField,
    /// The value given (or "missing").
    pub value: String,
    /// What is allowed, in words.
    pub allowed: String,
}

impl MotionError {
    /// A new error for `field`.
    pub fn new(field: MotionField, value: impl ToString, allowed: impl Into<String>) -> Self {
        Self {
            field,
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// A duration shorter than the limits allow.
    pub fn too_short(duration_s: f64, shortest_s: f64) -> Self {
        Self::new(
            MotionField::Duration,
            duration_s,
            format!("at least {shortest_s:.6} s, the shortest move these limits allow"),
        )
    }
}

/// Checks an optional limit: absent, or finite and > 0.
pub fn check_limit(field: MotionField, v: Option<f64>) -> Result<Option<f64>, MotionError> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => {
            Err(MotionError::new(field, x, "a finite limit > 0"))
        }
        other => Ok(other),
    }
}
