//! The Identify feature, as one unit (`app::feature`): the panel's state,
//! and what its actions do: a virtual experiment on the scene's beam, and
//! "Use f1, ζ1", which asks the sandbox to design the scene's shaper at
//! the mode. A record opened (`Action::OpenMeasured`) comes to it as the
//! identification `app::identify` made; a clip goes to the video feature,
//! a resonance test's spectra to the resonance test's.

use super::feature::{Acts, Feature, Host, Opened, Place, Request};
use super::identify::run_ident;
use crate::scene::edit::Edit;
use crate::ui::action::Action;
use crate::ui::action::IdentifyAction;
use crate::ui::{IdentOutcome, IdentState};

/// The Identify feature: what its panel shows and the user set.
#[derive(Default)]
pub struct Identify {
    /// The panel's state: the experiment, the record, the outcome.
    pub state: IdentState,
}

/// The scene's shaper designed at a mode, f (Hz) and ζ: the kind in use,
/// else ZV (the Identify and video panels' "Use f1, ζ1").
pub(crate) fn use_mode(host: &Host, freq_hz: f64, damping_ratio: f64) -> Request {
    let kind = host
        .scene
        .shaper
        .kind
        .as_ref()
        .map(|k| k.name())
        .unwrap_or_else(|| "zv".into());
    Request::Edits {
        edits: Edit::shaper_for_mode(&kind, freq_hz, damping_ratio).to_vec(),
        said: format!(
            "the {kind} shaper is now designed at {freq_hz:.4} Hz, ζ = {damping_ratio:.5}"
        ),
    }
}

/// A shaper's edits refused, as the banner says it (the Identify, video
/// and resonance panels' uses of a mode).
pub(crate) fn shaper_not_changed(why: &str) -> String {
    format!("shaper not changed: {why}")
}

impl Acts for Identify {
    type Action = IdentifyAction;

    fn act(&mut self, action: IdentifyAction, host: &Host) -> Vec<Request> {
        match action {
            IdentifyAction::Run => {
                self.state.outcome = Some(run_ident(host.scene, &self.state));
                Vec::new()
            }
            IdentifyAction::Use(f, z) => vec![use_mode(host, f, z)],
        }
    }
}

impl Feature for Identify {
    fn place(&self) -> Place {
        Place::Panel
    }

    fn update(&mut self, _: &Host, _: bool) -> Vec<Request> {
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
        Some(shaper_not_changed(&why))
    }

    /// The last scene's identification and "now designed at" go; the
    /// experiment's settings and the chooser's folder stay.
    fn scene_opened(&mut self) {
        let s = &mut self.state;
        s.outcome = None;
        s.applied = None;
        s.confirm_use = None;
        s.runs.clear();
        s.run = None;
    }

    /// A record's identification (the archive's runs with it), or a clip
    /// that would not open; the path stays in the panel's field whatever
    /// it was, and the panel opens (wherever the file came from: a drop).
    fn measured_opened(&mut self, opened: &Opened) -> Vec<Request> {
        self.scene_opened();
        let s = &mut self.state;
        s.record_path = opened.path().display().to_string();
        match opened {
            Opened::Record { run, record, .. } => {
                s.outcome = Some(record.outcome.clone());
                s.runs = record.runs.clone();
                s.run = run.clone();
            }
            Opened::Clip {
                path,
                setup: Err(e),
            } => {
                s.outcome = Some(IdentOutcome {
                    source: path.display().to_string(),
                    error: Some(e.clone()),
                    ..Default::default()
                });
            }
            Opened::Clip { setup: Ok(_), .. } => {}
        }
        vec![Request::OpenSection("identify".into())]
    }
}
