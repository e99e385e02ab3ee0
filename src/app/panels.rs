//! What the panels show, computed from the scene, and what their settings
//! mean for it: the shaper panel's design and checks, the identification
//! panel's virtual experiment, the effective values of the scene panels'
//! keys, and the edits a drawn path or a shaper setting makes. No window
//! here: the tests call these directly.

use std::collections::BTreeMap;

use crate::motion::Trajectory as _;
use crate::scene::Scene;
use crate::scene::edit::{Edit, SceneDoc};
use crate::sim::Analysis;

/// The shaper panel's settings for a scene's current shaper.
pub fn panel_from_scene(scene: &Scene) -> crate::ui::ShaperPanel {
    use crate::scene::resolve::{AutoOr, ShaperAxes};
    use crate::shaping::ShaperKind;
    let c = &scene.shaper;
    let mut p = crate::ui::ShaperPanel::default();
    p.kind = match &c.kind {
        None => "none".into(),
        Some(ShaperKind::ZvdN(n)) => {
            p.order = *n;
            "zvdn".into()
        }
        Some(k) => k.name(),
    };
    if let AutoOr::Value(f) = c.freq {
        p.freq_auto = false;
        p.freq_hz = f;
    }
    if let AutoOr::Value(z) = c.damping {
        p.damping_auto = false;
        p.damping = z;
    }
    p.modes = c.modes;
    p.common = c.axes == ShaperAxes::Common;
    if let Some(r) = c.rounding_s {
        p.rounding = true;
        p.rounding_ms = r * 1e3;
    }
    p.mistune_pct = 100.0 * scene.freq_error;
    p
}

/// The shaper choice the panel describes, or why it cannot be one.
pub fn panel_choice(
    p: &crate::ui::ShaperPanel,
    scene: &Scene,
) -> Result<crate::scene::ShaperChoice, String> {
    use crate::scene::resolve::{AutoOr, ShaperAxes};
    use crate::shaping::{ShaperKind, ShaperOptions};
    let kind = if p.kind == "none" {
        None
    } else {
        // the options the panel does not edit are the scene's (an SI range,
        // an EI tolerance), not the defaults
        let opts = ShaperOptions {
            order: p.order,
            ..scene.shaper.options
        };
        Some(
            ShaperKind::parse(&p.kind, &opts)
                .ok_or_else(|| format!("unknown shaper {}", p.kind))?,
        )
    };
    if !(p.freq_hz.is_finite() && p.freq_hz > 0.0) {
        return Err(format!("frequency {} Hz: expected > 0", p.freq_hz));
    }
    if !(p.damping.is_finite() && (0.0..1.0).contains(&p.damping)) {
        return Err(format!("damping {}: expected a ratio in [0, 1)", p.damping));
    }
    if p.modes < 1 || p.modes > scene.params.beam.modes {
        return Err(format!(
            "modes {}: expected 1 to beam.modes = {}",
            p.modes, scene.params.beam.modes
        ));
    }
    Ok(crate::scene::ShaperChoice {
        kind: kind.clone(),
        freq: if p.freq_auto {
            AutoOr::Auto
        } else {
            AutoOr::Value(p.freq_hz)
        },
        damping: if p.damping_auto {
            AutoOr::Auto
        } else {
            AutoOr::Value(p.damping)
        },
        modes: p.modes,
        axes: if p.common {
            ShaperAxes::Common
        } else {
            ShaperAxes::PerAxis
        },
        rounding_s: p.rounding.then_some(p.rounding_ms * 1e-3),
        tip_mass_range_kg: if matches!(kind, Some(ShaperKind::Si { .. })) {
            scene.shaper.tip_mass_range_kg
        } else {
            None
        },
        options: scene.shaper.options,
    })
}

