//! The identification panel: run a virtual experiment on the current beam
//! (free decay or chirp, with sensor noise), or open a measurement (a
//! phone's, a logger's or a printer's record, a clip; "Open a record…", a
//! typed path, or a file dropped on the window); see what was read and
//! repaired, the decay or the frequency response with its fit, each mode's
//! f, ζ, SNR and the methods that found it, and hand f₁, ζ₁ to the shaper
//! (after a question when the identification is poor). The panel edits
//! `IdentState` and asks (`Action::Identify`, `Action::OpenMeasured`); the
//! app's Identify feature runs them through the same workflow as `beamlab
//! identify`. A clip and a resonance test are shown by their own features'
//! sections below this one (`video_setup`, `resonance_view`).

use super::action::{Action, IdentifyAction};
use super::file_browser::{Browsed, FileBrowser};
use super::plots::ShowOnPanel as _;
use super::style::{ERROR_COLOR, OK_COLOR};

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
    /// The measured curve's Y axis, with its unit.
    pub y_label: String,
    /// Where the record came from: the experiment, or the file.
    pub source: String,
    /// What reading a record found: the report's lines (what was read,
    /// assumed and repaired); empty for an experiment.
    pub read: Vec<String>,
    /// Undamped lines found (mains hum, a fan), each in words.
    pub lines: Vec<String>,
    /// The record is a resonance test, said in these words: no
    /// free-decay fit is shown, the resonance test's section is the result.
    pub resonance_test: Option<String>,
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
    /// What the last "Use f1, ζ1" set, said beside the button.
    pub applied: Option<String>,
    /// The record path typed (or the last one opened).
    pub record_path: String,
    /// The record chooser, while it is open.
    pub browser: Option<FileBrowser>,
    /// The runs of the archive last opened (more than one: a choice).
    pub runs: Vec<String>,
    /// The run shown.
    pub run: Option<String>,
}

/// An SNR as the panel prints it: above `SNR_SHOWN_DB` a noise-free
/// record's figure means nothing but "no noise to speak of".
pub fn snr_text(snr_db: f64) -> String {
    if snr_db > SNR_SHOWN_DB {
        format!("SNR > {SNR_SHOWN_DB:.0} dB")
    } else {
        format!("SNR {snr_db:.0} dB")
    }
}

/// The highest SNR printed as a number (dB).
pub const SNR_SHOWN_DB: f64 = 120.0;

/// The measured curve's colour.
const MEASURED_COLOR: egui::Color32 = egui::Color32::from_rgb(90, 140, 230);
/// The fit's colour.
const FIT_COLOR: egui::Color32 = egui::Color32::from_rgb(230, 110, 70);

/// The measured curve and its fit, with axes and their units: the decay
/// against time, or the response's magnitude (log, labelled in powers of
/// ten) against frequency.
fn response_plot(ui: &mut egui::Ui, o: &IdentOutcome) {
    let ty = |y: f64| {
        if o.log_y {
            y.abs().max(1e-300).log10()
        } else {
            y
        }
    };
    // at most ~800 points: a line per pixel column is all the plot can show
    let curve = |pts: &[[f64; 2]]| -> Vec<[f64; 2]> {
        let step = (pts.len() / 800).max(1);
        pts.iter()
            .step_by(step)
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .map(|p| [p[0], ty(p[1])])
            .collect()
    };
    let x_label = if o.log_y { "f (Hz)" } else { "t (s)" };
    let mut plot = super::plots::side_plot("ident response", 150.0, x_label, &o.y_label)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false);
    if o.log_y {
        // the axis is log10 of the magnitude: its ticks say the magnitude
        plot = plot.y_axis_formatter(|m, _| format!("{:.0e}", 10f64.powf(m.value)));
    }
    plot.show_on_panel(ui, |p| {
        p.line(egui_plot::Line::new("measured", curve(&o.measured)).color(MEASURED_COLOR));
        p.line(egui_plot::Line::new("fit", curve(&o.fit)).color(FIT_COLOR));
    });
}

/// The identification section of the side panel.
pub fn ident_ui(ui: &mut egui::Ui, state: &mut IdentState, out: &mut Vec<Action>) {
    super::sections::section(
        ui,
        "Identify (experiment, record or video)",
        "identify",
        false,
    )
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
        let run = ui.button("Run experiment");
        if in_sight(ui, run, "Run experiment").clicked() {
            state.applied = None;
            out.push(Action::Identify(IdentifyAction::Run));
        }
        ui.separator();
        record_ui(ui, state, out);
        if let Some(o) = &state.outcome {
            ui.separator();
            outcome_ui(ui, o);
            if o.resonance_test.is_none() {
                let used = &mut state.confirm_use;
                use_ui(ui, o, used, state.applied.as_deref(), out, |f, z| {
                    Action::Identify(IdentifyAction::Use(f, z))
                });
            }
        }
    });
}

