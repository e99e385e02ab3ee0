//! The compare panel's variants as scenes: another shaper kind, another
//! controller (switched through the scene document, as the Hub panel
//! switches it), and the metrics table over them.

use crate::scene::Scene;

/// The scene with another shaper kind, its other shaper settings kept.
pub fn with_shaper_kind(scene: &Scene, kind: &str) -> Result<Scene, String> {
    let mut s = scene.clone();
    s.shaper.kind = if kind == "none" {
        None
    } else {
        let opts = crate::shaping::ShaperOptions::default();
        Some(
            crate::shaping::ShaperKind::parse(kind, &opts)
                .ok_or_else(|| format!("unknown shaper {kind}"))?,
        )
    };
    Ok(s)
}

/// The compare panel's variants as scenes, labelled, the scene's own first:
/// each under its shaper kind, and its controller switched (through the
/// scene document, as the Hub panel would) when it names one. A variant
/// that cannot be made is an error naming it.
pub fn variant_scenes(
    scene: &Scene,
    doc: &crate::scene::edit::SceneDoc,
    specs: &[crate::ui::compare_panel::VariantSpec],
) -> Result<Vec<(String, Scene)>, String> {
    specs
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let base = match (&v.controller, i) {
                (Some(c), 1..) => {
                    let edits = crate::scene::presets::controller_edits(c)
                        .ok_or_else(|| format!("unknown controller {c}"))?;
                    doc.clone()
                        .apply(&edits)
                        .map_err(|e| format!("{}: {e}", v.label()))?
                }
                _ => scene.clone(),
            };
            Ok((v.label(), with_shaper_kind(&base, &v.shaper)?))
        })
        .collect()
}

/// The metrics table of the compare panel: each variant's row.
pub fn variant_rows(
    scene: &Scene,
    variants: &[(String, Scene)],
) -> Result<Vec<crate::sim::Metrics>, String> {
    crate::sim::compare_scenes(scene, variants).map_err(|e| e.to_string())
}

/// The metrics table of the compare panel: the scene under each kind.
pub fn compare_rows(scene: &Scene, kinds: &[String]) -> Result<Vec<crate::sim::Metrics>, String> {
    let choices = kinds
        .iter()
        .map(|k| with_shaper_kind(scene, k).map(|s| s.shaper))
        .collect::<Result<Vec<_>, _>>()?;
    crate::sim::compare(scene, &choices).map_err(|e| e.to_string())
}
