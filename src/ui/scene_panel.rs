//! The beam, hub and motion panels, and the scene file controls (open, save).
//!
//! Every field edits one dotted scene key (the keys of the scene file and of
//! `--set`). A typed value is checked here only for being a number (or a
//! TOML value, for lists); the app applies it as a `scene::edit::Edit`, and
//! the scene loader decides whether it is allowed. A refusal comes back in
//! `errors` under its key and is shown in red under the field, with what the
//! user typed kept in the field; the run goes on with the last valid scene.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::scene::edit::Edit;

/// One row of the live mode table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeRow {
    /// 1-based mode number.
    pub mode: usize,
    /// 'x' or 'y'.
    pub axis: char,
    /// Natural frequency (Hz).
    pub freq_hz: f64,
    /// Modal damping ratio.
    pub damping_ratio: f64,
}

/// What the beam, hub and motion panels show and ask for.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScenePanel {
    /// The scene's effective value of each key, as text (set by the app).
    pub values: BTreeMap<String, String>,
    /// What the user typed into a field, kept while it is being typed or was refused.
    pub typed: BTreeMap<String, String>,
    /// Why a value was refused, by key.
    pub errors: BTreeMap<String, String>,
    /// Changes asked for this frame; each inner list is applied together.
    pub requests: Vec<Vec<Edit>>,
    /// The model's modes.
    pub modes: Vec<ModeRow>,
    /// The closed loop's poles as the controller's gain is swept (set by
    /// the app for a force-driven hub with a servo).
    pub pole_map: Option<PoleMap>,
    /// The path typed into the save / open field.
    pub file_path: String,
    /// Save the scene to this path.
    pub save_request: Option<PathBuf>,
    /// Saving onto an existing file other than the scene's own asks first.
    pub confirm_overwrite: Option<PathBuf>,
    /// The user said yes to overwriting this file.
    pub overwrite_ok: Option<PathBuf>,
    /// What the last open or save did.
    pub message: Option<String>,
    /// The scene has edits that are not saved.
    pub modified: bool,
}

/// A root locus: the closed loop's poles as one gain of the controller runs
/// from 0 to twice its value, each pole as (Re λ in 1/s, Im λ/2π in Hz).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PoleMap {
    /// What is swept, with its unit and value now ("tip-rate gain 10 N·s/m").
    pub swept: String,
    /// Every pole of every gain of the sweep (Re λ 1/s, damped frequency Hz).
    pub path: Vec<[f64; 2]>,
    /// The poles at the gain in use.
    pub now: Vec<[f64; 2]>,
}

impl ScenePanel {
    /// New effective values after an edit or a new scene: fields that are
    /// not refused show the scene's value again.
    pub fn refresh(&mut self, values: BTreeMap<String, String>) {
        self.values = values;
        let errors = &self.errors;
        self.typed.retain(|k, _| errors.contains_key(k));
    }

    /// The effective value of a key ("" when the scene has none).
    pub fn value(&self, key: &str) -> &str {
        self.values.get(key).map(String::as_str).unwrap_or("")
    }

    fn ask(&mut self, edits: Vec<Edit>) {
        self.requests.push(edits);
    }
}

/// What a field accepts before the scene loader sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FieldKind {
    Number,
    Integer,
    /// A TOML value such as `[0.05, 0.0]`.
    List,
}

/// Checks a typed value's form; `Err` is the inline message.
fn check_form(kind: FieldKind, text: &str) -> Result<(), String> {
    let t = text.trim();
    match kind {
        FieldKind::Number => match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(()),
            _ => Err(format!("{t:?} is not a number")),
        },
        FieldKind::Integer => t
            .parse::<i64>()
            .map(|_| ())
            .map_err(|_| format!("{t:?} is not a whole number")),
        FieldKind::List => format!("v = {t}")
            .parse::<toml::Table>()
            .map(|_| ())
            .map_err(|_| format!("{t:?} is not a list such as [0.05, 0.0]")),
    }
}

const RED: egui::Color32 = egui::Color32::from_rgb(230, 80, 70);

/// A labelled text field for one key, with its unit and inline error.
fn field(
    ui: &mut egui::Ui,
    p: &mut ScenePanel,
    key: &str,
    label: &str,
    unit: &str,
    kind: FieldKind,
) {
    let current = p.value(key).to_string();
    ui.horizontal(|ui| {
        let l = ui.add_sized([120.0, 18.0], egui::Label::new(label));
        let buf = p
            .typed
            .entry(key.to_string())
            .or_insert_with(|| current.clone());
        let r = ui
            .add(egui::TextEdit::singleline(buf).desired_width(90.0))
            .labelled_by(l.id);
        ui.label(unit);
        let committed = r.lost_focus();
        let text = buf.clone();
        if committed && text.trim() != current.trim() {
            match check_form(kind, &text) {
                Ok(()) => {
                    p.errors.remove(key);
                    p.ask(vec![Edit::set(key, text.trim())]);
                }
                Err(e) => {
                    p.errors.insert(key.to_string(), e);
                }
            }
        } else if !r.has_focus() && !p.errors.contains_key(key) && text != current {
            // not being typed into: show the scene's value
            p.typed.insert(key.to_string(), current.clone());
        }
    });
    if let Some(e) = p.errors.get(key) {
        ui.colored_label(RED, e);
    }
}

/// A row of options for `key`, its label in the fields' label column.
fn choice(
    ui: &mut egui::Ui,
    p: &mut ScenePanel,
    key: &str,
    label: &str,
    options: &[&str],
    edits: impl Fn(&str) -> Vec<Edit>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.add_sized([120.0, 18.0], egui::Label::new(label));
        options_ui(ui, p, key, options, edits);
    });
    if let Some(e) = p.errors.get(key) {
        ui.colored_label(RED, e);
    }
}

