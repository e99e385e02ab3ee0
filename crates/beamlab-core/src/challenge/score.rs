//! The score: the standard move's residual vibration on the hidden beam
//! under the student's shaper, as % of the unshaped move's, with the delay
//! the shaper adds (beamlab's `compare` metrics on the hidden scene).

use super::ChallengeError;
use super::file::Challenge;
use crate::scene::edit::{Edit, SceneDoc};

/// The shapers the answers list the best score of, and the challenge
/// panel offers.
pub const KINDS: [&str; 5] = ["zv", "zvd", "zvdd", "mzv", "ei"];

/// A shaper's score: residual (% of unshaped) and delay (s).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Score {
    /// The standard move's residual vibration, % of the unshaped move's.
    pub residual_pct: f64,
    /// The delay the shaper adds (s).
    pub delay_s: f64,
}

/// The score of shaper `kind` designed at `freq_hz`, `damping` on `ch`'s
/// hidden beam.
pub fn score(
    ch: &Challenge,
    kind: &str,
    freq_hz: f64,
    damping: f64,
) -> Result<Score, ChallengeError> {
    score_scene(&ch.hidden.scene, kind, freq_hz, damping)
}

/// The score of shaper `kind` designed at `freq_hz`, `damping` on the
/// hidden scene `scene` (its text, as the teacher's class file keeps it).
pub fn score_scene(
    scene: &str,
    kind: &str,
    freq_hz: f64,
    damping: f64,
) -> Result<Score, ChallengeError> {
    if !(freq_hz.is_finite() && freq_hz > 0.0 && (0.0..1.0).contains(&damping)) {
        return Err(ChallengeError::Options(format!(
            "design frequency {freq_hz} Hz, damping ratio {damping}: expected a frequency above 0 Hz and a damping ratio from 0 to 1"
        )));
    }
    let mut doc = SceneDoc::new(scene.to_string(), None);
    let edits = Edit::shaper_for_mode(kind, freq_hz, damping);
    let scene = doc
        .apply(&edits)
        .map_err(|e| ChallengeError::Options(format!("shaper {kind}: {e}")))?;
    let (_, m) =
        crate::sim::metrics::evaluate(&scene).map_err(|e| ChallengeError::Run(e.to_string()))?;
    Ok(Score {
        residual_pct: m.residual_pct,
        delay_s: m.delay_s,
    })
}

/// The score's scale for shaper `kind` on `ch`'s hidden beam: the best
/// residual (% of the unshaped move's) that kind reaches there, designed
/// at the true mode 1, as the teacher's answers list it (the unshaped
/// move is 100 %).
pub fn best_of_kind(ch: &Challenge, kind: &str) -> Result<f64, ChallengeError> {
    let [(f1, z1), _] = true_modes(ch)?;
    Ok(score(ch, kind, f1, z1)?.residual_pct)
}

/// The hidden beam's first two modes (f Hz, ζ).
pub fn true_modes(ch: &Challenge) -> Result<[(f64, f64); 2], ChallengeError> {
    let scene = ch.scene()?;
    let axes = crate::model::frequencies::natural_modes(&scene.params)
        .map_err(|e| ChallengeError::Run(e.to_string()))?;
    let m = &axes[0].modes;
    Ok([
        (m[0].freq_hz, m[0].damping_ratio),
        (m[1].freq_hz, m[1].damping_ratio),
    ])
}
