//! Why a scene could not be read or is not valid: with the file, line
//! and column, the key, the value and what is allowed.

use thiserror::Error;

/// A scene that could not be read or is not valid.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    /// A challenge file, whose beam is sealed: no scene command reads it.
    #[error(
        "{path}: a beamlab challenge, whose beam is sealed: probe it with the challenge's own experiments (a tap, a step, a chirp), then identify their records"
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
        /// "file:line:column" where the key is, or `OVERRIDE_LOCATION`
        /// for an override.
        location: String,
        /// The dotted key.
        key: String,
        /// The value as written.
        value: String,
        /// What would be accepted.
        allowed: String,
    },
    /// An override (`KEY=VALUE`) that is not KEY=VALUE or names no known
    /// key.
    #[error("the override {arg}: {message}")]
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

/// Where an overridden key's refusal says the value came from: an
/// override, which each front end names its own way (`--set` on the
/// command line, `set=` in Python) through `SaidAs`.
pub const OVERRIDE_LOCATION: &str = "an override";

impl crate::setting::SaidAs for SceneError {
    fn said_as(&self, speaker: &dyn crate::setting::Speaker) -> String {
        match self {
            Self::Invalid { location, .. } if location == OVERRIDE_LOCATION => {
                let said = self.to_string();
                format!(
                    "{}{}",
                    speaker.setting("set"),
                    &said[OVERRIDE_LOCATION.len()..]
                )
            }
            Self::Override { arg, message } => {
                format!("{} {arg}: {message}", speaker.setting("set"))
            }
            _ => self.to_string(),
        }
    }
}