/// What an identification found: its source, what was read, the record
/// with its fit, each mode, the lines of interference, the fit's quality
/// (the Identify panel's, and the challenge panel's).
pub fn outcome_ui(ui: &mut egui::Ui, o: &IdentOutcome) {
    ui.strong(format!("from {}", o.source));
    if let Some(e) = &o.error {
        ui.colored_label(ERROR_COLOR, e);
        return;
    }
    read_ui(ui, o);
    if let Some(words) = &o.resonance_test {
        ui.label(words);
        return;
    }
    response_plot(ui, o);
    ui.horizontal_wrapped(|ui| {
        let (measured, fit) = if o.log_y {
            ("— measured |deflection / hub acceleration|", "— modal fit")
        } else if o.read.is_empty() {
            ("— measured deflection", "— damped-sinusoid fit")
        } else {
            ("— measured", "— damped-sinusoid fit")
        };
        ui.colored_label(MEASURED_COLOR, measured);
        ui.colored_label(FIT_COLOR, fit);
    });
    for m in &o.modes {
        ui.label(format!(
            "mode {}  {:.4} Hz  ζ {:.5}  {}",
            m.mode,
            m.freq_hz,
            m.damping_ratio,
            snr_text(m.snr_db)
        ));
        // said on a line of its own: a tooltip here would hide the button below
        ui.weak(format!("  found by {}", m.methods.join(", ")));
    }
    for l in &o.lines {
        ui.colored_label(super::style::WARN_COLOR, l);
    }
    ui.label(format!("fit NRMSE {:.3}", o.nrmse));
    if !o.left_out.is_empty() {
        egui::CollapsingHeader::new(format!("{} candidate(s) left out", o.left_out.len()))
            .id_salt("left out")
            .default_open(false)
            .show(ui, |ui| {
                for l in &o.left_out {
                    ui.label(l);
                }
            });
    }
    if let Some(p) = &o.poor {
        ui.colored_label(egui::Color32::from_rgb(220, 150, 40), format!("poor: {p}"));
    }
}

/// The use button's label, as lessons quote it.
const USE_LABEL: &str = "Use f1, ζ1 for the shaper";

/// `response`, scrolled to when a lesson's step names `label`.
fn in_sight(ui: &egui::Ui, response: egui::Response, label: &str) -> egui::Response {
    super::sections::keep_in_sight(ui, &response, label);
    response
}

/// "Use f1, ζ1 for the shaper" (asking `use_mode` of it), the question
/// before a poor identification's (`confirm` holds its mode while it is
/// asked), and what the last use `applied` (the Identify and video panels').
pub fn use_ui(
    ui: &mut egui::Ui,
    o: &IdentOutcome,
    confirm: &mut Option<(f64, f64)>,
    applied: Option<&str>,
    out: &mut Vec<Action>,
    use_mode: fn(f64, f64) -> Action,
) {
    if o.error.is_some() {
        return;
    }
    if let Some((f, z)) = *confirm {
        ui.label(format!(
            "This identification is poor. Use f1 = {f:.4} Hz, ζ1 = {z:.5} for the shaper anyway?"
        ));
        ui.horizontal(|ui| {
            if ui.button("Use anyway").clicked() {
                out.push(use_mode(f, z));
                *confirm = None;
            }
            if ui.button("Cancel").clicked() {
                *confirm = None;
            }
        });
    } else if let Some(m) = o.modes.first() {
        let button = ui.button(USE_LABEL);
        if in_sight(ui, button, USE_LABEL).clicked() {
            if o.poor.is_some() {
                *confirm = Some((m.freq_hz, m.damping_ratio));
            } else {
                out.push(use_mode(m.freq_hz, m.damping_ratio));
            }
        }
    }
    if let Some(a) = applied {
        ui.colored_label(OK_COLOR, format!("✔ {a}"));
    }
}

/// The record's controls: "Open a record…" (the chooser), a path to type
/// and open, the archive's runs.
fn record_ui(ui: &mut egui::Ui, state: &mut IdentState, out: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        if ui.button("Open a record or video…").clicked() {
            let dir = std::path::Path::new(&state.record_path)
                .parent()
                .filter(|p| p.is_dir())
                .map(std::path::Path::to_path_buf)
                .or_else(|| std::env::current_dir().ok())
                .unwrap_or_default();
            state.browser = Some(FileBrowser::new(&dir));
        }
        ui.weak("or drop one on the window");
    });
    ui.horizontal(|ui| {
        let field = ui.add(
            egui::TextEdit::singleline(&mut state.record_path)
                .hint_text("record (.csv, .stdata), video or frame folder")
                // room for the Open button beside it
                .desired_width((ui.available_width() - 70.0).max(120.0)),
        );
        let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if (ui.button("Open").clicked() || enter) && !state.record_path.trim().is_empty() {
            out.push(Action::OpenMeasured {
                path: state.record_path.trim().into(),
                run: None,
            });
        }
    });
    if state.runs.len() > 1 {
        let shown = state.run.clone().unwrap_or_default();
        egui::ComboBox::from_label("run of the archive")
            .selected_text(&shown)
            .show_ui(ui, |ui| {
                for r in &state.runs {
                    if ui.selectable_label(*r == shown, r).clicked() && *r != shown {
                        out.push(Action::OpenMeasured {
                            path: state.record_path.trim().into(),
                            run: Some(r.clone()),
                        });
                    }
                }
            });
    }
    if let Some(b) = &mut state.browser {
        match b.ui(ui.ctx()) {
            Browsed::Open => {}
            Browsed::Closed => state.browser = None,
            Browsed::Picked(path) => {
                state.record_path = path.display().to_string();
                state.browser = None;
                out.push(Action::OpenMeasured { path, run: None });
            }
        }
    }
}

/// What reading the record found, folded under one line: what was read
/// first, then each repair and assumption (in the warning colour).
fn read_ui(ui: &mut egui::Ui, o: &IdentOutcome) {
    if o.read.is_empty() {
        return;
    }
    let repairs = o
        .read
        .iter()
        .filter(|l| l.trim_start().starts_with("repaired:"))
        .count();
    egui::CollapsingHeader::new(format!(
        "what was read ({repairs} repair{})",
        if repairs == 1 { "" } else { "s" }
    ))
    .id_salt("what was read")
    .default_open(true)
    .show(ui, |ui| {
        for l in &o.read {
            let l = l.trim_start();
            if l.starts_with("repaired:") || l.starts_with("assumed:") {
                ui.colored_label(super::style::WARN_COLOR, l);
            } else {
                ui.label(l);
            }
        }
    });
}
