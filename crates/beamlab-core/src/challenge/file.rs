//! A practice challenge's file: a public `[challenge]` table the student
//! may read, the sealed hidden beam with the challenge's signing key and
//! its experiment count, and the experiments run so far, each appended as
//! an `[[experiment]]` table linked to the one before by an HMAC under the
//! signing key. The seal carries the count and the last link, so a file
//! whose experiments were cut back (the count rewound) or edited is
//! refused in words; the count lives in the file itself, not beside it.

use std::path::Path;

use super::level::{HiddenBeam, Level};
use super::seal::{self, ClassKey};
use super::{ChallengeError, Mode};
use crate::scene::Scene;

/// Every practice challenge's `format`.
pub const FORMAT: &str = crate::scene::CHALLENGE_FORMAT;

/// What a challenge says openly.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Public {
    /// [`FORMAT`].
    pub format: String,
    /// practice in a file (its label); exam for the draw an exam file is
    /// made from, which is never written.
    pub mode: Mode,
    /// The class (from its key).
    pub class: String,
    /// This challenge: the class and its number.
    pub id: String,
    /// Its number in the class (1-based).
    pub number: u32,
    /// The student it was made for, where the teacher named one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub student: Option<String>,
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
    /// This challenge's signing key (hex), derived from the class key: it
    /// signs the experiment links and the submission.
    pub signing_key: String,
    /// Experiments run so far.
    pub experiments: u32,
    /// The last experiment's link (hex; empty before the first).
    pub last_link: String,
}

/// One experiment run, as the file lists it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Entry {
    /// Its number (1-based).
    pub number: u32,
    /// tap, chirp or step.
    pub kind: String,
    /// The rate it sampled at (Hz).
    pub rate_hz: f64,
    /// HMAC-SHA-256 of the challenge, this entry and the link before it,
    /// under the signing key (hex).
    pub link: String,
}

/// A challenge, opened.
#[derive(Debug, Clone, PartialEq)]
pub struct Challenge {
    /// What it says openly.
    pub public: Public,
    /// What the seal holds.
    pub hidden: Hidden,
    /// The experiments run, in order.
    pub experiments: Vec<Entry>,
}

/// The associated data a seal is bound to: the public part, canonical.
fn bound(p: &Public) -> String {
    serde_json::to_string(p).expect("the public part serialises")
}

/// A challenge's file: its public table, its seal and its experiments.
#[derive(serde::Serialize, serde::Deserialize)]
struct OnDisk {
    challenge: Public,
    sealed: String,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    experiment: Vec<Entry>,
}

impl Challenge {
    /// The file's text: how to use it, its public table, a fresh seal and
    /// the experiments.
    pub fn to_text(&self) -> Result<String, ChallengeError> {
        let plain = serde_json::to_vec(&self.hidden).expect("the hidden part serialises");
        let sealed = seal::seal(&bound(&self.public), &plain)?;
        let body = toml::to_string(&OnDisk {
            challenge: self.public.clone(),
            sealed,
            experiment: self.experiments.clone(),
        })
        .expect("a challenge serialises");
        Ok(format!(
            "# A beamlab practice challenge: a mystery beam. Its beam is sealed (an edited file is refused),\n\
             # for practice: someone who reads beamlab's source can open it. Graded work uses exam files.\n\
             # Probe it:     beamlab challenge experiment THIS_FILE --kind tap --csv record.csv\n\
             # Identify it:  beamlab identify record.csv\n\
             # Hand in:      beamlab challenge submit THIS_FILE --shaper zv --freq F --damping Z --student NAME --out SUBMISSION\n\
             {body}"
        ))
    }

