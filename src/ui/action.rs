//! What the user asks of the sandbox: an [`Action`] each, from the side
//! panel's fields and buttons, the timeline, the lessons, the Explore panel
//! and the keyboard. The panels only ask: each pushes its actions on the
//! view state's queue (`ViewState::actions`, `ViewState::ask`), and the
//! sandbox's `apply_actions` applies them in one place, once per frame and
//! in the order asked. The two the window answers (a screenshot, a
//! recording) stay queued for it (`ViewState::take`).

use std::path::PathBuf;

use crate::render::CameraPreset;
use crate::scene::edit::Edit;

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
    /// Take back the last scene change (an edit, a scene opened or reset
    /// to its preset, a lesson's step): Ctrl+Z.
    UndoScene,
    /// Make the last undone scene change again: Ctrl+Shift+Z or Ctrl+Y.
    RedoScene,
    /// Change the scene by these edits, together (a field of the beam, hub
    /// or motion panel); a refusal is shown at the first edit's key.
    Edit(Vec<Edit>),
    /// Save the scene to this file (an existing other file is only
    /// replaced once the user said so).
    Save(PathBuf),
    /// The firmware export window's: open it, save its text.
    Export(ExportAction),
    /// Open a lesson, go to one of its steps, or leave it.
    Lesson(LessonRequest),
    /// The shaper panel's settings changed: redo its diagram and curves.
    ShaperEdited,
    /// Make the shaper panel's settings the scene's shaper.
    ApplyShaper,
    /// Simulate the true beam with its frequencies off the design's by this
    /// much (%), the shaper kept (the mistune slider).
    Mistune(f64),
    /// Open a measurement: a record (an archive's `run`, else its first),
    /// a firmware's spectrum, a clip or a folder of frames (the Identify
    /// panel's Open, a file dropped on the window). Its kind says which
    /// feature shows it: Identify, the resonance test or the video.
    OpenMeasured {
        /// The file or folder.
        path: PathBuf,
        /// The archive's run to read.
        run: Option<String>,
    },
    /// The Identify panel's: its experiment run, a mode used.
    Identify(IdentifyAction),
    /// The video panel's: its clip tracked, a mode used.
    Video(VideoAction),
    /// The resonance test's: its recommendation used.
    Resonance(ResonanceAction),
    /// The Live panel's: a source connected or let go, the plucks' f1 and
    /// ζ1 used, the record saved.
    Live(LiveAction),
    /// Challenge mode's: a challenge or exam file opened, an experiment
    /// run, the shaper handed in.
    Challenge(ChallengeAction),
    /// Make the path canvas's path the scene's motion: a drawn stroke or
    /// waypoints (m) of this motion kind; no points, and the hub holds.
    CommitPath {
        /// "drawn" or "path".
        kind: String,
        /// The points (m).
        points_m: Vec<[f64; 2]>,
    },
    /// The answer to "save the edits before quitting?".
    Close(CloseAnswer),
    /// The compare variants changed: restart them and redo the table.
    CompareChanged,
    /// The Explore window's: open it, a map's point picked, a shaper run.
    Explore(ExploreAction),
    /// The window writes this frame to a PNG (F12).
    Screenshot,
    /// The window starts or stops a GIF recording.
    Record,
}

/// What the lessons' controls ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum LessonRequest {
    /// Open this lesson file at its first step.
    Open(PathBuf),
    /// Go to this step (from 0).
    Go(usize),
    /// Leave the lesson (the scene stays).
    Close,
}

/// The answers to "save the edits before quitting?".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CloseAnswer {
    /// Save to the file field's path, then quit.
    Save,
    /// Quit without saving.
    Discard,
    /// Stay.
    Cancel,
}

/// What the Explore window asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum ExploreAction {
    /// Open the window, or close it.
    Toggle,
    /// A point of a map picked: make it the run's true beam (frequency
    /// error, tip mass kg).
    Pick([f64; 2]),
    /// "run it" on a shaper of the table: make it the scene's shaper.
    Use(String),
}

/// What challenge mode asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum ChallengeAction {
    /// Open this practice challenge or exam file (the sandbox's Open of a
    /// file that is one).
    Open(PathBuf),
    /// Run this experiment (tap, chirp, step) on the practice challenge's
    /// sealed beam, or identify the exam's record of this name.
    Experiment(String),
    /// Hand in the panel's shaper.
    Submit,
}

/// What the firmware export window asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum ExportAction {
    /// Open the window (it closes itself).
    Open,
    /// Write this text (the export as shown) to a file.
    Save {
        /// The file.
        path: PathBuf,
        /// What to write.
        text: String,
    },
}

/// What the Identify panel asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum IdentifyAction {
    /// Run the virtual experiment on the scene's beam.
    Run,
    /// Design the scene's shaper at this mode: f (Hz), ζ.
    Use(f64, f64),
}

/// What the video panel asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum VideoAction {
    /// Track the clip shown, and identify its track.
    Track,
    /// Design the scene's shaper at this mode of the track: f (Hz), ζ.
    Use(f64, f64),
}

/// What the Live panel asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum LiveAction {
    /// Connect to the panel's address.
    Connect,
    /// Let the source go (the record so far is kept).
    Disconnect,
    /// Design the scene's shaper at this mode: f (Hz), ζ (the plucks'
    /// mean).
    Use(f64, f64),
    /// Write what came in to this file.
    Save(std::path::PathBuf),
}

/// What the resonance test's panel asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum ResonanceAction {
    /// Make this shaper the scene's (the firmware fit's recommendation).
    UseShaper {
        /// beamlab's kind.
        kind: String,
        /// Its frequency (Hz).
        freq_hz: f64,
        /// Its damping ratio.
        damping_ratio: f64,
    },
}
