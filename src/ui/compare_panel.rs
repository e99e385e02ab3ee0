//! The compare panel: up to four variants of the scene, one shaper (and,
//! on a force-driven hub with a servo, one controller) each.
//!
//! Variant 1 is the scene itself (its shaper is chosen in the shaper
//! panel); the others are the same scene with another shaper kind, its
//! frequency, damping, modes and axes settings kept, and optionally another
//! controller (from `scene::presets`): "ZV on PD" beside "none on pd+srf",
//! "none on lqr" and "ZV on lqr". Each runs on its own
//! physics thread and is drawn as a beam in the 3D view (side by side or
//! overlaid as ghosts) and a curve in the tip plot; the metrics table
//! (docs/shaping.md §5) is computed by the app when the variants change.

use super::action::Action;
use super::shaper_panel::kinds;
use crate::scene::presets::{CONTROLLER_KINDS, MODEL_CHOICES};
use crate::sim::Metrics;

/// At most this many variants, the scene's own included.
pub const MAX_VARIANTS: usize = 4;

/// One variant: a shaper kind, and the controller it runs under (None: the
/// scene's own).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VariantSpec {
    /// One of the shaper panel's `kinds()`.
    pub shaper: String,
    /// One of `CONTROLLER_KINDS`, or None for the scene's.
    pub controller: Option<String>,
    /// One of `MODEL_CHOICES` (linear, cubic, exact), or None for the
    /// scene's own model: a ghost of another model beside the run.
    pub model: Option<String>,
}

impl VariantSpec {
    /// The scene's controller under the shaper `kind`.
    pub fn shaper(kind: &str) -> Self {
        Self {
            shaper: kind.to_string(),
            controller: None,
            model: None,
        }
    }

    /// "zv" (the scene's controller and model), "zv@lqr" (another
    /// controller), "none+exact" (another model), or both, "zv@lqr+cubic"
    /// (`--compare`'s form).
    pub fn parse(text: &str) -> Result<Self, String> {
        // the last "+" names a model only when a model follows it: the
        // controller pd+srf has one of its own
        let (text, model) = match text.rsplit_once('+') {
            Some((t, m)) if MODEL_CHOICES.contains(&m.trim()) => (t, Some(m.trim().to_string())),
            _ => (text, None),
        };
        let (shaper, controller) = match text.split_once('@') {
            Some((s, c)) => (s.trim(), Some(c.trim())),
            None => (text.trim(), None),
        };
        if !kinds().any(|k| k == shaper) {
            let all: Vec<&str> = kinds().collect();
            return Err(format!("{text}: expected one of {}", all.join(", ")));
        }
        if let Some(c) = controller
            && !CONTROLLER_KINDS.contains(&c)
        {
            return Err(format!(
                "{text}: after @, a controller: one of {}",
                CONTROLLER_KINDS.join(", ")
            ));
        }
        Ok(Self {
            shaper: shaper.to_string(),
            controller: controller.map(str::to_string),
            model,
        })
    }

    /// Its name in the plots and the table: "zv", "zv @ lqr" under another
    /// controller than the scene's, "zv · exact" on another model.
    pub fn label(&self) -> String {
        let base = match &self.controller {
            None => self.shaper.clone(),
            Some(c) => format!("{} @ {c}", self.shaper),
        };
        match &self.model {
            None => base,
            Some(m) => format!("{base} · {m}"),
        }
    }
}

/// The panel's state.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparePanel {
    /// The variants after the scene's own (at most three).
    pub extra: Vec<VariantSpec>,
    /// Draw the variants side by side (else overlaid where the scene's beam is).
    pub side_by_side: bool,
    /// The metrics table, one row per variant, or why it could not be computed.
    pub table: Result<Vec<Metrics>, String>,
    /// The scene's own shaper name (shown, not edited, here).
    pub scene_kind: String,
    /// The scene's controller kind when its hub is force-driven with a
    /// servo (the variants may then choose another), else None.
    pub scene_controller: Option<String>,
}

