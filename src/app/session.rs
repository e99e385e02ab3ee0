//! The sandbox's document and what follows from it: the scene's text (a
//! `SceneDoc`, edited key by key), the scene resolved from it, its
//! `Analysis` (modes, closed-loop poles, the shaper's design and impulses,
//! warnings) and the undo and redo history of every change: an edit, a
//! scene opened or reset to its preset, a lesson's step. One owner, rebuilt once per valid edit:
//! the panels, the frame builder and the physics threads read what it holds
//! and compute none of it again.

use std::sync::Arc;

use crate::scene::Scene;
use crate::scene::edit::{Edit, EditError, SceneDoc};
use crate::sim::Analysis;
use crate::sim::thread::Program;

/// Where a document stands: a scene of the user's (a file, a preset, the
/// edits on it), a lesson's step, or a challenge's sealed beam. An undo
/// that goes back to a lesson's step shows that step's card again; a
/// sealed beam is never kept in the history, so no undo after leaving a
/// challenge brings it back into view.
#[derive(Debug, Clone, PartialEq)]
pub enum Context {
    /// A scene of the user's.
    Scene,
    /// Step `step` (from 0) of the lesson in the file `lesson`.
    Lesson {
        /// The lesson's file.
        lesson: std::path::PathBuf,
        /// The step.
        step: usize,
    },
    /// A challenge's sealed beam.
    Sealed,
}

/// One state of the document kept for undo or redo.
struct Kept {
    doc: SceneDoc,
    context: Context,
}

/// Most states kept for undo.
const UNDO_DEPTH: usize = 200;

/// The document, its scene and the scene's analysis.
pub struct Session {
    doc: SceneDoc,
    context: Context,
    scene: Arc<Scene>,
    analysis: Arc<Analysis>,
    /// Earlier states, for undo (the last the latest).
    undo: Vec<Kept>,
    /// States undone, for redo (the last the next).
    redo: Vec<Kept>,
}

impl Session {
    /// A session on `scene`, the text of `doc`.
    pub fn new(doc: SceneDoc, scene: Scene) -> Self {
        let analysis = Arc::new(Analysis::of(&scene));
        Self {
            doc,
            context: Context::Scene,
            scene: Arc::new(scene),
            analysis,
            undo: Vec::new(),
            redo: Vec::new(),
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

    /// Where the document stands (a scene, a lesson's step, a sealed beam).
    pub fn context(&self) -> &Context {
        &self.context
    }

    /// Whether there is a change to take back.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is an undone change to make again.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// The document as it now is.
    fn now(&self) -> Kept {
        Kept {
            doc: self.doc.clone(),
            context: self.context.clone(),
        }
    }

    /// Keeps a state the document leaves for undo (not a sealed beam's),
    /// and forgets what was undone: a new change starts a new branch.
    fn keep(&mut self, kept: Kept) {
        self.redo.clear();
        if kept.context == Context::Sealed {
            return;
        }
        self.undo.push(kept);
        if self.undo.len() > UNDO_DEPTH {
            self.undo.remove(0);
        }
    }

    /// Applies edits if they make a valid scene (else nothing changes and
    /// the refusal names its key); a motion edit that outlasts the run
    /// lengthens it. The analysis is made once, for the new scene.
    pub fn apply(&mut self, edits: &[Edit]) -> Result<(), EditError> {
        let before = self.now();
        let mut new = self.doc.apply(edits)?;
        if edits.iter().any(|e| e.key().starts_with("motion"))
            && let Some(d) = super::panels::duration_for(&new)
            && let Ok(longer) = self.doc.apply(&[Edit::set("sim.duration", format!("{d}"))])
        {
            new = longer;
        }
        self.keep(before);
        self.install(new);
        Ok(())
    }

    /// Takes back the last change (an edit, a scene opened, a lesson's
    /// step); the context it goes back to, or None when there is none (or
    /// its text no longer resolves, which leaves everything as it is).
    pub fn undo(&mut self) -> Option<Context> {
        let kept = self.undo.pop()?;
        let now = self.now();
        match self.restore(kept) {
            Ok(()) => {
                if now.context != Context::Sealed {
                    self.redo.push(now);
                }
                Some(self.context.clone())
            }
            Err(kept) => {
                self.undo.push(kept);
                None
            }
        }
    }

    /// Makes the last undone change again; the context it comes to, or
    /// None when there is none.
    pub fn redo(&mut self) -> Option<Context> {
        let kept = self.redo.pop()?;
        let now = self.now();
        match self.restore(kept) {
            Ok(()) => {
                self.undo.push(now);
                Some(self.context.clone())
            }
            Err(kept) => {
                self.redo.push(kept);
                None
            }
        }
    }

    /// Makes a kept state the document, if its text still resolves.
    fn restore(&mut self, kept: Kept) -> Result<(), Kept> {
        match kept.doc.scene() {
            Ok(s) => {
                self.doc = kept.doc;
                self.context = kept.context;
                self.install(s);
                Ok(())
            }
            Err(_) => Err(kept),
        }
    }

    /// Replaces the document (a scene opened, a preset reset, a lesson's
    /// step, a sealed beam), the one before it kept for undo. A sealed
    /// beam starts a history of its own: none before it is reachable from
    /// it, and it is in none.
    pub fn replace(&mut self, doc: SceneDoc, scene: Scene, context: Context) {
        if context == Context::Sealed {
            self.undo.clear();
            self.redo.clear();
        } else {
            let before = self.now();
            self.keep(before);
        }
        self.doc = doc;
        self.context = context;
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
