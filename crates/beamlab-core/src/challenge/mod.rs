//! Mystery beams: challenges a teacher makes for a class, which students
//! probe with virtual experiments, identify, shape, and are graded on.
//!
//! `level` draws a beam and its sensor at random within a level's physical
//! ranges (the same seed, the same class); `seal` encrypts and
//! authenticates the hidden part (ChaCha20-Poly1305) and signs submissions
//! (HMAC-SHA-256 with the class's key); `file` writes and reads the
//! challenge file, the class key and the teacher's answers; `experiment`
//! runs a tap, a chirp or a step on the hidden beam through the level's
//! accelerometer; `score` is the standard move's residual vibration under
//! a shaper on the hidden beam; `submission` writes and checks what a
//! student hands in; `grade` makes the class's table.
//!
//! What the seal protects against: reading the beam from the file (with a
//! text editor or any beamlab command) and editing the file or a
//! submission. What it does not: someone who reads beamlab's source, where
//! the key that opens every challenge is (docs/guide/teaching.md says so).

pub mod class;
pub mod experiment;
pub mod file;
pub mod grade;
pub mod level;
pub mod score;
pub mod seal;
pub mod submission;

use thiserror::Error;

/// Why a challenge command cannot go on; each says what to change.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ChallengeError {
    /// A file that cannot be read or is not what it should be.
    #[error("{0}")]
    File(String),
    /// A file that was edited or belongs to another class or challenge.
    #[error("{0}")]
    Refused(String),
    /// A bad option.
    #[error("{0}")]
    Options(String),
    /// The simulation of the hidden beam failed.
    #[error("{0}")]
    Run(String),
}