impl Default for ComparePanel {
    fn default() -> Self {
        Self {
            extra: vec![VariantSpec::shaper("none")],
            side_by_side: true,
            table: Ok(Vec::new()),
            scene_kind: "none".into(),
            scene_controller: None,
        }
    }
}

impl ComparePanel {
    /// All variants, the scene's own first.
    pub fn specs(&self) -> Vec<VariantSpec> {
        let own = VariantSpec::shaper(&self.scene_kind);
        // a variant that is the scene's own run (the unshaped ghost once
        // the scene itself is unshaped) is not shown twice; it comes back
        // when the scene's shaper changes again
        std::iter::once(own.clone())
            .chain(self.extra.iter().filter(|v| **v != own).cloned())
            .take(MAX_VARIANTS)
            .collect()
    }
}

/// A variant's model: the scene's own, or one of `MODEL_CHOICES`.
fn model_combo(ui: &mut egui::Ui, i: usize, model: &mut Option<String>) {
    egui::ComboBox::new(("variant model", i), "model")
        .selected_text(model.clone().unwrap_or_else(|| "scene's".into()))
        .width(60.0)
        .show_ui(ui, |ui| {
            ui.selectable_value(model, None, "scene's");
            for m in MODEL_CHOICES {
                ui.selectable_value(model, Some(m.to_string()), m);
            }
        });
}

/// The shaper kinds, as a combo box's options.
fn shaper_options(ui: &mut egui::Ui, kind: &mut String) {
    for k in kinds() {
        ui.selectable_value(kind, k.to_string(), k);
    }
}

/// The compare section of the side panel.
pub fn compare_ui(ui: &mut egui::Ui, c: &mut ComparePanel, out: &mut Vec<Action>) {
    super::sections::section(ui, "Compare", "compare", false).show(ui, |ui| {
        let before = (c.extra.clone(), c.side_by_side);
        match &c.scene_controller {
            None => ui.label(format!(
                "beam 1 (solid): the scene's shaper, {}",
                c.scene_kind
            )),
            Some(k) => ui.label(format!(
                "beam 1 (solid): the scene's shaper, {}, on its controller, {k}",
                c.scene_kind
            )),
        };
        let mut remove = None;
        let scene_controller = c.scene_controller.clone();
        for (i, v) in c.extra.iter_mut().enumerate() {
            ui.horizontal(|ui| {
                let Some(own) = &scene_controller else {
                    egui::ComboBox::from_label(format!("beam {}", i + 2))
                        .selected_text(v.shaper.clone())
                        .show_ui(ui, |ui| shaper_options(ui, &mut v.shaper));
                    model_combo(ui, i, &mut v.model);
                    if ui.small_button("remove").clicked() {
                        remove = Some(i);
                    }
                    return;
                };
                // beam N: [shaper ▾] shaper  [controller ▾] controller
                ui.label(format!("beam {}", i + 2));
                egui::ComboBox::new(("variant shaper", i), "shaper")
                    .selected_text(v.shaper.clone())
                    .width(60.0)
                    .show_ui(ui, |ui| shaper_options(ui, &mut v.shaper));
                let shown = v.controller.clone().unwrap_or_else(|| own.clone());
                egui::ComboBox::new(("variant controller", i), "controller")
                    .selected_text(shown)
                    .width(60.0)
                    .show_ui(ui, |ui| {
                        for k in CONTROLLER_KINDS {
                            // the scene's own kind means the scene's own
                            // gains, not the preset's
                            let value = (k != own.as_str()).then(|| k.to_string());
                            ui.selectable_value(&mut v.controller, value, k);
                        }
                    });
                model_combo(ui, i, &mut v.model);
                if ui.small_button("remove").clicked() {
                    remove = Some(i);
                }
            });
        }
        if let Some(i) = remove {
            c.extra.remove(i);
        }
        ui.horizontal(|ui| {
            if ui
                .add_enabled(
                    c.extra.len() + 1 < MAX_VARIANTS,
                    egui::Button::new("add a variant"),
                )
                .clicked()
            {
                let next = ["zvd", "ei", "zvdd", "zv"]
                    .into_iter()
                    .find(|k| !c.extra.iter().any(|e| e.shaper == *k) && *k != c.scene_kind)
                    .unwrap_or("zvd");
                c.extra.push(VariantSpec::shaper(next));
            }
            ui.checkbox(&mut c.side_by_side, "side by side");
        });
        if (c.extra.clone(), c.side_by_side) != before {
            out.push(Action::CompareChanged);
        }
        match &c.table {
            Err(e) => {
                ui.colored_label(egui::Color32::from_rgb(230, 80, 70), e);
            }
            Ok(rows) if !rows.is_empty() => metrics_table(ui, rows, c.scene_controller.is_some()),
            Ok(_) => {}
        }
    });
}

