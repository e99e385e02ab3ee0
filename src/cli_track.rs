//! The command line's tracking flags: `track`'s arguments, and the video
//! flags `identify` shares with it when it is handed a clip or a folder of
//! frames.

use std::path::PathBuf;

use clap::Args;

/// How to track a clip: what `track` and `identify VIDEO` both take.
#[derive(Args, Debug, Clone, Default)]
#[command(next_help_heading = "Video")]
pub(crate) struct VideoArgs {
    /// Video: how many markers to track, the strongest [default: every
    /// marker found, up to 8].
    #[arg(long, value_name = "N")]
    pub(crate) points: Option<usize>,
    /// Video: look for markers only in this region of the frame (px:
    /// left, top, width, height).
    #[arg(long, value_name = "X,Y,W,H")]
    pub(crate) roi: Option<String>,
    /// Video: what the markers are: auto (coloured stickers, else bright or
    /// dark dots, else the tip of a thin dark beam), bright, dark, tip, a
    /// colour (red, green, blue, yellow, orange, magenta, cyan) or #rrggbb.
    #[arg(long, default_value = "auto", value_name = "KIND")]
    pub(crate) marker: String,
    /// Video: track the markers nearest these points of the first frame
    /// (px), one flag each, instead of every marker found.
    #[arg(long, value_name = "X,Y")]
    pub(crate) pick: Vec<String>,
    /// Video: millimetres per pixel in the plane of the beam.
    #[arg(long, value_name = "MM_PER_PX", conflicts_with = "calibrate")]
    pub(crate) scale: Option<f64>,
    /// Video: a known length in the frame: two points (px) and the
    /// distance between them (mm), as a ruler's marks.
    #[arg(long, value_name = "X1,Y1,X2,Y2,MM")]
    pub(crate) calibrate: Option<String>,
    /// Video: the capture rate (frames per real second) [default: the
    /// clip's slow-motion capture rate from its metadata, the frames'
    /// times in their names, or a high-speed clip's own rate].
    #[arg(long, value_name = "F")]
    pub(crate) fps: Option<f64>,
    /// Video: which marker is on the clamp or hub (1 is the first in the
    /// report), or none [default: auto, the marker at an end of the line
    /// that barely moves or only sways with the camera].
    #[arg(long, default_value = "auto", value_name = "K")]
    pub(crate) hub: String,
}

/// `beamlab track` arguments.
#[derive(Args, Debug)]
pub(crate) struct TrackArgs {
    /// A video (MP4, MOV, … read through the system's ffmpeg) or a folder
    /// of PNG or JPEG frames.
    pub(crate) input: PathBuf,
    /// How to track it.
    #[command(flatten)]
    pub(crate) video: VideoArgs,
    /// Write the track as CSV: t, the tip's deflection, the hub, each
    /// marker's x, y and confidence (a lost sample left empty).
    #[arg(long, value_name = "OUT")]
    pub(crate) csv: Option<PathBuf>,
    /// Draw the first frame with the markers and the tip's path, and the
    /// track over time (PNG or SVG by the extension).
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
}
