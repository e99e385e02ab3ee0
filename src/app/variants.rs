//! The compare panel's variants as programs for the physics threads: another
//! shaper kind (designed on the session's analysis of the same beam),
//! another controller or another model (linear, cubic, exact: switched
//! through the scene document, as the Hub and Beam panels switch them), and
//! the metrics table over them.

use crate::scene::Scene;
use crate::sim::thread::Program;

use super::session::Session;

/// The scene with another shaper kind, every other shaper setting kept: the
/// scene's own kind exactly as it is, another one parsed with the scene's
/// options (its order, tolerance, SI band, negative impulse), not the
/// defaults.
pub fn with_shaper_kind(scene: &Scene, kind: &str) -> Result<Scene, String> {
    let mut s = scene.clone();
    if kind == scene.shaper.name() {
        return Ok(s);
    }
    s.shaper.kind = if kind == "none" {
        None
    } else {
        Some(
            crate::shaping::ShaperKind::parse(kind, &scene.shaper.options)
                .ok_or_else(|| format!("unknown shaper {kind}"))?,
        )
    };
    Ok(s)
}

/// The compare panel's variants as programs, labelled, the scene's own
/// first: each under its shaper kind, and its controller switched (through
/// the scene document, as the Hub panel would) when it names one. A variant
/// on the session's beam and controller takes its impulses from the
/// session's analysis; a variant that cannot be made is an error naming it.
pub fn variant_programs(
    session: &Session,
    specs: &[crate::ui::compare_panel::VariantSpec],
) -> Result<Vec<(String, Program)>, String> {
    let scene = session.scene();
    specs
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let program = match (&v.controller, i) {
                (_, 0) => session.program(),
                (c, _) if c.is_some() || v.model.is_some() => {
                    let mut edits = Vec::new();
                    if let Some(c) = c {
                        edits.extend(
                            crate::scene::presets::controller_edits(c)
                                .ok_or_else(|| format!("unknown controller {c}"))?,
                        );
                    }
                    if let Some(m) = &v.model {
                        edits.extend(
                            crate::scene::presets::model_edits(m, scene.params.kind)
                                .ok_or_else(|| format!("unknown model {m}"))?,
                        );
                    }
                    let base = session
                        .doc()
                        .clone()
                        .apply(&edits)
                        .map_err(|e| format!("{}: {e}", v.label()))?;
                    Program::of(with_shaper_kind(&base, &v.shaper)?)
                }
                _ => {
                    let s = with_shaper_kind(scene, &v.shaper)?;
                    let impulses = session
                        .analysis()
                        .impulses_for(&s, &s.shaper)
                        .map_err(|e| e.to_string());
                    Program { scene: s, impulses }
                }
            };
            Ok((v.label(), program))
        })
        .collect()
}

/// The metrics table of the compare panel: each variant's row.
pub fn variant_rows(
    scene: &Scene,
    variants: &[(String, Program)],
) -> Result<Vec<crate::sim::Metrics>, String> {
    let scenes: Vec<(String, Scene)> = variants
        .iter()
        .map(|(l, p)| (l.clone(), p.scene.clone()))
        .collect();
    crate::sim::compare_scenes(scene, &scenes).map_err(|e| e.to_string())
}

/// The metrics table of the compare panel: the scene under each kind.
pub fn compare_rows(scene: &Scene, kinds: &[String]) -> Result<Vec<crate::sim::Metrics>, String> {
    let choices = kinds
        .iter()
        .map(|k| with_shaper_kind(scene, k).map(|s| s.shaper))
        .collect::<Result<Vec<_>, _>>()?;
    crate::sim::compare(scene, &choices).map_err(|e| e.to_string())
}
