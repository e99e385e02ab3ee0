//! A measurement opened from a file: a record (a phone's, a logger's, a
//! printer's, an archive's run), a firmware's spectrum, a clip or a folder
//! of frames, its kind sniffed once (`workflow::input::kind_of`) and read
//! once, then handed to every feature (`Feature::measured_opened`): the
//! Identify panel takes the record's identification, the resonance test
//! its spectra, the video panel the clip's first frame.

use std::path::{Path, PathBuf};

use super::identify::{RecordOpened, run_record};
use crate::ui::video_setup::VideoSetup;
use crate::workflow::input::{InputKind, kind_of};

/// What opening a measurement gave.
#[derive(Debug, Clone)]
pub enum Opened {
    /// A record, read and identified (or said to be a resonance test).
    Record {
        /// The file.
        path: PathBuf,
        /// The archive's run shown (its first, unless one was asked for).
        run: Option<String>,
        /// What it gave each panel.
        record: Box<RecordOpened>,
    },
    /// A clip or a folder of frames, opened at its first frame to pick
    /// markers and draw the calibration on (or why it would not open).
    Clip {
        /// The clip or folder.
        path: PathBuf,
        /// Its first frame with the markers found, or the error.
        setup: Result<Box<VideoSetup>, String>,
    },
}

impl Opened {
    /// The file or folder opened.
    pub fn path(&self) -> &Path {
        match self {
            Self::Record { path, .. } | Self::Clip { path, .. } => path,
        }
    }
}

/// Opens the measurement at `path` (the archive's `run`, else its first);
/// a clip's first frame becomes a texture of `ctx`, its markers taken as
/// `marker_span_mm` apart until the user says otherwise.
pub fn open_measured(
    ctx: &egui::Context,
    path: &Path,
    run: Option<&str>,
    marker_span_mm: f64,
) -> Opened {
    if matches!(kind_of(path), InputKind::Video | InputKind::Frames) {
        return Opened::Clip {
            path: path.to_path_buf(),
            setup: super::video::open_video(ctx, path, marker_span_mm).map(Box::new),
        };
    }
    let record = run_record(path, run);
    let run = run
        .map(str::to_string)
        .or_else(|| record.runs.first().cloned());
    Opened::Record {
        path: path.to_path_buf(),
        run,
        record: Box::new(record),
    }
}
