//! What a feature of the sandbox is, so that each lives in one module: its
//! state (the panel's and any work on a thread), the actions its panel
//! asks for (one enum, one `ui::action::Action` variant that carries it),
//! its panel, and what it asks of the sandbox in return (`Request`), which
//! the sandbox fulfils in one place. A feature sees the scene through a
//! `Host` and never reaches into the sandbox's fields, so adding one is its
//! own module, its field and entry in `app::features`, and its line in
//! `apply_actions`; CODE_STYLE.md says how.

pub(crate) use super::measured::Opened;
use crate::scene::Scene;
use crate::scene::edit::{Edit, SceneDoc};
pub(crate) use crate::ui::Place;
use crate::ui::action::Action;

/// What a feature sees of the sandbox it lives in: the scene's document
/// (its text), the resolved scene, and egui's context for a worker thread
/// to ask for a repaint when its answer is in.
pub(crate) struct Host<'a> {
    /// The scene's document, as the user's text.
    pub doc: &'a SceneDoc,
    /// The resolved scene.
    pub scene: &'a Scene,
    /// The scene's analysis: its modes, and the shaper in use as designed
    /// (its design points and impulses).
    /// (Shared: one per valid edit, so a feature can tell a new one.)
    pub analysis: &'a std::sync::Arc<crate::sim::Analysis>,
    /// egui's context (`request_repaint` from a worker thread).
    pub ctx: &'a egui::Context,
}

impl<'a> Host<'a> {
    /// What a feature sees of the sandbox: the session's scene text and
    /// resolved scene, and egui's context (the sandbox's fields themselves,
    /// so that a feature, another of its fields, can be borrowed beside
    /// them).
    pub(crate) fn of(session: &'a crate::app::session::Session, ctx: &'a egui::Context) -> Self {
        Self {
            doc: session.doc(),
            scene: session.scene(),
            analysis: session.analysis(),
            ctx,
        }
    }
}

/// What a feature asks the sandbox to do.
#[derive(Debug, Clone)]
pub(crate) enum Request {
    /// Apply these scene edits as one undoable step; on success say
    /// `said` in the status line, on a refusal hand it back to the feature
    /// (`Feature::refused`) for its panel to show.
    Edits {
        /// The edits.
        edits: Vec<Edit>,
        /// What is said once they are applied (`Feature::done` says
        /// where).
        said: String,
    },
    /// Open this side-panel section at the next frame (one of
    /// `ui::SECTION_NAMES`).
    OpenSection(String),
    /// Bring the side panel's controls of these labels into sight at the
    /// next frame (scrolled to), those that are drawn (a lesson step's
    /// quoted labels).
    InSight(Vec<String>),
    /// Write `text` to the file `path`, and say where, or why not.
    WriteText {
        /// The file.
        path: std::path::PathBuf,
        /// Its text.
        text: String,
    },
    /// Make `scene` (the text of `doc`, read from `path`) the sandbox's
    /// scene: a fresh run, camera and panels, the undo history cleared.
    /// When `another` (not a lesson's next step), every other feature is
    /// told that another scene opened (`Feature::scene_opened`); the one
    /// that asked is not.
    Install {
        /// The scene's text.
        doc: SceneDoc,
        /// The scene it resolves to.
        scene: Box<Scene>,
        /// The file it came from (what "reset to preset" opens again).
        path: std::path::PathBuf,
        /// Another scene, not a step of the one shown.
        another: bool,
        /// Where it stands: a lesson's step, a sealed beam (kept for undo
        /// as such, or never).
        context: crate::app::session::Context,
    },
    /// Play the run (a lesson step is shown running).
    Play,
    /// Show these compare variants beside the scene's run.
    Compare(Vec<crate::ui::compare_panel::VariantSpec>),
    /// Say this problem in the banner over the 3D view (kept until
    /// dismissed).
    Problem(String),
}

/// A feature of the sandbox: what the sandbox does with every feature
/// alike, each frame and when a request of its was fulfilled. (Object
/// safe: the sandbox holds its features as one list, `Features::all`.)
pub(crate) trait Feature: std::any::Any {
    /// Where its panel is drawn.
    fn place(&self) -> Place;

    /// The frame's work, before the panels are drawn: a worker's answer
    /// taken, work started where the scene changed (waited for when
    /// `block`, as a headless capture needs).
    fn update(&mut self, host: &Host, block: bool) -> Vec<Request>;

    /// Its panel, asking for actions in `out`.
    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Action>);

    /// Its edits were applied: `said` is said in its panel, or returned
    /// for the status line.
    fn done(&mut self, said: String) -> Option<String> {
        Some(said)
    }

    /// Its edits were refused: `why` is said in its panel, or returned for
    /// the banner over the 3D view.
    fn refused(&mut self, why: String) -> Option<String>;

    /// Another scene, lesson or challenge was opened (not a lesson's next
    /// step, nor one this feature asked for): what it showed of the last
    /// one goes.
    fn scene_opened(&mut self) {}

    /// A measurement was opened (`Action::OpenMeasured`): the feature
    /// shows what of it is its own, and forgets what it showed of the last
    /// one; it asks for its section to open.
    fn measured_opened(&mut self, _opened: &Opened) -> Vec<Request> {
        Vec::new()
    }
}

/// A feature's own actions: one enum, carried by one `ui::action::Action`
/// variant, handed to it by the sandbox's `act_on`.
pub(crate) trait Acts: Feature {
    /// The actions its panel asks for.
    type Action;

    /// Handles one of its actions.
    fn act(&mut self, action: Self::Action, host: &Host) -> Vec<Request>;
}
