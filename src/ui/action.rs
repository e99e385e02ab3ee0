//! What the user asks of the sandbox through its own controls (the side
//! panel's buttons, the timeline, the keyboard): an [`Action`] each, queued
//! on the view state (`ViewState::ask`) and applied in one place, the
//! sandbox's `apply_actions`, once per frame and in the order asked. The two
//! the window answers (a screenshot, a recording) stay queued for it
//! (`ViewState::take`).

use std::path::PathBuf;

use crate::render::CameraPreset;

/// One request from the controls.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Look from a named viewpoint.
    Camera(CameraPreset),
    /// Restart the run.
    Reset,
    /// Knock the beam's tip ("tap the tip").
    Tap,
    /// Show the run at this time (s), paused: the timeline was scrubbed.
    Seek(f64),
    /// Open this scene file (the current one again: reset to preset).
    Open(PathBuf),
    /// Take back the last scene change.
    UndoScene,
    /// The window writes this frame to a PNG (F12).
    Screenshot,
    /// The window starts or stops a GIF recording.
    Record,
}