/// What the shaper panel shows for its settings on the scene's beam: the X
/// impulses, V against f / f_design with the true modes marked, V at the true
/// mode 1, the delay and I(5 %).
pub fn shaper_info(
    scene: &Scene,
    analysis: &Analysis,
    p: &crate::ui::ShaperPanel,
) -> crate::ui::ShaperInfo {
    use crate::shaping::{duration_s, insensitivity, residual_vibration, sensitivity_curve};
    let fail = |e: String| crate::ui::ShaperInfo {
        error: Some(e),
        ..Default::default()
    };
    let choice = match panel_choice(p, scene) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    let modes = match &analysis.modes {
        Ok(m) => m,
        Err(e) => return fail(e.to_string()),
    };
    let Some(m1) = analysis.mode1() else {
        return fail("the model has no modes".into());
    };
    let imp = match analysis.impulses_for(scene, &choice) {
        Ok(i) => i[0].clone(),
        Err(e) => return fail(e.to_string()),
    };
    let points = match analysis.design_points(&choice) {
        Ok(d) => d,
        Err(e) => return fail(e.to_string()),
    };
    let spatial = modes.len() > 1 && !p.common;
    let design = points
        .iter()
        .zip(['x', 'y'])
        .take(if spatial { 2 } else { 1 })
        .filter(|(d, _)| !d.is_empty())
        .map(|(d, axis)| crate::ui::AxisDesign {
            axis,
            points: d.iter().map(|q| (q.freq_hz, q.damping_ratio)).collect(),
        })
        .collect();
    // the curve's axis is f over the design's mode-1 frequency (the true
    // beam may be mistuned against it: beam.freq_error)
    let design_hz = points[0]
        .first()
        .map(|d| d.freq_hz)
        .unwrap_or(if p.freq_auto { m1.freq_hz } else { p.freq_hz });
    let z = m1.damping_ratio;
    // the modes the curve's 0–3 × f_design range shows
    let shown: Vec<_> = modes[0]
        .modes
        .iter()
        .filter(|m| m.freq_hz / design_hz <= 3.0)
        .collect();
    crate::ui::ShaperInfo {
        design,
        impulses: imp.iter().map(|i| (i.t_s, i.amplitude)).collect(),
        curve: sensitivity_curve(&imp, design_hz, z, 0.0, 3.0, 300)
            .iter()
            .map(|(r, v)| [*r, 100.0 * v])
            .collect(),
        true_ratios: shown.iter().map(|m| m.freq_hz / design_hz).collect(),
        mode_v_pct: shown
            .iter()
            .map(|m| 100.0 * residual_vibration(&imp, m.freq_hz, m.damping_ratio))
            .collect(),
        mode1_hz: m1.freq_hz,
        vibration_pct: 100.0 * residual_vibration(&imp, m1.freq_hz, z),
        delay_s: duration_s(&imp),
        insensitivity: insensitivity(&imp, design_hz, z, 0.05),
        error: None,
    }
}

/// A number as the scene file would have it (shortest text that reads back exactly).
pub(super) fn num(v: f64) -> String {
    format!("{v}")
}

/// The effective value of every key the beam, hub and motion panels show:
/// from the resolved scene where it has the value, else from the text, else
/// the documented default.
pub fn scene_values(scene: &Scene, doc: &SceneDoc) -> BTreeMap<String, String> {
    use crate::model::{Damping, ModelKind};
    use crate::scene::resolve::Section;
    let p = &scene.params;
    let mut v = BTreeMap::new();
    let mut put = |k: &str, s: String| {
        v.insert(k.to_string(), s);
    };
    put("beam.length", num(p.beam.length_m));
    put("beam.modes", p.beam.modes.to_string());
    put("beam.tip_mass", num(p.beam.tip_mass_kg));
    put("beam.linear_density", num(p.beam.linear_density_kg_m));
    put("beam.ei_x", num(p.beam.ei_x_n_m2));
    put("beam.ei_y", num(p.beam.ei_y_n_m2));
    // a section with a material gives EI and ρ; a section alone is only drawn
    let shape = doc.get("beam.section.shape");
    let has_material = doc.get("beam.material").is_some();
    put(
        "beam.stiffness",
        match (shape.as_deref(), has_material) {
            (Some("rectangle"), true) => "strip",
            (Some("circle"), true) => "rod",
            _ => "EI and ρ",
        }
        .into(),
    );
    match scene.section {
        Section::Rectangle {
            width_m,
            thickness_m,
        } => {
            put("beam.section.width", num(width_m));
            put("beam.section.thickness", num(thickness_m));
        }
        Section::Circle { diameter_m } => put("beam.section.diameter", num(diameter_m)),
    }
    if let Some(e) = doc.get("beam.material.youngs_modulus") {
        put("beam.material", "custom".into());
        put("beam.material.youngs_modulus", e);
        put(
            "beam.material.density",
            doc.get("beam.material.density").unwrap_or_default(),
        );
    } else if let Some(m) = doc.get("beam.material") {
        put("beam.material", m);
    }
    if let Damping::Ratio(z) = p.beam.damping {
        put("beam.damping.ratio", num(z));
    }
    put(
        "model.gravity",
        crate::scene::schema::word_or_default("model.gravity", doc.get("model.gravity").as_deref())
            .to_string(),
    );
    put(
        "model.kind",
        match p.kind {
            ModelKind::Planar => "planar",
            ModelKind::Spatial => "spatial",
            ModelKind::Exact => "exact",
        }
        .into(),
    );
    put("model.nonlinear", p.nonlinear.to_string());
    // the exact model's links: its field shows the count in use
    put("model.segments", p.segments.to_string());
    hub_values(p, doc, &mut put);
    put("sim.duration", num(scene.duration_s));
    let kind = doc.get("motion.kind").unwrap_or_else(|| "hold".into());
    for (key, start) in crate::scene::presets::motion_start(&kind) {
        let value = doc.get(&key).unwrap_or(start);
        put(&key, value);
    }
    // the keys a kind shows without starting them: the schema's defaults
    for key in [
        "motion.start",
        "motion.laps",
        "motion.profile",
        "motion.axis",
    ] {
        v.entry(key.to_string()).or_insert_with(|| {
            doc.get(key).unwrap_or_else(|| {
                crate::scene::schema::starter(key)
                    .unwrap_or_default()
                    .into()
            })
        });
    }
    v.insert("motion.kind".into(), kind);
    v
}

