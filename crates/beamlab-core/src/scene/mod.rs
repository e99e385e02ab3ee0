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

use thiserror::Error;

/// A scene that could not be read or is not valid.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    /// A challenge file, whose beam is sealed: no scene command reads it.
    #[error(
        "{path}: a beamlab challenge, whose beam is sealed: probe it with `beamlab challenge experiment {path} --kind tap --csv record.csv`, then `beamlab identify record.csv`"
    )]
    Sealed {
        /// The path as given.
        path: String,
    },
    /// An exam file: records of a mystery beam, no scene.
    #[error(
        "{path}: a beamlab exam file: it holds the records of experiments on a mystery beam, and no beam to simulate: identify them with `beamlab identify {path}`"
    )]
    Exam {
        /// The path as given.
        path: String,
    },
    /// The file could not be read.
    #[error("{path}: cannot read the scene file: {reason}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A syntax error, an unknown key or a value of the wrong type.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        /// The path as given.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A value of the right type but outside what is allowed.
    #[error("{location}: {key} = {value} is not allowed: expected {allowed}")]
    Invalid {
        /// "file:line:column" where the key is, or "--set" for an override.
        location: String,
        /// The dotted key.
        key: String,
        /// The value as written.
        value: String,
        /// What would be accepted.
        allowed: String,
    },
    /// A `--set` argument that is not KEY=VALUE or names no known key.
    #[error("--set {arg}: {message}")]
    Override {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        message: String,
    },
    /// The parameters are valid one by one but the model refuses them (buckling...).
    #[error("{location}: {message}")]
    Model {
        /// The scene path.
        location: String,
        /// The model's message.
        message: String,
    },
}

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
