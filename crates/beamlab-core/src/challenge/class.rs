//! Making a class: N challenges drawn from a seed at a level on a base
//! scene (its hub, move and model; the beam replaced by each one drawn),
//! the class's key, and each challenge's answers.

use super::ChallengeError;
use super::file::{Challenge, FORMAT, Hidden, Public};
use super::level::{Level, draw};
use super::seal;
use crate::scene::edit::{Edit, SceneDoc};

/// The most challenges a class may have.
pub const MAX_COUNT: u32 = 500;

/// The class of `count` challenges drawn from `seed` at `level` on the
/// base scene `base` (its text; `base_path` for messages), and its key.
pub fn make(
    seed: u64,
    count: u32,
    level: Level,
    base: &str,
    base_path: &str,
) -> Result<(seal::ClassKey, Vec<Challenge>), ChallengeError> {
    if count == 0 || count > MAX_COUNT {
        return Err(ChallengeError::Options(format!(
            "--count {count}: expected 1 to {MAX_COUNT}"
        )));
    }
    let key = seal::class_key(seed);
    let class = seal::class_id(&key);
    let doc = SceneDoc::new(base.to_string(), None);
    let to = doc.get("motion.to").unwrap_or_default();
    let kind = doc.get("motion.kind").unwrap_or_default();
    if kind.trim_matches('"') != "move" {
        return Err(ChallengeError::Options(format!(
            "--base {base_path}: its motion is {kind}; a challenge's standard move is a point-to-point move (motion.kind = \"move\")"
        )));
    }
    let mut out = Vec::new();
    for number in 1..=count {
        let beam = draw(seed, number, level);
        let id = format!("{class}-{number:02}");
        let mut edits = beam.edits();
        edits.extend([
            Edit::set("name", format!("\"mystery beam {id}\"")),
            Edit::remove("description"),
            Edit::set("shaper.kind", "\"none\""),
            Edit::set("motion.duration", format!("{}", level.move_duration_s())),
        ]);
        let text = doc
            .edited_text(&edits)
            .map_err(|e| ChallengeError::Options(format!("--base {base_path}: {e}")))?;
        crate::scene::load_str(&text, base_path, &[]).map_err(|e| {
            ChallengeError::Options(format!("--base {base_path}: with a drawn beam: {e}"))
        })?;
        out.push(Challenge {
            public: Public {
                format: FORMAT.into(),
                class: class.clone(),
                id,
                number,
                level,
                budget: level.budget().unwrap_or(0),
                max_rate_hz: beam.sensor.max_rate_hz,
                standard_move: format!("the hub moved to {to} m in {} s", level.move_duration_s()),
                nominal_tip_mass_kg: (level == Level::Hard).then_some(beam.nominal_tip_mass_kg),
            },
            hidden: Hidden {
                beam,
                scene: text,
                class_key: seal::hex(&key),
            },
        });
    }
    Ok((key, out))
}
