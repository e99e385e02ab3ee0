//! The resonance test, as one feature (`app::feature`): an accelerometer
//! record's spectra and the printer firmware's fit on them (made by
//! `app::resonance` when the record is opened), its panel, and "Use the
//! recommended shaper", which makes the fit's recommendation the scene's
//! shaper (so the export writes it with the printer's frequency and
//! damping).

use super::feature::{Acts, Feature, Host, Opened, Place, Request};
use super::identify_feature::shaper_not_changed;
use crate::scene::edit::Edit;
use crate::ui::action::{Action, ResonanceAction};
use crate::ui::resonance_view::ResonancePanel;

/// The resonance test feature: its panel's state.
#[derive(Default)]
pub struct Resonance {
    /// The panel's state: the view of the record opened.
    pub panel: ResonancePanel,
}

impl Acts for Resonance {
    type Action = ResonanceAction;

    fn act(&mut self, action: ResonanceAction, _: &Host) -> Vec<Request> {
        match action {
            ResonanceAction::UseShaper {
                kind,
                freq_hz,
                damping_ratio,
            } => vec![Request::Edits {
                edits: Edit::shaper_for_mode(&kind, freq_hz, damping_ratio).to_vec(),
                said: format!(
                    "the {kind} shaper is now designed at {freq_hz:.1} Hz, ζ = {damping_ratio}, the resonance test's recommendation"
                ),
            }],
        }
    }
}

impl Feature for Resonance {
    fn place(&self) -> Place {
        Place::Panel
    }

    fn update(&mut self, _: &Host, _: bool) -> Vec<Request> {
        Vec::new()
    }

    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Action>) {
        crate::ui::resonance_view::resonance_panel_ui(ui, &self.panel, out);
    }

    /// Said beside the button, not in the status line.
    fn done(&mut self, said: String) -> Option<String> {
        self.panel.applied = Some(said);
        None
    }

    fn refused(&mut self, why: String) -> Option<String> {
        Some(shaper_not_changed(&why))
    }

    /// The last record's view goes.
    fn scene_opened(&mut self) {
        self.panel = ResonancePanel::default();
    }

    /// A record with spectra is shown; a printer firmware's opens the
    /// section, being a resonance test as such.
    fn measured_opened(&mut self, opened: &Opened) -> Vec<Request> {
        self.scene_opened();
        let Opened::Record { record, .. } = opened else {
            return Vec::new();
        };
        self.panel.view = record.resonance.clone();
        match &self.panel.view {
            Some(v) if v.printer => vec![Request::OpenSection("resonance".into())],
            _ => Vec::new(),
        }
    }
}
