//! Challenge mode, as one unit (`app::feature`). A practice challenge
//! opened: its sealed beam is installed as the scene (`Request::Install`),
//! its panel replaces every other, experiments run on it against the budget
//! its own file counts, and Submit shows the practice score card. An exam
//! file opened: no beam (it holds none), its records identified one by
//! one, Submit writes the plain submission the teacher scores. While one is
//! open, the sandbox lets through only what `Challenge::allows` names, so
//! no request shows or saves the hidden beam. Another scene or lesson
//! opened leaves it (`Feature::scene_opened`).

use std::path::{Path, PathBuf};

use super::feature::{Acts, Feature, Host, Place, Request};
use crate::challenge::exam::Exam;
use crate::challenge::experiment::{self, Kind};
use crate::challenge::submission::Submission;
use crate::scene::edit::SceneDoc;
use crate::ui::IdentOutcome;
use crate::ui::action::{Action, ChallengeAction};
use crate::ui::challenge_panel::{ChallengeView, challenge_ui};

/// What is open: a practice challenge or an exam file.
enum Opened {
    /// A sealed beam to run experiments on.
    Practice(Box<crate::challenge::file::Challenge>),
    /// Records only.
    Exam(Box<Exam>),
}

/// An open challenge: its file, what it is, and its panel.
struct Open {
    /// The challenge or exam file (its budget is counted in it).
    path: PathBuf,
    /// What it is.
    opened: Opened,
    /// Its panel's state.
    view: ChallengeView,
}

/// The challenge feature: the challenge or exam open, if any.
#[derive(Default)]
pub struct Challenge {
    open: Option<Open>,
}

impl Challenge {
    /// Whether a challenge or an exam is open.
    pub fn is_open(&self) -> bool {
        self.open.is_some()
    }

    /// Whether the open file is an exam (no beam to draw).
    pub fn is_exam(&self) -> bool {
        matches!(
            self.open,
            Some(Open {
                opened: Opened::Exam(_),
                ..
            })
        )
    }

    /// The open challenge's panel.
    pub fn view(&self) -> Option<&ChallengeView> {
        self.open.as_ref().map(|o| &o.view)
    }

    /// The open challenge's panel, to be edited (as a user would).
    pub fn view_mut(&mut self) -> Option<&mut ChallengeView> {
        self.open.as_mut().map(|o| &mut o.view)
    }

    /// Whether `action` may run while this is open: everything when none
    /// is; else the view's own controls, leaving it (another scene, a
    /// lesson, quitting), and its experiments and submission; no edit,
    /// save, shaper, panel or window that would show the hidden beam.
    pub fn allows(&self, action: &Action) -> bool {
        self.open.is_none()
            || matches!(
                action,
                Action::Open(_)
                    | Action::Lesson(_)
                    | Action::Reset
                    | Action::Seek(_)
                    | Action::Camera(_)
                    | Action::Screenshot
                    | Action::Record
                    | Action::Close(_)
                    | Action::Challenge(_)
            )
    }

    /// Opens the challenge or exam file at `path`: a practice challenge
    /// asks for its sealed beam to be installed as the scene.
    fn open_file(&mut self, path: &Path) -> Vec<Request> {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        if Exam::is_exam(&text) {
            return self.open_exam(path, &text);
        }
        let opened = crate::challenge::file::Challenge::read(path)
            .and_then(|ch| ch.scene().map(|s| (ch, s)));
        let (ch, scene) = match opened {
            Ok(v) => v,
            Err(e) => return vec![Request::Problem(format!("not opened: {e}"))],
        };
        let p = &ch.public;
        let view = ChallengeView {
            title: format!("Practice challenge {} ({})", p.id, p.level.name()),
            about: about(&p.standard_move, p.max_rate_hz, p.nominal_tip_mass_kg),
            used: ch.hidden.experiments,
            budget: p.budget,
            kind: "zv".into(),
            student: p.student.clone().unwrap_or_default(),
            out_path: submission_path(path, p.number),
            ..Default::default()
        };
        let doc = SceneDoc::new(ch.hidden.scene.clone(), None);
        self.open = Some(Open {
            path: path.to_path_buf(),
            opened: Opened::Practice(Box::new(ch)),
            view,
        });
        vec![Request::Install {
            doc,
            scene: Box::new(scene),
            path: path.to_path_buf(),
            another: true,
            context: crate::app::session::Context::Sealed,
        }]
    }

