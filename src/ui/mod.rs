//! egui panels of the sandbox (no wgpu calls here).
//!
//! `ViewState` is what the panels edit; the app reads it each frame to build
//! the picture. Panels are functions ending in `_ui`.

pub mod action;
pub mod banner;
pub mod canvas;
mod canvas_view;
pub mod challenge_panel;
pub mod compare_panel;
pub mod control_panel;
pub mod curve_points;
pub mod explore_panel;
pub mod fields;
pub mod file_browser;
pub mod firmware_export;
pub mod help;
pub mod ident_panel;
pub mod labels;
pub mod lesson_card;
pub mod motion_panel;
pub mod plots;
pub mod present;
pub mod resonance_view;
pub mod scene_panel;
pub mod shaper_panel;
pub mod stroke;
pub mod video_setup;
pub mod view3d;

use crate::frame::ColorBy;
use crate::render::CameraPreset;
use action::Action;
pub use action::CloseAnswer;
pub use banner::{NOTICE_FADE_S, Notice, banner_ui};
pub use canvas::{Canvas, Tool, canvas_ui};
pub use compare_panel::{ComparePanel, compare_ui};
pub use fields::{ModeRow, PoleMap, ScenePanel};
pub use help::{DOCS, START_HERE, help_ui};
pub use ident_panel::{IdentExperiment, IdentOutcome, IdentState, ident_ui};
pub use motion_panel::motion_ui;
pub use plots::{PlotData, PlotSample, plots_ui};
pub use scene_panel::{beam_ui, file_ui, hub_ui};
pub use shaper_panel::{AxisDesign, ShaperInfo, ShaperPanel, shaper_ui};

/// The colour of a warning (an amber that reads on the dark and the light theme).
pub const WARN_COLOR: egui::Color32 = egui::Color32::from_rgb(226, 150, 30);
/// The colour of an error.
pub const ERROR_COLOR: egui::Color32 = egui::Color32::from_rgb(230, 80, 70);
/// The colour of a success.
pub const OK_COLOR: egui::Color32 = egui::Color32::from_rgb(80, 180, 100);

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
    /// The identification panel.
    pub ident: IdentState,
    /// A challenge open: its panel replaces every other.
    pub challenge: Option<challenge_panel::ChallengeView>,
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
    /// The lessons menu and the open lesson's card.
    pub lesson: lesson_card::LessonView,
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
    /// The Explore panel: robustness maps, a click sets the true beam.
    pub explore: explore_panel::ExplorePanel,
    /// A message for the banner over the 3D view: a file not opened (a
    /// problem, kept until dismissed), a screenshot written (fades).
    pub notice: Option<Notice>,
    /// There is a scene change to take back.
    pub can_undo_scene: bool,
    /// The window was asked to close with unsaved edits: ask what to do.
    pub close_prompt: bool,
    /// Side-panel sections to open at the next frame (a lesson step's).
    pub open_once: Vec<String>,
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
            ident: IdentState::default(),
            challenge: None,
            plots: PlotData::new(),
            shaper: ShaperPanel::default(),
            presets: Vec::new(),
            scene_path: None,
            help_open: false,
            lesson: lesson_card::LessonView::default(),
            present: false,
            recording_frames: None,
            light_theme: false,
            scene: ScenePanel::default(),
            canvas: Canvas::default(),
            compare: ComparePanel::default(),
            explore: Default::default(),
            notice: None,
            can_undo_scene: false,
            close_prompt: false,
            open_once: Vec::new(),
        }
    }
}

/// The id under which `open_sections` keeps its requests in egui's memory.
fn sections_id() -> egui::Id {
    egui::Id::unique("beamlab open sections")
}

/// The side panel's sections, by the names `section` knows them by: beam,
/// hub, motion, shaper, compare, identify, lessons.
pub const SECTION_NAMES: &str = "beam, hub, motion, shaper, compare, identify, lessons";

/// Holds these sections of the side panel open (true) or shut (false) from
/// now on, whatever their default (`render --ui --open`: a picture of a
/// given panel). Unknown names are returned.
pub fn open_sections(ctx: &egui::Context, sections: &[(String, bool)]) -> Vec<String> {
    let unknown = unknown_sections(sections.iter().map(|(n, _)| n.as_str()));
    let map: std::collections::BTreeMap<String, bool> = sections.iter().cloned().collect();
    ctx.data_mut(|d| d.insert_temp(sections_id(), map));
    unknown
}

/// The id under which `open_sections_once` keeps its requests.
fn once_id() -> egui::Id {
    egui::Id::unique("beamlab sections to open once")
}

/// Opens these sections of the side panel at the next frame, leaving them
/// to the user after (a lesson step opens what its words point into).
/// Unknown names are returned.
pub fn open_sections_once(ctx: &egui::Context, names: &[String]) -> Vec<String> {
    let bad = unknown_sections(names.iter().map(String::as_str));
    ctx.data_mut(|d| {
        d.get_temp_mut_or_default::<std::collections::BTreeSet<String>>(once_id())
            .extend(names.iter().filter(|n| !bad.contains(n)).cloned())
    });
    bad
}

