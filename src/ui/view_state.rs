//! `ViewState`: what the panels edit and the sandbox reads each frame to
//! build the picture, with the queue of actions the panels ask for.

use super::action::Action;
use super::canvas::Canvas;
use super::compare_panel::ComparePanel;
use super::fields::ScenePanel;
use super::notice::Notice;
use super::plots::PlotData;
use super::shaper_panel::ShaperPanel;
use crate::frame::ColorBy;

/// What the side panel controls.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewState {
    /// Show the static first-mode shape instead of the simulated run.
    pub static_shape: bool,
    /// Static tip deflection (m).
    pub tip_deflection_m: f64,
    /// Deflection scale in the picture.
    pub exaggeration: f64,
    /// Simulation running.
    pub playing: bool,
    /// Playback speed (1 = real time).
    pub speed: f64,
    /// What the controls asked for, in order, until applied
    /// (`action::Action`; the sandbox's `apply_actions`).
    pub actions: Vec<Action>,
    /// Status lines shown under the controls (frequencies, time, errors).
    pub status: Vec<String>,
    /// An error to show in red.
    pub error: Option<String>,
    /// What the scene's analysis warns of (an unstable loop, a mode past
    /// the model's range...): shown at the top of the side panel and over
    /// the 3D view.
    pub warnings: Vec<String>,
    /// What colours the beam.
    pub color_by: ColorBy,
    /// Keep the camera on the hub.
    pub follow_hub: bool,
    /// Show the window's measured frame rate over the 3D view (F3).
    pub show_frame_rate: bool,
    /// What the plots show.
    pub plots: PlotData,
    /// The shaper panel.
    pub shaper: ShaperPanel,
    /// The scene presets offered in the menu: (name, path).
    pub presets: Vec<(String, std::path::PathBuf)>,
    /// The file the current scene came from, if any.
    pub scene_path: Option<std::path::PathBuf>,
    /// The help overlay (F1) is shown.
    pub help_open: bool,
    /// Presentation mode: panels hidden, large readouts (F11, `--present`).
    pub present: bool,
    /// Frames in the recording under way (none when not recording), set by the window.
    pub recording_frames: Option<usize>,
    /// Light theme instead of dark.
    pub light_theme: bool,
    /// The beam, hub and motion panels and the file controls.
    pub scene: ScenePanel,
    /// The path canvas.
    pub canvas: Canvas,
    /// The compare panel.
    pub compare: ComparePanel,
    /// A message for the banner over the 3D view: a file not opened (a
    /// problem, kept until dismissed), a screenshot written (fades).
    pub notice: Option<Notice>,
    /// There is a scene change to take back.
    pub can_undo_scene: bool,
    /// There is an undone scene change to make again.
    pub can_redo_scene: bool,
    /// The window was asked to close with unsaved edits: ask what to do.
    pub close_prompt: bool,
    /// Side-panel sections to open at the next frame (a lesson step's).
    pub open_once: Vec<String>,
    /// Labels of controls to bring into sight at the next frame (a lesson
    /// step's quoted ones).
    pub in_sight_once: Vec<String>,
}

impl ViewState {
    /// Queues `action` for the sandbox (or the window) to apply.
    pub fn ask(&mut self, action: Action) {
        self.actions.push(action);
    }

    /// Takes the queued actions that `which` picks, saying whether there
    /// was one (the window takes its own this way).
    pub fn take(&mut self, which: impl Fn(&Action) -> bool) -> bool {
        let before = self.actions.len();
        self.actions.retain(|a| !which(a));
        self.actions.len() != before
    }

    /// Initial state for a beam of `length_m`.
    pub fn new(exaggeration: f64) -> Self {
        Self {
            static_shape: false,
            tip_deflection_m: 0.05,
            exaggeration,
            playing: true,
            speed: 1.0,
            actions: Vec::new(),
            status: Vec::new(),
            error: None,
            warnings: Vec::new(),
            color_by: ColorBy::Solid,
            follow_hub: false,
            show_frame_rate: false,
            plots: PlotData::new(),
            shaper: ShaperPanel::default(),
            presets: Vec::new(),
            scene_path: None,
            help_open: false,
            present: false,
            recording_frames: None,
            light_theme: false,
            scene: ScenePanel::default(),
            canvas: Canvas::default(),
            compare: ComparePanel::default(),
            notice: None,
            can_undo_scene: false,
            can_redo_scene: false,
            close_prompt: false,
            open_once: Vec::new(),
            in_sight_once: Vec::new(),
        }
    }
}
