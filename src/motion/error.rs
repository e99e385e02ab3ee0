//! Why a motion cannot be built: the scene key at fault, the value given and
//! what is allowed (the scene loader turns this into file:line:column).

use thiserror::Error;

/// A motion that cannot be planned.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{key} = {value} is not allowed: expected {allowed}")]
pub struct MotionError {
    /// The scene key, e.g. `motion.duration`.
    pub key: String,
    /// The value given (or "missing").
    pub value: String,
    /// What is allowed, in words.
    pub allowed: String,
}

impl MotionError {
    /// A new error for `key`.
    pub fn new(key: &str, value: impl ToString, allowed: impl Into<String>) -> Self {
        Self {
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// A duration shorter than the limits allow.
    pub fn too_short(duration_s: f64, shortest_s: f64) -> Self {
        Self::new(
            "motion.duration",
            duration_s,
            format!("at least {shortest_s:.6} s, the shortest move these limits allow"),
        )
    }
}

/// Checks an optional limit: absent, or finite and > 0.
pub fn check_limit(key: &str, v: Option<f64>) -> Result<Option<f64>, MotionError> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => {
            Err(MotionError::new(key, x, "a finite limit > 0"))
        }
        other => Ok(other),
    }
}
