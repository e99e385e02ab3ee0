//! The sandbox's video work for the Identify panel: a clip opened to its
//! first frame, tracked on a thread while the panel shows the progress,
//! and its track identified when it is done.

use super::Sandbox;
use crate::app::video::{identify_track, open_video, start};
use crate::ui::IdentOutcome;

impl Sandbox {
    /// Opens a clip or a folder of frames in the Identify panel: its first
    /// frame, to pick markers and draw the calibration on.
    pub(super) fn open_video(&mut self, path: &std::path::Path) {
        let ident = &mut self.view.ident;
        ident.applied = None;
        ident.confirm_use = None;
        ident.runs.clear();
        ident.run = None;
        ident.record_path = path.display().to_string();
        self.video_job = None;
        match open_video(&self.ctx, path) {
            Ok(v) => {
                ident.video = Some(v);
                ident.outcome = None;
            }
            Err(e) => {
                ident.video = None;
                ident.outcome = Some(IdentOutcome {
                    source: path.display().to_string(),
                    error: Some(e),
                    ..Default::default()
                });
            }
        }
        self.view.open_once.push("identify".into());
    }

    /// Starts tracking the clip the panel shows.
    pub(super) fn track_video(&mut self) {
        if self.video_job.is_some() {
            return;
        }
        if let Some(v) = &mut self.view.ident.video {
            self.video_job = Some(start(v, super::repaint_with(&self.ctx)()));
            v.progress = Some((0, None));
            self.view.ident.outcome = None;
        }
    }

    /// The tracking's progress into the panel, and its outcome when done.
    pub(super) fn poll_video(&mut self) {
        let Some(job) = &self.video_job else {
            return;
        };
        let ident = &mut self.view.ident;
        let Some(v) = &mut ident.video else {
            self.video_job = None;
            return;
        };
        v.progress = Some(job.progress());
        if let Some(result) = job.poll() {
            self.video_job = None;
            v.progress = None;
            match result {
                Ok(track) => ident.outcome = Some(identify_track(track)),
                Err(e) => v.error = Some(e),
            }
        }
    }

    /// Waits for the tracking to finish (a headless capture, a test).
    pub fn finish_video(&mut self) {
        while self.video_job.is_some() {
            std::thread::sleep(std::time::Duration::from_millis(5));
            self.poll_video();
        }
    }
}
