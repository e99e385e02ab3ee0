//! Lessons: a teacher's ordered steps over one base scene, in
//! `scenes/lessons/*.toml`.
//!
//! ```toml
//! title = "Why a fast move rings"
//! scene = "seed-1d-beam.toml"          # the base scene, beside scenes/lessons/
//!
//! [[step]]
//! title = "A quick move, no shaping"
//! text = "The hub moves 50 mm in 0.1 s. Watch the tip after the hub stops."
//! set = ["shaper.kind=none"]          # scene edits, the keys of --set
//! question = "Why does the beam keep ringing once the hub has stopped?"
//! watch = "The tip plot after 0.3 s."
//! open = ["shaper"]                   # side-panel sections the words point into
//! ```
//!
//! A control, readout or plot the words name is written in single quotes
//! with its label on screen ('Tap the tip', 'residual'): a test opens
//! every step and finds each quoted label in the sandbox.
//!
//! Each step is the base scene with its own edits (steps do not accumulate,
//! so a class can jump to any step). Every step is checked when the lesson
//! is read: an edit that does not make a valid scene is refused with the
//! lesson file, the step and the scene's own message.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::resolve::Scene;

use super::error::SceneError;

/// One step of a lesson.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LessonStep {
    /// What the step is called.
    pub title: String,
    /// A few sentences for the class.
    pub text: String,
    /// Scene edits, `key=value` as `--set` takes them.
    #[serde(default)]
    pub set: Vec<String>,
    /// A question to ask, if any.
    #[serde(default)]
    pub question: Option<String>,
    /// What to watch for, if anything.
    #[serde(default)]
    pub watch: Option<String>,
    /// The side panel's sections the step opens, because its words point
    /// into them (`beam`, `hub`, `motion`, `shaper`, `compare`, `identify`,
    /// `lessons`); in presentation mode, what of them the readouts can show.
    #[serde(default)]
    pub open: Vec<String>,
    /// The compare variants beside the step's scene, as `--compare` takes
    /// them ("none+cubic": unshaped on the cubic model, a ghost of it);
    /// none: the sandbox's default (the unshaped run, if shaped).
    #[serde(default)]
    pub compare: Vec<String>,
}

impl LessonStep {
    /// The on-screen labels its words quote ('Tap the tip', 'tip
    /// deflection'), in its text, question and watch line: a quote opens
    /// after a space or a bracket and closes before a space or
    /// punctuation, so the apostrophes of "beam's" quote nothing.
    pub fn quoted_labels(&self) -> Vec<String> {
        [
            Some(&self.text),
            self.question.as_ref(),
            self.watch.as_ref(),
        ]
        .into_iter()
        .flatten()
        .flat_map(|t| quoted_in(t))
        .collect()
    }
}

/// The labels quoted in `text` (`LessonStep::quoted_labels`).
fn quoted_in(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let opens = |i: usize| {
        chars[i] == '\'' && (i == 0 || chars[i - 1].is_whitespace() || "([".contains(chars[i - 1]))
    };
    let closes = |i: usize| {
        chars[i] == '\''
            && chars
                .get(i + 1)
                .is_none_or(|n| n.is_whitespace() || ",.;:)?!".contains(*n))
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        if opens(i)
            && let Some(end) = (i + 1..chars.len()).find(|&k| closes(k))
        {
            out.push(chars[i + 1..end].iter().collect());
            i = end + 1;
        } else {
            i += 1;
        }
    }
    out
}

/// A lesson as its file says.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    /// Its title.
    pub title: String,
    /// The base scene, relative to the lessons folder's parent (scenes/).
    pub scene: String,
    /// The steps, in order.
    #[serde(rename = "step")]
    pub steps: Vec<LessonStep>,
    /// Where the file is (filled in when read).
    #[serde(skip)]
    pub path: PathBuf,
}

impl Lesson {
    /// Reads a lesson and checks that every step makes a valid scene.
    pub fn open(path: &Path) -> Result<Self, SceneError> {
        let text = super::library::read(path).map_err(|e| SceneError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        let mut lesson: Lesson = toml::from_str(&text).map_err(|e| {
            let (line, column) = e
                .span()
                .map(|s| super::locate::line_column(&text, s.start))
                .unwrap_or((1, 1));
            SceneError::Parse {
                path: path.display().to_string(),
                line,
                column,
                message: e.message().to_string(),
            }
        })?;
        lesson.path = path.to_path_buf();
        if lesson.steps.is_empty() {
            return Err(SceneError::Model {
                location: path.display().to_string(),
                message: "a lesson needs at least one [[step]]".into(),
            });
        }
        for k in 0..lesson.steps.len() {
            lesson.step_scene(k)?;
        }
        Ok(lesson)
    }

    /// The base scene's file.
    pub fn scene_path(&self) -> PathBuf {
        let lessons_dir = self.path.parent().unwrap_or(Path::new("."));
        lessons_dir
            .parent()
            .unwrap_or(Path::new("."))
            .join(&self.scene)
    }

    /// Step `k`'s scene: the base scene with the step's edits.
    pub fn step_scene(&self, k: usize) -> Result<Scene, SceneError> {
        let step = &self.steps[k];
        super::load(&self.scene_path(), &step.set).map_err(|e| SceneError::Model {
            location: format!(
                "{} step {} (\"{}\")",
                self.path.display(),
                k + 1,
                step.title
            ),
            message: e.to_string(),
        })
    }
}

/// The lessons of the library folder `dir` (its `lessons/`, and the
/// shipped ones for `scenes`), by file name; ones that fail to read are
/// returned as their errors, so a menu can say why.
pub fn lessons_in(dir: &Path) -> Vec<Result<Lesson, SceneError>> {
    super::library::lesson_files(dir)
        .iter()
        .map(|p| Lesson::open(p))
        .collect()
}
