//! Scene files: the TOML a user writes, its validation, and `--set` overrides.
//!
//! A scene is read in three steps. `file` deserialises the text into plain
//! serde types that mirror the file (unknown keys are errors, with file, line
//! and column). `overrides` applies `--set KEY=VALUE` pairs on the parsed table.
//! `resolve` turns the result into the model's SI parameters, a motion and a
//! shaper choice, checking every value; its errors name the key and, where the
//! key is in the file, its line and column.

pub mod camera_preset;
mod context;
pub mod edit;
pub mod file;
pub mod lesson;
pub mod library;
pub mod locate;
pub mod motion_kinds;
pub mod param_keys;
pub mod presets;
pub mod resolve;
mod resolve_beam;
mod resolve_hub;
mod resolve_motion;
mod resolve_shaper;
pub mod schema;

pub use camera_preset::CameraPreset;
pub use file::SceneFile;
pub use resolve::{MotionSpec, Scene, ShaperAxes, ShaperChoice, ViewSpec};

mod error;
pub use error::SceneError;

/// The `format` line of every practice challenge file (`challenge::file`).
pub const CHALLENGE_FORMAT: &str = "beamlab challenge 2";

/// Whether `text` is a challenge file rather than a scene: a practice
/// challenge (of any beamlab's format) or an exam file (`ident::bundle`).
pub fn is_challenge(text: &str) -> bool {
    crate::ident::bundle::sniff(text.as_bytes())
        || (text.lines().any(|l| l.trim() == "[challenge]")
            && text.contains("format = \"beamlab challenge "))
}

/// Loads, overrides and resolves a scene file (from disk, or the shipped
/// one of that path: `library`).
pub fn load(path: &std::path::Path, overrides: &[String]) -> Result<Scene, SceneError> {
    let text = library::read(path).map_err(|e| SceneError::Io {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    load_str(&text, &path.display().to_string(), overrides)
}

/// Like `load`, from text already in memory; `path` is used in messages only.
pub fn load_str(text: &str, path: &str, overrides: &[String]) -> Result<Scene, SceneError> {
    if crate::ident::bundle::sniff(text.as_bytes()) {
        return Err(SceneError::Exam {
            path: path.to_string(),
        });
    }
    if is_challenge(text) {
        return Err(SceneError::Sealed {
            path: path.to_string(),
        });
    }
    let parsed = file::parse(text, path)?;
    let parsed = if overrides.is_empty() {
        parsed
    } else {
        file::apply_overrides(text, path, overrides)?
    };
    resolve::resolve(&parsed, text, path, !overrides.is_empty(), overrides)
}
