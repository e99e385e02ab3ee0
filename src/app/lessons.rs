//! The lessons, as one unit (`app::feature`): the menu of the lessons
//! found, the open lesson and the step shown, its card over the 3D view,
//! and what a step asks of the sandbox: its scene (the lesson's base scene
//! with the step's edits, in the user's editable text) installed, the run
//! playing, the sections its words name opened, its compare variants.
//! Another scene or challenge opened closes the lesson and its card
//! (`Feature::scene_opened`).

use super::feature::{Acts, Feature, Host, Place, Request};
use super::session::Context;
use crate::scene::edit::{Edit, SceneDoc};
use crate::scene::lesson::Lesson;
use crate::ui::action::{Action, LessonRequest};
use crate::ui::lesson_card::{LessonView, lesson_card_ui, lessons_menu_ui};

/// The lessons feature: the menu's state and the open lesson.
#[derive(Default)]
pub struct Lessons {
    /// What the menu and the card show: the lessons found, the open one's
    /// title and steps, the step shown, why the last request failed.
    pub view: LessonView,
    /// The open lesson.
    lesson: Option<Lesson>,
    /// Where the card was drawn last (points).
    card_rect: Option<egui::Rect>,
}

impl Lessons {
    /// Where the card was drawn last frame (points), if it was.
    pub fn card_rect(&self) -> Option<egui::Rect> {
        self.card_rect
    }

    /// Whether the step shown names the side-panel section `id` (in
    /// presentation mode, where the panels are away, its curve is shown
    /// beside the readouts).
    pub fn step_opens(&self, id: &str) -> bool {
        self.view
            .steps
            .get(self.view.step)
            .is_some_and(|s| s.open.iter().any(|o| o == id))
    }

    /// Whether the step shown quotes the on-screen label `label` (written
    /// in single quotes in its text, question or watch line, as lessons
    /// name what is on screen): presentation mode then shows it.
    pub fn step_quotes(&self, label: &str) -> bool {
        self.view
            .steps
            .get(self.view.step)
            .is_some_and(|s| s.quoted_labels().iter().any(|q| q == label))
    }

    /// The step's card over the 3D view `view_rect` (points), larger in
    /// presentation mode.
    pub fn card_ui(
        &mut self,
        ctx: &egui::Context,
        view_rect: egui::Rect,
        present: bool,
        out: &mut Vec<Action>,
    ) {
        self.card_rect = lesson_card_ui(ctx, &self.view, view_rect, present, out);
    }

    /// An undo or redo brought the document back to `context`: a lesson's
    /// step shows that step's card (the lesson opened again if it was
    /// left), anything else leaves the lesson.
    pub fn restored(&mut self, context: &Context) {
        let Context::Lesson { lesson, step } = context else {
            if self.lesson.is_some() {
                self.close();
            }
            return;
        };
        if self.lesson.as_ref().map(|l| &l.path) != Some(lesson) {
            match Lesson::open(lesson) {
                Ok(l) => self.load(l),
                Err(e) => {
                    self.close();
                    self.view.error = Some(e.to_string());
                    return;
                }
            }
        }
        self.view.step = *step;
        self.view.error = None;
    }

    /// Makes `l` the open lesson: its title and steps in the menu and on
    /// the card.
    fn load(&mut self, l: Lesson) {
        self.view.title = Some(l.title.clone());
        self.view.steps = l.steps.clone();
        self.lesson = Some(l);
    }

    /// Leaves the lesson; the menu keeps the lessons found.
    fn close(&mut self) {
        self.lesson = None;
        self.card_rect = None;
        self.view = LessonView {
            available: std::mem::take(&mut self.view.available),
            ..Default::default()
        };
    }

    /// Step `step` of the open lesson: what the sandbox must do to show it.
    fn go(&mut self, step: usize, first: bool) -> Vec<Request> {
        let Some(lesson) = &self.lesson else {
            return Vec::new();
        };
        let Some(s) = lesson.steps.get(step) else {
            return Vec::new();
        };
        let at = |what: String| format!("{} step {}: {what}", lesson.path.display(), step + 1);
        let path = lesson.scene_path();
        let edits: Vec<Edit> = Edit::from_set_pairs(&s.set);
        let loaded = SceneDoc::open(&path)
            .map_err(|e| e.to_string())
            .and_then(|(mut doc, _)| {
                let scene = doc.apply(&edits).map_err(|e| e.to_string())?;
                // the lesson's edits are the lesson's, not the user's: nothing
                // to save until the user changes something
                doc.modified = false;
                Ok((doc, scene))
            });
        let (doc, scene) = match loaded {
            Ok(v) => v,
            Err(e) => {
                self.view.error = Some(e);
                return Vec::new();
            }
        };
        self.view.step = step;
        let unknown = crate::ui::unknown_sections(s.open.iter().map(String::as_str));
        self.view.error = (!unknown.is_empty()).then(|| {
            at(format!(
                "no section {} to open (the sections: {})",
                unknown.join(", "),
                crate::ui::SECTION_NAMES
            ))
        });
        let mut asked = vec![
            Request::Install {
                doc,
                scene: Box::new(scene),
                path,
                another: first,
                context: Context::Lesson {
                    lesson: lesson.path.clone(),
                    step,
                },
            },
            // a step is shown running, however it was reached (the menu,
            // the card, a key, `--lesson`)
            Request::Play,
        ];
        asked.extend(
            s.open
                .iter()
                .filter(|o| !unknown.contains(o))
                .map(|o| Request::OpenSection(o.clone())),
        );
        // what its words name is brought into sight (scrolled to)
        asked.push(Request::InSight(s.quoted_labels()));
        if !s.compare.is_empty() {
            let specs: Result<Vec<_>, String> = s
                .compare
                .iter()
                .map(|c| crate::ui::compare_panel::VariantSpec::parse(c))
                .collect();
            match specs {
                Ok(v) => asked.push(Request::Compare(v)),
                Err(e) => self.view.error = Some(at(format!("compare: {e}"))),
            }
        }
        asked
    }
}

impl Acts for Lessons {
    type Action = LessonRequest;

    fn act(&mut self, action: LessonRequest, _: &Host) -> Vec<Request> {
        match action {
            LessonRequest::Close => {
                self.close();
                Vec::new()
            }
            LessonRequest::Open(path) => match Lesson::open(&path) {
                Ok(l) => {
                    self.load(l);
                    self.view.error = None;
                    self.go(0, true)
                }
                Err(e) => {
                    self.view.error = Some(e.to_string());
                    Vec::new()
                }
            },
            LessonRequest::Go(k) => self.go(k, false),
        }
    }
}

impl Feature for Lessons {
    fn place(&self) -> Place {
        Place::PanelTop
    }

    fn update(&mut self, _: &Host, _: bool) -> Vec<Request> {
        Vec::new()
    }

    /// The Lessons section of the side panel (the card is drawn over the
    /// 3D view by `card_ui`).
    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Action>) {
        lessons_menu_ui(ui, &self.view, out);
    }

    fn refused(&mut self, why: String) -> Option<String> {
        self.view.error = Some(why);
        None
    }

    /// Another scene or challenge opened: the lesson and its card go.
    fn scene_opened(&mut self) {
        if self.lesson.is_some() {
            self.close();
        }
    }
}
