//! The sandbox's scene document: the panels' edits applied (and refused
//! at their key), undone, saved, and a newly opened scene installed; what
//! the shaper panel asks for (each an `Action`, dispatched by
//! `Sandbox::apply_actions`).

use crate::scene::Scene;
use crate::scene::edit::{Edit, EditError, SceneDoc};
use crate::scene::library::own_name;

use super::super::panels::*;
use super::*;

impl Sandbox {
    /// Applies edits to the scene if they make a valid one: the run restarts
    /// with the trajectory kept, and a motion longer than the run lengthens it.
    pub(super) fn apply_edits(&mut self, edits: &[Edit]) -> Result<(), EditError> {
        self.session.apply(edits)?;
        self.restart();
        self.sync_panels();
        self.reframe();
        Ok(())
    }

    /// A beam, hub or motion panel's edits; a refusal is shown at the
    /// first edit's key.
    pub(super) fn panel_edits(&mut self, batch: &[Edit]) {
        let first = batch
            .first()
            .map(|e| e.key().to_string())
            .unwrap_or_default();
        match self.apply_edits(batch) {
            Ok(()) => {
                for e in batch {
                    self.view.scene.errors.remove(e.key());
                }
            }
            Err(e) => {
                let msg = if e.key == first {
                    e.message.clone()
                } else {
                    e.to_string()
                };
                self.view.scene.errors.insert(first, msg);
            }
        }
    }

    /// A path finished on the canvas becomes the scene's motion.
    pub(super) fn commit_path(&mut self, kind: &str, points: &[[f64; 2]]) {
        // no path (cleared, or undone back to before the first one): the hub holds
        let edits = if points.is_empty() {
            vec![Edit::remove("motion"), Edit::set("motion.kind", "hold")]
        } else {
            path_edits(self.session.scene(), self.session.doc(), kind, points)
        };
        match self.apply_edits(&edits) {
            Ok(()) => self.view.canvas.error = None,
            Err(e) => self.view.canvas.error = Some(e.to_string()),
        }
    }

    /// Saves the scene where the file field says; an existing other file is
    /// only replaced after the user says so, and a failed save changes nothing.
    pub(super) fn save(&mut self, path: PathBuf) {
        let own = self.doc().path.as_ref() == Some(&path);
        let confirmed = self.view.scene.overwrite_ok.as_ref() == Some(&path);
        if path.exists() && !own && !confirmed {
            self.view.scene.confirm_overwrite = Some(path);
            return;
        }
        match self.session.save(&path) {
            Ok(()) => {
                let stands_in = if crate::scene::library::shipped(&path).is_some() {
                    ": this copy now stands in for the shipped preset of that name in the preset menu (marked \"your copy\"); delete the file to get the shipped one back"
                } else {
                    ""
                };
                self.view.scene.message = Some(format!("saved to {}{stands_in}", path.display()));
                self.view.scene.modified = false;
                self.view.scene_path = Some(path);
            }
            Err(e) => {
                self.view.scene.message = Some(format!("not saved ({}): {e}", path.display()))
            }
        }
        self.view.scene.overwrite_ok = None;
    }

    /// Takes back the last scene change: an edit, a scene opened or reset
    /// to its preset, a lesson's step (whose card comes back with it).
    pub(super) fn undo_scene(&mut self) {
        match self.session.undo() {
            Some(context) => self.restored(&context, "undone"),
            None => self.say("nothing to undo".into()),
        }
    }

    /// Makes the last undone scene change again.
    pub(super) fn redo_scene(&mut self) {
        match self.session.redo() {
            Some(context) => self.restored(&context, "redone"),
            None => self.say("nothing to redo".into()),
        }
    }

    /// The session went back or forth to a kept state (`context`): the run,
    /// the panels, the file field and the lesson's card follow it.
    fn restored(&mut self, context: &crate::app::session::Context, what: &str) {
        self.restart();
        self.sync_panels();
        self.reframe();
        let path = self.doc().path.clone();
        if let Some(p) = &path {
            self.view.scene.file_path = own_name(p).display().to_string();
        }
        self.view.scene_path = path;
        self.features.lessons.restored(context);
        self.title = Some(format!("beamlab — {}", self.scene().name));
        self.say(format!("{what} (Ctrl+Z undoes, Ctrl+Shift+Z redoes)"));
    }

