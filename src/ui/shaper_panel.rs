//! The shaper panel: kind, automatic or manual design frequency and damping,
//! modes to shape, per-axis or common, rounding to a controller period; the
//! impulse diagram; the sensitivity curve V(f / f_design) with the beam's true
//! mode frequencies marked, on which dragging moves the design frequency; and
//! the vibration left, the delay and the insensitivity. The panel edits
//! `ShaperPanel`; the app designs, checks and applies it.

use super::action::Action;
use super::plots::ShowOnPanel as _;
use egui_plot::{Line, VLine};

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
    /// Settings edited and not yet applied to the run (the kind applies at
    /// once; the design values wait for "Apply to the run").
    pub pending: bool,
    /// The sensitivity curve under the pointer: (f / f_design, V %).
    pub hover: Option<(f64, f64)>,
    /// The sensitivity curve is shown large, in a window of its own.
    pub enlarged: bool,
    /// Where the side panel's sensitivity curve was drawn last (points).
    pub curve_rect: Option<egui::Rect>,
    /// The impulse diagram's time axis as last drawn (s): it follows the
    /// shaper's span, every impulse in sight.
    pub impulses_shown_s: [f64; 2],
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
            pending: false,
            hover: None,
            enlarged: false,
            curve_rect: None,
            impulses_shown_s: [0.0; 2],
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
) -> bool {
    ui.horizontal(|ui| {
        let was = *auto;
        let l = ui.checkbox(auto, label);
        if *auto {
            ui.label(shown);
            false
        } else {
            if was && let Some(v) = in_use {
                *value = v;
            }
            let r = ui.add(field(value)).labelled_by(l.id);
            entered(ui, &r)
        }
    })
    .inner
}

/// Whether a field's typed value was just committed with Enter.
fn entered(ui: &egui::Ui, r: &egui::Response) -> bool {
    r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter))
}

/// The scene schema's upper bound for `key` (`fallback` if it had none).
fn schema_upper(key: &str, fallback: f64) -> f64 {
    crate::scene::schema::key(key)
        .and_then(|k| k.range.upper())
        .unwrap_or(fallback)
}

/// The tooltip of a shaper kind: its one-sentence summary.
fn kind_tip(kind: &str) -> &'static str {
    crate::shaping::kind_summary(kind).unwrap_or("")
}

