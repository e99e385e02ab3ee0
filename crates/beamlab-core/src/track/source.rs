//! What a source of frames is: a [`FrameSource`] yields each frame with
//! its time, decoded ahead on its own thread through a short queue (a few
//! frames in memory, never the clip); `open` makes one of a folder of
//! images or a video file.

use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

use super::error::TrackError;
use super::frame::Frame;

/// What a source is.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SourceInfo {
    /// The family ("H.264 video", "PNG frames").
    pub format: String,
    /// Frame width (px).
    pub width: usize,
    /// Frame height (px).
    pub height: usize,
    /// Frames, where known before reading them.
    pub frames: Option<usize>,
    /// The capture rate (frames per real second).
    pub fps: f64,
    /// Where the rate and the times come from.
    pub timing: String,
    /// Frames the camera dropped, as the timestamps show them.
    pub dropped: Option<String>,
}

/// A stream of timed frames.
pub trait FrameSource: Send {
    /// What the source is.
    fn info(&self) -> &SourceInfo;
    /// The next frame and its time (s, real time from the first frame), or
    /// `None` at the end.
    fn next_frame(&mut self) -> Option<Result<(f64, Frame), TrackError>>;
    /// Hands a frame's pixels back for the decoder to fill again (a 1080p
    /// frame is 6 MB: new memory for each costs more than decoding it).
    fn recycle(&mut self, _frame: Frame) {}
}

/// A decoding thread's end of the queue: frames in order, or the error
/// that stopped it.
pub(super) type Feed = SyncSender<Result<(f64, Frame), TrackError>>;

/// A queue of `depth` decoded frames, filled by `decode` on its own
/// thread; the receiver yields them in order.
pub(super) fn decode_ahead(
    depth: usize,
    decode: impl FnOnce(Feed) + Send + 'static,
) -> Receiver<Result<(f64, Frame), TrackError>> {
    let (tx, rx) = sync_channel(depth);
    std::thread::spawn(move || decode(tx));
    rx
}

/// The frames dropped, as a list of times where the step between frames
/// is over 1.5 times the median's, said in words; `None` if none.
pub(super) fn dropped_frames(times: &[f64]) -> Option<String> {
    if times.len() < 3 {
        return None;
    }
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = steps.clone();
    sorted.sort_by(f64::total_cmp);
    let step = sorted[sorted.len() / 2];
    if step.is_nan() || step <= 0.0 {
        return None;
    }
    let (mut count, mut at) = (0usize, Vec::new());
    for (i, s) in steps.drain(..).enumerate() {
        if s > 1.5 * step {
            count += ((s / step).round() as usize).saturating_sub(1).max(1);
            at.push(times[i] - times[0]);
        }
    }
    (count > 0).then(|| {
        let shown: Vec<String> = at.iter().take(6).map(|t| format!("{t:.3} s")).collect();
        format!(
            "{count} frame{} dropped by the camera (the timestamps skip after {}{}); the record is resampled across them",
            if count == 1 { "" } else { "s" },
            shown.join(", "),
            if at.len() > 6 { ", …" } else { "" }
        )
    })
}
