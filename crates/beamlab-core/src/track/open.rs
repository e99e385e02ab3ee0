//! Opening a clip or a folder of frames as a [`FrameSource`] (`images`
//! for PNG and JPEG files, `ffmpeg` for a video), and a first look at its
//! first frame for the sandbox.

use std::path::Path;

use super::error::TrackError;
use super::frame::Frame;
use super::source::{FrameSource, SourceInfo};

/// The video files read through ffmpeg, by extension.
pub const VIDEO_EXTENSIONS: [&str; 7] = ["mp4", "mov", "m4v", "mkv", "avi", "webm", "3gp"];

/// Opens a folder of PNG or JPEG frames, or a video file (through the
/// system's ffmpeg); `fps` is the capture rate where the user gives it.
pub fn open_source(path: &Path, fps: Option<f64>) -> Result<Box<dyn FrameSource>, TrackError> {
    if let Some(f) = fps
        && !(f.is_finite() && f > 0.0 && f <= 100_000.0)
    {
        return Err(crate::setting::BadSetting::new(
            "fps",
            f,
            "expected the camera's capture rate in frames per second, above 0",
        )
        .into());
    }
    let meta = std::fs::metadata(path)
        .map_err(|e| TrackError::Source(format!("{}: cannot read: {e}", path.display())))?;
    if meta.is_dir() {
        return Ok(Box::new(super::images::ImageFolder::open(path, fps)?));
    }
    Ok(Box::new(super::ffmpeg::Video::open(path, fps)?))
}

/// A first look at `path`: its first frame and what the source is, for
/// the sandbox to show before tracking. Where the capture rate is unknown,
/// the frame all the same, with the message that asks for the rate.
pub fn first_frame(
    path: &Path,
    fps: Option<f64>,
) -> Result<(Frame, SourceInfo, Option<String>), TrackError> {
    let (mut source, rate_note) = match open_source(path, fps) {
        Ok(s) => (s, None),
        // any rate will do to look at the first frame
        Err(TrackError::UnknownRate(why)) => (open_source(path, Some(30.0))?, Some(why)),
        Err(e) => return Err(e),
    };
    let info = source.info().clone();
    match source.next_frame() {
        Some(f) => Ok((f?.1, info, rate_note)),
        None => Err(TrackError::Source(format!(
            "{}: holds no frame",
            path.display()
        ))),
    }
}
