//! A scene being edited: its TOML text, changed key by key, always valid.
//!
//! The sandbox's panels never touch a `Scene` directly. Each change is an
//! [`Edit`] of one dotted key (the same keys as the file and `--set`); the
//! document applies it to a copy of its text with `toml_edit` (so the
//! user's comments and layout survive a save), re-reads the result through
//! the same `load_str` as the command line, and keeps it only if it is a
//! valid scene. A refused edit leaves the document as it was and comes back
//! as the loader's error, which names the key, so a panel can show the
//! message next to the field that caused it.

use std::path::{Path, PathBuf};

use toml_edit::{DocumentMut, Item, Table, TableLike, Value};

use super::resolve::Scene;

use super::error::SceneError;

use super::load_str;

/// One change to a scene file.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// Set a dotted key to a TOML value written as text (`0.5`, `"zvd"`,
    /// `[[0, 0], [0.1, 0]]`); text that is not a TOML value is a string, as
    /// with `--set`.
    Set(String, String),
    /// Remove a dotted key (and everything under it); absent keys are fine.
    Remove(String),
}

impl Edit {
    /// `Edit::Set` from a key and a value's text.
    pub fn set(key: &str, value: impl Into<String>) -> Self {
        Self::Set(key.to_string(), value.into())
    }

    /// The edits `--set KEY=VALUE` pairs make (a lesson step's `set` list
    /// too); a pair without `=` is skipped (the scene loader refuses those).
    pub fn from_set_pairs(pairs: &[String]) -> Vec<Self> {
        pairs
            .iter()
            .filter_map(|kv| kv.split_once('='))
            .map(|(k, v)| Self::set(k.trim(), v.trim()))
            .collect()
    }

    /// The edits that design the scene's shaper, of kind `kind`, for one
    /// identified mode: its frequency `freq_hz` (Hz) and damping ratio
    /// `damping`. The one way an identification becomes a design, for the
    /// sandbox's "Use f1, ζ1" and a challenge's score alike.
    pub fn shaper_for_mode(kind: &str, freq_hz: f64, damping: f64) -> [Self; 4] {
        [
            Self::set("shaper.kind", format!("\"{kind}\"")),
            Self::set("shaper.freq", format!("{freq_hz}")),
            Self::set("shaper.damping", format!("{damping}")),
            Self::set("shaper.modes", "1"),
        ]
    }

    /// `Edit::Remove` of a key.
    pub fn remove(key: &str) -> Self {
        Self::Remove(key.to_string())
    }

    /// The key this edit changes.
    pub fn key(&self) -> &str {
        match self {
            Self::Set(k, _) | Self::Remove(k) => k,
        }
    }
}

/// Why an edit was refused.
#[derive(Debug, Clone, PartialEq)]
pub struct EditError {
    /// The key the message is about: the loader's key where it names one,
    /// else the first key of the edit.
    pub key: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl std::fmt::Display for EditError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.key, self.message)
    }
}

/// A scene's text and where it came from; every state it passes through is valid.
#[derive(Debug, Clone)]
pub struct SceneDoc {
    text: String,
    /// The file it was opened from or last saved to.
    pub path: Option<PathBuf>,
    /// Edited since it was opened or saved.
    pub modified: bool,
}

impl SceneDoc {
    /// A document from text already known to be a valid scene (or not: `scene` says).
    pub fn new(text: impl Into<String>, path: Option<PathBuf>) -> Self {
        Self {
            text: text.into(),
            path,
            modified: false,
        }
    }

    /// Reads a scene file; the error is the loader's (file, line, column, key).
    pub fn open(path: &Path) -> Result<(Self, Scene), SceneError> {
        let text = super::library::read(path).map_err(|e| SceneError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        let doc = Self::new(text, Some(path.to_path_buf()));
        let scene = doc.scene()?;
        Ok((doc, scene))
    }

    /// The current text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The name used in messages.
    pub fn label(&self) -> String {
        self.path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "(unsaved scene)".into())
    }

