//! `[hub.controller]` and `[disturbance]` resolved: the feedback's sensor
//! gains and LQR weights (control.md), and the knock at the tip.

use super::SceneError;
use super::context::Ctx;
use super::file::SceneFile;

/// `[hub.controller]`'s beam-sensor gain for `sensor` ("tip": g_v in
/// N·s/m; "root": N·s per unit strain rate), 0 when the controller has no
/// such sensor.
pub(crate) fn sensor_gain(cx: &Ctx, f: &SceneFile, sensor: &str) -> Result<f64, SceneError> {
    let Some(c) = &f.hub.controller else {
        return Ok(0.0);
    };
    let chosen = c.sensor.as_deref().unwrap_or("tip");
    if !matches!(chosen, "tip" | "root") {
        return Err(cx.invalid(
            "hub.controller.sensor",
            chosen,
            "\"tip\" (the tip deflection's rate) or \"root\" (the root strain's rate)",
        ));
    }
    match c.kind.as_deref().unwrap_or("pd") {
        "pd" | "lqr" => {
            if c.gain.is_some() {
                return Err(cx.invalid(
                    "hub.controller.gain",
                    "given",
                    "a beam-sensor gain only with kind = \"pd+srf\"",
                ));
            }
            Ok(0.0)
        }
        "pd+srf" if chosen != sensor => Ok(0.0),
        "pd+srf" if sensor == "root" && root_surface_m(f) == 0.0 => Err(cx.invalid(
            "hub.controller.sensor",
            "root",
            "a root strain gauge needs beam.section's thickness (or diameter): the strain is its half times the curvature",
        )),
        "pd+srf" => {
            let allowed = if sensor == "tip" {
                "the tip-rate gain g_v in N·s/m (control.md §2)"
            } else {
                "the root strain-rate gain in N·s (per unit strain rate)"
            };
            let g = c
                .gain
                .ok_or_else(|| cx.invalid("hub.controller.gain", "missing", allowed))?;
            if g.is_finite() && g.abs() <= 1e9 {
                Ok(g)
            } else {
                Err(cx.invalid("hub.controller.gain", g, "a finite gain within ±1e9"))
            }
        }
        other => Err(cx.invalid(
            "hub.controller.kind",
            other,
            "\"pd\", \"pd+srf\" or \"lqr\"",
        )),
    }
}

/// How far the root strain gauge sits from the neutral axis (m): half the
/// section's thickness along X (half its diameter), 0 with no section.
pub(crate) fn root_surface_m(f: &SceneFile) -> f64 {
    let s = f.beam.section.as_ref();
    s.and_then(|t| t.thickness.or(t.diameter))
        .map_or(0.0, |t| 0.5 * t)
}

/// `[hub.controller]`'s LQR weights, when its kind is `lqr` (defaults: 1 per
/// mm² of hub error, 1 per 0.1 mJ of beam energy, 1 per 100 N²).
pub(crate) fn lqr_weights(
    cx: &Ctx,
    f: &SceneFile,
) -> Result<Option<crate::model::LqrWeights>, SceneError> {
    let Some(c) = &f.hub.controller else {
        return Ok(None);
    };
    let weights = [
        ("q_hub", c.q_hub),
        ("q_beam", c.q_beam),
        ("r_force", c.r_force),
    ];
    if c.kind.as_deref() != Some("lqr") {
        if let Some((k, _)) = weights.iter().find(|(_, v)| v.is_some()) {
            return Err(cx.invalid(
                &format!("hub.controller.{k}"),
                "given",
                "LQR weights only with kind = \"lqr\"",
            ));
        }
        return Ok(None);
    }
    Ok(Some(crate::model::LqrWeights {
        hub_per_m2: cx.non_negative("hub.controller.q_hub", c.q_hub, 1e6)?,
        beam_per_j: cx.non_negative("hub.controller.q_beam", c.q_beam, 1e4)?,
        force_per_n2: cx.positive("hub.controller.r_force", c.r_force, 1e-2)?,
    }))
}

/// `[disturbance]`: the knock at the tip, if any.
pub(crate) fn tip_impulse(
    cx: &Ctx,
    f: &SceneFile,
) -> Result<Option<crate::model::TipImpulse>, SceneError> {
    let Some(d) = &f.disturbance else {
        return Ok(None);
    };
    let allowed = "an impulse in N·s: a number (along X) or [x, y], each within ±100";
    let ok = |v: f64| v.is_finite() && v.abs() <= 100.0;
    let impulse_n_s = match &d.tip_impulse {
        None => return Err(cx.invalid("disturbance.tip_impulse", "missing", allowed)),
        Some(toml::Value::Float(x)) if ok(*x) => [*x, 0.0],
        Some(toml::Value::Integer(i)) if ok(*i as f64) => [*i as f64, 0.0],
        Some(toml::Value::Array(a)) if a.len() == 2 => {
            let num = |v: &toml::Value| v.as_float().or(v.as_integer().map(|i| i as f64));
            match (num(&a[0]), num(&a[1])) {
                (Some(x), Some(y)) if ok(x) && ok(y) => [x, y],
                _ => return Err(cx.invalid("disturbance.tip_impulse", format!("{a:?}"), allowed)),
            }
        }
        Some(other) => return Err(cx.invalid("disturbance.tip_impulse", other, allowed)),
    };
    let at_s = cx.non_negative("disturbance.at", d.at, 0.0)?;
    Ok(Some(crate::model::TipImpulse { impulse_n_s, at_s }))
}
