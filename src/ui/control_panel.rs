//! The control panel inside the Hub section, for a force-driven hub with a
//! servo (shared/spec/control.md): the feedback controller's kind, its
//! sensor and gain, PPF's filter, or LQR's weights and observer, and the
//! root locus the app computes.

use super::fields::{FieldKind, PoleMap, RED, ScenePanel, choice, field, options_ui};
use crate::scene::edit::Edit;
use crate::scene::presets::{CONTROLLER_KINDS, OBSERVER_KEYS, controller_edits};

/// The controller on a force-driven hub (control.md): the kind, and its
/// gain, filter, or weights and observer. Switching kind starts from the
/// values of `scene::presets`.
pub(crate) fn control_ui(ui: &mut egui::Ui, p: &mut ScenePanel) {
    use FieldKind::*;
    ui.separator();
    // the label on its own line: four options do not fit beside it
    ui.label("feedback controller");
    ui.horizontal(|ui| {
        ui.add_space(24.0);
        options_ui(ui, p, "hub.controller.kind", &CONTROLLER_KINDS, |k| {
            controller_edits(k).unwrap_or_default()
        });
    });
    if let Some(e) = p.errors.get("hub.controller.kind") {
        ui.colored_label(RED, e);
    }
    match p.value("hub.controller.kind") {
        "pd+srf" => {
            choice(
                ui,
                p,
                "hub.controller.sensor",
                "sensor",
                &["tip", "root"],
                |k| {
                    // a gain per unit of the other sensor's signal would mean
                    // something else: each sensor starts from a stable one
                    let gain = if k == "root" { "30.0" } else { "10.0" };
                    vec![
                        Edit::set("hub.controller.sensor", k),
                        Edit::set("hub.controller.gain", gain),
                    ]
                },
            );
            if p.value("hub.controller.sensor") == "root" {
                field(
                    ui,
                    p,
                    "hub.controller.gain",
                    "strain-rate gain",
                    "N·s",
                    Number,
                );
            } else {
                field(
                    ui,
                    p,
                    "hub.controller.gain",
                    "tip-rate gain",
                    "N·s/m",
                    Number,
                );
            }
        }
        "ppf" => {
            for (key, label, unit) in [
                ("hub.controller.freq", "filter frequency", "Hz"),
                ("hub.controller.damping", "filter damping ratio", ""),
                ("hub.controller.gain", "gain", "N/m"),
            ] {
                field(ui, p, key, label, unit, Number);
            }
        }
        "lqr" => {
            lqr_fields(ui, p);
            observer_fields(ui, p);
        }
        _ => {}
    }
    if let Some(map) = &p.pole_map {
        pole_map_ui(ui, map);
    }
}

/// The LQR weights' fields.
fn lqr_fields(ui: &mut egui::Ui, p: &mut ScenePanel) {
    use FieldKind::*;
    for (key, label, unit) in [
        ("hub.controller.q_hub", "weight: hub error", "1/m²"),
        ("hub.controller.q_beam", "weight: beam energy", "1/J"),
        ("hub.controller.r_force", "weight: force", "1/N²"),
    ] {
        field(ui, p, key, label, unit, Number);
    }
}

/// LQR's observer: none (the true state) or Kalman, its beam sensor, the
/// noise densities its design assumes, and whether the run adds the noise.
fn observer_fields(ui: &mut egui::Ui, p: &mut ScenePanel) {
    use FieldKind::*;
    choice(
        ui,
        p,
        "hub.controller.observer",
        "state from",
        &["none", "kalman"],
        |k| {
            let mut edits: Vec<Edit> = OBSERVER_KEYS
                .iter()
                .map(|key| Edit::remove(&format!("hub.controller.{key}")))
                .collect();
            edits.push(Edit::set("hub.controller.observer", k));
            edits
        },
    );
    if p.value("hub.controller.observer") != "kalman" {
        return;
    }
    choice(
        ui,
        p,
        "hub.controller.sensor",
        "beam sensor",
        &["tip", "root"],
        |k| {
            // a density per unit of the other sensor's signal would mean
            // something else: each sensor starts from its default
            vec![
                Edit::set("hub.controller.sensor", k),
                Edit::remove("hub.controller.sensor_noise"),
            ]
        },
    );
    let sensor_unit = if p.value("hub.controller.sensor") == "root" {
        "strain/√Hz"
    } else {
        "m/√Hz"
    };
    for (key, label, unit) in [
        ("hub.controller.force_noise", "assumed force noise", "N/√Hz"),
        ("hub.controller.hub_noise", "hub encoder noise", "m/√Hz"),
        (
            "hub.controller.sensor_noise",
            "beam sensor noise",
            sensor_unit,
        ),
    ] {
        field(ui, p, key, label, unit, Number);
    }
    let on = p.value("hub.controller.noise") == "true";
    let mut v = on;
    ui.checkbox(&mut v, "add the sensor noise to the run");
    if v != on {
        p.errors.remove("hub.controller.noise");
        p.ask(vec![Edit::set("hub.controller.noise", v.to_string())]);
    }
}

/// The root locus: the sweep's poles small and grey, the poles in use
/// larger (red when one is unstable), the imaginary axis in red.
fn pole_map_ui(ui: &mut egui::Ui, map: &PoleMap) {
    use egui_plot::{Points, VLine};
    ui.label(format!(
        "poles as the {} goes from 0 to twice it",
        map.swept
    ));
    let unstable = map.now.iter().any(|p| p[0] > 0.0);
    super::plots::side_plot("pole map", 170.0, "Re λ (1/s)", "damped frequency (Hz)").show(
        ui,
        |pu| {
            pu.vline(VLine::new("stability edge", 0.0).color(egui::Color32::from_rgb(230, 80, 70)));
            pu.points(
                Points::new("sweep", map.path.clone())
                    .radius(1.2)
                    .color(egui::Color32::GRAY),
            );
            pu.points(
                Points::new("in use", map.now.clone())
                    .radius(3.5)
                    .color(if unstable {
                        egui::Color32::from_rgb(230, 80, 70)
                    } else {
                        egui::Color32::from_rgb(90, 150, 240)
                    }),
            );
        },
    );
}
