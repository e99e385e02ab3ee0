//! The Identify feature, as one unit (`app::feature`): the panel's state,
//! the clip being tracked on a thread, and what its actions do: a virtual
//! experiment on the scene's beam, a record or clip opened (and
//! identified, `app::identify`, or tracked, `app::video`), and "Use f1,
//! ζ1", which asks the sandbox to design the scene's shaper at the mode.

use std::path::Path;

use super::feature::{Acts, Feature, Host, Place, Request};
use super::identify::{run_ident, run_record};
use super::video::{VideoJob, identify_track, open_video, start};
use crate::scene::edit::Edit;
use crate::ui::action::Action;
use crate::ui::action::IdentifyAction;
use crate::ui::{IdentOutcome, IdentState};
use crate::workflow::input::{InputKind, kind_of};

/// The Identify feature: what its panel shows and the user set, and the
/// clip being tracked.
#[derive(Default)]
pub struct Identify {
    /// The panel's state: the experiment, the record or clip, the outcome.
    pub state: IdentState,
    /// The clip being tracked, while it is.
    video_job: Option<VideoJob>,
}

impl Acts for Identify {
    type Action = IdentifyAction;

    fn act(&mut self, action: IdentifyAction, host: &Host) -> Vec<Request> {
        match action {
            IdentifyAction::Run => {
                self.state.outcome = Some(run_ident(host.scene, &self.state));
                Vec::new()
            }
            IdentifyAction::Open { path, run } => {
                self.open(&path, run.as_deref(), host.ctx);
                // the panel shows it, wherever the file came from (a drop)
                vec![Request::OpenSection("identify".into())]
            }
            IdentifyAction::Track => {
                self.track(host.ctx);
                Vec::new()
            }
            IdentifyAction::UseShaper {
                kind,
                freq_hz,
                damping_ratio,
            } => vec![Request::Edits {
                edits: Edit::shaper_for_mode(&kind, freq_hz, damping_ratio).to_vec(),
                said: format!(
                    "the {kind} shaper is now designed at {freq_hz:.1} Hz, ζ = {damping_ratio}, the resonance test's recommendation"
                ),
            }],
            IdentifyAction::Use(f, z) => {
                let kind = host
                    .scene
                    .shaper
                    .kind
                    .as_ref()
                    .map(|k| k.name())
                    .unwrap_or_else(|| "zv".into());
                vec![Request::Edits {
                    edits: Edit::shaper_for_mode(&kind, f, z).to_vec(),
                    said: format!("the {kind} shaper is now designed at {f:.4} Hz, ζ = {z:.5}"),
                }]
            }
        }
    }
}

impl Feature for Identify {
    fn place(&self) -> Place {
        Place::Panel
    }

    fn update(&mut self, _: &Host, block: bool) -> Vec<Request> {
        self.poll_video();
        if block {
            self.finish_video();
        }
        Vec::new()
    }

    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Action>) {
        crate::ui::ident_ui(ui, &mut self.state, out);
    }

    /// Said beside the button, not in the status line.
    fn done(&mut self, said: String) -> Option<String> {
        self.state.applied = Some(said);
        None
    }

    fn refused(&mut self, why: String) -> Option<String> {
        Some(format!("shaper not changed: {why}"))
    }

    /// The last scene's identification and "now designed at" go; the
    /// experiment's settings and the chooser's folder stay.
    fn scene_opened(&mut self) {
        let s = &mut self.state;
        s.outcome = None;
        s.applied = None;
        s.confirm_use = None;
        s.video = None;
        s.runs.clear();
        s.run = None;
        self.video_job = None;
    }
}

impl Identify {
    /// Opens a measured record in the panel (the archive's `run`, else its
    /// first) and identifies it, or a clip or folder of frames to its first
    /// frame, to pick markers and draw the calibration on.
    fn open(&mut self, path: &Path, run: Option<&str>, ctx: &egui::Context) {
        let s = &mut self.state;
        s.applied = None;
        s.confirm_use = None;
        s.record_path = path.display().to_string();
        self.video_job = None;
        if matches!(kind_of(path), InputKind::Video | InputKind::Frames) {
            s.runs.clear();
            s.run = None;
            match open_video(ctx, path) {
                Ok(v) => {
                    s.video = Some(v);
                    s.outcome = None;
                }
                Err(e) => {
                    s.video = None;
                    s.outcome = Some(IdentOutcome {
                        source: path.display().to_string(),
                        error: Some(e),
                        ..Default::default()
                    });
                }
            }
            return;
        }
        let (outcome, runs) = run_record(path, run);
        s.video = None;
        s.run = run.map(str::to_string).or_else(|| runs.first().cloned());
        s.runs = runs;
        s.outcome = Some(outcome);
    }

    /// Starts tracking the clip the panel shows.
    fn track(&mut self, ctx: &egui::Context) {
        if self.video_job.is_some() {
            return;
        }
        if let Some(v) = &mut self.state.video {
            let ctx = ctx.clone();
            self.video_job = Some(start(v, Box::new(move || ctx.request_repaint())));
            v.progress = Some((0, None));
            self.state.outcome = None;
        }
    }

    /// Waits for the tracking to finish (a headless capture, a test).
    pub fn finish_video(&mut self) {
        while self.video_job.is_some() {
            std::thread::sleep(std::time::Duration::from_millis(5));
            self.poll_video();
        }
    }

    /// The tracking's progress into the panel, and its outcome when done.
    fn poll_video(&mut self) {
        let Some(job) = &self.video_job else {
            return;
        };
        let s = &mut self.state;
        let Some(v) = &mut s.video else {
            self.video_job = None;
            return;
        };
        v.progress = Some(job.progress());
        if let Some(result) = job.poll() {
            self.video_job = None;
            v.progress = None;
            match result {
                Ok(track) => s.outcome = Some(identify_track(track)),
                Err(e) => v.error = Some(e),
            }
        }
    }
}
