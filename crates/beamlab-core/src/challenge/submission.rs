//! What a student hands in: the challenge, their name, the shaper they
//! designed (kind, f, ζ), its score on the hidden beam and the
//! experiments they used, signed with the class's key (which the challenge
//! carries sealed): an edited or foreign submission does not check.

use std::path::Path;

use super::ChallengeError;
use super::file::Challenge;
use super::score::{Score, score};
use super::seal::{self, ClassKey};

/// The first line of every submission's `format`.
pub const FORMAT: &str = "beamlab submission 1";

/// A submission.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Submission {
    /// [`FORMAT`].
    pub format: String,
    /// The class.
    pub class: String,
    /// The challenge.
    pub challenge: String,
    /// The student.
    pub student: String,
    /// The shaper's kind.
    pub shaper: String,
    /// The frequency it was designed at (Hz): the student's f1.
    pub freq_hz: f64,
    /// The damping it was designed at: the student's ζ1.
    pub damping_ratio: f64,
    /// Its score on the hidden beam.
    pub score: Score,
    /// Experiments run before it.
    pub experiments: u32,
    /// HMAC-SHA-256 of the rest under the class's key (hex).
    pub signature: String,
}

impl Submission {
    /// What the signature covers: every field but itself, in order.
    fn signed_text(&self) -> String {
        let mut v = self.clone();
        v.signature.clear();
        serde_json::to_string(&v).expect("a submission serialises")
    }

    /// Makes and signs a submission for `ch`.
    pub fn make(
        ch: &Challenge,
        student: &str,
        shaper: &str,
        freq_hz: f64,
        damping_ratio: f64,
        experiments: u32,
    ) -> Result<Self, ChallengeError> {
        let s = score(ch, shaper, freq_hz, damping_ratio)?;
        let mut sub = Self {
            format: FORMAT.into(),
            class: ch.public.class.clone(),
            challenge: ch.public.id.clone(),
            student: student.into(),
            shaper: shaper.into(),
            freq_hz,
            damping_ratio,
            score: s,
            experiments,
            signature: String::new(),
        };
        sub.signature = seal::sign(&ch.class_key()?, &sub.signed_text());
        Ok(sub)
    }

    /// The file's text (JSON).
    pub fn to_text(&self) -> String {
        serde_json::to_string_pretty(self).expect("a submission serialises") + "\n"
    }

    /// Reads a submission.
    pub fn read(path: &Path) -> Result<Self, ChallengeError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ChallengeError::File(format!("{shown}: cannot read: {e}")))?;
        let s: Self = serde_json::from_str(&text).map_err(|e| {
            ChallengeError::File(format!("{shown}: not a beamlab submission ({e})"))
        })?;
        if s.format != FORMAT {
            return Err(ChallengeError::File(format!(
                "{shown}: format \"{}\", expected \"{FORMAT}\"",
                s.format
            )));
        }
        Ok(s)
    }

    /// Whether the signature is the class key's of the rest.
    pub fn checks(&self, key: &ClassKey) -> bool {
        seal::verify(key, &self.signed_text(), &self.signature)
    }
}
