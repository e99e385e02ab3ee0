//! The sandbox in challenge mode: a practice challenge dropped on the
//! window opens its panel and nothing of the beam (no Beam, Shaper or
//! Identify panel, no plot, no hidden value on screen; a shaper key does
//! nothing); a tap is run and identified to the hidden f1 within 1 %, and
//! counted in the file; "Use f1, ζ1" fills the design; Submit writes a
//! submission its signing key checks and shows the practice card; another
//! scene leaves the mode. An exam file dropped: no beam in the view, its
//! records identified, Submit writes the plain submission.

use std::sync::Arc;

use beamlab::challenge::class::{self, Class, ClassSpec};
use beamlab::challenge::level::Level;
use beamlab::challenge::score::true_modes;
use beamlab::challenge::submission::Submission;
use beamlab::challenge::{Mode, exam};
use egui_kittest::kittest::Queryable as _;

use crate::common::{Dropped, harness, scene_path, temp_file};
use beamlab::ui::challenge_panel::ChallengeView;

/// A class of one challenge at `level`, run as `mode`, on the seed paper's
/// move.
fn one(level: Level, mode: Mode) -> Class {
    let base = std::fs::read_to_string(scene_path("seed-paper-shapers.toml")).unwrap();
    class::make(&ClassSpec {
        seed: 21,
        level,
        mode,
        students: vec![None],
        base: &base,
        base_path: "seed-paper-shapers.toml",
    })
    .unwrap()
}

/// The open challenge's panel, as it is now.
fn panel(h: &egui_kittest::Harness<'static, crate::common::TestApp>) -> ChallengeView {
    h.state()
        .sandbox
        .features
        .challenge
        .view()
        .cloned()
        .expect("a challenge open")
}

#[test]
fn a_challenge_opens_sealed_and_is_probed_shaped_and_submitted() {
    let class = one(Level::Easy, Mode::Practice);
    let ch = &class.challenges[0];
    let file = temp_file("ui-challenge", "challenge-01.toml");
    std::fs::write(&file, ch.to_text().unwrap()).unwrap();
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    assert!(h.state_mut().sandbox.frame().grid.0 > 0.0, "a scene's grid");
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(file.clone())));
    h.run_steps(4);
    assert!(
        h.state().sandbox.features.challenge.is_open(),
        "challenge mode"
    );
    assert!(
        h.query_by_label_contains("Practice: your beam is sealed")
            .is_some()
    );
    // nothing in the picture measures the sealed beam: no floor grid, no
    // written scale, no hub path of the standard move's known length
    let frame = h.state_mut().sandbox.frame();
    assert_eq!(frame.grid.0, 0.0, "no floor grid");
    assert!(frame.paths.is_empty(), "no path on the floor");
    // nor can its tip be pulled: the pull's force would give the beam away
    let tip = h.state().sandbox.tips_on_screen()[0];
    crate::common::ctrl_drag(&mut h, &[tip, tip + egui::vec2(40.0, 0.0)]);
    h.run_steps(2);
    assert!(h.state().sandbox.snapshot().pull.is_none());
    assert!(
        h.query_by_label_contains("pluck: not on a sealed beam")
            .is_some()
    );
    crate::common::release_ctrl(&mut h, tip);
    let texts = beamlab::render::mesh::overlay_texts(&frame, 1.5);
    assert!(
        !texts.iter().any(|t| t.text.starts_with("grid")),
        "no scale"
    );
    for gone in [
        "Identify (experiment, record or video)",
        "Run experiment",
        "Apply",
    ] {
        assert!(
            h.query_by_label_contains(gone).is_none(),
            "{gone} is hidden"
        );
    }
    let b = &ch.hidden.beam;
    let [(f1, _), _] = true_modes(ch).unwrap();
    let shown =
        |v: f64| (2..=4).flat_map(move |d| [format!("{:.*}", d, v), format!("{:.*}", d, v * 1e3)]);
    for v in [
        b.length_m,
        b.width_m,
        b.thickness_m,
        b.tip_mass_kg,
        b.damping_ratio,
        f1,
    ] {
        for s in shown(v) {
            assert!(h.query_by_label_contains(&s).is_none(), "{s} on screen");
        }
    }
    // a shaper key is dropped: the hidden beam stays unshaped
    h.key_press(egui::Key::Num2);
    h.run_steps(3);
    assert!(
        h.state().scene().shaper.kind.is_none(),
        "no shaper through the keys"
    );

    let m = identifies(&mut h, "Tap", f1);
    let v = panel(&h);
    assert_eq!(v.used, 1);
    let counted = beamlab::challenge::file::Challenge::read(&file).unwrap();
    assert_eq!(counted.hidden.experiments, 1, "counted in the file itself");
    h.get_by_label("Use f1, ζ1 for the shaper").click();
    h.run_steps(2);
    let out = temp_file("ui-challenge", "ada.json");
    assert_eq!(
        h.state().sandbox.features.challenge.view().unwrap().freq_hz,
        m.freq_hz
    );
    let sub = submit_as(&mut h, "Ada", &out);
    assert!(
        sub.checks(&ch.signing_key().unwrap()),
        "signed with its key"
    );
    assert_eq!((sub.student.as_str(), sub.experiments), ("Ada", Some(1)));
    assert!(
        h.query_by_label_contains("practice score:").is_some(),
        "the practice card"
    );
    // its scale: the best the kind reaches, designed at the hidden beam's
    // true mode (the teacher's answers' figure), well under the unshaped
    let best = beamlab::challenge::score::best_of_kind(ch, &sub.shaper).unwrap();
    assert!((0.0..50.0).contains(&best), "{best} %");
    h.get_by_label_contains(&format!(
        "the best {} on this beam, designed at its true mode, leaves {best:.2} %",
        sub.shaper
    ));

    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(scene_path("seed-1d-beam.toml"))));
    h.run_steps(4);
    assert!(
        !h.state().sandbox.features.challenge.is_open(),
        "another scene leaves the mode"
    );
    let _ = std::fs::remove_dir_all(file.parent().unwrap());
}

