//! The shaper panel: kind, automatic or manual design frequency and damping,
//! modes to shape, per-axis or common, rounding to a controller period; the
//! impulse diagram; the sensitivity curve V(f / f_design) with the beam's true
//! mode frequencies marked, on which dragging moves the design frequency; and
//! the vibration left, the delay and the insensitivity. The panel edits
//! `ShaperPanel`; the app designs, checks and applies it.

use super::action::Action;
use egui_plot::{Line, Plot, VLine};

/// The shaper kinds the menu offers, in the schema's order: every value of
/// `shaper.kind` but "custom" (a list of impulses, which the panel does not
/// edit).
pub fn kinds() -> impl Iterator<Item = &'static str> {
    crate::shaping::SHAPER_KINDS
        .iter()
        .copied()
        .filter(|k| *k != "custom")
}

/// What one axis's shaper is designed for: (frequency Hz, damping ratio)
/// per shaped mode, the values in use (`auto` resolved).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AxisDesign {
    /// 'x' or 'y'; 'x' also for a planar scene or a common shaper.
    pub axis: char,
    /// (Hz, ζ) per shaped mode.
    pub points: Vec<(f64, f64)>,
}

/// The values in use, as the panel prints them: "3.564 Hz", or per axis
/// "x 3.419 Hz · y 115.96 Hz"; several modes joined by commas.
pub fn design_text(design: &[AxisDesign], value: impl Fn(&(f64, f64)) -> String) -> String {
    let per_axis = |d: &AxisDesign| d.points.iter().map(&value).collect::<Vec<_>>().join(", ");
    match design {
        [] => "—".into(),
        [one] => per_axis(one),
        all => all
            .iter()
            .map(|d| format!("{} {}", d.axis, per_axis(d)))
            .collect::<Vec<_>>()
            .join(" · "),
    }
}

/// A design frequency as the panel prints it (4 significant digits).
pub fn hz_text(p: &(f64, f64)) -> String {
    let digits = (3 - p.0.abs().max(1e-9).log10().floor() as i32).clamp(0, 6) as usize;
    format!("{:.digits$} Hz", p.0)
}

/// A design damping ratio as the panel prints it.
pub fn zeta_text(p: &(f64, f64)) -> String {
    format!("{:.4}", p.1)
}

/// What the app computed for the current settings.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ShaperInfo {
    /// The design values in use, per axis.
    pub design: Vec<AxisDesign>,
    /// X-axis impulses (time s, amplitude).
    pub impulses: Vec<(f64, f64)>,
    /// V (%) against f / f_design.
    pub curve: Vec<[f64; 2]>,
    /// The beam's true mode frequencies over the design frequency.
    pub true_ratios: Vec<f64>,
    /// The shaper's V (%) at each of those modes (each at its own damping).
    pub mode_v_pct: Vec<f64>,
    /// The model's mode-1 frequency (Hz), for dragging.
    pub mode1_hz: f64,
    /// V at the true mode 1 (%).
    pub vibration_pct: f64,
    /// Duration (s).
    pub delay_s: f64,
    /// I(5 %).
    pub insensitivity: f64,
    /// Why the settings cannot be designed.
    pub error: Option<String>,
}

/// The panel's settings and requests.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaperPanel {
    /// One of `kinds()`.
    pub kind: String,
    /// Use the model's frequency.
    pub freq_auto: bool,
    /// Manual design frequency (Hz).
    pub freq_hz: f64,
    /// Use the model's damping.
    pub damping_auto: bool,
    /// Manual design damping.
    pub damping: f64,
    /// Modes to shape.
    pub modes: usize,
    /// One shaper for both axes.
    pub common: bool,
    /// Round impulse times to a controller period.
    pub rounding: bool,
    /// The period (ms).
    pub rounding_ms: f64,
    /// ZVDⁿ order.
    pub order: u32,
    /// What the app computed.
    pub info: ShaperInfo,
    /// The true beam's frequencies against the design's (%): the scene's
    /// `beam.freq_error` × 100, set by the mistune slider.
    pub mistune_pct: f64,
}