    /// The scene the text describes.
    pub fn scene(&self) -> Result<Scene, SceneError> {
        load_str(&self.text, &self.label(), &[])
    }

    /// The text after `edits`, or why they cannot be written at all (a key
    /// that runs through a value that is not a table).
    pub fn edited_text(&self, edits: &[Edit]) -> Result<String, EditError> {
        let mut doc: DocumentMut =
            self.text
                .parse()
                .map_err(|e: toml_edit::TomlError| EditError {
                    key: edits
                        .first()
                        .map(|e| e.key().to_string())
                        .unwrap_or_default(),
                    message: e.message().to_string(),
                })?;
        for e in edits {
            let parts: Vec<&str> = e.key().split('.').collect();
            if parts.iter().any(|p| p.trim().is_empty()) {
                return Err(EditError {
                    key: e.key().into(),
                    message: "a key is dotted names, such as beam.length".into(),
                });
            }
            let (last, path) = parts.split_last().expect("split gives at least one part");
            match e {
                Edit::Set(_, raw) => {
                    let table =
                        table_at(doc.as_table_mut(), path, true).ok_or_else(|| EditError {
                            key: e.key().into(),
                            message: "a part of this key is a value, not a table".into(),
                        })?;
                    let value = parse_value(raw);
                    // keep the comment after an existing value
                    let decor = table
                        .get(last)
                        .and_then(|i| i.as_value())
                        .map(|v| v.decor().clone());
                    let mut value = value;
                    if let Some(d) = decor {
                        *value.decor_mut() = d;
                    }
                    table.insert(last, Item::Value(value));
                }
                Edit::Remove(_) => {
                    if let Some(t) = table_at(doc.as_table_mut(), path, false) {
                        t.remove(last);
                    }
                }
            }
        }
        Ok(doc.to_string())
    }

    /// Applies `edits` together if the result is a valid scene, and returns it;
    /// otherwise the document is unchanged and the error names the key.
    pub fn apply(&mut self, edits: &[Edit]) -> Result<Scene, EditError> {
        let text = self.edited_text(edits)?;
        let first = edits
            .first()
            .map(|e| e.key().to_string())
            .unwrap_or_default();
        match load_str(&text, &self.label(), &[]) {
            Ok(scene) => {
                self.text = text;
                self.modified = true;
                Ok(scene)
            }
            Err(e) => Err(EditError {
                key: match &e {
                    SceneError::Invalid { key, .. } => key.clone(),
                    _ => first,
                },
                message: match &e {
                    SceneError::Invalid { value, allowed, .. } => {
                        format!("{value} is not allowed: expected {allowed}")
                    }
                    SceneError::Parse { message, .. } => message.clone(),
                    SceneError::Model { message, .. } => message.clone(),
                    other => other.to_string(),
                },
            }),
        }
    }

    /// The value of a dotted key as written in the text, if it is there.
    pub fn get(&self, key: &str) -> Option<String> {
        let doc: DocumentMut = self.text.parse().ok()?;
        let parts: Vec<&str> = key.split('.').collect();
        let (last, path) = parts.split_last()?;
        let mut t: &dyn TableLike = doc.as_table();
        for p in path {
            t = t.get(p)?.as_table_like()?;
        }
        let item = t.get(last)?;
        Some(match item.as_value() {
            Some(Value::String(s)) => s.value().clone(),
            Some(v) => v.clone().decorated("", "").to_string(),
            None => item.to_string(),
        })
    }

    /// Writes the text to `path` without ever leaving a half-written file:
    /// a temporary file beside it is written, flushed and renamed over it.
    pub fn save(&mut self, path: &Path) -> std::io::Result<()> {
        use std::io::Write as _;
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene.toml".into());
        // a shipped scene saved from a folder without its own `scenes/`:
        // the folder is made, and the saved file wins over the shipped one
        if super::library::shipped(path).is_some() {
            std::fs::create_dir_all(dir)?;
        }
        let tmp = dir.join(format!(".{name}.beamlab-tmp"));
        {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(self.text.as_bytes())?;
            f.sync_all()?;
        }
        std::fs::rename(&tmp, path).inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })?;
        self.path = Some(path.to_path_buf());
        self.modified = false;
        Ok(())
    }
}