    /// Opens an exam file: its records in the panel, no beam in the view.
    fn open_exam(&mut self, path: &Path, text: &str) -> Vec<Request> {
        let exam = match Exam::parse(text, &path.display().to_string()) {
            Ok(e) => e,
            Err(e) => return vec![Request::Problem(format!("not opened: {e}"))],
        };
        let p = &exam.public;
        let mut lines = about(&p.standard_move, p.max_rate_hz, p.nominal_tip_mass_kg);
        if let Some(s) = &p.student {
            lines.insert(0, format!("made for {s}"));
        }
        let view = ChallengeView {
            title: format!("Exam {} ({})", p.id, p.level.name()),
            about: lines,
            records: exam
                .records
                .iter()
                .map(|r| (r.name.clone(), r.about.clone()))
                .collect(),
            kind: "zv".into(),
            student: p.student.clone().unwrap_or_default(),
            out_path: submission_path(path, p.number),
            ..Default::default()
        };
        self.open = Some(Open {
            path: path.to_path_buf(),
            opened: Opened::Exam(Box::new(exam)),
            view,
        });
        Vec::new()
    }

    /// Runs experiment `kind` on a practice challenge's sealed beam, or
    /// reads an exam's record of that name, and identifies it.
    fn experiment(&mut self, kind: &str) {
        let Some(Open { path, opened, view }) = &mut self.open else {
            return;
        };
        let result = match opened {
            Opened::Practice(ch) => (|| -> Result<IdentOutcome, String> {
                let k = Kind::parse(kind).ok_or("an unknown experiment")?;
                let (used, draw) = experiment::next(ch, path).map_err(|e| e.to_string())?;
                let m = experiment::run(ch, k, None, None, draw).map_err(|e| e.to_string())?;
                experiment::record_use(ch, path, k, m.rate_hz).map_err(|e| e.to_string())?;
                identify_csv(
                    &m.to_csv(ch, k),
                    format!("{} experiment {}", k.name(), used + 1),
                )
            })(),
            // the same opening as `beamlab identify FILE --run NAME`
            Opened::Exam(_) => crate::ident::open::open_record(
                path,
                &crate::ident::open::OpenOptions {
                    run: Some(kind.to_string()),
                    ..Default::default()
                },
            )
            .map_err(|e| e.to_string())
            .map(|mut o| {
                let shown = format!("the exam's {kind} record");
                let m = crate::workflow::identify::Measured::of_opened(o.swap_remove(0), &shown);
                super::identify::identified(&m, shown)
            }),
        };
        match result {
            Ok(o) => {
                view.outcome = Some(o);
                if let Opened::Practice(ch) = opened {
                    view.used = ch.hidden.experiments;
                }
            }
            Err(e) => view.error = Some(e),
        }
    }

