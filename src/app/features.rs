//! Every feature of the sandbox (`app::feature`), as one list: the field
//! each is held in, and the order of their frame's work and of their
//! panels at each `Place`. A new feature adds its field to `Features`, its
//! entry in `Features::all`, and its line in `Sandbox::apply_actions`.

use super::feature::{Feature, Place};
use crate::ui::action::Action;

/// Every feature of the sandbox.
#[derive(Default)]
pub struct Features {
    /// The lessons: the menu, the open lesson and its card.
    pub lessons: crate::app::lessons::Lessons,
    /// Identify: its panel (an experiment, a record opened).
    pub identify: crate::app::identify_feature::Identify,
    /// The video: a clip opened, tracked and identified.
    pub video: crate::app::video_feature::Video,
    /// The resonance test: a record's spectra and the firmware's fit.
    pub resonance: crate::app::resonance_feature::Resonance,
    /// Live: a phone, a sensor or a printer streaming, its plucks.
    pub live: crate::app::live_feature::Live,
    /// Explore: its window and its maps' computation.
    pub explore: crate::app::explore::Explore,
    /// The firmware export: its window, and the shaper the run uses.
    pub export: crate::app::export::Export,
    /// Challenge mode: a practice challenge's sealed beam, or an exam's
    /// records.
    pub challenge: crate::app::challenge_feature::Challenge,
}

impl Features {
    /// Every feature, in the order of the frame's work and of the panels
    /// in each place.
    pub(crate) fn all(&mut self) -> [&mut dyn Feature; 8] {
        [
            &mut self.lessons,
            &mut self.identify,
            &mut self.video,
            &mut self.resonance,
            &mut self.live,
            &mut self.explore,
            &mut self.export,
            &mut self.challenge,
        ]
    }

    /// The panels of every feature drawn at `place`.
    pub(crate) fn ui(&mut self, place: Place, ui: &mut egui::Ui, out: &mut Vec<Action>) {
        for f in self.all() {
            if f.place() == place {
                f.ui(ui, out);
            }
        }
    }
}
