//! The files of a class: each challenge (a public `[challenge]` table the
//! student may read, and the sealed hidden beam with the class's key), the
//! teacher's class key, and the reading of both.

use std::path::Path;

use super::ChallengeError;
use super::level::{HiddenBeam, Level};
use super::seal::{self, ClassKey};
use crate::scene::Scene;

/// Every challenge's `format`.
pub const FORMAT: &str = crate::scene::CHALLENGE_FORMAT;

/// What a challenge says openly.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Public {
    /// [`FORMAT`].
    pub format: String,
    /// The class (from its key).
    pub class: String,
    /// This challenge: the class and its number.
    pub id: String,
    /// Its number in the class (1-based).
    pub number: u32,
    /// Its level.
    pub level: Level,
    /// Experiments allowed (0: as many as wanted).
    pub budget: u32,
    /// The sensor's fastest rate (Hz).
    pub max_rate_hz: f64,
    /// The move the score is measured on, in words.
    pub standard_move: String,
    /// The payload the beam is said to carry (kg): the hard level's, which
    /// the real one is not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nominal_tip_mass_kg: Option<f64>,
}

/// What the seal holds.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Hidden {
    /// The beam and its sensor.
    pub beam: HiddenBeam,
    /// The hidden scene (the base scene with this beam, unshaped).
    pub scene: String,
    /// The class's key (hex): it signs the student's submission.
    pub class_key: String,
}

/// A challenge, opened.
#[derive(Debug, Clone, PartialEq)]
pub struct Challenge {
    /// What it says openly.
    pub public: Public,
    /// What the seal holds.
    pub hidden: Hidden,
}

/// The associated data a seal is bound to: the public part, canonical.
fn bound(p: &Public) -> String {
    serde_json::to_string(p).expect("the public part serialises")
}

/// A challenge's file: how to use it, its public table and its seal.
#[derive(serde::Serialize, serde::Deserialize)]
struct OnDisk {
    challenge: Public,
    sealed: String,
}

impl Challenge {
    /// The file's text.
    pub fn to_text(&self) -> String {
        let plain = serde_json::to_vec(&self.hidden).expect("the hidden part serialises");
        let sealed = seal::seal(&self.public.id, &bound(&self.public), &plain);
        let body = toml::to_string(&OnDisk {
            challenge: self.public.clone(),
            sealed,
        })
        .expect("a challenge serialises");
        format!(
            "# A beamlab challenge: a mystery beam. Its beam is sealed (an edited file is refused).\n\
             # Probe it:     beamlab challenge experiment THIS_FILE --kind tap --csv record.csv\n\
             # Identify it:  beamlab identify record.csv\n\
             # Hand in:      beamlab challenge submit THIS_FILE --shaper zv --freq F --damping Z --student NAME --out SUBMISSION\n\
             {body}"
        )
    }

    /// Reads and opens the challenge at `path`.
    pub fn read(path: &Path) -> Result<Self, ChallengeError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ChallengeError::File(format!("{shown}: cannot read: {e}")))?;
        let disk: OnDisk = toml::from_str(&text).map_err(|e| {
            ChallengeError::File(format!(
                "{shown}: not a beamlab challenge ({})",
                e.message()
            ))
        })?;
        if disk.challenge.format != FORMAT {
            return Err(ChallengeError::File(format!(
                "{shown}: format \"{}\", expected \"{FORMAT}\"",
                disk.challenge.format
            )));
        }
        let plain = seal::open(
            &disk.challenge.id,
            &bound(&disk.challenge),
            &disk.sealed,
            &shown,
        )?;
        let hidden: Hidden = serde_json::from_slice(&plain)
            .map_err(|e| ChallengeError::File(format!("{shown}: a damaged seal ({e})")))?;
        Ok(Self {
            public: disk.challenge,
            hidden,
        })
    }

    /// The hidden beam's scene, unshaped.
    pub fn scene(&self) -> Result<Scene, ChallengeError> {
        crate::scene::load_str(&self.hidden.scene, &self.public.id, &[])
            .map_err(|e| ChallengeError::Run(format!("{}: the hidden scene: {e}", self.public.id)))
    }

    /// The class's key, as the seal carries it.
    pub fn class_key(&self) -> Result<ClassKey, ChallengeError> {
        seal::unhex(&self.hidden.class_key)
            .and_then(|v| v.try_into().ok())
            .ok_or_else(|| ChallengeError::File(format!("{}: a damaged class key", self.public.id)))
    }
}

/// The teacher's key file's text.
pub fn key_text(key: &ClassKey) -> String {
    format!(
        "# A beamlab class key: keep it from the students. It checks their submissions:\n\
         #   beamlab challenge grade SUBMISSIONS... --answers answers.csv --key THIS_FILE\n\
         class = \"{}\"\nkey = \"{}\"\n",
        seal::class_id(key),
        seal::hex(key)
    )
}

/// Reads a key file: the class and its key.
pub fn read_key(path: &Path) -> Result<(String, ClassKey), ChallengeError> {
    let shown = path.display().to_string();
    let bad = |why: &str| ChallengeError::File(format!("{shown}: not a class key file ({why})"));
    let text = std::fs::read_to_string(path)
        .map_err(|e| ChallengeError::File(format!("{shown}: cannot read: {e}")))?;
    let v: toml::Table = toml::from_str(&text).map_err(|e| bad(e.message()))?;
    let key: ClassKey = v
        .get("key")
        .and_then(|k| k.as_str())
        .and_then(seal::unhex)
        .and_then(|b| b.try_into().ok())
        .ok_or_else(|| bad("no key = \"64 hex digits\""))?;
    let class = v
        .get("class")
        .and_then(|c| c.as_str())
        .ok_or_else(|| bad("no class"))?;
    if class != seal::class_id(&key) {
        return Err(ChallengeError::Refused(format!(
            "{shown}: the key is not class {class}'s (the file was edited)"
        )));
    }
    Ok((class.to_string(), key))
}
