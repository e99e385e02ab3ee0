//! The beam and hub panels, and the scene file controls (open, save): each
//! field one scene key (see `fields`), the hub's controller in
//! `control_panel`.

use super::action::Action;
use std::path::PathBuf;

use super::fields::{RED, ScenePanel, choice, choice_of, field};
use crate::scene::edit::Edit;
use crate::scene::schema::starter;

/// The value the schema starts a new `key` at ("" for none: every key the
/// panel starts has one, `tests/scene_keys.rs` checks).
fn start(key: &str) -> &'static str {
    starter(key).unwrap_or("")
}

/// The scene file controls: a path field, open, save. Unsaved edits mark
/// the field's label (`file*`), on the same line, so that nothing below
/// moves when the first edit is made or the scene is saved.
pub fn file_ui(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        let l = if p.modified {
            ui.label("file*")
                .on_hover_text("The scene has edits that are not saved: Save writes them")
        } else {
            ui.label("file")
        };
        ui.add(egui::TextEdit::singleline(&mut p.file_path).desired_width(180.0))
            .labelled_by(l.id)
            .on_hover_text("The scene file Open reads and Save writes (TOML)");
        let path = PathBuf::from(p.file_path.trim());
        let has_path = !p.file_path.trim().is_empty();
        if ui
            .add_enabled(has_path, egui::Button::new("Open"))
            .clicked()
        {
            out.push(Action::Open(path.clone()));
        }
        if ui
            .add_enabled(has_path, egui::Button::new("Save"))
            .clicked()
        {
            out.push(Action::Save(path));
        }
    });
    if let Some(path) = p.confirm_overwrite.clone() {
        ui.colored_label(RED, format!("{} exists. Overwrite it?", path.display()));
        ui.horizontal(|ui| {
            if ui.button("Overwrite").clicked() {
                p.confirm_overwrite = None;
                out.push(Action::Save(path.clone()));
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
pub fn beam_ui(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>) {
    super::sections::section(ui, "Beam", "beam", false).show(ui, |ui| {
        field(ui, p, out, "beam.length");
        stiffness_choice(ui, p, out);
        section_fields(ui, p, out);
        field(ui, p, out, "beam.modes");
        field(ui, p, out, "beam.tip_mass");
        field(ui, p, out, "beam.damping.ratio");
        model_fields(ui, p, out);
        mode_table(ui, p);
    });
}

/// How the beam's stiffness and mass are given: a steel or aluminium strip,
/// a rod, or EI and ρ directly (which keep the section, then only drawn).
fn stiffness_choice(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>) {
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
    choice_of(
        ui,
        p,
        out,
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
                        (start("beam.section.width"), start("beam.section.thickness"))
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
                    let d = if d.is_empty() {
                        start("beam.section.diameter")
                    } else {
                        &d[..]
                    };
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
fn section_fields(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>) {
    match p.value("beam.stiffness") {
        "strip" | "rod" => {
            if p.value("beam.stiffness") == "strip" {
                field(ui, p, out, "beam.section.width");
                field(ui, p, out, "beam.section.thickness");
            } else {
                field(ui, p, out, "beam.section.diameter");
            }
            choice_of(
                ui,
                p,
                out,
                "beam.material",
                "material",
                &["steel", "aluminium", "custom"],
                |m| {
                    if m == "custom" {
                        let table = format!(
                            "{{ youngs_modulus = {}, density = {} }}",
                            start("beam.material.youngs_modulus"),
                            start("beam.material.density")
                        );
                        vec![Edit::set("beam.material", table)]
                    } else {
                        vec![Edit::set("beam.material", m)]
                    }
                },
            );
            if p.value("beam.material") == "custom" {
                field(ui, p, out, "beam.material.youngs_modulus");
                field(ui, p, out, "beam.material.density");
            }
        }
        _ => {
            field(ui, p, out, "beam.linear_density");
            field(ui, p, out, "beam.ei_x");
            field(ui, p, out, "beam.ei_y");
        }
    }
}

/// Gravity, the model (planar, spatial, exact), the spatial one's cubic
/// coupling, the exact one's links: linear, cubic or exact.
fn model_fields(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>) {
    choice(ui, p, out, "model.gravity", |g| {
        vec![Edit::set("model.gravity", g)]
    });
    choice(ui, p, out, "model.kind", |k| {
        let mut e = vec![Edit::set("model.kind", k)];
        if k != "spatial" {
            e.push(Edit::remove("model.nonlinear"));
        }
        if k != "exact" {
            e.push(Edit::remove("model.segments"));
        }
        e
    });
    if p.value("model.kind") == "exact" {
        field(ui, p, out, "model.segments");
    }
    if p.value("model.kind") == "spatial" {
        let on = p.value("model.nonlinear") == "true";
        let mut v = on;
        ui.checkbox(&mut v, "nonlinear (cubic coupling)");
        if v != on {
            p.errors.remove("model.nonlinear");
            out.push(Action::Edit(vec![Edit::set(
                "model.nonlinear",
                v.to_string(),
            )]));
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
pub fn hub_ui(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>) {
    super::sections::section(ui, "Hub", "hub", false).show(ui, |ui| {
        choice(ui, p, out, "hub.drive", |d| {
            if d == "force" {
                let servo = format!(
                    "{{ kp = {}, kd = {} }}",
                    start("hub.servo.kp"),
                    start("hub.servo.kd")
                );
                vec![
                    Edit::set("hub.drive", "force"),
                    Edit::set("hub.servo", servo),
                ]
            } else {
                vec![
                    Edit::set("hub.drive", "position"),
                    Edit::remove("hub.servo"),
                    Edit::remove("hub.controller"),
                ]
            }
        });
        field(ui, p, out, "hub.mass");
        if p.value("hub.drive") == "force" {
            field(ui, p, out, "hub.servo.kp");
            field(ui, p, out, "hub.servo.kd");
            super::control_panel::control_ui(ui, p, out);
        }
        field(ui, p, out, "sim.duration");
    });
}
