//! The beam and hub panels, and the scene file controls (open, save): each
//! field one scene key (see `fields`), the hub's controller in
//! `control_panel`.

use std::path::PathBuf;

use super::fields::{FieldKind, RED, ScenePanel, choice, field};
use crate::scene::edit::Edit;

/// The scene file controls: a path field, open, save.
pub fn file_ui(ui: &mut egui::Ui, p: &mut ScenePanel, actions: &mut Vec<super::action::Action>) {
    ui.horizontal(|ui| {
        let l = ui.label("file");
        ui.add(egui::TextEdit::singleline(&mut p.file_path).desired_width(150.0))
            .labelled_by(l.id);
    });
    ui.horizontal(|ui| {
        let path = PathBuf::from(p.file_path.trim());
        let has_path = !p.file_path.trim().is_empty();
        if ui
            .add_enabled(has_path, egui::Button::new("Open"))
            .clicked()
        {
            actions.push(super::action::Action::Open(path.clone()));
        }
        if ui
            .add_enabled(has_path, egui::Button::new("Save"))
            .clicked()
        {
            p.save_request = Some(path);
        }
        if p.modified {
            ui.label("(unsaved edits)");
        }
    });
    if let Some(path) = p.confirm_overwrite.clone() {
        ui.colored_label(RED, format!("{} exists. Overwrite it?", path.display()));
        ui.horizontal(|ui| {
            if ui.button("Overwrite").clicked() {
                p.confirm_overwrite = None;
                p.save_request = Some(path.clone());
                p.overwrite_ok = Some(path.clone());
            }
            if ui.button("Cancel").clicked() {
                p.confirm_overwrite = None;
            }
        });
    }
    if let Some(m) = &p.message {
        ui.label(m);
    }
}

/// The beam panel: geometry, stiffness, material, modes, tip mass, damping,
/// gravity, model kind, and the live table of mode frequencies.
pub fn beam_ui(ui: &mut egui::Ui, p: &mut ScenePanel) {
    use FieldKind::*;
    super::section(ui, "Beam", "beam", false).show(ui, |ui| {
        field(ui, p, "beam.length", "length", "m", Number);
        stiffness_choice(ui, p);
        section_fields(ui, p);
        field(ui, p, "beam.modes", "modes", "per direction", Integer);
        field(ui, p, "beam.tip_mass", "tip mass", "kg", Number);
        field(ui, p, "beam.damping.ratio", "damping ratio", "", Number);
        model_fields(ui, p);
        mode_table(ui, p);
    });
}

/// How the beam's stiffness and mass are given: a steel or aluminium strip,
/// a rod, or EI and ρ directly (which keep the section, then only drawn).
fn stiffness_choice(ui: &mut egui::Ui, p: &mut ScenePanel) {
    let w = p.value("beam.section.width").to_string();
    let t = p.value("beam.section.thickness").to_string();
    let d = p.value("beam.section.diameter").to_string();
    let rho = p.value("beam.linear_density").to_string();
    let eix = p.value("beam.ei_x").to_string();
    let eiy = p.value("beam.ei_y").to_string();
    let material = match p.value("beam.material") {
        "" | "custom" => "steel".to_string(),
        m => m.to_string(),
    };
    choice(
        ui,
        p,
        "beam.stiffness",
        "stiffness",
        &["strip", "rod", "EI and ρ"],
        |c| {
            // EI and ρ given directly keep the section, which is then only drawn
            let mut e = vec![Edit::remove("beam.material")];
            if c != "EI and ρ" {
                e.push(Edit::remove("beam.section"));
                e.push(Edit::remove("beam.ei_x"));
                e.push(Edit::remove("beam.ei_y"));
                e.push(Edit::remove("beam.linear_density"));
            }
            match c {
                "strip" => {
                    let (w, t) = if w.is_empty() {
                        ("0.0288", "0.00088")
                    } else {
                        (&w[..], &t[..])
                    };
                    e.push(Edit::set(
                        "beam.section",
                        format!("{{ shape = \"rectangle\", width = {w}, thickness = {t} }}"),
                    ));
                    e.push(Edit::set("beam.material", material.clone()));
                }
                "rod" => {
                    let d = if d.is_empty() { "0.004" } else { &d[..] };
                    e.push(Edit::set(
                        "beam.section",
                        format!("{{ shape = \"circle\", diameter = {d} }}"),
                    ));
                    e.push(Edit::set("beam.material", material.clone()));
                }
                _ => {
                    e.push(Edit::set("beam.linear_density", rho.clone()));
                    e.push(Edit::set("beam.ei_x", eix.clone()));
                    e.push(Edit::set("beam.ei_y", eiy.clone()));
                }
            }
            e
        },
    );
}