/// The hub's values in use: its mass, drive, servo and controller (the
/// controller's as resolved: LQR's weights and observer, PPF's filter with
/// "auto" in Hz, rate feedback's gain as written with its sensor).
fn hub_values(p: &crate::model::ModelParams, doc: &SceneDoc, put: &mut impl FnMut(&str, String)) {
    use crate::model::Drive;
    put("hub.mass", num(p.hub.mass_x_kg));
    match p.hub.drive {
        Drive::Position => put("hub.drive", "position".into()),
        Drive::Force { servo } => {
            put("hub.drive", "force".into());
            if let Some(s) = servo {
                put("hub.servo.kp", num(s.kp_n_per_m));
                put("hub.servo.kd", num(s.kd_n_s_per_m));
                // the controller in use, as resolved
                let kind = match (s.lqr, doc.get("hub.controller.kind").as_deref()) {
                    (Some(w), _) => {
                        put("hub.controller.q_hub", num(w.hub_per_m2));
                        put("hub.controller.q_beam", num(w.beam_per_j));
                        put("hub.controller.r_force", num(w.force_per_n2));
                        observer_values(s.observer, put);
                        "lqr"
                    }
                    (None, Some("ppf")) => {
                        // the filter in use ("auto" resolved to its Hz)
                        if let Some(f) = s.ppf {
                            put("hub.controller.freq", num(f.freq_hz));
                            put("hub.controller.damping", num(f.damping_ratio));
                            put("hub.controller.gain", num(f.gain_n_per_m));
                        }
                        "ppf"
                    }
                    (None, Some("pd+srf")) => {
                        // the gain as written: per unit of the sensor's signal
                        let sensor = doc
                            .get("hub.controller.sensor")
                            .unwrap_or_else(|| "tip".into());
                        let gain = if sensor == "root" {
                            doc.get("hub.controller.gain").unwrap_or_default()
                        } else {
                            num(s.tip_rate_gain_n_s_per_m)
                        };
                        put("hub.controller.gain", gain);
                        put("hub.controller.sensor", sensor);
                        "pd+srf"
                    }
                    _ => "pd",
                };
                put("hub.controller.kind", kind.into());
            }
        }
    }
}

/// The observer's values in use (its defaults resolved), or "none".
fn observer_values(o: Option<crate::model::Observer>, put: &mut impl FnMut(&str, String)) {
    let Some(o) = o else {
        put("hub.controller.observer", "none".into());
        return;
    };
    put("hub.controller.observer", "kalman".into());
    let sensor = match o.sensor {
        crate::model::BeamSensor::Tip => "tip",
        crate::model::BeamSensor::Root { .. } => "root",
    };
    put("hub.controller.sensor", sensor.into());
    put("hub.controller.force_noise", num(o.force_noise_n_per_rt_hz));
    put("hub.controller.hub_noise", num(o.hub_noise_m_per_rt_hz));
    put("hub.controller.sensor_noise", num(o.sensor_noise_per_rt_hz));
    put("hub.controller.noise", o.noisy.to_string());
}

