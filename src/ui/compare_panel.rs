//! The compare panel: up to four variants of the scene, one shaper each.
//!
//! Variant 1 is the scene itself (its shaper is chosen in the shaper
//! panel); the others are the same scene with another shaper kind, its
//! frequency, damping, modes and axes settings kept. Each runs on its own
//! physics thread and is drawn as a beam in the 3D view (side by side or
//! overlaid as ghosts) and a curve in the tip plot; the metrics table
//! (shaping.md §5) is computed by the app when the variants change.

use super::shaper_panel::KINDS;
use crate::sim::Metrics;

/// At most this many variants, the scene's own included.
pub const MAX_VARIANTS: usize = 4;

/// The panel's state.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparePanel {
    /// Shaper kinds of the variants after the scene's own (at most three).
    pub extra: Vec<String>,
    /// Draw the variants side by side (else overlaid where the scene's beam is).
    pub side_by_side: bool,
    /// The variants changed: restart them and recompute the table.
    pub changed: bool,
    /// The metrics table, one row per variant, or why it could not be computed.
    pub table: Result<Vec<Metrics>, String>,
    /// The scene's own shaper name (shown, not edited, here).
    pub scene_kind: String,
}

impl Default for ComparePanel {
    fn default() -> Self {
        Self {
            extra: vec!["none".into()],
            side_by_side: true,
            changed: false,
            table: Ok(Vec::new()),
            scene_kind: "none".into(),
        }
    }
}

impl ComparePanel {
    /// The shaper kinds of all variants, the scene's first.
    pub fn kinds(&self) -> Vec<String> {
        std::iter::once(self.scene_kind.clone())
            .chain(self.extra.iter().cloned())
            .take(MAX_VARIANTS)
            .collect()
    }
}

/// The compare section of the side panel.
pub fn compare_ui(ui: &mut egui::Ui, c: &mut ComparePanel) {
    super::section(ui, "Compare", "compare", false).show(ui, |ui| {
        let before = (c.extra.clone(), c.side_by_side);
        ui.label(format!(
            "beam 1 (solid): the scene's shaper, {}",
            c.scene_kind
        ));
        let mut remove = None;
        for (i, kind) in c.extra.iter_mut().enumerate() {
            ui.horizontal(|ui| {
                egui::ComboBox::from_label(format!("beam {}", i + 2))
                    .selected_text(kind.clone())
                    .show_ui(ui, |ui| {
                        for k in KINDS {
                            ui.selectable_value(kind, k.to_string(), k);
                        }
                    });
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
                    .find(|k| !c.extra.iter().any(|e| e == k) && *k != c.scene_kind)
                    .unwrap_or("zvd");
                c.extra.push(next.into());
            }
            ui.checkbox(&mut c.side_by_side, "side by side");
        });
        if (c.extra.clone(), c.side_by_side) != before {
            c.changed = true;
        }
        match &c.table {
            Err(e) => {
                ui.colored_label(egui::Color32::from_rgb(230, 80, 70), e);
            }
            Ok(rows) if !rows.is_empty() => {
                egui::Grid::new("metrics").striped(true).show(ui, |ui| {
                    for h in ["shaper", "residual", "of none", "settles", "delay", "peak"] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for r in rows {
                        ui.monospace(&r.shaper);
                        ui.monospace(format!("{:.3} mm", r.residual_m * 1e3));
                        ui.monospace(format!("{:.1} %", r.residual_pct));
                        ui.monospace(
                            r.settling_s
                                .map(|s| format!("{s:.3} s"))
                                .unwrap_or_else(|| "—".into()),
                        );
                        ui.monospace(format!("{:.3} s", r.delay_s));
                        ui.monospace(format!("{:.2} mm", r.peak_m * 1e3));
                        ui.end_row();
                    }
                });
            }
            Ok(_) => {}
        }
    });
}