/// The section's and material's fields for a strip or a rod, or EI and ρ.
fn section_fields(ui: &mut egui::Ui, p: &mut ScenePanel) {
    use FieldKind::*;
    match p.value("beam.stiffness") {
        "strip" | "rod" => {
            if p.value("beam.stiffness") == "strip" {
                field(ui, p, "beam.section.width", "width (along Y)", "m", Number);
                field(
                    ui,
                    p,
                    "beam.section.thickness",
                    "thickness (along X)",
                    "m",
                    Number,
                );
            } else {
                field(ui, p, "beam.section.diameter", "diameter", "m", Number);
            }
            choice(
                ui,
                p,
                "beam.material",
                "material",
                &["steel", "aluminium", "custom"],
                |m| {
                    if m == "custom" {
                        vec![Edit::set(
                            "beam.material",
                            "{ youngs_modulus = 2.0e11, density = 7850.0 }",
                        )]
                    } else {
                        vec![Edit::set("beam.material", m)]
                    }
                },
            );
            if p.value("beam.material") == "custom" {
                field(
                    ui,
                    p,
                    "beam.material.youngs_modulus",
                    "Young's modulus",
                    "Pa",
                    Number,
                );
                field(ui, p, "beam.material.density", "density", "kg/m³", Number);
            }
        }
        _ => {
            field(
                ui,
                p,
                "beam.linear_density",
                "ρ (mass / length)",
                "kg/m",
                Number,
            );
            field(ui, p, "beam.ei_x", "EI along X", "N·m²", Number);
            field(ui, p, "beam.ei_y", "EI along Y", "N·m²", Number);
        }
    }
}

/// Gravity, the planar or spatial model, and the spatial one's cubic coupling.
fn model_fields(ui: &mut egui::Ui, p: &mut ScenePanel) {
    choice(
        ui,
        p,
        "model.gravity",
        "gravity",
        &["off", "hanging", "upright"],
        |g| vec![Edit::set("model.gravity", g)],
    );
    choice(ui, p, "model.kind", "model", &["planar", "spatial"], |k| {
        let mut e = vec![Edit::set("model.kind", k)];
        if k == "planar" {
            e.push(Edit::remove("model.nonlinear"));
        }
        e
    });
    if p.value("model.kind") == "spatial" {
        let on = p.value("model.nonlinear") == "true";
        let mut v = on;
        ui.checkbox(&mut v, "nonlinear (cubic coupling)");
        if v != on {
            p.errors.remove("model.nonlinear");
            p.ask(vec![Edit::set("model.nonlinear", v.to_string())]);
        }
        if let Some(e) = p.errors.get("model.nonlinear") {
            ui.colored_label(RED, e);
        }
    }
}

/// The model's modes in use: frequency and damping ratio, the first 12.
fn mode_table(ui: &mut egui::Ui, p: &ScenePanel) {
    egui::Grid::new("mode table").striped(true).show(ui, |ui| {
        ui.strong("mode");
        ui.strong("f (Hz)");
        ui.strong("ζ");
        ui.end_row();
        for m in p.modes.iter().take(12) {
            ui.monospace(format!("{}{}", m.mode, m.axis));
            ui.monospace(format!("{:10.4}", m.freq_hz));
            ui.monospace(format!("{:.5}", m.damping_ratio));
            ui.end_row();
        }
    });
}

/// The hub panel: drive, servo gains, mass.
pub fn hub_ui(ui: &mut egui::Ui, p: &mut ScenePanel) {
    use FieldKind::*;
    super::section(ui, "Hub", "hub", false).show(ui, |ui| {
        choice(ui, p, "hub.drive", "drive", &["position", "force"], |d| {
            if d == "force" {
                vec![
                    Edit::set("hub.drive", "force"),
                    Edit::set("hub.servo", "{ kp = 2000.0, kd = 100.0 }"),
                ]
            } else {
                vec![
                    Edit::set("hub.drive", "position"),
                    Edit::remove("hub.servo"),
                    Edit::remove("hub.controller"),
                ]
            }
        });
        field(ui, p, "hub.mass", "mass", "kg", Number);
        if p.value("hub.drive") == "force" {
            field(ui, p, "hub.servo.kp", "servo kp", "N/m", Number);
            field(ui, p, "hub.servo.kd", "servo kd", "N·s/m", Number);
            super::control_panel::control_ui(ui, p);
        }
        field(ui, p, "sim.duration", "run length", "s", Number);
    });
}
