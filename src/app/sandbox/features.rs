//! The sandbox's side of its features (`app::features`, the list): what
//! each sees of the sandbox (`Host`), the frame's work of each, and what
//! they ask for, fulfilled here in one place.

use std::any::{Any, TypeId};

use super::Sandbox;
use crate::app::feature::{Acts, Feature, Host, Request};
use crate::app::features::Features;

/// Which feature `f` is.
fn id(f: &dyn Feature) -> TypeId {
    (f as &dyn Any).type_id()
}

/// Picks one feature out of the list.
type Pick<F> = fn(&mut Features) -> &mut F;

impl Sandbox {
    /// Hands `action` to the feature `pick` names, and does what it asks.
    pub(super) fn act_on<F: Acts>(&mut self, action: F::Action, pick: Pick<F>) {
        let asked = pick(&mut self.features).act(action, &Host::of(&self.session, &self.ctx));
        self.fulfil(asked, Some(TypeId::of::<F>()));
    }

    /// Each feature's work for the frame (waited for when `block`), and
    /// what it asks for.
    pub(super) fn update_features(&mut self, block: bool) {
        let host = Host::of(&self.session, &self.ctx);
        let asked: Vec<(TypeId, Vec<Request>)> = self
            .features
            .all()
            .into_iter()
            .map(|f| (id(f), f.update(&host, block)))
            .collect();
        for (who, a) in asked {
            self.fulfil(a, Some(who));
        }
    }

    /// Opens the measurement at `path` (the archive's `run`, else its
    /// first) and hands it to every feature, each to show what of it is
    /// its own (`Feature::measured_opened`).
    /// (Read on a thread: `take_opened` hands it on once it is done.)
    /// A clip's markers are taken as the scene's beam length apart until
    /// the user types theirs (`app::video::open_video`).
    pub(super) fn open_measured(&mut self, path: &std::path::Path, run: Option<&str>) {
        let span_mm = 1e3 * self.session.scene().params.beam.length_m;
        self.opening = Some(crate::app::opening::Opening::start(
            &self.ctx, path, run, span_mm,
        ));
    }

    /// The measurement being opened, handed to the features once it is
    /// read (waited for when `wait`).
    pub(super) fn take_opened(&mut self, wait: bool) {
        if !self.opening.as_ref().is_some_and(|o| wait || o.done()) {
            return;
        }
        let Some(opening) = self.opening.take() else {
            return;
        };
        let opened = match opening.take() {
            Ok(o) => o,
            Err(why) => {
                self.view.notice = Some(crate::ui::Notice::problem(why));
                return;
            }
        };
        let asked: Vec<(TypeId, Vec<Request>)> = self
            .features
            .all()
            .into_iter()
            .map(|f| (id(f), f.measured_opened(&opened)))
            .collect();
        for (who, a) in asked {
            self.fulfil(a, Some(who));
        }
    }

    /// Tells every feature but `asker` that another scene, lesson or
    /// challenge opened.
    pub(super) fn features_scene_opened(&mut self, asker: Option<TypeId>) {
        for f in self.features.all() {
            if Some(id(f)) != asker {
                f.scene_opened();
            }
        }
    }

    /// Waits for the measurement being opened and hands it on (a test, a
    /// headless capture: what follows reads what it gave).
    pub fn finish_opening(&mut self) {
        self.take_opened(true);
    }

    /// The measurement being opened, and for how long (s), once that is
    /// past the busy sign's threshold (`app::opening::BUSY_AFTER`).
    pub fn opening_busy(&self) -> Option<(String, f32)> {
        let o = self.opening.as_ref()?;
        o.busy_for()
            .map(|t| (o.path.display().to_string(), t.as_secs_f32()))
    }

    /// The feature `who`.
    fn feature(&mut self, who: Option<TypeId>) -> Option<&mut dyn Feature> {
        self.features
            .all()
            .into_iter()
            .find(|f| Some(id(*f)) == who)
    }

    /// Does what a feature (`who`) asked, in order; what became of its
    /// edits goes back to it, for its panel to show.
    fn fulfil(&mut self, asked: Vec<Request>, who: Option<TypeId>) {
        for request in asked {
            match request {
                Request::Edits { edits, said } => {
                    let result = self.apply_edits(&edits);
                    let Some(f) = self.feature(who) else { continue };
                    match result {
                        Ok(()) => {
                            if let Some(said) = f.done(said) {
                                self.say(said);
                            }
                        }
                        Err(e) => {
                            if let Some(why) = f.refused(e.to_string()) {
                                self.view.notice = Some(crate::ui::Notice::problem(why));
                            }
                        }
                    }
                }
                Request::OpenSection(id) => self.view.open_once.push(id),
                Request::InSight(labels) => self.view.in_sight_once.extend(labels),
                Request::WriteText { path, text } => self.save_text(&path, &text),
                Request::Install {
                    doc,
                    scene,
                    path,
                    another,
                    context,
                } => {
                    self.install(doc, *scene, &path, context);
                    if another {
                        self.features_scene_opened(who);
                    }
                }
                Request::Play => self.view.playing = true,
                Request::Compare(variants) => {
                    self.view.compare.extra = variants;
                    self.restart();
                }
                Request::Problem(why) => {
                    self.view.notice = Some(crate::ui::Notice::problem(why));
                }
            }
        }
    }
}
