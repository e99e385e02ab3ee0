//! The video feature, as one unit (`app::feature`): a clip (or a folder of
//! frames) opened to its first frame, tracked on a thread of its own
//! (`app::video`) with the progress its panel shows, its track identified
//! as `beamlab identify VIDEO` identifies it, and "Use f1, ζ1" for the
//! scene's shaper.

use super::feature::{Acts, Feature, Host, Opened, Place, Request};
use super::identify_feature::{shaper_not_changed, use_mode};
use super::video::{VideoJob, identify_track, start};
use crate::ui::action::{Action, VideoAction};
use crate::ui::video_setup::VideoPanel;

/// The video feature: its panel's state, and the clip being tracked.
#[derive(Default)]
pub struct Video {
    /// The panel's state: the clip, its setup, what its track gave.
    pub panel: VideoPanel,
    /// The clip being tracked, while it is.
    job: Option<VideoJob>,
}

impl Acts for Video {
    type Action = VideoAction;

    fn act(&mut self, action: VideoAction, host: &Host) -> Vec<Request> {
        match action {
            VideoAction::Track => {
                self.track(host.ctx);
                Vec::new()
            }
            VideoAction::Use(f, z) => vec![use_mode(host, f, z)],
        }
    }
}

impl Feature for Video {
    fn place(&self) -> Place {
        Place::Panel
    }

    fn update(&mut self, _: &Host, block: bool) -> Vec<Request> {
        self.poll();
        if block {
            self.finish();
        }
        Vec::new()
    }

    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Action>) {
        crate::ui::video_setup::video_panel_ui(ui, &mut self.panel, out);
    }

    /// Said beside the button, not in the status line.
    fn done(&mut self, said: String) -> Option<String> {
        self.panel.applied = Some(said);
        None
    }

    fn refused(&mut self, why: String) -> Option<String> {
        Some(shaper_not_changed(&why))
    }

    /// The clip and its track go.
    fn scene_opened(&mut self) {
        self.panel = VideoPanel::default();
        self.job = None;
    }

    /// A clip opened is shown at its first frame; anything else, and the
    /// last clip goes.
    fn measured_opened(&mut self, opened: &Opened) -> Vec<Request> {
        self.scene_opened();
        match opened {
            Opened::Clip { setup: Ok(v), .. } => {
                self.panel.setup = Some((**v).clone());
                vec![Request::OpenSection("video".into())]
            }
            _ => Vec::new(),
        }
    }
}

impl Video {
    /// Starts tracking the clip the panel shows.
    fn track(&mut self, ctx: &egui::Context) {
        if self.job.is_some() {
            return;
        }
        if let Some(v) = &mut self.panel.setup {
            let ctx = ctx.clone();
            self.job = Some(start(v, Box::new(move || ctx.request_repaint())));
            v.progress = Some((0, None));
            self.panel.outcome = None;
            self.panel.applied = None;
        }
    }

    /// Waits for the tracking to finish (a headless capture, a test).
    pub fn finish(&mut self) {
        while self.job.is_some() {
            std::thread::sleep(std::time::Duration::from_millis(5));
            self.poll();
        }
    }

    /// The tracking's progress into the panel, and its outcome when done.
    fn poll(&mut self) {
        let Some(job) = &self.job else {
            return;
        };
        let p = &mut self.panel;
        let Some(v) = &mut p.setup else {
            self.job = None;
            return;
        };
        v.progress = Some(job.progress());
        if let Some(result) = job.poll() {
            self.job = None;
            v.progress = None;
            match result {
                Ok(track) => p.outcome = Some(identify_track(track)),
                Err(e) => v.error = Some(e),
            }
        }
    }
}
