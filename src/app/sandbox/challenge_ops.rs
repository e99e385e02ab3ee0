//! The sandbox in challenge mode: a challenge file opened (its hidden beam
//! runs in the view, its panel replaces every other), the experiments run
//! on it against its budget and identified, the submission written; and
//! the requests a challenge allows (the rest, which would show or save the
//! hidden beam, are dropped).

use std::path::{Path, PathBuf};

use super::Sandbox;
use crate::challenge::experiment::{self, Kind};
use crate::challenge::file::Challenge;
use crate::challenge::submission::Submission;
use crate::scene::edit::SceneDoc;
use crate::ui::IdentOutcome;
use crate::ui::action::Action;
use crate::ui::challenge_panel::ChallengeView;

/// A challenge open in the sandbox.
pub(crate) struct ChallengeSession {
    path: PathBuf,
    challenge: Challenge,
}

/// Whether a challenge lets `action` through: the view's own controls,
/// leaving it (another scene, a lesson, quitting), and its experiments and
/// submission; no edit, save, shaper, panel or window that would show the
/// hidden beam.
pub(super) fn allowed(action: &Action) -> bool {
    matches!(
        action,
        Action::Open(_)
            | Action::Lesson(_)
            | Action::Reset
            | Action::Seek(_)
            | Action::Camera(_)
            | Action::Screenshot
            | Action::Record
            | Action::Close(_)
            | Action::ChallengeExperiment(_)
            | Action::ChallengeSubmit
    )
}

impl Sandbox {
    /// Opens the challenge at `path`: its beam in the view, its panel.
    pub(super) fn open_challenge(&mut self, path: &Path) {
        let opened = Challenge::read(path).and_then(|ch| ch.scene().map(|s| (ch, s)));
        let (ch, scene) = match opened {
            Ok(v) => v,
            Err(e) => {
                self.view.notice = Some(crate::ui::Notice::problem(format!("not opened: {e}")));
                return;
            }
        };
        let used = experiment::used(&ch, path).unwrap_or(0);
        let p = &ch.public;
        let number = p.number;
        let mut about = vec![
            format!("standard move: {}", p.standard_move),
            format!(
                "sensor: an accelerometer on the tip, up to {} Hz",
                p.max_rate_hz
            ),
        ];
        if let Some(m) = p.nominal_tip_mass_kg {
            about.push(format!(
                "nominal tip mass: {:.0} g (the real payload may differ)",
                m * 1e3
            ));
        }
        self.view.challenge = Some(ChallengeView {
            title: format!("Challenge {} ({})", p.id, p.level.name()),
            about,
            used,
            budget: p.budget,
            kind: "zv".into(),
            out_path: path
                .with_file_name(format!("submission-{number:02}.json"))
                .display()
                .to_string(),
            ..Default::default()
        });
        self.install(SceneDoc::new(ch.hidden.scene.clone(), None), scene, path);
        self.challenge = Some(ChallengeSession {
            path: path.to_path_buf(),
            challenge: ch,
        });
        self.view.scene.message = None;
    }

    /// Leaves challenge mode (another scene or a lesson was opened).
    pub(super) fn leave_challenge(&mut self) {
        self.challenge = None;
        self.view.challenge = None;
    }

    /// Runs experiment `kind` on the hidden beam and identifies its record.
    pub(super) fn challenge_experiment(&mut self, kind: &str) {
        let (Some(s), Some(v)) = (&self.challenge, &mut self.view.challenge) else {
            return;
        };
        let result = (|| -> Result<IdentOutcome, String> {
            let k = Kind::parse(kind).ok_or("an unknown experiment")?;
            let ch = &s.challenge;
            let (used, draw) = experiment::next(ch, &s.path).map_err(|e| e.to_string())?;
            let m = experiment::run(ch, k, None, None, draw).map_err(|e| e.to_string())?;
            experiment::record_use(ch, &s.path, k, used + 1).map_err(|e| e.to_string())?;
            let csv = m.to_csv(ch, k);
            let name = format!("{} experiment {}", k.name(), used + 1);
            let opened = crate::ident::open::open_reader(
                std::io::BufReader::new(csv.as_bytes()),
                &name,
                false,
                &Default::default(),
            )
            .map_err(|e| e.to_string())?;
            Ok(crate::app::identify::identified(&opened[0], name))
        })();
        match result {
            Ok(o) => {
                v.outcome = Some(o);
                v.used += 1;
            }
            Err(e) => v.error = Some(e),
        }
    }

    /// Hands in the panel's shaper: scored on the hidden beam, written.
    pub(super) fn challenge_submit(&mut self) {
        let (Some(s), Some(v)) = (&self.challenge, &mut self.view.challenge) else {
            return;
        };
        let ch = &s.challenge;
        let used = experiment::used(ch, &s.path).unwrap_or(v.used);
        match Submission::make(ch, v.student.trim(), &v.kind, v.freq_hz, v.damping, used) {
            Ok(sub) => match std::fs::write(v.out_path.trim(), sub.to_text()) {
                Ok(()) => {
                    v.card = vec![
                        format!(
                            "{} at {:.4} Hz, ζ {:.5}: residual {:.2} % of the unshaped move's",
                            sub.shaper, sub.freq_hz, sub.damping_ratio, sub.score.residual_pct
                        ),
                        format!(
                            "delay {:.3} s · {used} experiment(s) used",
                            sub.score.delay_s
                        ),
                        format!("saved to {}: hand it in", v.out_path.trim()),
                    ];
                }
                Err(e) => v.error = Some(format!("{}: cannot write: {e}", v.out_path.trim())),
            },
            Err(e) => v.error = Some(e.to_string()),
        }
    }
}
