//! The sandbox in challenge mode. A practice challenge opened: its sealed
//! beam runs in the view, its panel replaces every other, experiments run
//! on it against the budget its own file counts, and Submit shows the
//! practice score card. An exam file opened: no beam (it holds none), its
//! records identified one by one, Submit writes the plain submission the
//! teacher scores. Every request that would show or save the hidden beam
//! is dropped.

use std::path::Path;

use super::Sandbox;
use super::challenge_session::{ChallengeSession, Opened};
use crate::challenge::exam::Exam;
use crate::challenge::experiment::{self, Kind};
use crate::challenge::file::Challenge;
use crate::challenge::submission::Submission;
use crate::scene::edit::SceneDoc;
use crate::ui::IdentOutcome;
use crate::ui::challenge_panel::ChallengeView;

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
    Ok(crate::app::identify::identified(&m, name))
}

impl Sandbox {
    /// Opens the challenge or exam file at `path` in its panel.
    pub(super) fn open_challenge(&mut self, path: &Path) {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        if Exam::is_exam(&text) {
            return self.open_exam(path, &text);
        }
        let opened = Challenge::read(path).and_then(|ch| ch.scene().map(|s| (ch, s)));
        let (ch, scene) = match opened {
            Ok(v) => v,
            Err(e) => {
                self.view.notice = Some(crate::ui::Notice::problem(format!("not opened: {e}")));
                return;
            }
        };
        let p = &ch.public;
        let number = p.number;
        self.view.challenge = Some(ChallengeView {
            title: format!("Practice challenge {} ({})", p.id, p.level.name()),
            about: about(&p.standard_move, p.max_rate_hz, p.nominal_tip_mass_kg),
            used: ch.hidden.experiments,
            budget: p.budget,
            kind: "zv".into(),
            student: p.student.clone().unwrap_or_default(),
            out_path: path
                .with_file_name(format!("submission-{number:02}.json"))
                .display()
                .to_string(),
            ..Default::default()
        });
        self.install(SceneDoc::new(ch.hidden.scene.clone(), None), scene, path);
        self.features_scene_opened();
        self.challenge = Some(ChallengeSession {
            path: path.to_path_buf(),
            opened: Opened::Practice(Box::new(ch)),
        });
        self.view.scene.message = None;
    }

    /// Opens an exam file: its records in the panel, no beam in the view.
    fn open_exam(&mut self, path: &Path, text: &str) {
        let exam = match Exam::parse(text, &path.display().to_string()) {
            Ok(e) => e,
            Err(e) => {
                self.view.notice = Some(crate::ui::Notice::problem(format!("not opened: {e}")));
                return;
            }
        };
        let p = &exam.public;
        let mut lines = about(&p.standard_move, p.max_rate_hz, p.nominal_tip_mass_kg);
        if let Some(s) = &p.student {
            lines.insert(0, format!("made for {s}"));
        }
        self.view.challenge = Some(ChallengeView {
            title: format!("Exam {} ({})", p.id, p.level.name()),
            about: lines,
            records: exam
                .records
                .iter()
                .map(|r| (r.name.clone(), r.about.clone()))
                .collect(),
            kind: "zv".into(),
            student: p.student.clone().unwrap_or_default(),
            out_path: path
                .with_file_name(format!("submission-{:02}.json", p.number))
                .display()
                .to_string(),
            ..Default::default()
        });
        self.challenge = Some(ChallengeSession {
            path: path.to_path_buf(),
            opened: Opened::Exam(Box::new(exam)),
        });
        self.view.scene.message = None;
    }

    /// Leaves challenge mode (another scene or a lesson was opened).
    pub(super) fn leave_challenge(&mut self) {
        self.challenge = None;
        self.view.challenge = None;
    }

    /// Runs experiment `kind` on a practice challenge's sealed beam, or
    /// reads an exam's record of that name, and identifies it.
    pub(super) fn challenge_experiment(&mut self, kind: &str) {
        let (Some(s), Some(v)) = (&mut self.challenge, &mut self.view.challenge) else {
            return;
        };
        let result = match &mut s.opened {
            Opened::Practice(ch) => (|| -> Result<IdentOutcome, String> {
                let k = Kind::parse(kind).ok_or("an unknown experiment")?;
                let (used, draw) = experiment::next(ch, &s.path).map_err(|e| e.to_string())?;
                let m = experiment::run(ch, k, None, None, draw).map_err(|e| e.to_string())?;
                experiment::record_use(ch, &s.path, k, m.rate_hz).map_err(|e| e.to_string())?;
                identify_csv(
                    &m.to_csv(ch, k),
                    format!("{} experiment {}", k.name(), used + 1),
                )
            })(),
            // the same opening as `beamlab identify FILE --run NAME`
            Opened::Exam(_) => crate::ident::open::open_record(
                &s.path,
                &crate::ident::open::OpenOptions {
                    run: Some(kind.to_string()),
                    ..Default::default()
                },
            )
            .map_err(|e| e.to_string())
            .map(|mut o| {
                let shown = format!("the exam's {kind} record");
                let m = crate::workflow::identify::Measured::of_opened(o.swap_remove(0), &shown);
                crate::app::identify::identified(&m, shown)
            }),
        };
        match result {
            Ok(o) => {
                v.outcome = Some(o);
                if let Opened::Practice(ch) = &s.opened {
                    v.used = ch.hidden.experiments;
                }
            }
            Err(e) => v.error = Some(e),
        }
    }

    /// Hands in the panel's shaper: a practice challenge's scored on its
    /// sealed beam, an exam's written for the teacher to score.
    pub(super) fn challenge_submit(&mut self) {
        let (Some(s), Some(v)) = (&self.challenge, &mut self.view.challenge) else {
            return;
        };
        let student = v.student.trim();
        let made = match &s.opened {
            Opened::Practice(ch) => {
                Submission::practice(ch, student, &v.kind, v.freq_hz, v.damping)
            }
            Opened::Exam(e) => Submission::exam(e, student, &v.kind, v.freq_hz, v.damping),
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