/// The table at `path` under `root`, created (as `[a.b]` sections) when `create`.
fn table_at<'a>(root: &'a mut Table, path: &[&str], create: bool) -> Option<&'a mut dyn TableLike> {
    let mut t: &mut dyn TableLike = root;
    for p in path {
        if t.get(p).is_none() {
            if !create {
                return None;
            }
            let mut fresh = Table::new();
            fresh.set_implicit(true);
            t.insert(p, Item::Table(fresh));
        }
        t = t.get_mut(p)?.as_table_like_mut()?;
    }
    Some(t)
}

/// A TOML value from its text; anything that is not one is a string.
fn parse_value(raw: &str) -> Value {
    let raw = raw.trim();
    raw.parse::<Value>()
        .map(|v| v.decorated(" ", ""))
        .unwrap_or_else(|_| Value::from(raw).decorated(" ", ""))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"t\"\n# the beam\n[beam]\nlength = 0.45 # m\nmodes = 6\nlinear_density = 0.2\nei_x = 0.332714\n\n[motion]\nkind = \"move\"\nto = [0.05, 0.0]\nduration = 0.1\n\n[sim]\nduration = 1.0\n";

    #[test]
    fn an_edit_keeps_comments_and_changes_the_scene() {
        let mut doc = SceneDoc::new(TEXT, None);
        let s = doc.apply(&[Edit::set("beam.length", "0.5")]).unwrap();
        assert_eq!(s.params.beam.length_m, 0.5);
        assert!(doc.text().contains("# the beam"));
        assert!(doc.text().contains("length = 0.5 # m"), "{}", doc.text());
        assert_eq!(doc.get("beam.length").as_deref(), Some("0.5"));
        assert!(doc.modified);
    }

    #[test]
    fn a_refused_edit_names_its_key_and_changes_nothing() {
        let mut doc = SceneDoc::new(TEXT, None);
        let e = doc.apply(&[Edit::set("beam.length", "-1")]).unwrap_err();
        assert_eq!(e.key, "beam.length");
        assert!(e.message.contains("-1"), "{e}");
        let e = doc.apply(&[Edit::set("beam.modes", "31")]).unwrap_err();
        assert_eq!(e.key, "beam.modes");
        // a string where a number belongs
        let e = doc.apply(&[Edit::set("beam.length", "abc")]).unwrap_err();
        assert_eq!(e.key, "beam.length");
        assert_eq!(doc.text(), TEXT);
        assert!(!doc.modified);
    }

    #[test]
    fn new_sections_and_removals() {
        let mut doc = SceneDoc::new(TEXT, None);
        let s = doc
            .apply(&[
                Edit::remove("motion"),
                Edit::set("motion.kind", "circle"),
                Edit::set("motion.radius", "0.02"),
                Edit::set("model.kind", "spatial"),
                Edit::set("beam.damping.ratio", "0.01"),
            ])
            .unwrap();
        assert_eq!(s.params.kind, crate::model::ModelKind::Spatial);
        assert_eq!(doc.get("motion.kind").as_deref(), Some("circle"));
        assert_eq!(doc.get("motion.to"), None);
        // the saved text reads back as the same scene
        let again = crate::scene::load_str(doc.text(), "x", &[]).unwrap();
        assert_eq!(again.params, s.params);
    }

    #[test]
    fn save_writes_the_whole_text_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("beamlab-edit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.toml");
        let mut doc = SceneDoc::new(TEXT, None);
        doc.apply(&[Edit::set("beam.modes", "4")]).unwrap();
        doc.save(&path).unwrap();
        assert!(!doc.modified);
        let (back, scene) = SceneDoc::open(&path).unwrap();
        assert_eq!(back.text(), doc.text());
        assert_eq!(scene.params.beam.modes, 4);
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(names.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
