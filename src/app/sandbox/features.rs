//! The sandbox's side of its features (`app::feature`): what each sees of
//! it (`host`), the frame's work of each, and what they ask for, fulfilled
//! here in one place. A new feature adds its line to `update_features` and
//! to the panels and actions in `mod.rs`.

use super::Sandbox;
use crate::app::feature::{Feature, Host, Request};

/// Picks one feature out of the sandbox.
type Pick<F> = fn(&mut Sandbox) -> &mut F;

impl Sandbox {
    /// Hands `action` to the feature `pick` names, and does what it asks.
    pub(super) fn act_on<F: Feature + Default>(&mut self, action: F::Action, pick: Pick<F>) {
        // taken out for the call (an action is rare; a frame's update
        // borrows the fields directly), so that it and the scene it sees,
        // other fields of the sandbox, are borrowed apart
        let mut f = std::mem::take(pick(self));
        let asked = f.act(action, &Host::of(&self.session, &self.ctx));
        *pick(self) = f;
        self.fulfil(asked, pick);
    }

    /// Each feature's work for the frame (waited for when `block`), and
    /// what it asks for. (Each field borrowed beside the scene directly:
    /// every frame, so without `act_on`'s taking out and putting back.)
    pub(super) fn update_features(&mut self, block: bool) {
        let host = Host::of(&self.session, &self.ctx);
        let explore = self.explore.update(&host, block);
        let identify = self.identify.update(&host, block);
        let export = self.export.update(&host, block);
        self.fulfil(explore, |s| &mut s.explore);
        self.fulfil(identify, |s| &mut s.identify);
        self.fulfil(export, |s| &mut s.export);
    }

    /// Tells every feature that another scene, lesson or challenge opened.
    pub(super) fn features_scene_opened(&mut self) {
        self.explore.scene_opened();
        self.identify.scene_opened();
        self.export.scene_opened();
    }

    /// Does what a feature asked, in order; a refusal goes back to the
    /// feature `feature` picks out of the sandbox, for its panel to show.
    fn fulfil<F: Feature>(&mut self, asked: Vec<Request>, feature: Pick<F>) {
        for request in asked {
            match request {
                Request::Edits { edits, said } => match self.apply_edits(&edits) {
                    Ok(()) => {
                        if let Some(said) = feature(self).done(said) {
                            self.say(said);
                        }
                    }
                    Err(e) => {
                        if let Some(why) = feature(self).refused(e.to_string()) {
                            self.view.notice = Some(crate::ui::Notice::problem(why));
                        }
                    }
                },
                Request::OpenSection(id) => self.view.open_once.push(id.into()),
                Request::WriteText { path, text } => self.save_text(&path, &text),
            }
        }
    }
}
