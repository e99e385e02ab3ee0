//! The live feature, as one unit (`app::feature`): the Live panel's
//! address connected to on a worker thread (`app::live`), its view taken
//! each frame, the plucks' mean f1 and ζ1 used for the scene's shaper, and
//! what came in saved as a record. The addresses connected to are kept
//! for the session, newest first.

use super::feature::{Acts, Feature, Host, Place, Request};
use super::identify_feature::{shaper_not_changed, use_mode};
use super::live::LiveJob;
use crate::ident::axis::AxisChoice;
use crate::ui::action::{Action, LiveAction};
use crate::ui::live_panel::{LivePanel, RECENT};

/// The live feature: its panel's state, and the source being read.
#[derive(Default)]
pub struct Live {
    /// The panel's state: the address, the stream's view.
    pub panel: LivePanel,
    /// The source being read (and, once it ended, the record it wrote).
    job: Option<LiveJob>,
}

impl Acts for Live {
    type Action = LiveAction;

    fn act(&mut self, action: LiveAction, host: &Host) -> Vec<Request> {
        match action {
            LiveAction::Connect => {
                self.connect(host.ctx);
                vec![Request::OpenSection("live".into())]
            }
            LiveAction::Disconnect => {
                if let Some(j) = &self.job {
                    j.stop();
                }
                Vec::new()
            }
            LiveAction::Use(f, z) => vec![use_mode(host, f, z)],
            LiveAction::Save(path) => self.save(path),
        }
    }
}

impl Feature for Live {
    fn place(&self) -> Place {
        Place::Panel
    }

    fn update(&mut self, _: &Host, _block: bool) -> Vec<Request> {
        if let Some(j) = &self.job {
            self.panel.view = Some(j.view());
            self.panel.running = !j.done();
        }
        Vec::new()
    }

    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Action>) {
        crate::ui::live_panel::live_panel_ui(ui, &mut self.panel, out);
    }

    /// Said beside the button, not in the status line.
    fn done(&mut self, said: String) -> Option<String> {
        self.panel.applied = Some(said);
        None
    }

    fn refused(&mut self, why: String) -> Option<String> {
        Some(shaper_not_changed(&why))
    }
}

impl Live {
    /// Connects to the panel's address, the last source let go.
    fn connect(&mut self, ctx: &egui::Context) {
        let p = &mut self.panel;
        let address = p.address.trim().to_string();
        let axis = AxisChoice::parse(&p.axis).unwrap_or_default();
        let ctx = ctx.clone();
        self.job = Some(LiveJob::start(
            &address,
            axis,
            Box::new(move || ctx.request_repaint()),
        ));
        p.recent.retain(|a| *a != address);
        p.recent.insert(0, address);
        p.recent.truncate(RECENT);
        p.running = true;
        p.applied = None;
        p.view = self.job.as_ref().map(LiveJob::view);
    }

    /// Copies the record of what came in to `path`.
    fn save(&mut self, path: std::path::PathBuf) -> Vec<Request> {
        let Some(j) = &self.job else {
            self.panel.applied = Some("nothing came in yet: connect first".into());
            return Vec::new();
        };
        match std::fs::read_to_string(&j.record) {
            Ok(text) => vec![Request::WriteText { path, text }],
            Err(e) => {
                self.panel.applied = Some(format!("no record to save: {e}"));
                Vec::new()
            }
        }
    }

    /// Waits until the source has ended (a test, a headless capture of a
    /// replay).
    pub fn finish(&mut self) {
        while self.job.as_ref().is_some_and(|j| !j.done()) {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        if let Some(j) = &self.job {
            self.panel.view = Some(j.view());
            self.panel.running = false;
        }
    }
}