/// An exam file dropped on the window: its panel, its records and no beam
/// in the view; "Identify tap" identifies the record to the hidden f1
/// within 1 %; Submit writes a plain submission (no score) from the exam,
/// and says the teacher scores it.
#[test]
fn an_exam_opens_with_its_records_and_no_beam() {
    let class = one(Level::Easy, Mode::Exam);
    let ch = &class.challenges[0];
    let issued = exam::make(ch, &class.key, &[exam_kind("tap"), exam_kind("step")]).unwrap();
    let file = temp_file("ui-exam", "exam-01.toml");
    std::fs::write(&file, &issued.text).unwrap();
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(file.clone())));
    h.run_steps(4);
    assert!(h.query_by_label_contains("No beam to show").is_some());
    assert!(
        h.query_by_label_contains("Tap").is_none(),
        "no experiments to run"
    );
    let [(f1, _), _] = true_modes(ch).unwrap();
    let m = identifies(&mut h, "Identify tap", f1);
    assert!(
        (m.freq_hz / f1 - 1.0).abs() < 0.01,
        "{} against {f1}",
        m.freq_hz
    );
    h.get_by_label("Use f1, ζ1 for the shaper").click();
    let out = temp_file("ui-exam", "ada.json");
    let sub = submit_as(&mut h, "Ada", &out);
    assert_eq!(sub.mode, Mode::Exam);
    assert_eq!(sub.exam.as_deref(), Some(issued.token.as_str()));
    assert_eq!(sub.exam_digest.as_deref(), Some(issued.digest.as_str()));
    assert!(sub.score.is_none(), "the teacher scores it");
    assert_eq!(sub.freq_hz, m.freq_hz);
    assert!(
        h.query_by_label_contains("your teacher computes its score")
            .is_some()
    );
    let _ = std::fs::remove_dir_all(file.parent().unwrap());
}

/// Clicks `button`, and asserts that its record identifies mode 1 within
/// 1 % of the hidden `f1_hz`; the mode.
fn identifies(
    h: &mut egui_kittest::Harness<'static, crate::common::TestApp>,
    button: &str,
    f1_hz: f64,
) -> beamlab::ident::IdentifiedMode {
    h.get_by_label(button).click();
    h.run_steps(3);
    let v = panel(h);
    let m = v.outcome.as_ref().expect("identified").modes[0].clone();
    println!(
        "sandbox: {button} identifies f1 {} Hz (hidden {f1_hz} Hz)",
        m.freq_hz
    );
    assert!(
        (m.freq_hz / f1_hz - 1.0).abs() < 0.01,
        "{} against {f1_hz}",
        m.freq_hz
    );
    m
}

/// Fills in `student` and `out` in the challenge panel, presses Submit,
/// and reads back what it wrote.
fn submit_as(
    h: &mut egui_kittest::Harness<'static, crate::common::TestApp>,
    student: &str,
    out: &std::path::Path,
) -> Submission {
    {
        let v = h.state_mut().sandbox.features.challenge.view_mut().unwrap();
        v.student = student.into();
        v.out_path = out.display().to_string();
    }
    h.run_steps(1);
    h.get_by_label("Submit").click();
    h.run_steps(3);
    Submission::read(out).expect("written")
}

/// An experiment kind by name.
fn exam_kind(name: &str) -> beamlab::challenge::experiment::Kind {
    beamlab::challenge::experiment::Kind::parse(name).unwrap()
}

/// The challenge panel after a tap, rendered through wgpu and compared
/// with tests/snapshots/challenge_panel.png (the other panels' tolerance).
#[test]
fn challenge_panel_snapshot() {
    use beamlab::ui::action::Action;
    use beamlab::ui::challenge_panel::{ChallengeView, challenge_ui};
    let class = one(Level::Medium, Mode::Practice);
    let ch = &class.challenges[0];
    let kind = beamlab::challenge::experiment::Kind::Tap;
    let m = beamlab::challenge::experiment::run(ch, kind, None, None, 1).unwrap();
    let csv = m.to_csv(ch, kind);
    let mut opened = beamlab::ident::open::open_reader(
        std::io::BufReader::new(csv.as_bytes()),
        "tap experiment 1",
        false,
        &Default::default(),
    )
    .unwrap();
    let record = beamlab::workflow::identify::Measured::of_opened(opened.swap_remove(0), "tap");
    let outcome = beamlab::app::identified(&record, "tap experiment 1".into());
    let view = ChallengeView {
        // a fixed name: a class's is drawn from its random key
        title: "Practice challenge class-1a2b3c4d-01 (medium)".into(),
        about: vec![format!("standard move: {}", ch.public.standard_move)],
        used: 1,
        budget: 6,
        outcome: Some(outcome),
        kind: "zvd".into(),
        freq_hz: 3.0,
        damping: 0.01,
        student: "Ada".into(),
        out_path: "submission-01.json".into(),
        ..Default::default()
    };
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(392.0, 980.0))
        .wgpu()
        .build_ui_state(
            |ui, (v, out): &mut (ChallengeView, Vec<Action>)| challenge_ui(ui, v, out),
            (view, Vec::new()),
        );
    h.run();
    let options = egui_kittest::SnapshotOptions::new()
        .threshold(0.6)
        .max_failed_pixels(8);
    h.snapshot_options("challenge_panel", &options);
}
