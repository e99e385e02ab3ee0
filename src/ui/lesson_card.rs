//! Lessons in the sandbox: a Lessons menu in the side panel, and the step's
//! card over the 3D view (title, text, the question and what to watch for)
//! with Back and Next. The panel only asks (`Action::Lesson`); the app
//! opens the lesson and loads the step's scene.

use std::path::PathBuf;

use super::action::Action;
pub use super::action::LessonRequest;
use crate::scene::lesson::LessonStep;

/// The lessons' state as the UI shows it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LessonView {
    /// The lessons found: (title, file).
    pub available: Vec<(String, PathBuf)>,
    /// The open lesson's title.
    pub title: Option<String>,
    /// Its steps.
    pub steps: Vec<LessonStep>,
    /// The step shown (from 0).
    pub step: usize,
    /// Why the last request failed.
    pub error: Option<String>,
}

impl LessonView {
    /// Whether a lesson is open.
    pub fn active(&self) -> bool {
        self.title.is_some()
    }

    /// The request for the step `delta` steps away, if there is one.
    pub fn go_by(&self, delta: isize) -> Option<Action> {
        let k = self.step.checked_add_signed(delta)?;
        (self.active() && k < self.steps.len()).then_some(Action::Lesson(LessonRequest::Go(k)))
    }
}

/// The Lessons section of the side panel.
pub fn lessons_menu_ui(ui: &mut egui::Ui, v: &LessonView, out: &mut Vec<Action>) {
    super::sections::section(ui, "Lessons", "lessons", false).show(ui, |ui| {
        for (title, path) in &v.available {
            let open = v.title.as_deref() == Some(title.as_str());
            if ui.selectable_label(open, title).clicked() {
                out.push(Action::Lesson(LessonRequest::Open(path.clone())));
            }
        }
        if v.available.is_empty() {
            ui.weak("no lessons in scenes/lessons/");
        }
        if v.active() && ui.button("Leave the lesson").clicked() {
            out.push(Action::Lesson(LessonRequest::Close));
        }
        if let Some(e) = &v.error {
            ui.colored_label(egui::Color32::from_rgb(230, 80, 70), e);
        }
    });
}

/// The card's body text in presentation mode, as a share of the window's
/// height: read from the back row, beside readouts of `present`'s size,
/// and small enough that the beams stand framed under the card.
pub const PRESENT_CARD_TEXT: f32 = 0.026;

/// The card's text styles sized for the back row: the body
/// `PRESENT_CARD_TEXT` of the window's height (`window_h`, points), the
/// heading larger, the small print smaller.
fn back_row_text(ui: &mut egui::Ui, window_h: f32) {
    let body = (PRESENT_CARD_TEXT * window_h).max(16.0);
    let styles = &mut ui.style_mut().text_styles;
    for (style, scale) in [
        (egui::TextStyle::Body, 1.0),
        (egui::TextStyle::Button, 1.0),
        (egui::TextStyle::Small, 0.8),
        (egui::TextStyle::Heading, 1.4),
    ] {
        styles.insert(style, egui::FontId::proportional(body * scale));
    }
}

/// The step's card, in the top right corner of the 3D view (`view`, points):
/// the beams stand in the view's middle, so the card leaves them and their
/// labels in sight (presentation mode frames the beams under it). Returns
/// where it is.
pub fn lesson_card_ui(
    ctx: &egui::Context,
    v: &LessonView,
    view: egui::Rect,
    present: bool,
    out: &mut Vec<Action>,
) -> Option<egui::Rect> {
    let (Some(title), Some(step)) = (v.title.clone(), v.steps.get(v.step).cloned()) else {
        return None;
    };
    // in presentation mode wider and so shorter: the beams are framed under it
    let width = if present {
        (0.6 * view.width()).clamp(300.0, 1000.0)
    } else {
        (0.36 * view.width()).clamp(300.0, 560.0)
    };
    let shown = egui::Area::new(egui::Id::unique("beamlab lesson card"))
        .pivot(egui::Align2::RIGHT_TOP)
        .fixed_pos(view.right_top() + egui::vec2(-12.0, 12.0))
        .show(ctx, |ui| {
            if present {
                back_row_text(ui, ctx.content_rect().height());
            }
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.set_width(width);
                ui.weak(format!(
                    "{title} · step {} of {}",
                    v.step + 1,
                    v.steps.len()
                ));
                ui.heading(&step.title);
                ui.label(&step.text);
                if let Some(q) = &step.question {
                    ui.label(egui::RichText::new(format!("Question: {q}")).italics());
                }
                if let Some(w) = &step.watch {
                    ui.label(format!("Watch: {w}"));
                }
                // presentation mode shows the shaper's curve itself; the
                // other panels a step points into are a key away
                let hidden: Vec<&str> = step
                    .open
                    .iter()
                    .map(String::as_str)
                    .filter(|o| *o != "shaper")
                    .collect();
                if present && !hidden.is_empty() {
                    ui.colored_label(
                        super::style::WARN_COLOR,
                        format!(
                            "This step uses the {} panel: F11 shows the panels",
                            hidden.join(", ")
                        ),
                    );
                }
                ui.horizontal(|ui| {
                    if ui
                        .add_enabled(v.step > 0, egui::Button::new("Back"))
                        .clicked()
                    {
                        out.extend(v.go_by(-1));
                    }
                    if ui
                        .add_enabled(v.step + 1 < v.steps.len(), egui::Button::new("Next"))
                        .clicked()
                    {
                        out.extend(v.go_by(1));
                    }
                    ui.weak("or the Left and Right arrow keys");
                });
            });
        });
    Some(shown.response.rect)
}
