//! The identification panel: run a virtual experiment on the current beam
//! (free decay or chirp, with sensor noise), see the decay or the frequency
//! response with its fit, read each mode's f, ζ, SNR and the methods that
//! found it, and hand f₁, ζ₁ to the shaper (after a question when the
//! identification is poor). The panel edits `IdentState` and asks
//! (`Action::Identify`, `Action::UseIdentified`); the app runs the
//! experiment through the same `ident::analysis` as `beamlab identify`.

use super::action::Action;

/// Which experiment the panel runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IdentExperiment {
    /// Released from a deflection.
    #[default]
    Decay,
    /// A 0.5–30 Hz sweep of the hub.
    Chirp,
}

/// What an experiment found, ready to draw.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IdentOutcome {
    /// The modes found, lowest first.
    pub modes: Vec<crate::ident::IdentifiedMode>,
    /// Candidates left out, each "f Hz: why".
    pub left_out: Vec<String>,
    /// NRMSE of the fit.
    pub nrmse: f64,
    /// Why the identification is poor, if it is.
    pub poor: Option<String>,
    /// The measured curve: decay (t, m) or |FRF| (f, s²).
    pub measured: Vec<[f64; 2]>,
    /// The fit over it: envelope or modal model.
    pub fit: Vec<[f64; 2]>,
    /// Logarithmic Y (the FRF).
    pub log_y: bool,
    /// An error instead of a result.
    pub error: Option<String>,
}

/// The panel's state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IdentState {
    /// Experiment kind.
    pub experiment: IdentExperiment,
    /// Sensor noise (fraction of RMS).
    pub noise: f64,
    /// The last outcome.
    pub outcome: Option<IdentOutcome>,
    /// A poor identification's (f₁ Hz, ζ₁) waiting for the user's yes.
    pub confirm_use: Option<(f64, f64)>,
}

/// Draws a curve (and its fit) into a small plot area with the painter.
fn mini_plot(ui: &mut egui::Ui, o: &IdentOutcome) {
    let (rect, _) = ui.allocate_exact_size(
        egui::vec2(ui.available_width(), 120.0),
        egui::Sense::hover(),
    );
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, ui.visuals().extreme_bg_color);
    let ty = |y: f64| {
        if o.log_y {
            y.abs().max(1e-300).log10()
        } else {
            y
        }
    };
    let all = o.measured.iter().chain(&o.fit);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in all {
        if p[0].is_finite() && p[1].is_finite() {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(ty(p[1]));
            y1 = y1.max(ty(p[1]));
        }
    }
    if !(x1 > x0 && y1 > y0) {
        return;
    }
    let to = |p: &[f64; 2]| {
        egui::pos2(
            rect.left() + ((p[0] - x0) / (x1 - x0)) as f32 * rect.width(),
            rect.bottom() - ((ty(p[1]) - y0) / (y1 - y0)) as f32 * rect.height(),
        )
    };
    let line = |pts: &[[f64; 2]], color: egui::Color32| {
        // at most ~800 points: a line per pixel column is all the plot can show
        let step = (pts.len() / 800).max(1);
        let v: Vec<egui::Pos2> = pts.iter().step_by(step).map(to).collect();
        painter.add(egui::Shape::line(v, egui::Stroke::new(1.0, color)));
    };
    line(&o.measured, egui::Color32::from_rgb(90, 140, 230));
    line(&o.fit, egui::Color32::from_rgb(230, 110, 70));
}

/// The identification section of the side panel.
pub fn ident_ui(ui: &mut egui::Ui, state: &mut IdentState, out: &mut Vec<Action>) {
    super::section(ui, "Identify (virtual experiment)", "identify", false)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.selectable_value(&mut state.experiment, IdentExperiment::Decay, "free decay");
                ui.selectable_value(
                    &mut state.experiment,
                    IdentExperiment::Chirp,
                    "chirp 0.5–30 Hz",
                );
            });
            ui.add(egui::Slider::new(&mut state.noise, 0.0..=0.05).text("sensor noise (of RMS)"));
            if ui.button("Run experiment").clicked() {
                out.push(Action::Identify);
            }
            if let Some(o) = &state.outcome {
                if let Some(e) = &o.error {
                    ui.colored_label(egui::Color32::from_rgb(230, 80, 70), e);
                    return;
                }
                mini_plot(ui, o);
                ui.small(if o.log_y {
                    "|deflection / hub acceleration| (s², log) against frequency (Hz); fit in orange"
                } else {
                    "deflection (m) against time (s); damped-sinusoid fit in orange"
                });
                for m in &o.modes {
                    ui.label(format!(
                        "mode {}  {:.4} Hz  ζ {:.5}  SNR {:.0} dB",
                        m.mode, m.freq_hz, m.damping_ratio, m.snr_db
                    ))
                    .on_hover_text(format!("found by {}", m.methods.join(", ")));
                }
                ui.label(format!("fit NRMSE {:.3}", o.nrmse));
                for l in &o.left_out {
                    ui.label(format!("left out: {l}"));
                }
                if let Some(p) = &o.poor {
                    ui.colored_label(egui::Color32::from_rgb(220, 150, 40), format!("poor: {p}"));
                }
                if let Some((f, z)) = state.confirm_use {
                    ui.label(format!(
                        "This identification is poor. Use f1 = {f:.4} Hz, ζ1 = {z:.5} for the shaper anyway?"
                    ));
                    ui.horizontal(|ui| {
                        if ui.button("Use anyway").clicked() {
                            out.push(Action::UseIdentified(f, z));
                            state.confirm_use = None;
                        }
                        if ui.button("Cancel").clicked() {
                            state.confirm_use = None;
                        }
                    });
                } else if let Some(m) = o.modes.first()
                    && ui.button("Use f1, ζ1 for the shaper").clicked()
                {
                    let pick = (m.freq_hz, m.damping_ratio);
                    if o.poor.is_some() {
                        state.confirm_use = Some(pick);
                    } else {
                        out.push(Action::UseIdentified(pick.0, pick.1));
                    }
                }
            }
        });
}