/// The names among `names` that are no section of the side panel
/// (`SECTION_NAMES`).
pub fn unknown_sections<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let known: Vec<&str> = SECTION_NAMES.split(", ").collect();
    names
        .filter(|n| !known.contains(n))
        .map(str::to_string)
        .collect()
}

/// A collapsing section of the side panel, `key` its name for
/// `open_sections` (held) and `open_sections_once` (opened this frame).
fn section(ui: &egui::Ui, title: &str, key: &str, default_open: bool) -> egui::CollapsingHeader {
    let held = ui.ctx().data(|d| {
        d.get_temp::<std::collections::BTreeMap<String, bool>>(sections_id())
            .and_then(|m| m.get(key).copied())
    });
    let once = ui.ctx().data_mut(|d| {
        d.get_temp_mut_or_default::<std::collections::BTreeSet<String>>(once_id())
            .remove(key)
    });
    egui::CollapsingHeader::new(title)
        .default_open(default_open)
        .open(held.or(once.then_some(true)))
}

/// The side panel's width (points): fixed, so that opening a section
/// never shifts the 3D view and the plots (a long section scrolls), and
/// wide enough for a sensitivity curve of 300 px.
pub const SIDE_PANEL_WIDTH: f32 = 392.0;

/// The smallest text the sandbox draws (points at scale 1): egui's "small"
/// style is 9, too small to read on a projector.
pub const SMALLEST_TEXT: f32 = 11.0;

/// The sandbox's text sizes on `ctx`: nothing under `SMALLEST_TEXT` (the
/// sandbox applies them to the context that draws it).
pub fn apply_style(ctx: &egui::Context) {
    ctx.all_styles_mut(|s| {
        for font in s.text_styles.values_mut() {
            font.size = font.size.max(SMALLEST_TEXT);
        }
    });
}

/// The left side panel: picture and run controls.
pub fn side_panel_ui(root: &mut egui::Ui, state: &mut ViewState, scene_name: &str) {
    egui::Panel::left("controls")
        .resizable(false)
        .exact_size(SIDE_PANEL_WIDTH)
        .show(root, |ui| {
            egui::ScrollArea::vertical()
                .auto_shrink([false, false])
                .show(ui, |ui| side_contents_ui(ui, state, scene_name));
        });
}

/// The question asked when the window is closed with unsaved edits.
pub fn close_prompt_ui(ctx: &egui::Context, state: &mut ViewState) {
    if !state.close_prompt {
        return;
    }
    egui::Window::new("Unsaved edits")
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.label(format!(
                "The scene has edits that are not saved. Save them to {} before quitting?",
                state.scene.file_path.trim()
            ));
            if let Some(m) = &state.scene.message {
                ui.label(m);
            }
            ui.horizontal(|ui| {
                if ui.button("Save and quit").clicked() {
                    state.ask(Action::Close(CloseAnswer::Save));
                }
                if ui.button("Quit without saving").clicked() {
                    state.ask(Action::Close(CloseAnswer::Discard));
                }
                if ui.button("Cancel").clicked() {
                    state.ask(Action::Close(CloseAnswer::Cancel));
                }
            });
        });
}

/// The side panel's contents (scrollable): the file and the lessons, the
/// warnings, then the shaper (beamlab's subject: its curve in sight at
/// start in an 800-point window), the run's and the picture's controls,
/// the beam, hub and motion, compare, identify, the status lines.
fn side_contents_ui(ui: &mut egui::Ui, state: &mut ViewState, scene_name: &str) {
    // a challenge shows its own panel and nothing of the beam
    if let Some(c) = &mut state.challenge {
        challenge_panel::challenge_ui(ui, c, &mut state.actions);
        return;
    }
    file_and_theme_ui(ui, state, scene_name);
    warnings_ui(ui, &state.warnings);
    ui.separator();
    shaper_ui(ui, &mut state.shaper, &mut state.actions);
    ui.separator();
    playback_ui(ui, state);
    ui.separator();
    picture_options_ui(ui, state);
    ui.separator();
    let out = &mut state.actions;
    beam_ui(ui, &mut state.scene, out);
    hub_ui(ui, &mut state.scene, out);
    motion_ui(ui, &mut state.scene, out, &mut state.canvas.open);
    compare_ui(ui, &mut state.compare, out);
    ident_ui(ui, &mut state.ident, out);
    ui.separator();
    for line in &state.status {
        ui.monospace(line);
    }
    ui.separator();
    ui.label("drag: orbit · right-drag: pan · wheel: zoom · Space: play/pause · Right/Left: step · -/=: speed · R: reset · F1: help");
}

