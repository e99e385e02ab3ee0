//! The motion panel: the motion's kind (switching kinds starts from their
//! default keys) and the keys of that kind; drawn paths come from the canvas.

use super::fields::{FieldKind, ScenePanel, choice, field};
use crate::scene::edit::Edit;

/// Default keys of each motion kind, for switching kinds (interface.md's examples).
pub fn motion_defaults(kind: &str) -> Vec<(&'static str, &'static str)> {
    match kind {
        "move" => vec![
            ("to", "[0.05, 0.0]"),
            ("duration", "0.1"),
            ("profile", "quintic"),
            ("start", "0.1"),
        ],
        "path" => vec![
            ("points", "[[0.0, 0.0], [0.1, 0.0], [0.1, 0.05]]"),
            ("max_velocity", "0.5"),
            ("max_acceleration", "5.0"),
            ("corner", "stop"),
        ],
        "drawn" => vec![
            (
                "points",
                "[[0.0, 0.0], [0.03, 0.02], [0.07, 0.02], [0.1, 0.0]]",
            ),
            ("max_velocity", "0.5"),
            ("max_acceleration", "5.0"),
        ],
        "circle" => vec![("radius", "0.05"), ("duration", "1.0"), ("laps", "1")],
        "figure8" => vec![("size", "[0.1, 0.05]"), ("duration", "2.0"), ("laps", "1")],
        "chirp" => vec![
            ("axis", "x"),
            ("amplitude", "0.002"),
            ("f0", "0.5"),
            ("f1", "30.0"),
            ("duration", "20.0"),
        ],
        "multisine" => vec![
            ("axis", "x"),
            ("amplitude", "0.002"),
            ("freqs", "[1.0, 3.5, 22.0]"),
            ("duration", "20.0"),
        ],
        _ => vec![],
    }
}

/// The edits that switch the motion to `kind` with its default keys; the
/// run is made long enough to show it, and XY paths get the spatial model.
pub fn motion_switch(kind: &str, sim_duration_s: f64) -> Vec<Edit> {
    let mut e = vec![Edit::remove("motion"), Edit::set("motion.kind", kind)];
    for (k, v) in motion_defaults(kind) {
        e.push(Edit::set(&format!("motion.{k}"), v));
    }
    let need_s: f64 = match kind {
        "chirp" | "multisine" => 22.0,
        "circle" | "path" | "drawn" => 4.0,
        "figure8" => 5.0,
        _ => 3.0,
    };
    if sim_duration_s < need_s {
        e.push(Edit::set("sim.duration", format!("{need_s}")));
    }
    if matches!(kind, "circle" | "figure8") {
        e.push(Edit::set("model.kind", "spatial"));
    }
    e
}

/// The keys shown for a motion kind: (key, label, unit, form).
fn motion_fields(kind: &str) -> Vec<(&'static str, &'static str, &'static str, FieldKind)> {
    use FieldKind::*;
    match kind {
        "move" => vec![
            ("motion.to", "to", "m", List),
            ("motion.duration", "duration", "s", Number),
            ("motion.start", "start", "s", Number),
        ],
        "path" | "drawn" => vec![
            ("motion.max_velocity", "max velocity", "m/s", Number),
            (
                "motion.max_acceleration",
                "max acceleration",
                "m/s²",
                Number,
            ),
        ],
        "circle" => vec![
            ("motion.radius", "radius", "m", Number),
            ("motion.duration", "lap time", "s", Number),
            ("motion.laps", "laps", "", Number),
        ],
        "figure8" => vec![
            ("motion.size", "size", "m", List),
            ("motion.duration", "lap time", "s", Number),
            ("motion.laps", "laps", "", Number),
        ],
        "chirp" => vec![
            ("motion.amplitude", "amplitude", "m", Number),
            ("motion.f0", "f0", "Hz", Number),
            ("motion.f1", "f1", "Hz", Number),
            ("motion.duration", "duration", "s", Number),
        ],
        "multisine" => vec![
            ("motion.amplitude", "amplitude", "m", Number),
            ("motion.freqs", "frequencies", "Hz", List),
            ("motion.duration", "duration", "s", Number),
        ],
        _ => vec![],
    }
}

/// The motion kinds offered (the schema's, `scene::schema::MOTION_KINDS`).
pub use crate::scene::schema::MOTION_KINDS;

/// The motion panel: the kind, its keys; drawn paths come from the canvas.
pub fn motion_ui(ui: &mut egui::Ui, p: &mut ScenePanel, canvas_open: &mut bool) {
    super::section(ui, "Motion", "motion", false).show(ui, |ui| {
        let sim_s: f64 = p.value("sim.duration").parse().unwrap_or(0.0);
        choice(ui, p, "motion.kind", "kind", MOTION_KINDS, |k| {
            motion_switch(k, sim_s)
        });
        let kind = p.value("motion.kind").to_string();
        if kind == "move" {
            choice(
                ui,
                p,
                "motion.profile",
                "profile",
                &["quintic", "cycloidal", "trapezoid", "scurve"],
                |pr| vec![Edit::set("motion.profile", pr)],
            );
        }
        if matches!(kind.as_str(), "chirp" | "multisine") {
            choice(ui, p, "motion.axis", "axis", &["x", "y"], |a| {
                vec![Edit::set("motion.axis", a)]
            });
        }
        for (key, label, unit, form) in motion_fields(&kind) {
            field(ui, p, key, label, unit, form);
        }
        if ui.button("Path canvas…").clicked() {
            *canvas_open = !*canvas_open;
        }
    });
}
