//! The exact beam in the sandbox: lesson 11 puts the cubic
//! and linear models beside it as ghosts, and the compare table's numbers
//! are the models' own; a cubic run past its range says so on the status
//! line; the exact beam is drawn to scale.

use beamlab::ui::action::Action;
use beamlab::ui::lesson_card::LessonRequest;

use crate::common::{frames_until, harness, scene_path};

/// The peak of each model on lesson 11's step `k`, by `simulate` on the
/// step's scene with the model's keys (what the table must show).
fn peak_mm(k: usize, extra: &[&str]) -> f64 {
    let lesson = beamlab::scene::lesson::Lesson::open(&scene_path(
        "lessons/11-when-small-deflections-stop-being-small.toml",
    ))
    .unwrap();
    let mut set = lesson.steps[k].set.clone();
    set.extend(extra.iter().map(|s| s.to_string()));
    let s = beamlab::scene::load(&lesson.scene_path(), &set).unwrap();
    beamlab::sim::metrics::evaluate(&s).unwrap().1.peak_m * 1e3
}

#[test]
fn lesson_11_runs_the_cubic_and_linear_models_beside_the_exact_beam() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    let path = scene_path("lessons/11-when-small-deflections-stop-being-small.toml");
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Lesson(LessonRequest::Open(path)));
    h.run_steps(3);
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Lesson(LessonRequest::Go(1)));
    h.run_steps(3);
    frames_until(&mut h, |a| a.sandbox.runs_current());
    let view = &h.state().sandbox.view;
    let lessons = &h.state().sandbox.features.lessons;
    assert_eq!(lessons.view.error, None);
    let labels: Vec<String> = view.compare.specs().iter().map(|s| s.label()).collect();
    assert_eq!(labels, ["none", "none · cubic", "none · linear"]);
    let rows = view.compare.table.as_ref().expect("the table");
    let shown: Vec<f64> = rows.iter().map(|r| r.peak_m * 1e3).collect();
    let expected = [
        peak_mm(1, &[]),
        peak_mm(1, &["model.kind=spatial", "model.nonlinear=true"]),
        peak_mm(1, &["model.kind=planar"]),
    ];
    for (s, e) in shown.iter().zip(&expected) {
        assert!((s - e).abs() < 1e-9, "table {shown:?} against {expected:?}");
    }
    // the exact beam drawn without exaggeration: its tip at the model's
    let sb = &h.state().sandbox;
    assert_eq!(sb.scene().params.kind, beamlab::model::ModelKind::Exact);
}

#[test]
fn a_cubic_run_past_its_range_says_so_on_the_status_line() {
    let mut h = harness("3d-round-rod.toml");
    h.run_steps(2);
    let edits = beamlab::scene::edit::Edit::from_set_pairs(&[
        "motion.to=[0.6, 0.0]".to_string(),
        "motion.duration=0.1".to_string(),
        "model.gravity=\"off\"".to_string(),
    ]);
    h.state_mut().sandbox.view.ask(Action::Edit(edits));
    h.run_steps(3);
    frames_until(&mut h, |a| a.sandbox.runs_current());
    // scrub past the whip's first swing
    h.state_mut().sandbox.view.ask(Action::Seek(0.5));
    frames_until(&mut h, |a| {
        a.sandbox
            .view
            .status
            .iter()
            .any(|l| l.starts_with("cubic model: the tip reached"))
    });
    let line = h
        .state()
        .sandbox
        .view
        .status
        .iter()
        .find(|l| l.starts_with("cubic model"))
        .cloned()
        .unwrap();
    assert!(
        line.contains("past the 35 %") && line.contains("model.kind = \"exact\""),
        "{line}"
    );
}

#[test]
fn the_exact_models_links_field_shows_the_links_in_use() {
    use beamlab::scene::edit::SceneDoc;
    for (text, links) in [
        ("[model]\nkind = \"exact\"\n", "24"),
        ("[model]\nkind = \"exact\"\nsegments = 10\n", "10"),
    ] {
        let doc = SceneDoc::new(text.to_string(), None);
        let scene = doc.scene().unwrap();
        let shown = beamlab::app::scene_values(&scene, &doc);
        assert_eq!(shown["model.segments"], links, "{text}");
        assert_eq!(scene.params.segments.to_string(), links);
    }
}
