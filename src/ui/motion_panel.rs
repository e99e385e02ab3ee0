//! The motion panel: the motion's kind (switching kinds starts from the
//! schema's values, `scene::presets::motion_switch`) and the keys of that
//! kind, each field's label, unit and form from the scene schema; drawn
//! paths come from the canvas.

use super::action::Action;
use super::fields::{ScenePanel, choice, field, field_as};
use crate::scene::edit::Edit;
use crate::scene::presets::motion_switch;

/// The keys shown for a motion kind, with the label a kind gives a key of
/// its own (a closed curve's duration is its lap time), else the schema's.
fn motion_fields(kind: &str) -> Vec<(&'static str, Option<&'static str>)> {
    match kind {
        "move" => vec![
            ("motion.to", None),
            ("motion.duration", None),
            ("motion.start", None),
        ],
        "path" | "drawn" => vec![
            ("motion.max_velocity", None),
            ("motion.max_acceleration", None),
        ],
        "circle" => vec![
            ("motion.radius", None),
            ("motion.duration", Some("lap time")),
            ("motion.laps", None),
        ],
        "figure8" => vec![
            ("motion.size", None),
            ("motion.duration", Some("lap time")),
            ("motion.laps", None),
        ],
        "chirp" => vec![
            ("motion.amplitude", None),
            ("motion.f0", None),
            ("motion.f1", None),
            ("motion.duration", None),
        ],
        "multisine" => vec![
            ("motion.amplitude", None),
            ("motion.freqs", None),
            ("motion.duration", None),
        ],
        _ => vec![],
    }
}

/// The motion panel: the kind, its keys; drawn paths come from the canvas.
pub fn motion_ui(
    ui: &mut egui::Ui,
    p: &mut ScenePanel,
    out: &mut Vec<Action>,
    canvas_open: &mut bool,
) {
    super::sections::section(ui, "Motion", "motion", false).show(ui, |ui| {
        let sim_s: f64 = p.value("sim.duration").parse().unwrap_or(0.0);
        choice(ui, p, out, "motion.kind", |k| motion_switch(k, sim_s));
        let kind = p.value("motion.kind").to_string();
        if kind == "move" {
            choice(ui, p, out, "motion.profile", |pr| {
                vec![Edit::set("motion.profile", pr)]
            });
        }
        if matches!(kind.as_str(), "chirp" | "multisine") {
            choice(ui, p, out, "motion.axis", |a| {
                vec![Edit::set("motion.axis", a)]
            });
        }
        for (key, label) in motion_fields(&kind) {
            match label {
                Some(label) => {
                    let unit = crate::scene::schema::key(key).map_or("", |k| k.unit);
                    field_as(ui, p, out, key, label, unit);
                }
                None => field(ui, p, out, key),
            }
        }
        if ui.button("Path canvas…").clicked() {
            *canvas_open = !*canvas_open;
        }
    });
}