    /// Opens the Explore window and waits for its maps (a headless capture:
    /// the picture shows them, whatever the machine's speed).
    pub fn explore_now(&mut self) {
        self.features.explore.panel.open = true;
        self.update_features(true);
    }

    /// The mistune slider: the true beam's frequencies `pct` % off the
    /// shaper's design.
    pub(super) fn mistune(&mut self, pct: f64) {
        let edit = Edit::set("beam.freq_error", format!("{}", pct / 100.0));
        match self.apply_edits(&[edit]) {
            Ok(()) => self.say(format!(
                "true beam: frequencies {pct:+.1} % against the shaper's design"
            )),
            Err(e) => self.view.shaper.info.error = Some(e.to_string()),
        }
    }

    /// The shaper panel's settings changed: its diagram and curves again.
    pub(super) fn shaper_edited(&mut self) {
        use crate::ui::shaper_panel::settings;
        let p = &mut self.view.shaper;
        p.info = shaper_info(self.session.scene(), self.session.analysis(), p);
        p.pending = settings(p) != settings(&panel_from_scene(self.session.scene()));
    }

    /// Makes the shaper panel's settings the scene's shaper, unless they
    /// cannot be designed (the panel shows why and the run is kept).
    pub(super) fn apply_shaper(&mut self) {
        let p = &mut self.view.shaper;
        let edits = match panel_choice(p, self.session.scene()) {
            Ok(_) if p.info.error.is_none() => shaper_edits(p),
            // the run is kept as it was; the panel shows why
            Ok(_) => return,
            Err(e) => {
                p.info.error = Some(e);
                return;
            }
        };
        let kind = p.kind.clone();
        match self.apply_edits(&edits) {
            Ok(()) => self.say(format!("shaper applied: {kind}")),
            Err(e) => self.view.shaper.info.error = Some(e.to_string()),
        }
    }

    /// Writes a text the panels made (a firmware export) to `path`, and
    /// says where, or why not.
    pub(super) fn save_text(&mut self, path: &std::path::Path, text: &str) {
        self.view.notice = Some(match std::fs::write(path, text) {
            Ok(()) => crate::ui::Notice::ok(format!("written: {}", path.display())),
            Err(e) => crate::ui::Notice::problem(format!("{} not written: {e}", path.display())),
        });
    }

    /// Makes `s` (the text of `doc`, read from `path`) the scene: a fresh
    /// run, camera, canvas and panels, the undo history cleared.
    pub(super) fn install(
        &mut self,
        doc: SceneDoc,
        s: Scene,
        path: &std::path::Path,
        context: crate::app::session::Context,
    ) {
        self.session.replace(doc, s, context);
        let scene = self.session.scene().clone();
        self.view.compare = default_compare(&scene);
        self.restart();
        self.frame_camera(scene.view.camera);
        self.view.exaggeration = scene.view.exaggeration;
        self.view.scene.errors.clear();
        self.view.scene.typed.clear();
        let open = self.view.canvas.open;
        self.view.canvas = crate::ui::Canvas::default();
        self.view.canvas.open = open;
        self.sync_panels();
        self.view.canvas.fit_view();
        self.view.scene.file_path = own_name(path).display().to_string();
        self.view.scene_path = Some(path.to_path_buf());
        self.view.error = None;
        self.view.notice = None;
        self.view.scene.message = None;
        self.title = Some(format!("beamlab — {}", scene.name));
    }

    /// Opens a scene the user picked; a file that fails to open leaves the
    /// current scene as it was and says why.
    pub(super) fn open_scene(&mut self, path: &std::path::Path) {
        let text = crate::scene::library::read(path).unwrap_or_default();
        if crate::scene::is_challenge(&text) {
            let open = crate::ui::action::ChallengeAction::Open(path.to_path_buf());
            return self.act_on(open, |f| &mut f.challenge);
        }
        match SceneDoc::open(path) {
            Ok((doc, s)) => {
                let had_edits = self.doc().modified;
                self.install(doc, s, path, crate::app::session::Context::Scene);
                // the lesson's card, a challenge, a feature's results go
                self.features_scene_opened(None);
                let back = if had_edits {
                    " (Ctrl+Z brings the edits back)"
                } else {
                    ""
                };
                self.view.scene.message = Some(format!("opened {}{back}", path.display()));
            }
            Err(e) => {
                self.view.notice = Some(crate::ui::Notice::problem(format!("not opened: {e}")))
            }
        }
    }
}