    /// Hands in the panel's shaper: a practice challenge's scored on its
    /// sealed beam, an exam's written for the teacher to score.
    fn submit(&mut self) {
        let Some(Open {
            opened, view: v, ..
        }) = &mut self.open
        else {
            return;
        };
        let student = v.student.trim();
        // a practice score's scale: the best its kind reaches on this beam
        let (made, best) = match opened {
            Opened::Practice(ch) => (
                Submission::practice(ch, student, &v.kind, v.freq_hz, v.damping),
                crate::challenge::score::best_of_kind(ch, &v.kind).ok(),
            ),
            Opened::Exam(e) => (
                Submission::exam(e, student, &v.kind, v.freq_hz, v.damping),
                None,
            ),
        };
        let sub = match made {
            Ok(sub) => sub,
            Err(e) => {
                v.error = Some(e.to_string());
                return;
            }
        };
        let out = v.out_path.trim().to_string();
        if let Err(e) = std::fs::write(&out, sub.to_text()) {
            v.error = Some(format!("{out}: cannot write: {e}"));
            return;
        }
        let design = format!(
            "{} at {:.4} Hz, ζ {:.5}",
            sub.shaper, sub.freq_hz, sub.damping_ratio
        );
        v.card = match sub.score {
            Some(score) => vec![
                format!(
                    "practice score: {design}: residual {:.2} % of the unshaped move's",
                    score.residual_pct
                ),
                scale_line(&sub.shaper, best),
                format!(
                    "delay {:.3} s · {} experiment(s) used",
                    score.delay_s,
                    sub.experiments.unwrap_or(0)
                ),
                format!("saved to {out}: hand it in"),
            ],
            None => vec![
                format!("handed in: {design}"),
                format!("saved to {out}: hand it in; your teacher computes its score on your beam"),
            ],
        };
    }
}

/// A practice score's scale, in words: the unshaped move is 100 %, and
/// the best `kind` reaches `best_pct` on this beam (designed at its true
/// mode 1, as the teacher's answers list it).
fn scale_line(kind: &str, best_pct: Option<f64>) -> String {
    match best_pct {
        Some(b) => format!(
            "scale: the unshaped move is 100 %; the best {kind} on this beam, designed at its true mode, leaves {b:.2} %"
        ),
        None => "scale: the unshaped move is 100 %".into(),
    }
}

impl Acts for Challenge {
    type Action = ChallengeAction;

    fn act(&mut self, action: ChallengeAction, _: &Host) -> Vec<Request> {
        match action {
            ChallengeAction::Open(path) => return self.open_file(&path),
            ChallengeAction::Experiment(kind) => self.experiment(&kind),
            ChallengeAction::Submit => self.submit(),
        }
        Vec::new()
    }
}

impl Feature for Challenge {
    fn place(&self) -> Place {
        Place::WholePanel
    }

    fn update(&mut self, _: &Host, _: bool) -> Vec<Request> {
        Vec::new()
    }

    /// The challenge's panel (the sandbox draws it in place of the side
    /// panel's contents, while one is open).
    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Action>) {
        if let Some(o) = &mut self.open {
            challenge_ui(ui, &mut o.view, out);
        }
    }

    fn refused(&mut self, why: String) -> Option<String> {
        Some(why)
    }

    /// Another scene or lesson opened: the challenge is left.
    fn scene_opened(&mut self) {
        self.open = None;
    }
}

/// The public lines both kinds of file state.
fn about(standard_move: &str, rate_hz: f64, nominal_kg: Option<f64>) -> Vec<String> {
    let mut about = vec![
        format!("standard move: {standard_move}"),
        format!("sensor: an accelerometer on the tip, up to {rate_hz} Hz"),
    ];
    if let Some(m) = nominal_kg {
        about.push(format!(
            "nominal tip mass: {:.0} g (the real payload may differ)",
            m * 1e3
        ));
    }
    about
}

/// Where a submission is written: beside the challenge file, by its number.
fn submission_path(challenge: &Path, number: u32) -> String {
    challenge
        .with_file_name(format!("submission-{number:02}.json"))
        .display()
        .to_string()
}

/// Identifies a practice experiment's CSV record `csv`, named `name`.
fn identify_csv(csv: &str, name: String) -> Result<IdentOutcome, String> {
    let mut opened = crate::ident::open::open_reader(
        std::io::BufReader::new(csv.as_bytes()),
        &name,
        false,
        &Default::default(),
    )
    .map_err(|e| e.to_string())?;
    let m = crate::workflow::identify::Measured::of_opened(opened.swap_remove(0), &name);
    Ok(super::identify::identified(&m, name))
}
