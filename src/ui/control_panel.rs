//! The control panel inside the Hub section, for a force-driven hub with a
//! servo (docs/control.md): the feedback controller's kind, its
//! sensor and gain, PPF's filter, or LQR's weights and observer, and the
//! root locus the app computes.

use super::action::Action;
use super::fields::{PoleMap, RED, ScenePanel, choice, choice_of, field, field_as, options_ui};
use super::plots::ShowOnPanel as _;
use crate::scene::edit::Edit;
use crate::scene::presets::{CONTROLLER_KINDS, OBSERVER_KEYS, controller_edits, srf_sensor_edits};
use crate::scene::schema::unit_in;

/// The controller on a force-driven hub (docs/control.md): the kind, and its
/// gain, filter, or weights and observer. Switching kind starts from the
/// values of `scene::presets`.
pub(crate) fn control_ui(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>) {
    ui.separator();
    // the label on its own line: four options do not fit beside it
    ui.label("feedback controller");
    ui.horizontal(|ui| {
        ui.add_space(24.0);
        options_ui(ui, p, out, "hub.controller.kind", &CONTROLLER_KINDS, |k| {
            controller_edits(k).unwrap_or_default()
        });
    });
    if let Some(e) = p.errors.get("hub.controller.kind") {
        ui.colored_label(RED, e);
    }
    match p.value("hub.controller.kind") {
        "pd+srf" => {
            choice(ui, p, out, "hub.controller.sensor", srf_sensor_edits);
            let (label, context) = if p.value("hub.controller.sensor") == "root" {
                ("strain-rate gain", "root strain rate")
            } else {
                ("tip-rate gain", "tip rate")
            };
            let unit = unit_in("hub.controller.gain", context);
            field_as(ui, p, out, "hub.controller.gain", label, unit);
        }
        "ppf" => {
            field(ui, p, out, "hub.controller.freq");
            field(ui, p, out, "hub.controller.damping");
            let unit = unit_in("hub.controller.gain", "ppf");
            field_as(ui, p, out, "hub.controller.gain", "gain", unit);
        }
        "lqr" => {
            lqr_fields(ui, p, out);
            observer_fields(ui, p, out);
        }
        _ => {}
    }
    if let Some(map) = &p.pole_map {
        pole_map_ui(ui, map);
    }
}

/// The LQR weights' fields.
fn lqr_fields(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>) {
    for key in [
        "hub.controller.q_hub",
        "hub.controller.q_beam",
        "hub.controller.r_force",
    ] {
        field(ui, p, out, key);
    }
}

/// LQR's observer: none (the true state) or Kalman, its beam sensor, the
/// noise densities its design assumes, and whether the run adds the noise.
fn observer_fields(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>) {
    choice(ui, p, out, "hub.controller.observer", |k| {
        let mut edits: Vec<Edit> = OBSERVER_KEYS
            .iter()
            .map(|key| Edit::remove(&format!("hub.controller.{key}")))
            .collect();
        edits.push(Edit::set("hub.controller.observer", k));
        edits
    });
    if p.value("hub.controller.observer") != "kalman" {
        return;
    }
    let sensors = ["tip", "root"];
    choice_of(
        ui,
        p,
        out,
        "hub.controller.sensor",
        "beam sensor",
        &sensors,
        |k| {
            // a density per unit of the other sensor's signal would mean
            // something else: each sensor starts from its default
            vec![
                Edit::set("hub.controller.sensor", k),
                Edit::remove("hub.controller.sensor_noise"),
            ]
        },
    );
    field(ui, p, out, "hub.controller.force_noise");
    field(ui, p, out, "hub.controller.hub_noise");
    let sensor = if p.value("hub.controller.sensor") == "root" {
        "root"
    } else {
        "tip"
    };
    let unit = unit_in("hub.controller.sensor_noise", sensor);
    field_as(
        ui,
        p,
        out,
        "hub.controller.sensor_noise",
        "beam sensor noise",
        unit,
    );
    let on = p.value("hub.controller.noise") == "true";
    let mut v = on;
    ui.checkbox(&mut v, "add the sensor noise to the run");
    if v != on {
        p.errors.remove("hub.controller.noise");
        out.push(Action::Edit(vec![Edit::set(
            "hub.controller.noise",
            v.to_string(),
        )]));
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
    super::plots::side_plot("pole map", 170.0, "Re λ (1/s)", "damped frequency (Hz)")
        .show_on_panel(ui, |pu| {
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
        });
}