/// The analysis's warnings, each on an amber line with its sign.
pub fn warnings_ui(ui: &mut egui::Ui, warnings: &[String]) {
    for w in warnings {
        ui.label(
            egui::RichText::new(format!("⚠ warning: {w}"))
                .color(WARN_COLOR)
                .strong(),
        );
    }
}

/// The scene's name, the lessons, the presets, the file controls, the theme
/// and help.
fn file_and_theme_ui(ui: &mut egui::Ui, state: &mut ViewState, scene_name: &str) {
    ui.horizontal(|ui| {
        ui.heading("beamlab");
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            if ui
                .button("help (F1)")
                .on_hover_text("Where to start, the lessons, the keys and the docs")
                .clicked()
            {
                state.help_open = !state.help_open;
            }
            ui.checkbox(&mut state.light_theme, "light theme");
        });
    });
    ui.label(scene_name);
    lesson_card::lessons_menu_ui(ui, &state.lesson, &mut state.actions);
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("preset")
            .selected_text("open…")
            .show_ui(ui, |ui| {
                for (name, path) in &state.presets {
                    if ui.selectable_label(false, name).clicked() {
                        state.actions.push(Action::Open(path.clone()));
                    }
                }
            });
        if ui
            .add_enabled(
                state.scene_path.is_some(),
                egui::Button::new("reset to preset"),
            )
            .clicked()
            && let Some(p) = state.scene_path.clone()
        {
            state.ask(Action::Open(p));
        }
    });
    file_ui(ui, &mut state.scene, &mut state.actions);
}

/// What the picture shows: a static mode shape, the exaggeration, the
/// colouring, the camera following the hub.
fn picture_options_ui(ui: &mut egui::Ui, state: &mut ViewState) {
    ui.checkbox(&mut state.static_shape, "static mode shape");
    ui.add_enabled(
        state.static_shape,
        egui::Slider::new(&mut state.tip_deflection_m, -0.15..=0.15)
            .text("tip deflection (m)")
            .max_decimals(3),
    );
    // the exact beam is drawn as it is: scaling its deflection would
    // stretch it (`frame::picture` draws it at 1×)
    let exact = state.scene.value("model.kind") == "exact";
    ui.add_enabled(
        !exact,
        egui::Slider::new(&mut state.exaggeration, 1.0..=50.0)
            .text(if exact {
                "exaggeration (exact: 1×)"
            } else {
                "exaggeration"
            })
            .logarithmic(true),
    );
    ui.horizontal(|ui| {
        ui.label("colour");
        ui.selectable_value(&mut state.color_by, ColorBy::Solid, "solid");
        ui.selectable_value(&mut state.color_by, ColorBy::Strain, "strain");
        ui.selectable_value(&mut state.color_by, ColorBy::Deflection, "deflection");
    });
    ui.checkbox(&mut state.follow_hub, "camera follows the hub");
}

/// Play and pause, reset, recording, tapping the tip, Explore, the speed,
/// and the camera's views.
fn playback_ui(ui: &mut egui::Ui, state: &mut ViewState) {
    ui.horizontal(|ui| {
        if ui
            .button(if state.playing { "Pause" } else { "Play" })
            .clicked()
        {
            state.playing = !state.playing;
        }
        if ui.button("Reset").clicked() {
            state.ask(Action::Reset);
        }

        // the window writes beamlab-recording-N.gif (F12: a screenshot)
        let record = match state.recording_frames {
            Some(n) => egui::Button::new(
                egui::RichText::new(format!("stop recording ({n} frames)"))
                    .color(egui::Color32::from_rgb(230, 80, 70)),
            ),
            None => egui::Button::new("Record GIF"),
        };
        if ui
            .add(record)
            .on_hover_text(
                "Records the window (panels and picture) to beamlab-recording-N.gif \
                 in the working directory; press again to stop",
            )
            .clicked()
        {
            state.ask(Action::Record);
        }
    });
    ui.horizontal(|ui| {
        if ui
            .button("Tap the tip")
            .on_hover_text(
                "Knocks the beam's tip now (an impulse of its mass × 0.25 m/s): \
                 shaping cannot stop this ringing, feedback can",
            )
            .clicked()
        {
            state.ask(Action::Tap);
        }
        if ui
            .button("Explore…")
            .on_hover_text(
                "Maps what each shaper leaves when the true beam's frequencies \
                 or payload are not the design's; click the map to run that beam",
            )
            .clicked()
        {
            state.explore.open = !state.explore.open;
        }
    });
    ui.add(
        egui::Slider::new(&mut state.speed, 1.0 / 128.0..=4.0)
            .text("speed")
            .logarithmic(true),
    );
    ui.horizontal(|ui| {
        for (name, p) in CameraPreset::ALL {
            if ui.button(name).clicked() {
                state.ask(Action::Camera(p));
            }
        }
    });
}
