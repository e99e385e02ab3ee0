//! The resonance test's section of the side panel, as the printer
//! firmware's users know it: each axis's power spectral density to 200 Hz
//! (the firmware's Welch estimate), its resonances marked, and the
//! firmware's fit beside it: each family's frequency, remaining vibration
//! and max_accel, the recommended one first, each family's response under
//! the spectra (the recommended one bold, the others faint, each named).
//! Shown for any accelerometer record opened (`app::resonance` makes it),
//! open by itself on a printer's.

use super::action::{Action, ResonanceAction};
use super::plots::ShowOnPanel as _;

/// The resonance test's panel: the view of the record opened, and what
/// using its recommendation set.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ResonancePanel {
    /// The record's spectra and the firmware's fit; the section is shown
    /// while there is one.
    pub view: Option<ResonanceView>,
    /// What the last "Use … for the shaper" set, said beside the button.
    pub applied: Option<String>,
}

/// What the app worked out of a record's spectra, ready to draw.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ResonanceView {
    /// Each axis's (name, points (Hz, (mm/s²)²/Hz)), then the sum's.
    pub axes: Vec<(String, Vec<[f64; 2]>)>,
    /// The resonances of the sum (Hz).
    pub resonances_hz: Vec<f64>,
    /// The firmware's fit, a line each, the recommended one first.
    pub fits: Vec<String>,
    /// Whose rules the fit follows ("Klipper master 84104bbbd
    /// (2026-08-07)"), empty where there is no fit.
    pub follows: String,
    /// Each fitted family's response (name, points (Hz, 1)), the
    /// recommended one first.
    pub responses: Vec<(String, Vec<[f64; 2]>)>,
    /// The recommended shaper as beamlab designs it: its kind (beamlab's
    /// name), frequency (Hz) and the damping ratio the fit assumed.
    pub recommended: Option<(String, f64, f64)>,
    /// The record is a printer firmware's (a resonance test as such): the
    /// section opens by itself.
    pub printer: bool,
}

/// Each axis's colour, as the CLI's graph has it.
const COLOURS: [egui::Color32; 4] = [
    egui::Color32::from_rgb(220, 80, 60),
    egui::Color32::from_rgb(70, 170, 80),
    egui::Color32::from_rgb(80, 130, 230),
    egui::Color32::from_rgb(170, 110, 210),
];

/// The "Resonance test" section, while a record with spectra is open:
/// open by itself on a printer firmware's record (a resonance test as
/// such, and this is its answer). "Use the recommended shaper" asks for it
/// in `out`.
pub fn resonance_panel_ui(ui: &mut egui::Ui, state: &ResonancePanel, out: &mut Vec<Action>) {
    let Some(v) = &state.view else {
        return;
    };
    let title = "Resonance test (the printer firmware's view)";
    super::sections::section(ui, title, "resonance", v.printer).show(ui, |ui| {
        resonance_ui(ui, v, out);
        if let Some(a) = &state.applied {
            ui.colored_label(super::style::OK_COLOR, format!("✔ {a}"));
        }
    });
}

/// The view: the recommendation's button, the spectra, the fitted
/// families' responses and their figures.
fn resonance_ui(ui: &mut egui::Ui, v: &ResonanceView, out: &mut Vec<Action>) {
    if let Some((kind, f, z)) = &v.recommended
        && ui
            .button(format!("Use {kind} at {f:.1} Hz, ζ {z} for the shaper"))
            .on_hover_text(
                "Makes the firmware's recommendation the run's shaper, so the export \
                 window writes it with the printer's frequency and damping",
            )
            .clicked()
    {
        out.push(Action::Resonance(ResonanceAction::UseShaper {
            kind: kind.clone(),
            freq_hz: *f,
            damping_ratio: *z,
        }));
    }
    // the legend above its plot, not between the two plots
    ui.horizontal_wrapped(|ui| {
        ui.label("PSD of");
        for (k, (name, _)) in v.axes.iter().enumerate() {
            let text = egui::RichText::new(format!("— {name}")).color(COLOURS[k % COLOURS.len()]);
            ui.add(egui::Label::new(text).wrap_mode(egui::TextWrapMode::Extend));
        }
    });
    super::plots::side_plot("resonance psd", 160.0, "f (Hz)", "PSD ((mm/s²)²/Hz)")
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .show_on_panel(ui, |p| {
            for (k, (name, pts)) in v.axes.iter().enumerate() {
                p.line(
                    egui_plot::Line::new(name.as_str(), pts.clone())
                        .color(COLOURS[k % COLOURS.len()]),
                );
            }
            for f in &v.resonances_hz {
                p.vline(egui_plot::VLine::new(format!("{f:.1} Hz"), *f).color(egui::Color32::GRAY));
            }
        });
    let peaks: Vec<String> = v
        .resonances_hz
        .iter()
        .map(|f| format!("{f:.1} Hz"))
        .collect();
    ui.label(format!(
        "resonances (grey lines): {}",
        if peaks.is_empty() {
            "none".to_string()
        } else {
            peaks.join(", ")
        }
    ));
    responses_ui(ui, v);
    for (k, line) in v.fits.iter().enumerate() {
        if k == 0 {
            ui.strong(line);
        } else {
            ui.label(line);
        }
    }
    if !v.follows.is_empty() {
        ui.weak(format!("by the rules of {}", v.follows));
    }
}

/// Each fitted family's colour in the response plot (the recommended one,
/// first, is drawn bold in the text colour instead).
const FAMILY_COLOURS: [egui::Color32; 5] = [
    egui::Color32::from_rgb(230, 160, 40),
    egui::Color32::from_rgb(60, 180, 200),
    egui::Color32::from_rgb(200, 90, 170),
    egui::Color32::from_rgb(120, 190, 70),
    egui::Color32::from_rgb(150, 150, 240),
];

/// How much of its colour a family other than the recommended one keeps
/// (faint beside the bold recommendation, still told apart).
const FAINT: f32 = 0.45;

/// The fitted families' responses, the recommended one bold, each named
/// in its colour above the plot.
fn responses_ui(ui: &mut egui::Ui, v: &ResonanceView) {
    if v.responses.is_empty() {
        return;
    }
    let strong = ui.visuals().strong_text_color();
    let colour = |k: usize| {
        if k == 0 {
            strong
        } else {
            FAMILY_COLOURS[(k - 1) % FAMILY_COLOURS.len()].gamma_multiply(FAINT)
        }
    };
    ui.horizontal_wrapped(|ui| {
        ui.label("response of");
        for (k, (name, _)) in v.responses.iter().enumerate() {
            let text = egui::RichText::new(format!("— {name}")).color(colour(k));
            let text = if k == 0 { text.strong() } else { text };
            // a name is never broken across lines
            ui.add(egui::Label::new(text).wrap_mode(egui::TextWrapMode::Extend));
        }
    });
    super::plots::side_plot("resonance shapers", 140.0, "f (Hz)", "response (1)")
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .include_y(0.0)
        .include_y(1.0)
        .show_on_panel(ui, |p| {
            for (k, (name, pts)) in v.responses.iter().enumerate() {
                let line = egui_plot::Line::new(name.as_str(), pts.clone()).color(colour(k));
                p.line(if k == 0 { line.width(2.5) } else { line });
            }
        });
    ui.weak("the recommended shaper's response bold, the others faint");
}