/// The shaper section of the side panel. Choosing a kind applies it at
/// once (with undo, as keys 1–4 do), so the run, the 3D labels and the
/// plots always show the kind the menu shows; a typed design value applies
/// on Enter; dragged ones are applied together by "Apply to the run", and
/// until then the panel says its figures are the edit's.
pub fn shaper_ui(ui: &mut egui::Ui, s: &mut ShaperPanel, out: &mut Vec<Action>) {
    super::sections::section(ui, "Shaper", "shaper", true).show(ui, |ui| {
        let before = s.clone();
        let combo = egui::ComboBox::from_label("kind")
            .selected_text(s.kind.clone())
            .show_ui(ui, |ui| {
                let mut picked = false;
                for k in kinds() {
                    picked |= ui
                        .selectable_value(&mut s.kind, k.to_string(), k)
                        .on_hover_text(kind_tip(k))
                        .clicked();
                }
                picked
            });
        combo.response.on_hover_text(kind_tip(&s.kind));
        let kind_picked = combo.inner.unwrap_or(false) && s.kind != before.kind;
        if s.kind == "zvdn" {
            let top = schema_upper("shaper.order", 8.0) as u32;
            ui.add(egui::Slider::new(&mut s.order, 0..=top).text("order n"));
        }
        let mut enter = design_point_ui(ui, s);
        enter |= ui
            .horizontal(|ui| {
                let l = ui.label("modes");
                let r = ui
                    .add(egui::DragValue::new(&mut s.modes).range(1..=6))
                    .labelled_by(l.id);
                ui.checkbox(&mut s.common, "common to both axes");
                entered(ui, &r)
            })
            .inner;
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
        let edited = settings(s) != settings(&before);
        if edited {
            out.push(Action::ShaperEdited);
        }
        // a kind picked applies at once; a typed value on Enter, as the
        // help says; a dragged one waits for "Apply to the run"
        if kind_picked || (enter && (edited || s.pending)) {
            out.push(Action::ApplyShaper);
        }
        // the button and the hint before the figures: a pending edit's
        // figures are said to be of the edit, right above them
        ui.horizontal_wrapped(|ui| {
            if ui
                .add_enabled(s.pending, egui::Button::new("Apply to the run"))
                .on_hover_text("Makes these design values the run's shaper (Ctrl+Z in the file panel's undo takes it back)")
                .on_disabled_hover_text("The run already uses these settings")
                .clicked()
            {
                out.push(Action::ApplyShaper);
            }
            super::firmware_export::export_button_ui(ui, out);
            // on the buttons' line, so that nothing below moves as it
            // comes and goes
            if s.pending {
                ui.colored_label(super::style::WARN_COLOR, "edited, not applied")
                    .on_hover_text(
                        "The figures below are the edit's; the run keeps its shaper until \
                         Enter in a field or \"Apply to the run\"",
                    );
            }
        });
        figures_ui(ui, s);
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

/// The sensitivity curve large, in a window of its own, while the panel's
/// "enlarge" is on.
pub fn sensitivity_window_ui(ctx: &egui::Context, s: &mut ShaperPanel) {
    if !s.enlarged {
        return;
    }
    let mut open = true;
    egui::Window::new("Sensitivity curve")
        .open(&mut open)
        .default_size([640.0, 420.0])
        .show(ctx, |ui| {
            let size = ui.available_size();
            sensitivity_ui(
                ui,
                s,
                "sensitivity (large)",
                size.x.max(300.0),
                (size.y - 40.0).max(200.0),
            );
        });
    s.enlarged &= open;
}

/// The sensitivity curve in presentation mode, when a lesson step points
/// at it: top left of the screen, over the readouts, a third of the
/// screen wide. Returns where it is (points).
pub fn present_curve_ui(ctx: &egui::Context, s: &mut ShaperPanel) -> Option<egui::Rect> {
    if s.kind == "none" || s.info.error.is_some() {
        return None;
    }
    let screen = ctx.content_rect();
    let (w, h) = (0.36 * screen.width(), 0.36 * screen.height());
    let r = egui::Area::new(egui::Id::unique("beamlab presentation curve"))
        .fixed_pos(screen.min + egui::vec2(0.02 * screen.height(), 0.02 * screen.height()))
        .show(ctx, |ui| {
            egui::Frame::new()
                .fill(egui::Color32::from_black_alpha(170))
                .corner_radius(8.0)
                .inner_margin(8.0)
                .show(ui, |ui| {
                    ui.strong("sensitivity of the shaper in use");
                    sensitivity_ui(ui, s, "sensitivity (presentation)", w, h);
                });
        });
    Some(r.response.rect)
}

/// The panel's settings, without what the app computed or the pointer:
/// what "edited" and "not applied" compare.
pub fn settings(s: &ShaperPanel) -> ShaperPanel {
    ShaperPanel {
        info: ShaperInfo::default(),
        pending: false,
        hover: None,
        enlarged: false,
        curve_rect: None,
        ..s.clone()
    }
}

/// The design frequency and damping: auto shows the value in use (per axis
/// where shaping is per axis); turning auto off starts the field from it.
fn design_point_ui(ui: &mut egui::Ui, s: &mut ShaperPanel) -> bool {
    let in_use = s
        .info
        .design
        .first()
        .and_then(|d| d.points.first())
        .copied();
    let shown_hz = design_text(&s.info.design, hz_text);
    let shown_zeta = design_text(&s.info.design, zeta_text);
    let f_entered = auto_or_value(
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
    let zeta_entered = auto_or_value(
        ui,
        "auto ζ",
        (&mut s.damping_auto, &mut s.damping),
        in_use.map(|p| p.1),
        &shown_zeta,
        |v| egui::DragValue::new(v).range(0.0..=0.99).speed(0.001),
    );
    f_entered || zeta_entered
}

/// The figures' names and tooltips: what each means, and where.
pub const FIGURE_TIPS: [(&str, &str); 3] = [
    (
        "V at mode 1",
        "Residual vibration: what the shaper leaves of an impulse's ringing at the beam's true mode 1, as % of the unshaped (shaping.md §1).",
    ),
    (
        "delay",
        "The shaper's duration: how much later the shaped move ends than the planned one (shaping.md §1).",
    ),
    (
        "I(5 %)",
        "Insensitivity: the width of the band of frequencies, as a fraction of f_design, over which V stays under 5 % (shaping.md §1).",
    ),
];

/// The design's figures (V at mode 1, delay, insensitivity), its impulses,
/// and its sensitivity curve with the beam's modes on it, dragged to move
/// the design frequency; or the design's error.
fn figures_ui(ui: &mut egui::Ui, s: &mut ShaperPanel) {
    let info = &s.info;
    if let Some(e) = &info.error {
        ui.colored_label(egui::Color32::from_rgb(230, 80, 70), e);
        return;
    }
    if s.kind == "none" {
        return;
    }
    egui::Grid::new("shaper figures")
        .num_columns(2)
        .show(ui, |ui| {
            let values = [
                format!("{:.2} %", info.vibration_pct),
                format!("{:.4} s", info.delay_s),
                format!("{:.1} % of f", 100.0 * info.insensitivity),
            ];
            for ((name, tip), value) in FIGURE_TIPS.iter().zip(values) {
                ui.label(*name).on_hover_text(*tip);
                ui.monospace(value).on_hover_text(*tip);
                ui.end_row();
            }
        });
    s.impulses_shown_s = impulses_ui(ui, &info.impulses, info.delay_s);
    ui.horizontal(|ui| {
        ui.strong("sensitivity");
        ui.toggle_value(&mut s.enlarged, "enlarge")
            .on_hover_text("Shows the sensitivity curve large, in a window of its own");
    });
    let width = ui.available_width();
    sensitivity_ui(ui, s, "sensitivity", width, 170.0);
}

/// The impulse diagram: each impulse's amplitude (of the total 1) at its
/// time, with an amplitude axis and room around the impulses. Its bounds
/// are the shaper's span every frame (a kind or design changed, the axis
/// follows: the plot cannot be dragged or zoomed); returns its time axis
/// as drawn (s).
fn impulses_ui(ui: &mut egui::Ui, impulses: &[(f64, f64)], delay_s: f64) -> [f64; 2] {
    let top = impulses.iter().map(|i| i.1).fold(0.0_f64, f64::max);
    let bottom = impulses.iter().map(|i| i.1).fold(0.0_f64, f64::min);
    let span_s = delay_s.max(1e-3);
    let shown = super::plots::side_plot("impulses", 110.0, "t (s)", "A (1)")
        .default_x_bounds(-0.1 * span_s, 1.1 * span_s)
        .default_y_bounds(1.2 * bottom, 1.2 * top.max(1e-3))
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .reset()
        .label_formatter(|pos| match pos {
            // the impulse under the pointer: its time and amplitude
            egui_plot::HoverPosition::NearDataPoint { position, .. } => {
                Some(format!("t {:.4} s\nA {:.3}", position.x, position.y))
            }
            egui_plot::HoverPosition::Elsewhere { .. } => None,
        })
        .show_on_panel(ui, |p| {
            for &(t, a) in impulses {
                p.line(
                    Line::new("impulse", vec![[t, 0.0], [t, a]])
                        .width(3.0)
                        .color(egui::Color32::from_rgb(90, 150, 240)),
                );
            }
        });
    let b = shown.transform.bounds();
    [b.min()[0], b.max()[0]]
}

/// A tick of the ratio axis as a person writes it: 0.25, 0.5, 1, 1.75.
pub fn quarter_label(value: f64) -> String {
    let text = format!("{value:.2}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// V (%) of `curve` at `ratio`, linearly between its samples; None outside it.
pub fn v_at(curve: &[[f64; 2]], ratio: f64) -> Option<f64> {
    let k = curve
        .windows(2)
        .position(|w| w[0][0] <= ratio && ratio <= w[1][0])?;
    let ([x0, y0], [x1, y1]) = (curve[k], curve[k + 1]);
    let u = if x1 > x0 {
        (ratio - x0) / (x1 - x0)
    } else {
        0.0
    };
    Some(y0 + u * (y1 - y0))
}

/// The sensitivity curve, `width` × `height` points: V (%) against
/// f / f_design with a tick every 0.25, the beam's modes marked with what
/// the shaper leaves of each, a readout of V under the pointer, and a drag
/// that moves the design frequency.
fn sensitivity_ui(ui: &mut egui::Ui, s: &mut ShaperPanel, id: &str, width: f32, height: f32) {
    let info = &s.info;
    // the legend is a row of its own above the curve, so it never covers it
    let curve_color = egui::Color32::from_rgb(230, 100, 90);
    let mode_color = egui::Color32::from_rgb(90, 150, 240);
    ui.horizontal_wrapped(|ui| {
        ui.colored_label(curve_color, "— V (%)");
        for (i, v) in info.mode_v_pct.iter().enumerate() {
            ui.colored_label(mode_color, format!("| mode {}: V {v:.1} %", i + 1));
        }
    });
    let quarter = |_: egui_plot::GridInput| [0.05, 0.25, 1.0];
    // a label at every 0.25, which egui_plot would drop as too close
    // together under 60 points apart: 0 to 2 over 300 points leaves 37
    let x_axis = egui_plot::AxisHints::new_x()
        .label("f / f_design (1)")
        .formatter(|mark, _| quarter_label(mark.value))
        .label_spacing(24.0..=32.0);
    let r = super::plots::side_plot(id, height, "f / f_design (1)", "V (%)")
        .width(width)
        .custom_x_axes(vec![x_axis])
        .default_x_bounds(0.0, 2.0)
        .x_grid_spacer(egui_plot::uniform_grid_spacer(quarter))
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        // the readout under the curve says V; no floating label over it
        .label_formatter(|_| None)
        .show_on_panel(ui, |p| {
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
    if id == "sensitivity" {
        s.curve_rect = Some(r.response.rect);
    }
    let at = r
        .inner
        .filter(|_| r.response.hovered() || r.response.dragged());
    s.hover = at.and_then(|pt| v_at(&info.curve, pt.x).map(|v| (pt.x, v)));
    ui.label(match s.hover {
        Some((x, v)) => format!("at f / f_design = {x:.3}: V = {v:.2} %"),
        None => "point at the curve for V; drag to move the design".into(),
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

#[cfg(test)]
mod tests {
    use super::{quarter_label, v_at};

    #[test]
    fn ratio_ticks_read_in_quarters() {
        let t: Vec<String> = [0.0, 0.25, 0.5, 1.0, 1.75].map(quarter_label).into();
        assert_eq!(t, ["0", "0.25", "0.5", "1", "1.75"]);
    }

    #[test]
    fn v_is_read_between_the_curve_samples() {
        let curve = [[0.0, 100.0], [1.0, 0.0], [2.0, 50.0]];
        assert_eq!(v_at(&curve, 0.25), Some(75.0));
        assert_eq!(v_at(&curve, 1.5), Some(25.0));
        assert_eq!(v_at(&curve, 2.5), None);
        assert_eq!(v_at(&[], 1.0), None);
    }
}
