//! An exam file: for one student, the records of the experiments the
//! level allows (a tap, a chirp, a step; no more than its budget), each
//! computed on the teacher's machine through the level's accelerometer
//! (its rate, noise, offset, range and resolution), and the public lines a
//! student needs: the challenge, the student, the level, the standard move,
//! the exam's identifier. No parameter of the beam is in it, and nothing a
//! beam could be rebuilt from but what the records measure. The file is a
//! record bundle (`ident::bundle`): `identify` reads it as it reads an
//! archive, its check line refuses a hand edit.

use std::path::Path;

use super::ChallengeError;
use super::experiment::{Kind, draw_seed, run};
use super::file::Challenge;
use super::level::Level;
use super::seal::{self, ClassKey};
use crate::ident::bundle::{self, Bundled};

/// Every exam file's `format`.
pub const FORMAT: &str = "beamlab exam 1";

/// The length of an exam's identifier (bytes of the derived key).
const TOKEN_BYTES: usize = 16;

/// What an exam file says besides its records.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ExamPublic {
    /// [`FORMAT`].
    pub format: String,
    /// The class.
    pub class: String,
    /// The challenge: the class and its number.
    pub id: String,
    /// Its number in the class.
    pub number: u32,
    /// This file's own identifier (hex), derived from the class key: a
    /// submission names it, and the teacher's grade checks it.
    pub exam: String,
    /// The student it was made for, where the teacher named one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub student: Option<String>,
    /// Its level.
    pub level: Level,
    /// The sensor's rate (Hz).
    pub max_rate_hz: f64,
    /// The move the score is measured on, in words.
    pub standard_move: String,
    /// The payload the beam is said to carry (kg): the hard level's, which
    /// the real one is not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nominal_tip_mass_kg: Option<f64>,
}

/// An exam file, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Exam {
    /// Its public lines.
    pub public: ExamPublic,
    /// Its records.
    pub records: Vec<Bundled>,
    /// The SHA-256 of its text as it was handed out (hex).
    pub digest: String,
}

/// An exam file made: its text, and what the teacher keeps of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Issued {
    /// The file's text.
    pub text: String,
    /// Its identifier.
    pub token: String,
    /// Its digest.
    pub digest: String,
    /// How many records it holds.
    pub records: u32,
}

/// The file as written.
#[derive(serde::Serialize, serde::Deserialize)]
struct OnDisk {
    exam: ExamPublic,
    record: Vec<Bundled>,
}

/// The identifier of challenge `id`'s exam file in the class of `key`.
pub fn token(key: &ClassKey, id: &str) -> String {
    seal::hex(&seal::derive(key, "exam file", id)[..TOKEN_BYTES])
}

/// What a record of `kind` is, in words, at `rate_hz`.
fn about(kind: Kind, rate_hz: f64) -> String {
    let what = match kind {
        Kind::Tap => "released from a 20 mm tip deflection, the hub held",
        Kind::Chirp => "the hub swept 0.5-30 Hz, then held",
        Kind::Step => "the standard move, unshaped",
    };
    format!(
        "{}: {what}; an accelerometer on the tip at {} Hz",
        kind.name(),
        crate::ident::format_rate(rate_hz)
    )
}

/// The exam file of `ch` (drawn in the class of `key`) with a record of
/// each of `kinds`, refused past the level's budget.
pub fn make(ch: &Challenge, key: &ClassKey, kinds: &[Kind]) -> Result<Issued, ChallengeError> {
    let p = &ch.public;
    if kinds.is_empty() || (p.budget > 0 && kinds.len() > p.budget as usize) {
        return Err(ChallengeError::Options(format!(
            "{} records: the {} level allows 1 to {} experiments",
            kinds.len(),
            p.level.name(),
            if p.budget == 0 { 3 } else { p.budget }
        )));
    }
    let mut record = Vec::new();
    for (i, &kind) in kinds.iter().enumerate() {
        let m = run(ch, kind, None, None, draw_seed(p.number, i as u32))?;
        record.push(Bundled {
            name: if kinds[..i].contains(&kind) {
                format!("{}-{}", kind.name(), i + 1)
            } else {
                kind.name().to_string()
            },
            about: about(kind, m.rate_hz),
            csv: m.to_csv(ch, kind),
        });
    }
    let token = token(key, &p.id);
    let public = ExamPublic {
        format: FORMAT.into(),
        class: p.class.clone(),
        id: p.id.clone(),
        number: p.number,
        exam: token.clone(),
        student: p.student.clone(),
        level: p.level,
        max_rate_hz: p.max_rate_hz,
        standard_move: p.standard_move.clone(),
        nominal_tip_mass_kg: p.nominal_tip_mass_kg,
    };
    let n = record.len() as u32;
    let toml = toml::to_string(&OnDisk {
        exam: public,
        record,
    })
    .expect("an exam serialises");
    let body = format!(
        "{}: the records of experiments on a mystery beam, and nothing of the beam itself.\n\
         # Identify them:  beamlab identify THIS_FILE   (every record; --run tap picks one)\n\
         # Hand in:        beamlab challenge submit THIS_FILE --shaper zv --freq F --damping Z --student NAME --out SUBMISSION\n\
         # Your teacher computes the score on your beam. An edited file is refused.\n\
         {toml}",
        bundle::FIRST_LINE
    );
    let (text, digest) = bundle::close(&body);
    Ok(Issued {
        text,
        token,
        digest,
        records: n,
    })
}

impl Exam {
    /// Whether `text` is an exam file's.
    pub fn is_exam(text: &str) -> bool {
        bundle::sniff(text.as_bytes())
    }

    /// Reads and checks the exam file at `path`.
    pub fn read(path: &Path) -> Result<Self, ChallengeError> {
        let (text, shown) = super::read_text(path)?;
        Self::parse(&text, &shown)
    }

    /// An exam file's text, checked (`shown` for messages).
    pub fn parse(text: &str, shown: &str) -> Result<Self, ChallengeError> {
        if !Self::is_exam(text) {
            return Err(ChallengeError::File(format!(
                "{shown}: not a beamlab exam file (its first line is not \"{}…\")",
                bundle::FIRST_LINE
            )));
        }
        let refused = |e: crate::ident::IdentError| ChallengeError::Refused(e.to_string());
        let (_, digest) = bundle::checked(text, shown).map_err(refused)?;
        let (mut head, records) = bundle::read(text, shown).map_err(refused)?;
        let public: ExamPublic = head
            .remove("exam")
            .ok_or_else(|| ChallengeError::File(format!("{shown}: no [exam] table")))?
            .try_into()
            .map_err(|e: toml::de::Error| {
                ChallengeError::File(format!("{shown}: a damaged [exam] table ({})", e.message()))
            })?;
        if public.format != FORMAT {
            return Err(ChallengeError::File(format!(
                "{shown}: format \"{}\", expected \"{FORMAT}\"",
                public.format
            )));
        }
        Ok(Self {
            public,
            records: records.into_iter().map(|(r, _)| r).collect(),
            digest,
        })
    }
}