    /// Reads and opens the challenge at `path`, its experiments checked
    /// against the seal.
    pub fn read(path: &Path) -> Result<Self, ChallengeError> {
        let (text, shown) = super::read_text(path)?;
        if crate::ident::bundle::sniff(text.as_bytes()) {
            return Err(ChallengeError::File(format!(
                "{shown}: an exam file: it holds its records already and no beam to run experiments on; identify its records and hand in a shaper"
            )));
        }
        let disk: OnDisk = toml::from_str(&text).map_err(|e| {
            ChallengeError::File(format!(
                "{shown}: not a beamlab challenge ({})",
                e.message()
            ))
        })?;
        if disk.challenge.format != FORMAT {
            return Err(ChallengeError::File(format!(
                "{shown}: format \"{}\", expected \"{FORMAT}\" (a file made by another beamlab: ask your teacher for one made by this version)",
                disk.challenge.format
            )));
        }
        let plain = seal::open(&bound(&disk.challenge), &disk.sealed, &shown)?;
        let hidden: Hidden = serde_json::from_slice(&plain)
            .map_err(|e| ChallengeError::File(format!("{shown}: a damaged seal ({e})")))?;
        let ch = Self {
            public: disk.challenge,
            hidden,
            experiments: disk.experiment,
        };
        ch.check_experiments(&shown)?;
        Ok(ch)
    }

    /// The link of experiment `number` of `kind` at `rate_hz` after `before`.
    fn link(
        &self,
        number: u32,
        kind: &str,
        rate_hz: f64,
        before: &str,
    ) -> Result<String, ChallengeError> {
        Ok(seal::sign(
            &self.signing_key()?,
            &format!(
                "{} experiment {number} {kind} {rate_hz} after {before}",
                self.public.id
            ),
        ))
    }

    /// Refuses experiments that were cut back, reordered or edited.
    fn check_experiments(&self, shown: &str) -> Result<(), ChallengeError> {
        let (listed, sealed) = (self.experiments.len(), self.hidden.experiments as usize);
        if listed < sealed {
            return Err(ChallengeError::Refused(format!(
                "{shown}: its experiments were rewound: the seal counts {sealed} experiments, the file lists {listed}; a practice challenge's count cannot be reset (put back the file as it was after your last experiment)"
            )));
        }
        if listed > sealed {
            return Err(ChallengeError::Refused(format!(
                "{shown}: it lists {listed} experiments where its seal counts {sealed} (the file was edited)"
            )));
        }
        let mut before = String::new();
        for (i, e) in self.experiments.iter().enumerate() {
            let n = i as u32 + 1;
            if e.number != n || e.link != self.link(n, &e.kind, e.rate_hz, &before)? {
                return Err(ChallengeError::Refused(format!(
                    "{shown}: experiment {n} in the file was edited (its link does not check): ask your teacher for the file as it was handed out"
                )));
            }
            before.clone_from(&e.link);
        }
        if before != self.hidden.last_link {
            return Err(ChallengeError::Refused(format!(
                "{shown}: its experiments are not the ones its seal counts (the file was edited)"
            )));
        }
        Ok(())
    }

    /// Appends experiment `kind` at `rate_hz` to the list and the seal.
    pub fn add_experiment(&mut self, kind: &str, rate_hz: f64) -> Result<(), ChallengeError> {
        let n = self.hidden.experiments + 1;
        let link = self.link(n, kind, rate_hz, &self.hidden.last_link)?;
        self.experiments.push(Entry {
            number: n,
            kind: kind.into(),
            rate_hz,
            link: link.clone(),
        });
        self.hidden.experiments = n;
        self.hidden.last_link = link;
        Ok(())
    }

    /// Writes the file to `path` through a temporary file beside it, so a
    /// failed write leaves the old file whole.
    pub fn save(&self, path: &Path) -> Result<(), ChallengeError> {
        let text = self.to_text()?;
        let mut tmp = path.as_os_str().to_os_string();
        tmp.push(".writing");
        let tmp = std::path::PathBuf::from(tmp);
        std::fs::write(&tmp, text)
            .and_then(|()| std::fs::rename(&tmp, path))
            .map_err(|e| ChallengeError::File(format!("{}: cannot write: {e}", path.display())))
    }

    /// The hidden beam's scene, unshaped.
    pub fn scene(&self) -> Result<Scene, ChallengeError> {
        crate::scene::load_str(&self.hidden.scene, &self.public.id, &[])
            .map_err(|e| ChallengeError::Run(format!("{}: the hidden scene: {e}", self.public.id)))
    }

    /// This challenge's signing key, as the seal carries it.
    pub fn signing_key(&self) -> Result<ClassKey, ChallengeError> {
        seal::unhex(&self.hidden.signing_key)
            .and_then(|v| v.try_into().ok())
            .ok_or_else(|| {
                ChallengeError::File(format!("{}: a damaged signing key", self.public.id))
            })
    }
}
