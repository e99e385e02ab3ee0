//! Making a class: one challenge a student, drawn from a seed at a level
//! on a base scene (its hub, move and model; the beam replaced by each one
//! drawn), under a class key from the operating system's random source.
//! The seed makes the same beams again; the key, and so the class's name,
//! its exam identifiers and its signing keys, is new each time.

use super::file::{Challenge, FORMAT, Hidden, Public};
use super::level::{Level, draw};
use super::seal::{self, ClassKey};
use super::{ChallengeError, Mode};
use crate::scene::edit::{Edit, SceneDoc};

/// The most challenges a class may have.
pub const MAX_COUNT: u32 = 500;

/// A class, made.
#[derive(Debug, Clone)]
pub struct Class {
    /// Its key: the teacher's alone.
    pub key: ClassKey,
    /// Its name (from the key).
    pub id: String,
    /// How it is run.
    pub mode: Mode,
    /// Its challenges, in order, each with its student where named.
    pub challenges: Vec<Challenge>,
}

/// What a class is made of.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassSpec<'a> {
    /// The seed the beams are drawn from.
    pub seed: u64,
    /// Its level.
    pub level: Level,
    /// How it is run.
    pub mode: Mode,
    /// One entry a challenge: the student's name, where given.
    pub students: Vec<Option<String>>,
    /// The base scene's text.
    pub base: &'a str,
    /// The base scene's path, for messages.
    pub base_path: &'a str,
}

/// The class `spec` describes.
pub fn make(spec: &ClassSpec) -> Result<Class, ChallengeError> {
    let count = spec.students.len();
    if count == 0 || count > MAX_COUNT as usize {
        return Err(ChallengeError::Options(format!(
            "a class of {count} challenges: expected 1 to {MAX_COUNT}"
        )));
    }
    let key = seal::class_key()?;
    let class = seal::class_id(&key);
    let level = spec.level;
    let doc = SceneDoc::new(spec.base.to_string(), None);
    let to = doc.get("motion.to").unwrap_or_default();
    let kind = doc.get("motion.kind").unwrap_or_default();
    if kind.trim_matches('"') != "move" {
        return Err(ChallengeError::Options(format!(
            "the base scene {}: its motion is {kind}; a challenge's standard move is a point-to-point move (motion.kind = \"move\")",
            spec.base_path
        )));
    }
    let mut out = Vec::new();
    for (i, student) in spec.students.iter().enumerate() {
        let number = i as u32 + 1;
        let beam = draw(spec.seed, number, level);
        let id = format!("{class}-{number:02}");
        let mut edits = beam.edits();
        edits.extend([
            Edit::set("name", format!("\"mystery beam {id}\"")),
            Edit::remove("description"),
            Edit::set("shaper.kind", "\"none\""),
            Edit::set("motion.duration", format!("{}", level.move_duration_s())),
        ]);
        let with_beam =
            |e: String| ChallengeError::Options(format!("the base scene {}: {e}", spec.base_path));
        let text = doc
            .edited_text(&edits)
            .map_err(|e| with_beam(e.to_string()))?;
        crate::scene::load_str(&text, spec.base_path, &[])
            .map_err(|e| with_beam(format!("with a drawn beam: {e}")))?;
        out.push(Challenge {
            public: Public {
                format: FORMAT.into(),
                mode: spec.mode,
                class: class.clone(),
                id: id.clone(),
                number,
                student: student.clone(),
                level,
                budget: level.budget().unwrap_or(0),
                max_rate_hz: beam.sensor.max_rate_hz,
                standard_move: format!("the hub moved to {to} m in {} s", level.move_duration_s()),
                nominal_tip_mass_kg: (level == Level::Hard).then_some(beam.nominal_tip_mass_kg),
            },
            hidden: Hidden {
                beam,
                scene: text,
                signing_key: seal::hex(&seal::practice_signing_key(&key, &id)),
                experiments: 0,
                last_link: String::new(),
            },
            experiments: Vec::new(),
        });
    }
    Ok(Class {
        key,
        id: class,
        mode: spec.mode,
        challenges: out,
    })
}

/// The students of a roster file's text: one name a line, `#` lines and
/// blank lines skipped; each name once.
pub fn roster(text: &str, path: &str) -> Result<Vec<String>, ChallengeError> {
    let mut names: Vec<String> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let name = line.trim();
        if name.is_empty() || name.starts_with('#') {
            continue;
        }
        if name.contains(['"', '\\']) || name.chars().any(char::is_control) {
            return Err(ChallengeError::Options(format!(
                "{path}:{}: a name with a quote, a backslash or a control character; write the name plainly",
                i + 1
            )));
        }
        if names.iter().any(|n| n == name) {
            return Err(ChallengeError::Options(format!(
                "{path}:{}: {name} is on the roster twice; each student once",
                i + 1
            )));
        }
        names.push(name.to_string());
    }
    if names.is_empty() {
        return Err(ChallengeError::Options(format!(
            "{path}: no names: a roster has one student's name a line"
        )));
    }
    Ok(names)
}
