//! What a student hands in: a plain JSON file naming the class, the
//! challenge, the student, the shaper and its numbers (kind, f, ζ).
//!
//! From an exam file it also names the exam's identifier and digest, and
//! nothing else: the teacher computes the score. From a practice challenge
//! it carries the score card (the score on the sealed beam and the
//! experiments run), signed with the challenge's signing key; the grade
//! recomputes the score all the same, and labels the row practice.

use std::path::Path;

use super::exam::Exam;
use super::file::Challenge;
use super::score::{Score, score};
use super::seal::{self, ClassKey};
use super::{ChallengeError, Mode};

/// Every submission's `format`.
pub const FORMAT: &str = "beamlab submission 2";

/// A submission.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Submission {
    /// [`FORMAT`].
    pub format: String,
    /// Made from an exam file or a practice challenge.
    pub mode: Mode,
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
    /// The exam file's identifier (exam).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exam: Option<String>,
    /// The exam file's digest (exam).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exam_digest: Option<String>,
    /// Its score on the sealed beam, the practice card's (practice).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub score: Option<Score>,
    /// Experiments run before it (practice).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub experiments: Option<u32>,
    /// HMAC-SHA-256 of the rest under the challenge's signing key (hex;
    /// practice).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub signature: Option<String>,
}

/// The fields every submission must have, and what each is.
const REQUIRED: [(&str, &str); 8] = [
    ("format", "the format line"),
    ("mode", "exam or practice"),
    ("class", "the class"),
    ("challenge", "the challenge's id"),
    ("student", "the student's name"),
    ("shaper", "the shaper's kind"),
    ("freq_hz", "the shaper's design frequency (Hz)"),
    ("damping_ratio", "the shaper's design damping ratio"),
];

/// Refuses a design no shaper can be made for, in the domain's words.
fn check_design(freq_hz: f64, damping_ratio: f64) -> Result<(), ChallengeError> {
    if !(freq_hz.is_finite() && freq_hz > 0.0 && (0.0..1.0).contains(&damping_ratio)) {
        return Err(ChallengeError::Options(format!(
            "design frequency {freq_hz} Hz, damping ratio {damping_ratio}: expected a frequency above 0 Hz and a damping ratio from 0 to 1"
        )));
    }
    Ok(())
}

/// The student who hands in from a file made for `named` (where the
/// teacher named one): that name, or `given` where it is the same or the
/// file names none; refused for another student's name or no name.
fn student_for(named: Option<&str>, given: &str) -> Result<String, ChallengeError> {
    let student = match (named, given.trim()) {
        (Some(named), "") => named.to_string(),
        (Some(named), given) if given != named => {
            return Err(ChallengeError::Refused(format!(
                "this file was made for {named}, not {given}: hand in from your own file"
            )));
        }
        (_, given) => given.to_string(),
    };
    if student.is_empty() {
        return Err(ChallengeError::Options(
            "no student name: a submission names the student who hands it in".into(),
        ));
    }
    Ok(student)
}

impl Submission {
    /// What the signature covers: every field but itself, in order.
    fn signed_text(&self) -> String {
        let mut v = self.clone();
        v.signature = None;
        serde_json::to_string(&v).expect("a submission serialises")
    }

    /// Makes a practice submission for `ch`: scored on its sealed beam and
    /// signed with its signing key.
    pub fn practice(
        ch: &Challenge,
        student: &str,
        shaper: &str,
        freq_hz: f64,
        damping_ratio: f64,
    ) -> Result<Self, ChallengeError> {
        let student = student_for(ch.public.student.as_deref(), student)?;
        check_design(freq_hz, damping_ratio)?;
        let s = score(ch, shaper, freq_hz, damping_ratio)?;
        let mut sub = Self {
            format: FORMAT.into(),
            mode: Mode::Practice,
            class: ch.public.class.clone(),
            challenge: ch.public.id.clone(),
            student,
            shaper: shaper.into(),
            freq_hz,
            damping_ratio,
            exam: None,
            exam_digest: None,
            score: Some(s),
            experiments: Some(ch.hidden.experiments),
            signature: None,
        };
        sub.signature = Some(seal::sign(&ch.signing_key()?, &sub.signed_text()));
        Ok(sub)
    }

    /// Makes an exam submission from `exam`: the shaper and its numbers,
    /// no score. An exam made for a named student takes no other name.
    pub fn exam(
        exam: &Exam,
        student: &str,
        shaper: &str,
        freq_hz: f64,
        damping_ratio: f64,
    ) -> Result<Self, ChallengeError> {
        let p = &exam.public;
        let student = student_for(p.student.as_deref(), student)?;
        check_design(freq_hz, damping_ratio)?;
        Ok(Self {
            format: FORMAT.into(),
            mode: Mode::Exam,
            class: p.class.clone(),
            challenge: p.id.clone(),
            student,
            shaper: shaper.into(),
            freq_hz,
            damping_ratio,
            exam: Some(p.exam.clone()),
            exam_digest: Some(exam.digest.clone()),
            score: None,
            experiments: None,
            signature: None,
        })
    }

    /// The file's text (JSON).
    pub fn to_text(&self) -> String {
        serde_json::to_string_pretty(self).expect("a submission serialises") + "\n"
    }

    /// Reads a submission, naming a missing or malformed field.
    pub fn read(path: &Path) -> Result<Self, ChallengeError> {
        let (text, shown) = super::read_text(path)?;
        Self::parse(&text, &shown)
    }

    /// A submission's text (`shown` for messages).
    pub fn parse(text: &str, shown: &str) -> Result<Self, ChallengeError> {
        let bad = |m: String| ChallengeError::File(format!("{shown}: {m}"));
        let v: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| bad(format!("not a beamlab submission ({e})")))?;
        let format = v.get("format").and_then(|f| f.as_str()).unwrap_or_default();
        if format != FORMAT {
            return Err(bad(format!(
                "format \"{format}\", expected \"{FORMAT}\" (a submission made by another beamlab: hand it in again with this one)"
            )));
        }
        for (key, what) in REQUIRED {
            if v.get(key).is_none_or(serde_json::Value::is_null) {
                return Err(bad(format!(
                    "no \"{key}\" ({what}): a submission names the challenge, the student, the shaper and its numbers"
                )));
            }
        }
        let s: Self =
            serde_json::from_value(v).map_err(|e| bad(format!("a malformed field ({e})")))?;
        check_design(s.freq_hz, s.damping_ratio).map_err(|e| bad(e.to_string()))?;
        Ok(s)
    }

    /// Whether a practice submission's signature is `key`'s of the rest.
    pub fn checks(&self, key: &ClassKey) -> bool {
        self.signature
            .as_deref()
            .is_some_and(|sig| seal::verify(key, &self.signed_text(), sig))
    }
}