/// The metrics' column titles and what each means (docs/shaping.md §5):
/// the tooltips of the table's heads.
pub const METRIC_TIPS: [(&str, &str, &str); 7] = [
    (
        "residual",
        "mm",
        "Residual vibration: the tip's largest deflection from the hub in the window after the shaped command ends (1 s, or 5 periods of mode 1 if longer; shaping.md §5).",
    ),
    (
        "of none",
        "%",
        "The residual as % of the unshaped move's: 100 % is no better than not shaping (shaping.md §5).",
    ),
    (
        "settles",
        "s",
        "Settling time: from the command's start until the tip stays within 5 % of the unshaped move's peak deflection (shaping.md §5); — if it never does.",
    ),
    (
        "delay",
        "s",
        "The time the shaper adds to the move: its duration (shaping.md §1).",
    ),
    (
        "peak",
        "mm",
        "The tip's peak deflection during the move (shaping.md §5).",
    ),
    (
        "contour error",
        "mm",
        "On a path, the largest distance between the commanded path and the shaped one (shaping.md §4).",
    ),
    (
        "peak force",
        "N",
        "The largest force the servo puts on the hub (control.md).",
    ),
];

/// A column's head: its name (with its tooltip) over its unit, so the
/// table of numbers fits the side panel.
fn head(ui: &mut egui::Ui, name: &str) {
    let Some((_, unit, tip)) = METRIC_TIPS.iter().find(|(n, _, _)| *n == name) else {
        ui.strong(name);
        return;
    };
    ui.vertical(|ui| {
        let strong = egui::RichText::new(name).strong();
        ui.add(egui::Label::new(strong).extend())
            .on_hover_text(*tip);
        ui.add(egui::Label::new(egui::RichText::new(format!("({unit})")).weak()).extend());
    });
}

/// The metrics table, a row per variant (docs/shaping.md §5), with the peak
/// hub force when the hub is force-driven (`force`) and the contour error
/// on a path; wider than the panel, it scrolls sideways.
fn metrics_table(ui: &mut egui::Ui, rows: &[Metrics], force: bool) {
    // a path's contour error; a straight move's is rounding (under 1 µm)
    let contour = rows.iter().any(|r| r.contour_error_m > 1e-6);
    egui::ScrollArea::horizontal().show(ui, |ui| {
        egui::Grid::new("metrics").striped(true).show(ui, |ui| {
            // a row names a shaper, or a shaper on a controller
            ui.strong(if force { "variant" } else { "shaper" });
            for h in ["residual", "of none", "settles", "delay", "peak"] {
                head(ui, h);
            }
            if contour {
                head(ui, "contour error");
            }
            if force {
                head(ui, "peak force");
            }
            ui.end_row();
            // the units are in the heads: the cells are numbers, so the
            // table fits the panel
            for r in rows {
                ui.monospace(&r.shaper);
                ui.monospace(format!("{:.3}", r.residual_m * 1e3));
                ui.monospace(format!("{:.1}", r.residual_pct));
                ui.monospace(
                    r.settling_s
                        .map(|s| format!("{s:.3}"))
                        .unwrap_or_else(|| "—".into()),
                );
                ui.monospace(format!("{:.3}", r.delay_s));
                ui.monospace(format!("{:.2}", r.peak_m * 1e3));
                if contour {
                    ui.monospace(format!("{:.2}", r.contour_error_m * 1e3));
                }
                if force {
                    ui.monospace(format!("{:.1}", r.peak_force_n));
                }
                ui.end_row();
            }
        });
    });
}
