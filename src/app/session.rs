//! The sandbox's document and what follows from it: the scene's text (a
//! `SceneDoc`, edited key by key), the scene resolved from it, its
//! `Analysis` (modes, closed-loop poles, the shaper's design and impulses,
//! warnings) and the undo history. One owner, rebuilt once per valid edit:
//! the panels, the frame builder and the physics threads read what it holds
//! and compute none of it again.

use std::sync::Arc;

use crate::scene::Scene;
use crate::scene::edit::{Edit, EditError, SceneDoc};
use crate::sim::Analysis;
use crate::sim::thread::Program;

/// The document, its scene and the scene's analysis.
pub struct Session {
    doc: SceneDoc,
    scene: Arc<Scene>,
    analysis: Arc<Analysis>,
    /// Earlier texts of the scene, for "undo the last change".
    undo: Vec<String>,
}

impl Session {
    /// A session on `scene`, the text of `doc`.
    pub fn new(doc: SceneDoc, scene: Scene) -> Self {
        let analysis = Arc::new(Analysis::of(&scene));
        Self {
            doc,
            scene: Arc::new(scene),
            analysis,
            undo: Vec::new(),
        }
    }

    /// The scene's text.
    pub fn doc(&self) -> &SceneDoc {
        &self.doc
    }

    /// The scene as it now is.
    pub fn scene(&self) -> &Arc<Scene> {
        &self.scene
    }

    /// The scene's analysis.
    pub fn analysis(&self) -> &Arc<Analysis> {
        &self.analysis
    }

    /// What the scene's own physics thread runs: the scene and its impulses.
    pub fn program(&self) -> Program {
        Program {
            scene: (*self.scene).clone(),
            impulses: self.analysis.impulses.clone().map_err(|e| e.to_string()),
        }
    }

    /// Whether there is a change to take back.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Applies edits if they make a valid scene (else nothing changes and
    /// the refusal names its key); a motion edit that outlasts the run
    /// lengthens it. The analysis is made once, for the new scene.
    pub fn apply(&mut self, edits: &[Edit]) -> Result<(), EditError> {
        let before = self.doc.text().to_string();
        let mut new = self.doc.apply(edits)?;
        if edits.iter().any(|e| e.key().starts_with("motion"))
            && let Some(d) = super::panels::duration_for(&new)
            && let Ok(longer) = self.doc.apply(&[Edit::set("sim.duration", format!("{d}"))])
        {
            new = longer;
        }
        self.undo.push(before);
        self.install(new);
        Ok(())
    }

    /// Takes back the last change; false when there is none (or its text no
    /// longer resolves, which leaves everything as it is).
    pub fn undo(&mut self) -> bool {
        let Some(text) = self.undo.pop() else {
            return false;
        };
        let mut doc = SceneDoc::new(text, self.doc.path.clone());
        doc.modified = true;
        match doc.scene() {
            Ok(s) => {
                self.doc = doc;
                self.install(s);
                true
            }
            Err(_) => false,
        }
    }

    /// Replaces the document (a scene opened, a lesson's step); the undo
    /// history starts again.
    pub fn replace(&mut self, doc: SceneDoc, scene: Scene) {
        self.doc = doc;
        self.undo.clear();
        self.install(scene);
    }

    /// Saves the text to `path` (the document then belongs there).
    pub fn save(&mut self, path: &std::path::Path) -> std::io::Result<()> {
        self.doc.save(path)
    }

    fn install(&mut self, scene: Scene) {
        self.analysis = Arc::new(Analysis::of(&scene));
        self.scene = Arc::new(scene);
    }
}
