//! The resonance test's graph in the Identify panel, as the printer
//! firmware's users know it: each axis's power spectral density to 200 Hz
//! (the firmware's Welch estimate), its resonances marked, and the
//! firmware's fit beside it: each family's frequency, remaining vibration
//! and max_accel, the recommended one first, each family's response under
//! the spectra (the recommended one bold). Drawn for any accelerometer
//! record the panel opens.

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

/// The collapsible "Resonance test" section, open by itself on a printer
/// firmware's record (a resonance test as such, and this is its answer).
/// "Use the recommended shaper" asks for it in `out`.
pub fn resonance_ui(ui: &mut egui::Ui, v: &ResonanceView, out: &mut Vec<super::action::Action>) {
    egui::CollapsingHeader::new("Resonance test (the printer firmware's view)")
        .id_salt("resonance test")
        .default_open(v.printer)
        .show(ui, |ui| {
            if let Some((kind, f, z)) = &v.recommended
                && ui
                    .button(format!("Use {kind} at {f:.1} Hz, ζ {z} for the shaper"))
                    .on_hover_text(
                        "Makes the firmware's recommendation the run's shaper, so the export \
                         window writes it with the printer's frequency and damping",
                    )
                    .clicked()
            {
                out.push(super::action::Action::Identify(
                    super::action::IdentifyAction::UseShaper {
                        kind: kind.clone(),
                        freq_hz: *f,
                        damping_ratio: *z,
                    },
                ));
            }
            super::plots::side_plot("resonance psd", 160.0, "f (Hz)", "PSD ((mm/s²)²/Hz)")
                .allow_drag(false)
                .allow_zoom(false)
                .allow_boxed_zoom(false)
                .show(ui, |p| {
                    for (k, (name, pts)) in v.axes.iter().enumerate() {
                        p.line(
                            egui_plot::Line::new(name.as_str(), pts.clone())
                                .color(COLOURS[k % COLOURS.len()]),
                        );
                    }
                    for f in &v.resonances_hz {
                        p.vline(
                            egui_plot::VLine::new(format!("{f:.1} Hz"), *f)
                                .color(egui::Color32::GRAY),
                        );
                    }
                });
            ui.horizontal_wrapped(|ui| {
                for (k, (name, _)) in v.axes.iter().enumerate() {
                    ui.colored_label(COLOURS[k % COLOURS.len()], format!("— {name}"));
                }
            });
            let peaks: Vec<String> = v
                .resonances_hz
                .iter()
                .map(|f| format!("{f:.1} Hz"))
                .collect();
            ui.label(format!(
                "resonances: {}",
                if peaks.is_empty() {
                    "none".to_string()
                } else {
                    peaks.join(", ")
                }
            ));
            if !v.responses.is_empty() {
                let strong = ui.visuals().strong_text_color();
                super::plots::side_plot("resonance shapers", 140.0, "f (Hz)", "response (1)")
                    .allow_drag(false)
                    .allow_zoom(false)
                    .allow_boxed_zoom(false)
                    .include_y(0.0)
                    .include_y(1.0)
                    .show(ui, |p| {
                        for (k, (name, pts)) in v.responses.iter().enumerate() {
                            let line = egui_plot::Line::new(name.as_str(), pts.clone());
                            p.line(if k == 0 {
                                line.color(strong).width(2.5)
                            } else {
                                line.color(COLOURS[k % COLOURS.len()].gamma_multiply(0.6))
                            });
                        }
                    });
                ui.weak("the recommended shaper's response drawn bold, the others faint");
            }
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
        });
}
