//! The context a scene is resolved in: its text, its path and the `--set`
//! overrides, so every refusal names where the value was written.

use super::error::SceneError;
use super::locate::locate_key;
use crate::motion::MotionError;

/// Where a scene's text came from, so an error can name its file, line and
/// column (or `--set`): what every resolving function is handed.
pub(crate) struct Ctx<'a> {
    /// The scene file's text.
    pub(crate) text: &'a str,
    /// Its path as shown.
    pub(crate) path: &'a str,
    /// `--set` overrides were applied.
    pub(crate) overridden: bool,
    /// The overrides, as given.
    pub(crate) overrides: &'a [String],
}

impl Ctx<'_> {
    pub(crate) fn location(&self, key: &str) -> String {
        if self.overridden {
            let prefix = format!("{key}=");
            if self
                .overrides
                .iter()
                .any(|o| o.trim_start().starts_with(&prefix))
            {
                return super::error::OVERRIDE_LOCATION.to_string();
            }
        }
        match locate_key(self.text, key) {
            Some((l, c)) => format!("{}:{l}:{c}", self.path),
            None => self.path.to_string(),
        }
    }

    pub(crate) fn invalid(
        &self,
        key: &str,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> SceneError {
        SceneError::Invalid {
            location: self.location(key),
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// A motion planning error at its key.
    pub(crate) fn motion(&self, e: MotionError) -> SceneError {
        let key = super::param_keys::motion_key(e.field).unwrap_or("motion");
        self.invalid(key, e.value, e.allowed)
    }

    /// `v`, or the schema's default for `key`, refused unless the schema's
    /// range for it allows it (`scene::schema`: the one place for both).
    pub(crate) fn number(&self, key: &str, v: Option<f64>) -> Result<f64, SceneError> {
        let Some(k) = super::schema::key(key) else {
            return Err(self.invalid(key, "given", "a key the scene schema knows"));
        };
        let x = v.unwrap_or_else(|| super::schema::default_number(key));
        if k.range.allows(x) {
            Ok(x)
        } else {
            Err(self.invalid(key, super::schema::readable(x), k.allowed()))
        }
    }

    /// `v` (or `default`), refused unless finite and > 0.
    pub(crate) fn positive(
        &self,
        key: &str,
        v: Option<f64>,
        default: f64,
    ) -> Result<f64, SceneError> {
        self.checked(
            key,
            v.unwrap_or(default),
            |x| x > 0.0,
            "a finite number > 0",
        )
    }

    /// `v` (or `default`), refused unless finite and ≥ 0.
    pub(crate) fn non_negative(
        &self,
        key: &str,
        v: Option<f64>,
        default: f64,
    ) -> Result<f64, SceneError> {
        self.checked(
            key,
            v.unwrap_or(default),
            |x| x >= 0.0,
            "a finite number ≥ 0",
        )
    }

    fn checked(
        &self,
        key: &str,
        x: f64,
        ok: impl Fn(f64) -> bool,
        allowed: &str,
    ) -> Result<f64, SceneError> {
        if x.is_finite() && ok(x) {
            Ok(x)
        } else {
            Err(self.invalid(key, x, allowed))
        }
    }

    pub(crate) fn point(
        &self,
        key: &str,
        v: &Option<Vec<f64>>,
        default: [f64; 2],
    ) -> Result<[f64; 2], SceneError> {
        match v {
            None => Ok(default),
            Some(p) if p.len() == 2 && p.iter().all(|x| x.is_finite()) => Ok([p[0], p[1]]),
            Some(p) => Err(self.invalid(key, format!("{p:?}"), "two finite numbers [x, y] in m")),
        }
    }
}
