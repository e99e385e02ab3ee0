//! The window's Record GIF button: while it is on, the window hands a frame
//! (panels and picture, as F12 and `render --ui` draw them) to a writer
//! thread about `RECORD_FPS` times a second, and the thread encodes them
//! with the same `GifWriter` as the headless path. Each frame is shown in
//! the GIF for the time it was on screen, so the GIF keeps the run's pace;
//! a frame that comes while the writer is still busy is skipped, not queued
//! without bound.

use std::path::PathBuf;
use std::sync::mpsc::{SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;
use std::time::Instant;

use crate::gif::{GifError, GifWriter};

/// Frames a second the window records.
pub const RECORD_FPS: f64 = 15.0;

/// Frames waiting for the writer at most.
const QUEUE: usize = 8;

/// A recording in progress.
pub struct Recorder {
    tx: SyncSender<(image::RgbaImage, u32)>,
    worker: JoinHandle<Result<usize, GifError>>,
    path: PathBuf,
    last: Option<Instant>,
    /// Frames handed to the writer.
    pub frames: usize,
    /// Frames skipped because the writer was busy.
    pub skipped: usize,
}

impl Recorder {
    /// Starts writing a GIF at `path`.
    pub fn start(path: PathBuf) -> Result<Self, GifError> {
        let mut gif = GifWriter::create(&path, RECORD_FPS)?;
        let (tx, rx) = sync_channel::<(image::RgbaImage, u32)>(QUEUE);
        let worker = std::thread::spawn(move || {
            for (img, shown_ms) in rx {
                gif.push_shown_ms(&img, shown_ms)?;
            }
            Ok(gif.frames())
        });
        Ok(Self {
            tx,
            worker,
            path,
            last: None,
            frames: 0,
            skipped: 0,
        })
    }

    /// Whether the next frame is due (a frame every 1/`RECORD_FPS` s).
    pub fn due(&self, now: Instant) -> bool {
        self.last
            .is_none_or(|t| now.duration_since(t).as_secs_f64() >= 1.0 / RECORD_FPS)
    }

    /// Hands over a frame drawn at `now`; the one before is shown until then.
    pub fn push(&mut self, img: image::RgbaImage, now: Instant) {
        let shown_ms = self
            .last
            .map_or(1000.0 / RECORD_FPS, |t| {
                now.duration_since(t).as_secs_f64() * 1e3
            })
            .round() as u32;
        match self.tx.try_send((img, shown_ms)) {
            Ok(()) => {
                self.last = Some(now);
                self.frames += 1;
            }
            Err(TrySendError::Full(_)) => self.skipped += 1,
            // the writer stopped on an error: `finish` says which
            Err(TrySendError::Disconnected(_)) => {}
        }
    }

    /// Stops and waits for the file: its path and frame count.
    pub fn finish(self) -> Result<(PathBuf, usize), GifError> {
        drop(self.tx);
        let frames = self.worker.join().unwrap_or_else(|_| {
            Err(GifError {
                path: self.path.display().to_string(),
                reason: "the GIF writer panicked".into(),
            })
        })?;
        Ok((self.path, frames))
    }
}
