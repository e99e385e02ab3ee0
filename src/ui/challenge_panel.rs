//! The side panel in challenge mode: a mystery beam's public lines (its
//! level, its standard move, the experiments left), the experiments (a
//! practice challenge's tap, chirp and step on the sealed beam, through its
//! accelerometer; an exam file's records, computed by the teacher), the
//! last one identified, the shaper to hand in (kind, f, ζ: "Use f1, ζ1"
//! fills them from the identification) and Submit, then the card (a
//! practice score, or an exam's "handed in"). Nothing of the hidden beam is
//! shown: no Beam panel, no plots, no readouts; the app drops every request
//! but these (`app::challenge_feature`).

use super::action::{Action, ChallengeAction};
use super::ident_panel::{IdentOutcome, outcome_ui};

use crate::challenge::score::KINDS;

/// The challenge panel's state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ChallengeView {
    /// "Challenge class-…-07 (easy)".
    pub title: String,
    /// Its public lines (the standard move, the sensor's rate).
    pub about: Vec<String>,
    /// Experiments run, and the budget (0: none).
    pub used: u32,
    /// The budget (0: as many as wanted).
    pub budget: u32,
    /// An exam file's records, each its name and what it is (empty for a
    /// practice challenge, whose experiments run on its sealed beam).
    pub records: Vec<(String, String)>,
    /// The last experiment, identified.
    pub outcome: Option<IdentOutcome>,
    /// The shaper to hand in.
    pub kind: String,
    /// Its design frequency (Hz).
    pub freq_hz: f64,
    /// Its design damping ratio.
    pub damping: f64,
    /// The student's name.
    pub student: String,
    /// Where the submission is written.
    pub out_path: String,
    /// The score card, once submitted.
    pub card: Vec<String>,
    /// Why an experiment or the submission failed.
    pub error: Option<String>,
}

/// A practice challenge's experiments against its budget, or an exam's
/// records, each a button that identifies it.
fn experiments_ui(ui: &mut egui::Ui, v: &mut ChallengeView, out: &mut Vec<Action>) {
    if v.records.is_empty() {
        ui.strong("Experiments");
        let left = if v.budget == 0 {
            format!("{} run so far (as many as you like)", v.used)
        } else {
            format!("{} of {} left", v.budget.saturating_sub(v.used), v.budget)
        };
        ui.label(left);
        let can = v.budget == 0 || v.used < v.budget;
        ui.horizontal(|ui| {
            for (label, kind) in [("Tap", "tap"), ("Chirp", "chirp"), ("Step", "step")] {
                if ui.add_enabled(can, egui::Button::new(label)).clicked() {
                    v.error = None;
                    out.push(Action::Challenge(ChallengeAction::Experiment(kind.into())));
                }
            }
        });
        ui.weak("tap: released from a deflection · chirp: the hub swept 0.5–30 Hz · step: the standard move, unshaped");
    } else {
        ui.strong("Records");
        for (name, about) in &v.records {
            // the words under the button: they wrap in the panel's width
            if ui.button(format!("Identify {name}")).clicked() {
                v.error = None;
                out.push(Action::Challenge(ChallengeAction::Experiment(name.clone())));
            }
            ui.weak(about);
        }
    }
}

/// The panel.
pub fn challenge_ui(ui: &mut egui::Ui, v: &mut ChallengeView, out: &mut Vec<Action>) {
    ui.heading(&v.title);
    if v.records.is_empty() {
        ui.label("Practice: your beam is sealed and its numbers are not shown. Measure it, identify it, hand in a shaper.");
    } else {
        ui.label("Exam: your beam is not in this file, only the records your teacher measured on it. Identify them, hand in a shaper; your teacher computes the score.");
    }
    for l in &v.about {
        ui.weak(l);
    }
    ui.separator();
    experiments_ui(ui, v, out);
    if let Some(o) = &v.outcome {
        outcome_ui(ui, o);
        if let Some(m) = o.modes.first()
            && ui.button("Use f1, ζ1 for the shaper").clicked()
        {
            v.freq_hz = m.freq_hz;
            v.damping = m.damping_ratio;
        }
    }
    ui.separator();
    ui.strong("Hand in");
    egui::ComboBox::from_label("shaper")
        .selected_text(&v.kind)
        .show_ui(ui, |ui| {
            for k in KINDS {
                ui.selectable_value(&mut v.kind, k.to_string(), k);
            }
        });
    ui.horizontal(|ui| {
        let l = ui.label("design f1");
        ui.add(
            egui::DragValue::new(&mut v.freq_hz)
                .range(0.0..=1000.0)
                .speed(0.01)
                .max_decimals(4)
                .suffix(" Hz"),
        )
        .labelled_by(l.id);
        let l = ui.label("ζ1");
        ui.add(
            egui::DragValue::new(&mut v.damping)
                .range(0.0..=0.5)
                .speed(0.0005)
                .max_decimals(5),
        )
        .labelled_by(l.id);
    });
    ui.horizontal(|ui| {
        let l = ui.label("your name");
        ui.add(egui::TextEdit::singleline(&mut v.student).desired_width(200.0))
            .labelled_by(l.id);
    });
    ui.horizontal(|ui| {
        let l = ui.label("save to");
        ui.add(egui::TextEdit::singleline(&mut v.out_path).desired_width(240.0))
            .labelled_by(l.id);
    });
    let ready = v.freq_hz > 0.0 && !v.student.trim().is_empty() && !v.out_path.trim().is_empty();
    if ui.add_enabled(ready, egui::Button::new("Submit")).clicked() {
        v.error = None;
        out.push(Action::Challenge(ChallengeAction::Submit));
    }
    if !ready {
        ui.weak("to submit: a design frequency, your name and a file to save to");
    }
    for l in &v.card {
        ui.colored_label(super::style::OK_COLOR, l);
    }
    if let Some(e) = &v.error {
        ui.colored_label(super::style::ERROR_COLOR, e);
    }
}

/// The view's place in an exam: no beam is drawn (the file holds none),
/// and the words say why.
pub fn exam_view_ui(ui: &mut egui::Ui) {
    egui::CentralPanel::default().show(ui, |ui| {
        ui.vertical_centered(|ui| {
            ui.add_space(ui.available_height() * 0.35);
            ui.heading("No beam to show");
            ui.label("An exam file holds only the records your teacher measured on your beam.");
            ui.label("Identify them in the panel, design a shaper, and hand it in.");
        });
    });
}
