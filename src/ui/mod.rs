//! egui panels of the sandbox (no wgpu calls here).
//!
//! `ViewState` is what the panels edit; the app reads it each frame to build
//! the picture. Panels are functions ending in `_ui`.

pub mod action;
pub mod banner;
mod banner_room;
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
pub mod live_panel;
pub mod motion_panel;
mod notice;
pub mod plots;
pub mod present;
pub mod resonance_view;
pub mod scene_panel;
mod sections;
pub mod shaper_panel;
pub mod stroke;
mod style;
pub mod video_setup;
pub mod view3d;
mod view_state;

use crate::frame::ColorBy;
use crate::render::CameraPreset;
use action::Action;
pub use action::CloseAnswer;
pub use banner::banner_ui;
pub use canvas::{Canvas, Tool, canvas_ui};
pub use compare_panel::{ComparePanel, compare_ui};
pub use fields::{ModeRow, PoleMap, ScenePanel};
pub use help::{DOCS, START_HERE, help_ui};
pub use ident_panel::{IdentExperiment, IdentOutcome, IdentState, ident_ui};
pub use motion_panel::motion_ui;
pub use notice::{NOTICE_FADE_S, Notice};
pub use plots::{PlotData, PlotSample, plots_ui};
pub use scene_panel::{beam_ui, file_ui, hub_ui};
pub use sections::{
    SECTION_NAMES, in_sight_once, open_sections, open_sections_once, unknown_sections,
};
pub use shaper_panel::{AxisDesign, ShaperInfo, ShaperPanel, shaper_ui};
pub use style::{ERROR_COLOR, OK_COLOR, SIDE_PANEL_WIDTH, SMALLEST_TEXT, WARN_COLOR, apply_style};
pub use view_state::ViewState;

/// The left side panel: picture and run controls.
/// The app's features draw their sections where `features` is called,
/// after compare and before the status lines.
pub fn side_panel_ui(
    root: &mut egui::Ui,
    state: &mut ViewState,
    scene_name: &str,
    features: &mut dyn FnMut(Place, &mut egui::Ui, &mut Vec<Action>),
) {
    side_panel_alone_ui(root, &mut |ui| {
        side_contents_ui(ui, state, scene_name, features)
    });
}

/// The side panel (scrollable) holding only what `contents` draws (a
/// challenge's panel, in place of the scene's).
pub fn side_panel_alone_ui(root: &mut egui::Ui, contents: &mut dyn FnMut(&mut egui::Ui)) {
    egui::Panel::left("controls")
        .resizable(false)
        .exact_size(SIDE_PANEL_WIDTH)
        .show(root, |ui| {
            egui::ScrollArea::vertical()
                .auto_shrink([false, false])
                .show(ui, |ui| contents(ui));
        });
}

/// Where a feature's panel is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// A section of the side panel, under the scene's name (the lessons).
    PanelTop,
    /// A section of the side panel, after the scene's own (Identify).
    Panel,
    /// A window of its own (Explore, the export), not in presentation
    /// mode nor in a challenge.
    Window,
    /// The whole side panel while it is open, alone (a challenge): the
    /// sandbox draws it in place of every other.
    WholePanel,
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
fn side_contents_ui(
    ui: &mut egui::Ui,
    state: &mut ViewState,
    scene_name: &str,
    features: &mut dyn FnMut(Place, &mut egui::Ui, &mut Vec<Action>),
) {
    file_and_theme_ui(ui, state, scene_name, features);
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
    features(Place::Panel, ui, out);
    ui.separator();
    for line in &state.status {
        ui.monospace(line);
    }
    ui.separator();
    ui.label("drag: orbit · right-drag: pan · wheel: zoom · Ctrl+drag a tip: pluck · Space: play/pause · Right/Left: step · -/=: speed · R: reset · F1: help");
}

/// The tap button's label, as lessons quote it.
const TAP_LABEL: &str = "Tap the tip";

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
fn file_and_theme_ui(
    ui: &mut egui::Ui,
    state: &mut ViewState,
    scene_name: &str,
    features: &mut dyn FnMut(Place, &mut egui::Ui, &mut Vec<Action>),
) {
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
    features(Place::PanelTop, ui, &mut state.actions);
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
        undo_redo_ui(ui, state);
    });
    file_ui(ui, &mut state.scene, &mut state.actions);
}

/// Undo and redo of every scene change: an edit, a shaper, a preset
/// reset, a lesson's step (Ctrl+Z, Ctrl+Shift+Z).
fn undo_redo_ui(ui: &mut egui::Ui, state: &mut ViewState) {
    if ui
        .add_enabled(state.can_undo_scene, egui::Button::new("undo"))
        .on_hover_text(
            "Takes back the last change: an edit, a shaper, a preset reset, a lesson's step (Ctrl+Z)",
        )
        .clicked()
    {
        state.ask(Action::UndoScene);
    }
    if ui
        .add_enabled(state.can_redo_scene, egui::Button::new("redo"))
        .on_hover_text("Makes the last undone change again (Ctrl+Shift+Z)")
        .clicked()
    {
        state.ask(Action::RedoScene);
    }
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
    ui.horizontal(|ui| {
        ui.checkbox(&mut state.follow_hub, "camera follows the hub");
        ui.checkbox(&mut state.show_frame_rate, "frame rate (F3)")
            .on_hover_text("The window's measured frames per second, over the 3D view");
    });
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
        let tap = ui.button(TAP_LABEL).on_hover_text(
            "Knocks the beam's tip now (an impulse of its mass × 0.25 m/s): \
             shaping cannot stop this ringing, feedback can",
        );
        sections::keep_in_sight(ui, &tap, TAP_LABEL);
        if tap.clicked() {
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
            state.ask(Action::Explore(action::ExploreAction::Toggle));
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
