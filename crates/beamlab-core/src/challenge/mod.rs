//! Mystery beams: challenges a teacher makes for a class, which students
//! measure, identify and shape, and are graded on.
//!
//! Two modes. An **exam** (`exam`) hands each student a file of experiment
//! records only, computed on the teacher's machine through the level's
//! sensor: no beam is in it, so there is nothing to open; the student hands
//! in a plain submission (the shaper and its numbers) and the teacher's
//! grade computes every score on the hidden beam from the teacher's own
//! files (`teacher`). A **practice** challenge (`file`) carries its beam
//! sealed, so a student can run experiments on it (`experiment`, against a
//! budget counted inside the file) and see a score card at once; someone
//! who reads beamlab's source can open it, which its label says.
//!
//! `level` draws a beam and its sensor within a level's physical ranges
//! (the same seed, the same beams); `seal` makes the class's random key,
//! what is derived from it, and the practice seal; `class` draws a class;
//! `score` is the standard move's residual under a shaper on a hidden
//! beam; `submission` is what a student hands in; `grade` makes the
//! class's table.

pub mod class;
pub mod exam;
pub mod experiment;
pub mod file;
pub mod grade;
pub mod level;
pub mod score;
pub mod seal;
pub mod submission;
pub mod teacher;

use thiserror::Error;

/// Why a challenge command cannot go on; each says what to change.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ChallengeError {
    /// A file that cannot be read or is not what it should be.
    #[error("{0}")]
    File(String),
    /// A file that was edited or belongs to another class, challenge or
    /// student.
    #[error("{0}")]
    Refused(String),
    /// A bad option.
    #[error("{0}")]
    Options(String),
    /// The simulation of the hidden beam failed.
    #[error("{0}")]
    Run(String),
    /// A setting the challenge does not allow (a rate above its sensor's).
    #[error(transparent)]
    Setting(#[from] crate::setting::BadSetting),
}

impl crate::setting::SaidAs for ChallengeError {
    fn said_as(&self, speaker: &dyn crate::setting::Speaker) -> String {
        match self {
            Self::Setting(s) => crate::setting::SaidAs::said_as(s, speaker),
            _ => self.to_string(),
        }
    }
}

/// The text of the file at `path`, and the path as messages show it.
fn read_text(path: &std::path::Path) -> Result<(String, String), ChallengeError> {
    let shown = path.display().to_string();
    std::fs::read_to_string(path)
        .map(|t| (t, shown.clone()))
        .map_err(|e| ChallengeError::File(format!("{shown}: cannot read: {e}")))
}

/// How a class is run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Files of records only; the teacher computes every score.
    Exam,
    /// Sealed beams with experiments and an immediate score card.
    Practice,
}

impl Mode {
    /// What `--mode` takes.
    pub const NAMES: &'static str = "exam or practice";

    /// Parses `--mode`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "exam" => Some(Self::Exam),
            "practice" => Some(Self::Practice),
            _ => None,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Exam => "exam",
            Self::Practice => "practice",
        }
    }
}
