//! The recommendation: every shaper kind, designed for the nominal beam,
//! over an uncertainty box of the true beam's parameters; ranked by the delay
//! it adds among those that keep the residual within the tolerance
//! everywhere in the box, then the rest by their worst case. The "fastest"
//! is the first within the tolerance, the "most robust" the one with the
//! smallest worst case.

use super::grid::{MapAxis, RobustnessMap};
use super::map::{Progress, robustness_map_with};
use crate::scene::edit::SceneDoc;
use crate::scene::{Scene, ShaperChoice};
use crate::shaping::{ShaperKind, ShaperOptions, duration_s};
use crate::sim::command::impulses_for;

/// One shaper's line of the recommendation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    /// The shaper kind.
    pub shaper: String,
    /// The delay it adds (s): its longest axis's impulse span.
    pub delay_s: f64,
    /// The largest residual over the box (% of unshaped).
    pub worst_pct: f64,
    /// Within the tolerance everywhere in the box.
    pub passes: bool,
}

/// The ranking and its two picks.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Recommendation {
    /// The tolerance (% of unshaped).
    pub tolerance_pct: f64,
    /// The shortest shaper within the tolerance, if any is.
    pub fastest: Option<String>,
    /// The shaper with the smallest worst case.
    pub most_robust: Option<String>,
    /// Every candidate, best first.
    pub ranking: Vec<Candidate>,
}

/// Every kind a recommendation weighs: all but `custom` (which needs a list).
pub fn candidate_kinds() -> Vec<&'static str> {
    crate::shaping::SHAPER_KINDS
        .iter()
        .copied()
        .filter(|k| !matches!(*k, "none" | "custom"))
        .collect()
}

/// The scene's shaper settings with another kind (and the scene's options:
/// an SI range, a tolerance), or None for a name that is not a kind.
pub fn choice_of_kind(scene: &Scene, name: &str) -> Option<ShaperChoice> {
    let mut opts = ShaperOptions::default();
    if let Some(ShaperKind::Si { range, vtol }) = &scene.shaper.kind {
        opts.si_range = *range;
        opts.vtol = *vtol;
    }
    let mut c = scene.shaper.clone();
    c.kind = if name == "none" {
        None
    } else {
        Some(ShaperKind::parse(name, &opts)?)
    };
    Some(c)
}

/// Ranks every candidate kind over `axes` (a `grid` of the box) against
/// `tolerance_pct`; kinds longer than `max_delay_s`, or that cannot be
/// designed for this beam, are left out. The maps it ranked on come with it
/// (each named by its kind, in `candidate_kinds` order), None when no kind
/// was left. `progress` is told the box's points done as the map is made.
pub fn recommend(
    doc: &SceneDoc,
    scene: &Scene,
    axes: [&MapAxis; 2],
    grid: (usize, usize),
    tolerance_pct: f64,
    max_delay_s: Option<f64>,
    progress: Progress,
) -> Result<(Recommendation, Option<RobustnessMap>), String> {
    let mut names = Vec::new();
    let mut choices = Vec::new();
    let mut delays = Vec::new();
    for name in candidate_kinds() {
        let Some(choice) = choice_of_kind(scene, name) else {
            continue;
        };
        // a kind that cannot be designed here (a fit outside its range) is left out
        let Ok(imp) = impulses_for(scene, &choice) else {
            continue;
        };
        let delay_s = imp.iter().map(|v| duration_s(v)).fold(0.0, f64::max);
        if max_delay_s.is_some_and(|m| delay_s > m) {
            continue;
        }
        names.push(name.to_string());
        choices.push(choice);
        delays.push(delay_s);
    }
    let mut map = if choices.is_empty() {
        None
    } else {
        Some(robustness_map_with(
            doc, scene, &choices, axes, grid, progress,
        )?)
    };
    if let Some(m) = &mut map {
        for (shaper_map, name) in m.maps.iter_mut().zip(&names) {
            shaper_map.shaper = name.clone();
        }
    }
    let mut ranking: Vec<Candidate> = names
        .into_iter()
        .zip(delays)
        .enumerate()
        .map(|(k, (shaper, delay_s))| {
            let worst_pct = map.as_ref().map_or(f64::INFINITY, |m| {
                m.maps[k]
                    .residual_pct
                    .iter()
                    .flatten()
                    .copied()
                    .fold(0.0, f64::max)
            });
            Candidate {
                shaper,
                delay_s,
                worst_pct,
                passes: worst_pct <= tolerance_pct,
            }
        })
        .collect();
    // within the tolerance first, by delay; then the rest by their worst case
    ranking.sort_by(|p, q| {
        q.passes.cmp(&p.passes).then(if p.passes {
            p.delay_s.total_cmp(&q.delay_s)
        } else {
            p.worst_pct.total_cmp(&q.worst_pct)
        })
    });
    let fastest = ranking.iter().find(|c| c.passes).map(|c| c.shaper.clone());
    let most_robust = ranking
        .iter()
        .min_by(|p, q| p.worst_pct.total_cmp(&q.worst_pct))
        .map(|c| c.shaper.clone());
    Ok((
        Recommendation {
            tolerance_pct,
            fastest,
            most_robust,
            ranking,
        },
        map,
    ))
}
