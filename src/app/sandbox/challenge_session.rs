//! What the sandbox holds of an open challenge, and what it lets through:
//! the file and what it is (a practice challenge's sealed beam, or an exam
//! file's records), and the one list of actions a challenge allows.
//! `challenge_ops` does the work.

use std::path::PathBuf;

use crate::challenge::exam::Exam;
use crate::challenge::file::Challenge;
use crate::ui::action::Action;

/// What is open: a practice challenge or an exam file.
pub(super) enum Opened {
    /// A sealed beam to run experiments on.
    Practice(Box<Challenge>),
    /// Records only.
    Exam(Box<Exam>),
}

/// A challenge open in the sandbox.
pub(crate) struct ChallengeSession {
    pub(super) path: PathBuf,
    pub(super) opened: Opened,
}

/// Whether a challenge lets `action` through: the view's own controls,
/// leaving it (another scene, a lesson, quitting), and its experiments and
/// submission; no edit, save, shaper, panel or window that would show the
/// hidden beam.
pub(super) fn allowed(action: &Action) -> bool {
    matches!(
        action,
        Action::Open(_)
            | Action::Lesson(_)
            | Action::Reset
            | Action::Seek(_)
            | Action::Camera(_)
            | Action::Screenshot
            | Action::Record
            | Action::Close(_)
            | Action::ChallengeExperiment(_)
            | Action::ChallengeSubmit
    )
}
