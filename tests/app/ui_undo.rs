//! Undo and redo of every scene change, as a user gives them: a typed
//! field, a shaper key, "reset to preset", a lesson's step, each taken
//! back by Ctrl+Z and made again by Ctrl+Shift+Z, with the run, the
//! panels and the lesson's card following; and a challenge's sealed beam
//! never reachable by undo once it is left. A shipped preset opened offers
//! a file name of the user's own to save to (a copy in the preset's place
//! is the core's `library::users_copy`, tested there).

use crate::common::{harness, scene_path, type_into};
use beamlab::ui::action::{Action, LessonRequest};
use egui_kittest::kittest::Queryable;

/// Ctrl+Z.
fn undo(h: &mut egui_kittest::Harness<'static, crate::common::TestApp>) {
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(3);
}

/// Ctrl+Shift+Z.
fn redo(h: &mut egui_kittest::Harness<'static, crate::common::TestApp>) {
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run_steps(3);
}

#[test]
fn ctrl_z_takes_back_an_edit_a_shaper_key_and_a_reset_to_preset() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    let preset = h.state().scene().clone();
    h.get_by_label("Beam").click();
    h.run_steps(2);
    type_into(&mut h, "length", "0.3");
    assert_eq!(h.state().scene().params.beam.length_m, 0.3);
    // the EI key: the shaper changes, the length stays
    h.key_press(egui::Key::Num4);
    h.run_steps(3);
    assert_eq!(h.state().scene().shaper.name(), "ei");
    // reset to preset throws both away, and Ctrl+Z brings them back
    h.get_by_label("reset to preset").click();
    h.run_steps(3);
    assert_eq!(h.state().scene().params, preset.params);
    assert_eq!(h.state().scene().shaper.name(), "zv");
    assert!(
        h.query_by_label_contains("Ctrl+Z brings the edits back")
            .is_some()
    );
    undo(&mut h);
    assert_eq!(h.state().scene().shaper.name(), "ei");
    assert_eq!(h.state().scene().params.beam.length_m, 0.3);
    assert!(
        h.state().sandbox.doc().modified,
        "the edits are unsaved again"
    );
    undo(&mut h);
    assert_eq!(h.state().scene().shaper.name(), "zv");
    assert_eq!(h.state().scene().params.beam.length_m, 0.3);
    undo(&mut h);
    assert_eq!(h.state().scene().params, preset.params);
    // the panel shows what runs: its length field follows the undo
    assert_eq!(h.state().sandbox.view.scene.value("beam.length"), "0.45");
    // and forward again, to the reset
    redo(&mut h);
    redo(&mut h);
    assert_eq!(h.state().scene().shaper.name(), "ei");
    redo(&mut h);
    assert_eq!(h.state().scene().params, preset.params);
    // a new change after an undo starts a new branch: nothing to redo
    undo(&mut h);
    h.key_press(egui::Key::Num2);
    h.run_steps(3);
    assert!(!h.state().sandbox.view.can_redo_scene);
    // the buttons do what the keys do
    h.get_by_label("undo").click();
    h.run_steps(3);
    assert_eq!(h.state().scene().shaper.name(), "ei");
}

#[test]
fn ctrl_z_walks_a_lessons_steps_back_with_their_card() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    let lesson = scene_path("lessons/2-zv-two-impulses-cancel.toml");
    let ask = |h: &mut egui_kittest::Harness<'static, crate::common::TestApp>, r| {
        h.state_mut().sandbox.view.ask(Action::Lesson(r));
        h.run_steps(3);
    };
    ask(&mut h, LessonRequest::Open(lesson.clone()));
    let step0 = h.state().scene().clone();
    ask(&mut h, LessonRequest::Go(1));
    let step1 = h.state().scene().clone();
    assert_ne!(step0.shaper.name(), step1.shaper.name(), "the steps differ");
    undo(&mut h);
    let lessons = &h.state().sandbox.features.lessons.view;
    assert_eq!(lessons.step, 0, "the card is back at the first step");
    assert_eq!(h.state().scene().shaper.name(), step0.shaper.name());
    redo(&mut h);
    assert_eq!(h.state().sandbox.features.lessons.view.step, 1);
    assert_eq!(h.state().scene().shaper.name(), step1.shaper.name());
    // back past the lesson's opening: the scene before it, the card gone
    undo(&mut h);
    undo(&mut h);
    assert!(!h.state().sandbox.features.lessons.view.active());
    assert_eq!(
        h.state().sandbox.doc().path,
        Some(scene_path("seed-zv-shaped.toml"))
    );
}

#[test]
fn a_sealed_beam_is_never_reached_by_undo() {
    use beamlab::challenge::class::{self, ClassSpec};
    let base = std::fs::read_to_string(scene_path("seed-paper-shapers.toml")).unwrap();
    let class = class::make(&ClassSpec {
        seed: 5,
        level: beamlab::challenge::level::Level::Easy,
        mode: beamlab::challenge::Mode::Practice,
        students: vec![None],
        base: &base,
        base_path: "seed-paper-shapers.toml",
    })
    .unwrap();
    let file = crate::common::temp_file("ui-undo", "challenge-01.toml");
    std::fs::write(&file, class.challenges[0].to_text().unwrap()).unwrap();
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    h.key_press(egui::Key::Num4);
    h.run_steps(3);
    h.state_mut().sandbox.view.ask(Action::Open(file));
    h.run_steps(3);
    assert!(h.state().sandbox.features.challenge.is_open());
    let sealed = h.state().scene().params.clone();
    // no undo in a challenge: the scene before it is not brought back
    undo(&mut h);
    assert_eq!(h.state().scene().params, sealed);
    assert!(h.state().sandbox.features.challenge.is_open());
    // leave it: an undo then goes nowhere near the sealed beam
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Open(scene_path("seed-1d-beam.toml")));
    h.run_steps(3);
    assert!(!h.state().sandbox.features.challenge.is_open());
    assert!(!h.state().sandbox.view.can_undo_scene);
    undo(&mut h);
    assert_ne!(h.state().scene().params, sealed);
}

#[test]
fn an_opened_preset_offers_a_file_of_ones_own_to_save_to() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    // a preset from the menu, as shipped (the checkout's own files are the
    // shipped text, so none is marked as the user's copy)
    let presets = h.state().sandbox.view.presets.clone();
    assert!(
        presets.iter().all(|p| !p.0.contains("your copy")),
        "{presets:?}"
    );
    let (_, path) = presets
        .iter()
        .find(|p| p.0 == "seed-zv-shaped")
        .expect("the preset in the menu")
        .clone();
    h.state_mut().sandbox.view.ask(Action::Open(path.clone()));
    h.run_steps(3);
    assert_eq!(h.state().sandbox.doc().path, Some(path));
    // the field offers a file of the user's, not the shipped path
    assert_eq!(
        h.state().sandbox.view.scene.file_path,
        "my-seed-zv-shaped.toml"
    );
}
