//! The teacher's folder: `class.toml` (the class key, how the class is run,
//! and for each challenge its student, the file handed out, the exam's
//! identifier and digest, and the hidden scene the grade scores on) and
//! `answers.csv` (`grade`). Nothing in it goes to the students; the grade
//! reads it alone, and trusts nothing a student computed.

use std::path::{Path, PathBuf};

use super::class::Class;
use super::level::Level;
use super::seal::{self, ClassKey};
use super::{ChallengeError, Mode};

/// The class file's `format`.
pub const FORMAT: &str = "beamlab class 1";

/// The class file's name in the teacher's folder.
pub const CLASS_FILE: &str = "class.toml";

/// The answers' name in the teacher's folder.
pub const ANSWERS_FILE: &str = "answers.csv";

/// One challenge as the teacher keeps it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Kept {
    /// Its number.
    pub number: u32,
    /// Its id.
    pub id: String,
    /// The student it was made for, where named.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub student: Option<String>,
    /// The file handed out (in the students' folder).
    pub file: String,
    /// An exam file's identifier.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exam: Option<String>,
    /// An exam file's digest as handed out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exam_digest: Option<String>,
    /// The records an exam file holds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub records: Option<u32>,
    /// The hidden scene (the base scene with this beam, unshaped).
    pub scene: String,
}

/// The class file's `[class]` table.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ClassHead {
    /// [`FORMAT`].
    pub format: String,
    /// The class's name.
    pub class: String,
    /// Its key (hex).
    pub key: String,
    /// How it is run.
    pub mode: Mode,
    /// Its level.
    pub level: Level,
    /// The seed its beams were drawn from.
    pub seed: u64,
    /// The base scene.
    pub base: String,
}

/// The teacher's class file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Teacher {
    /// The class.
    pub class: ClassHead,
    /// Its challenges, in order.
    pub challenge: Vec<Kept>,
}

impl Teacher {
    /// The teacher's record of `class` (seed `seed`, base `base`), each
    /// challenge's file name and, for an exam, its identifier, digest and
    /// record count.
    pub fn new(
        class: &Class,
        seed: u64,
        base: &str,
        files: Vec<(String, Option<super::exam::Issued>)>,
    ) -> Self {
        let level = class.challenges[0].public.level;
        Self {
            class: ClassHead {
                format: FORMAT.into(),
                class: class.id.clone(),
                key: seal::hex(&class.key),
                mode: class.mode,
                level,
                seed,
                base: base.into(),
            },
            challenge: class
                .challenges
                .iter()
                .zip(files)
                .map(|(ch, (file, issued))| Kept {
                    number: ch.public.number,
                    id: ch.public.id.clone(),
                    student: ch.public.student.clone(),
                    file,
                    exam: issued.as_ref().map(|i| i.token.clone()),
                    exam_digest: issued.as_ref().map(|i| i.digest.clone()),
                    records: issued.as_ref().map(|i| i.records),
                    scene: ch.hidden.scene.clone(),
                })
                .collect(),
        }
    }

    /// The class file's text.
    pub fn to_text(&self) -> String {
        format!(
            "# A beamlab class: the teacher's. It holds the class key and every hidden beam: keep this folder from the students.\n\
             # Grade:  beamlab challenge grade SUBMISSIONS... --teacher THIS_FOLDER\n{}",
            toml::to_string(self).expect("a class serialises")
        )
    }

    /// The answers' path, given the teacher's folder `dir` or its class
    /// file.
    pub fn answers_path(dir: &Path) -> PathBuf {
        if dir.is_dir() {
            dir.join(ANSWERS_FILE)
        } else {
            dir.with_file_name(ANSWERS_FILE)
        }
    }

    /// Reads the class file in the teacher's folder `dir` (or the class
    /// file `dir` names).
    pub fn read(dir: &Path) -> Result<Self, ChallengeError> {
        let path: PathBuf = if dir.is_dir() {
            dir.join(CLASS_FILE)
        } else {
            dir.to_path_buf()
        };
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            ChallengeError::File(format!(
                "{shown}: cannot read: {e} (the teacher's folder that `challenge new` wrote holds {CLASS_FILE})"
            ))
        })?;
        let t: Self = toml::from_str(&text).map_err(|e| {
            ChallengeError::File(format!(
                "{shown}: not a beamlab class file ({})",
                e.message()
            ))
        })?;
        if t.class.format != FORMAT {
            return Err(ChallengeError::File(format!(
                "{shown}: format \"{}\", expected \"{FORMAT}\"",
                t.class.format
            )));
        }
        if seal::class_id(&t.key()?) != t.class.class {
            return Err(ChallengeError::Refused(format!(
                "{shown}: its key is not class {}'s (the file was edited)",
                t.class.class
            )));
        }
        Ok(t)
    }

    /// The class key.
    pub fn key(&self) -> Result<ClassKey, ChallengeError> {
        seal::unhex(&self.class.key)
            .and_then(|v| v.try_into().ok())
            .ok_or_else(|| {
                ChallengeError::File(format!(
                    "class {}: a damaged key (expected 64 hex digits)",
                    self.class.class
                ))
            })
    }

    /// The challenge `id`, if the class has it.
    pub fn find(&self, id: &str) -> Option<&Kept> {
        self.challenge.iter().find(|c| c.id == id)
    }
}