impl Default for ShaperPanel {
    fn default() -> Self {
        Self {
            kind: "zv".into(),
            freq_auto: true,
            freq_hz: 3.5,
            damping_auto: true,
            damping: 0.0075,
            modes: 1,
            common: false,
            rounding: false,
            rounding_ms: 1.0,
            order: 2,
            info: ShaperInfo::default(),
            mistune_pct: 0.0,
        }
    }
}

/// A row "auto X": while auto, the value in use as `shown`; else a field
/// for `value`, started from `in_use` the moment auto is turned off.
fn auto_or_value<'a>(
    ui: &mut egui::Ui,
    label: &str,
    (auto, value): (&mut bool, &'a mut f64),
    in_use: Option<f64>,
    shown: &str,
    field: impl FnOnce(&'a mut f64) -> egui::DragValue<'a>,
) {
    ui.horizontal(|ui| {
        let was = *auto;
        let l = ui.checkbox(auto, label);
        if *auto {
            ui.label(shown);
        } else {
            if was && let Some(v) = in_use {
                *value = v;
            }
            ui.add(field(value)).labelled_by(l.id);
        }
    });
}

/// The scene schema's upper bound for `key` (`fallback` if it had none).
fn schema_upper(key: &str, fallback: f64) -> f64 {
    crate::scene::schema::key(key)
        .and_then(|k| k.range.upper())
        .unwrap_or(fallback)
}

/// The shaper section of the side panel.
pub fn shaper_ui(ui: &mut egui::Ui, s: &mut ShaperPanel, out: &mut Vec<Action>) {
    super::section(ui, "Shaper", "shaper", true).show(ui, |ui| {
        let before = s.clone();
        egui::ComboBox::from_label("kind")
            .selected_text(s.kind.clone())
            .show_ui(ui, |ui| {
                for k in kinds() {
                    ui.selectable_value(&mut s.kind, k.to_string(), k);
                }
            });
        if s.kind == "zvdn" {
            let top = schema_upper("shaper.order", 8.0) as u32;
            ui.add(egui::Slider::new(&mut s.order, 0..=top).text("order n"));
        }
        design_point_ui(ui, s);
        ui.horizontal(|ui| {
            let l = ui.label("modes");
            ui.add(egui::DragValue::new(&mut s.modes).range(1..=6))
                .labelled_by(l.id);
            ui.checkbox(&mut s.common, "common to both axes");
        });
        ui.horizontal(|ui| {
            let l = ui.checkbox(&mut s.rounding, "round to");
            ui.add_enabled(
                s.rounding,
                egui::DragValue::new(&mut s.rounding_ms)
                    .range(0.01..=1e3 * schema_upper("shaper.rounding", 0.1))
                    .speed(0.1)
                    .suffix(" ms"),
            )
            .labelled_by(l.id);
        });
        figures_ui(ui, s);
        if *s != before {
            out.push(Action::ShaperEdited);
        }
        if ui.button("Apply to the run").clicked() {
            out.push(Action::ApplyShaper);
        }
        // the true beam against the design: the shaper keeps its design,
        // the beam's frequencies move (beam.freq_error)
        // its label on a line of its own: the side panel is narrow
        let l = ui.label("mistune: the true beam's f against the design");
        let r = ui
            .add(
                egui::Slider::new(&mut s.mistune_pct, -30.0..=30.0)
                    .step_by(0.5)
                    .suffix(" %"),
            )
            .labelled_by(l.id)
            .on_hover_text(
                "Every frequency of the beam the run simulates, against those the \
                 shaper is designed for; the sensitivity curve's marks follow",
            );
        if r.drag_stopped() || (r.changed() && !r.dragged()) {
            out.push(Action::Mistune(s.mistune_pct));
        }
    });
}

/// The design frequency and damping: auto shows the value in use (per axis
/// where shaping is per axis); turning auto off starts the field from it.
fn design_point_ui(ui: &mut egui::Ui, s: &mut ShaperPanel) {
    let in_use = s
        .info
        .design
        .first()
        .and_then(|d| d.points.first())
        .copied();
    let shown_hz = design_text(&s.info.design, hz_text);
    let shown_zeta = design_text(&s.info.design, zeta_text);
    auto_or_value(
        ui,
        "auto f",
        (&mut s.freq_auto, &mut s.freq_hz),
        in_use.map(|p| p.0),
        &shown_hz,
        |v| {
            egui::DragValue::new(v)
                .range(0.01..=1000.0)
                .speed(0.01)
                .suffix(" Hz")
        },
    );
    auto_or_value(
        ui,
        "auto ζ",
        (&mut s.damping_auto, &mut s.damping),
        in_use.map(|p| p.1),
        &shown_zeta,
        |v| egui::DragValue::new(v).range(0.0..=0.99).speed(0.001),
    );
}

/// The design's figures (V at mode 1, delay, insensitivity), its impulses,
/// and its sensitivity curve with the beam's modes on it, dragged to move
/// the design frequency; or the design's error.
fn figures_ui(ui: &mut egui::Ui, s: &mut ShaperPanel) {
    let info = &s.info;
    if let Some(e) = &info.error {
        ui.colored_label(egui::Color32::from_rgb(230, 80, 70), e);
    } else if s.kind != "none" {
        egui::Grid::new("shaper figures")
            .num_columns(2)
            .show(ui, |ui| {
                for (name, value) in [
                    ("V at mode 1", format!("{:.2} %", info.vibration_pct)),
                    ("delay", format!("{:.4} s", info.delay_s)),
                    (
                        "I(5 %)",
                        format!("{:.1} % of f", 100.0 * info.insensitivity),
                    ),
                ] {
                    ui.label(name);
                    ui.monospace(value);
                    ui.end_row();
                }
            });
        // the impulse diagram
        Plot::new("impulses")
            .height(90.0)
            .show_axes([true, false])
            .x_axis_label("t (s)")
            .x_grid_spacer(egui_plot::uniform_grid_spacer(
                super::plots::nice_steps_for(3.0),
            ))
            .x_axis_formatter(super::plots::tick_label)
            .allow_scroll(false)
            .allow_drag(false)
            .allow_zoom(false)
            .show(ui, |p| {
                for &(t, a) in &info.impulses {
                    p.line(Line::new("impulse", vec![[t, 0.0], [t, a]]).width(3.0));
                }
            });
        // the sensitivity curve: drag on it to move the design
        // frequency. Its legend is a row of its own above it, so it
        // never covers the curve
        let curve_color = egui::Color32::from_rgb(230, 100, 90);
        let mode_color = egui::Color32::from_rgb(90, 150, 240);
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(curve_color, "— V (%)");
            for (i, v) in info.mode_v_pct.iter().enumerate() {
                ui.colored_label(mode_color, format!("| mode {}: V {v:.1} %", i + 1));
            }
        });
        let r = super::plots::side_plot("sensitivity", 150.0, "f / f_design (1)", "V (%)")
            .allow_drag(false)
            .show(ui, |p| {
                p.line(Line::new("V", info.curve.clone()).color(curve_color));
                // every mode of the beam, with what the shaper leaves of it
                for (i, (r, v)) in info.true_ratios.iter().zip(&info.mode_v_pct).enumerate() {
                    let name = format!("mode {}: V {v:.1} %", i + 1);
                    p.vline(VLine::new(name.clone(), *r).color(mode_color));
                    p.points(
                        egui_plot::Points::new(name, vec![[*r, *v]])
                            .radius(3.5)
                            .color(mode_color),
                    );
                }
                p.pointer_coordinate()
            });
        if r.response.dragged()
            && let Some(pt) = r.inner
            && pt.x > 0.05
            && info.mode1_hz > 0.0
        {
            // put the beam's mode 1 where the pointer is on the ratio axis
            s.freq_auto = false;
            s.freq_hz = (info.mode1_hz / pt.x).clamp(0.01, 1000.0);
        }
    }
}