/// The live mode table: every mode of every bending direction.
pub fn mode_rows(analysis: &Analysis) -> Vec<crate::ui::ModeRow> {
    analysis
        .modes
        .as_ref()
        .map(|axes| {
            axes.iter()
                .flat_map(|a| {
                    a.modes.iter().map(move |m| crate::ui::ModeRow {
                        mode: m.mode,
                        axis: a.axis.chars().next().unwrap_or('x'),
                        freq_hz: m.freq_hz,
                        damping_ratio: m.damping_ratio,
                    })
                })
                .collect()
        })
        .unwrap_or_default()
}

/// The edits that make the scene's shaper what the shaper panel says.
pub fn shaper_edits(p: &crate::ui::ShaperPanel) -> Vec<Edit> {
    if p.kind == "none" {
        return vec![Edit::set("shaper.kind", "none")];
    }
    let mut e = vec![
        Edit::set("shaper.kind", p.kind.clone()),
        Edit::set(
            "shaper.freq",
            if p.freq_auto {
                "auto".to_string()
            } else {
                num(p.freq_hz)
            },
        ),
        Edit::set(
            "shaper.damping",
            if p.damping_auto {
                "auto".to_string()
            } else {
                num(p.damping)
            },
        ),
        Edit::set("shaper.modes", p.modes.to_string()),
        Edit::set("shaper.axes", if p.common { "common" } else { "per-axis" }),
    ];
    if p.kind == "zvdn" {
        e.push(Edit::set("shaper.order", p.order.to_string()));
    }
    e.push(if p.rounding {
        Edit::set("shaper.rounding", num(p.rounding_ms * 1e-3))
    } else {
        Edit::remove("shaper.rounding")
    });
    e
}

/// A list of XY points as a TOML array.
pub fn points_toml(points: &[[f64; 2]]) -> String {
    let inner: Vec<String> = points
        .iter()
        .map(|p| format!("[{}, {}]", num(p[0]), num(p[1])))
        .collect();
    format!("[{}]", inner.join(", "))
}

/// The edits that make the scene's motion the canvas's path: the points,
/// the kind (switched with its limits kept if it was another kind), and the
/// spatial model if the path leaves the X axis of a planar scene.
pub fn path_edits(scene: &Scene, doc: &SceneDoc, kind: &str, points: &[[f64; 2]]) -> Vec<Edit> {
    let current = doc.get("motion.kind").unwrap_or_default();
    let mut e = Vec::new();
    if current != kind {
        let keep = |k: &str, d: &str| doc.get(&format!("motion.{k}")).unwrap_or_else(|| d.into());
        let v = keep("max_velocity", "0.5");
        let a = keep("max_acceleration", "5.0");
        e.push(Edit::remove("motion"));
        e.push(Edit::set("motion.kind", kind));
        e.push(Edit::set("motion.max_velocity", v));
        e.push(Edit::set("motion.max_acceleration", a));
    }
    e.push(Edit::set("motion.points", points_toml(points)));
    let leaves_x = points.iter().any(|p| p[1].abs() > 1e-9);
    if leaves_x && scene.params.kind == crate::model::ModelKind::Planar {
        e.push(Edit::set("model.kind", "spatial"));
    }
    e
}

/// A run length that shows a command ending at `end_s` and its ring-down, if
/// the scene's is shorter.
pub fn duration_for(scene: &Scene) -> Option<f64> {
    let traj = crate::sim::shaped_command(scene).ok()?;
    let need = (traj.end_time_s() + 2.0).ceil();
    (need > scene.duration_s).then_some(need)
}

/// The path the canvas shows as planned (unshaped command) and shaped, at
/// about 400 points each (m).
pub fn command_paths(scene: &Scene, analysis: &Analysis) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let (Ok(inner), Ok(impulses)) = (crate::sim::scene_trajectory(scene), &analysis.impulses)
    else {
        return (Vec::new(), Vec::new());
    };
    let shaped = crate::sim::command::shape(inner, impulses);
    let end = shaped
        .end_time_s()
        .max(scene.dt_s)
        .min(scene.duration_s.max(scene.dt_s));
    let n = 400;
    let at = |i: usize| end * i as f64 / n as f64;
    (
        (0..=n).map(|i| shaped.inner.sample(at(i)).pos_m).collect(),
        (0..=n).map(|i| shaped.sample(at(i)).pos_m).collect(),
    )
}