/// The options of `key` as selectable labels; a click on another asks for
/// its edits.
fn options_ui(
    ui: &mut egui::Ui,
    p: &mut ScenePanel,
    key: &str,
    options: &[&str],
    edits: impl Fn(&str) -> Vec<Edit>,
) {
    let current = p.value(key).to_string();
    for o in options {
        if ui.selectable_label(current == *o, *o).clicked() && current != *o {
            p.errors.remove(key);
            let e = edits(o);
            p.ask(e);
        }
    }
}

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

/// The motion kinds offered.
pub const MOTION_KINDS: [&str; 8] = [
    "hold",
    "move",
    "path",
    "drawn",
    "circle",
    "figure8",
    "chirp",
    "multisine",
];

/// The scene file controls: a path field, open, save.
pub fn file_ui(ui: &mut egui::Ui, p: &mut ScenePanel, open_request: &mut Option<PathBuf>) {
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
            *open_request = Some(path.clone());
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
        field(ui, p, "beam.modes", "modes", "per direction", Integer);
        field(ui, p, "beam.tip_mass", "tip mass", "kg", Number);
        field(ui, p, "beam.damping.ratio", "damping ratio", "", Number);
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
            control_ui(ui, p);
        }
        field(ui, p, "sim.duration", "run length", "s", Number);
    });
}

/// The keys of `[hub.controller]` each kind leaves out.
const CONTROLLER_KEYS: [&str; 5] = ["gain", "sensor", "q_hub", "q_beam", "r_force"];

/// The controller on a force-driven hub (control.md): the kind, and the
/// tip-rate gain or the LQR weights. Switching kind starts from the values
/// control.md's lesson uses.
fn control_ui(ui: &mut egui::Ui, p: &mut ScenePanel) {
    use FieldKind::*;
    ui.separator();
    // the label on its own line: three options do not fit beside it
    ui.label("feedback controller");
    ui.horizontal(|ui| {
        ui.add_space(24.0);
        options_ui(
            ui,
            p,
            "hub.controller.kind",
            &["pd", "pd+srf", "lqr"],
            |k| {
                let mut edits: Vec<Edit> = CONTROLLER_KEYS
                    .iter()
                    .map(|key| Edit::remove(&format!("hub.controller.{key}")))
                    .collect();
                edits.push(Edit::set("hub.controller.kind", k));
                match k {
                    "pd+srf" => {
                        edits.push(Edit::set("hub.controller.sensor", "tip"));
                        edits.push(Edit::set("hub.controller.gain", "10.0"));
                    }
                    "lqr" => {
                        edits.push(Edit::set("hub.controller.q_hub", "1e6"));
                        edits.push(Edit::set("hub.controller.q_beam", "1e4"));
                        edits.push(Edit::set("hub.controller.r_force", "1e-2"));
                    }
                    _ => {}
                }
                edits
            },
        );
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
        "lqr" => {
            lqr_fields(ui, p);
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

/// The root locus: the sweep's poles small and grey, the poles in use
/// larger (red when one is unstable), the imaginary axis in red.
fn pole_map_ui(ui: &mut egui::Ui, map: &PoleMap) {
    use egui_plot::{Plot, Points, VLine};
    ui.label(format!(
        "poles as the {} goes from 0 to twice it",
        map.swept
    ));
    let unstable = map.now.iter().any(|p| p[0] > 0.0);
    Plot::new("pole map")
        .height(170.0)
        .x_axis_label("Re λ (1/s)")
        .y_axis_label("damped frequency (Hz)")
        .x_grid_spacer(egui_plot::uniform_grid_spacer(
            super::plots::nice_steps_for(3.0),
        ))
        .y_grid_spacer(egui_plot::uniform_grid_spacer(
            super::plots::nice_steps_for(3.0),
        ))
        .x_axis_formatter(super::plots::tick_label)
        .y_axis_formatter(super::plots::tick_label)
        .allow_scroll(false)
        .show(ui, |pu| {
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

/// The motion panel: the kind, its keys; drawn paths come from the canvas.
pub fn motion_ui(ui: &mut egui::Ui, p: &mut ScenePanel, canvas_open: &mut bool) {
    super::section(ui, "Motion", "motion", false).show(ui, |ui| {
        let sim_s: f64 = p.value("sim.duration").parse().unwrap_or(0.0);
        choice(ui, p, "motion.kind", "kind", &MOTION_KINDS, |k| {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_are_checked_before_the_loader() {
        assert!(check_form(FieldKind::Number, "0.5").is_ok());
        assert!(check_form(FieldKind::Number, "1e-3").is_ok());
        assert!(check_form(FieldKind::Number, "abc").is_err());
        assert!(check_form(FieldKind::Number, "NaN").is_err());
        assert!(check_form(FieldKind::Integer, "2.5").is_err());
        assert!(check_form(FieldKind::List, "[0.05, 0]").is_ok());
        assert!(check_form(FieldKind::List, "[0.05,").is_err());
    }

    #[test]
    fn refresh_keeps_refused_text_only() {
        let mut p = ScenePanel::default();
        p.typed.insert("beam.length".into(), "-1".into());
        p.typed.insert("beam.modes".into(), "7".into());
        p.errors.insert("beam.length".into(), "no".into());
        p.refresh(BTreeMap::from([(
            "beam.modes".to_string(),
            "7".to_string(),
        )]));
        assert_eq!(p.typed.len(), 1);
        assert_eq!(p.typed["beam.length"], "-1");
    }
}
