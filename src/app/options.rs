//! What the window is started with: the command line's options for it,
//! and what they ask of the sandbox once it is up.

use std::path::PathBuf;

/// Options of the window.
#[derive(Debug, Clone, Default)]
pub struct AppOptions {
    /// A challenge file to open in challenge mode once the window is up.
    pub challenge: Option<PathBuf>,
    /// Quit after this many frames.
    pub exit_after_frames: Option<u64>,
    /// Write the last frame to this PNG.
    pub screenshot: Option<PathBuf>,
    /// Window size in physical pixels.
    pub size: (u32, u32),
    /// The file the scene came from (for "reset to preset").
    pub scene_path: Option<PathBuf>,
    /// Samples per pixel of the 3D view; `None`: 4 on a GPU, 1 on a CPU rasterizer.
    pub msaa: Option<u32>,
    /// Start in presentation mode (full screen, large readouts).
    pub present: bool,
    /// Record the window to this GIF from the first frame (as Record GIF).
    pub record: Option<PathBuf>,
    /// Open this lesson at its first step.
    pub lesson: Option<PathBuf>,
    /// A user's library folders, listed in the menus beside the shipped scenes.
    pub library: Vec<PathBuf>,
    /// A live source to connect the Live panel to once the window is up.
    pub live: Option<String>,
}

impl AppOptions {
    /// What the options ask of the sandbox once the window is up: a
    /// challenge opened, a lesson at its first step, the Live panel
    /// connected.
    pub(crate) fn ask_at_start(
        &self,
        sandbox: &mut crate::app::sandbox::Sandbox,
        ctx: &egui::Context,
    ) {
        use crate::ui::action::{Action, LiveAction};
        if let Some(path) = self.challenge.clone() {
            sandbox.view.ask(Action::Open(path));
        }
        if let Some(name) = &self.lesson {
            // a shipped lesson by its number or name, as well as its path
            let path = crate::scene::library::lesson_named(name);
            sandbox
                .view
                .ask(Action::Lesson(crate::ui::lesson_card::LessonRequest::Open(
                    path,
                )));
        }
        if let Some(address) = &self.live {
            sandbox.features.live.panel.address = address.clone();
            crate::ui::open_sections_once(ctx, &["live".to_string()]);
            sandbox.view.ask(Action::Live(LiveAction::Connect));
        }
    }
}
