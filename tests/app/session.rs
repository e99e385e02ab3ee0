//! The sandbox's session: one analysis per edit, shared by the panels and
//! the physics threads, which load the new scene instead of being started
//! again; and the compare variants keep the scene's shaper options.

use std::process::Command;

use beamlab::model::galerkin::builds;
use beamlab::scene::edit::Edit;
use beamlab::ui::action::Action;

use crate::common;

/// Set in the child process that counts builds alone: the other tests of
/// this binary build models on their own threads at the same time, and the
/// count is the process's.
const ALONE: &str = "BEAMLAB_COUNT_BUILDS_ALONE";

#[test]
fn an_edit_builds_the_beams_matrices_once_and_every_reader_shares_them() {
    if std::env::var_os(ALONE).is_none() {
        let name = "session::an_edit_builds_the_beams_matrices_once_and_every_reader_shares_them";
        let out = Command::new(std::env::current_exe().unwrap())
            .args([name, "--exact", "--test-threads=1", "--nocapture"])
            .env(ALONE, "1")
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "the counting run failed:\n{text}");
        assert!(
            text.contains("1 passed"),
            "the counting run ran no test:\n{text}"
        );
        return;
    }
    // the default scene: ZV beside the unshaped run, a compare table
    let mut h = common::harness("seed-paper-shapers.toml");
    common::frames_until(&mut h, |a| a.sandbox.runs_current());
    let threads = h.state().sandbox.variant_snapshots().len();
    assert_eq!(threads, 2, "the scene and its unshaped twin");
    let f_before = h.state().sandbox.analysis().mode1().unwrap().freq_hz;
    let before = builds();
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Edit(vec![Edit::set("beam.length", "0.5")]));
    h.step();
    common::frames_until(&mut h, |a| a.sandbox.runs_current());
    for _ in 0..5 {
        h.step();
    }
    let built = builds() - before;
    assert_eq!(
        built, 1,
        "one edit built the matrices {built} times (the loader's check, the analysis, the shaper panel, the compare table and {threads} threads should share one)"
    );
    // and what was built is the new beam's: f₁ ∝ 1/L² exactly
    let f_after = h.state().sandbox.analysis().mode1().unwrap().freq_hz;
    let want = f_before * (0.45f64 / 0.5).powi(2);
    assert!(
        (f_after - want).abs() < 1e-9 * want,
        "{f_after} Hz against {want} Hz"
    );
    // the panels show the analysis' numbers, and the threads run the new beam
    let sb = &h.state().sandbox;
    assert_eq!(sb.view.scene.modes[0].freq_hz, f_after);
    assert!((sb.view.shaper.info.mode1_hz - f_after).abs() < 1e-12);
    assert!(sb.runs_current());
}

#[test]
fn the_threads_load_the_new_scene_and_are_not_started_again() {
    let mut h = common::harness("seed-paper-shapers.toml");
    common::frames_until(&mut h, |a| a.sandbox.runs_current());
    let ids: Vec<_> = h.state().sandbox.thread_ids();
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Edit(vec![Edit::set("beam.length", "0.4")]));
    h.step();
    common::frames_until(&mut h, |a| a.sandbox.runs_current());
    assert_eq!(h.state().sandbox.thread_ids(), ids, "the same threads");
    let gens: Vec<u64> = h
        .state()
        .sandbox
        .variant_snapshots()
        .iter()
        .map(|(_, s)| s.generation)
        .collect();
    assert_eq!(gens, [1, 1], "each loaded one new program");
}

#[test]
fn a_compare_variant_keeps_the_scenes_shaper_options() {
    // EI at a 10 % tolerance (the default is 5 %): the scene's own variant
    // and an EI2 variant beside it are designed at 10 %, not the default
    let (mut doc, _) =
        beamlab::scene::edit::SceneDoc::open(&common::scene_path("seed-zv-shaped.toml")).unwrap();
    let scene = doc
        .apply(&[
            Edit::set("shaper.kind", "\"ei\""),
            Edit::set("shaper.tolerance", "0.1"),
        ])
        .unwrap();
    let vtol_of = |k: &Option<beamlab::shaping::ShaperKind>| match k {
        Some(beamlab::shaping::ShaperKind::Ei {
            form: beamlab::shaping::EiForm::Closed { vtol },
            ..
        }) => *vtol,
        other => panic!("not a closed-form EI: {other:?}"),
    };
    assert_eq!(vtol_of(&scene.shaper.kind), 0.1);
    let own = beamlab::app::with_shaper_kind(&scene, "ei").unwrap();
    assert_eq!(
        own.shaper, scene.shaper,
        "the scene's own variant is the scene's shaper"
    );
    let ei2 = beamlab::app::with_shaper_kind(&scene, "ei2").unwrap();
    assert_eq!(
        vtol_of(&ei2.shaper.kind),
        0.1,
        "another kind takes the scene's tolerance"
    );
    // what the variant's run is shaped by: EI leaves V = V_tol at its design
    // point (docs/shaping.md §2), so 10 % there, not the default's 5 %
    let a = beamlab::sim::Analysis::of(&own);
    let imp = a.impulses.unwrap();
    let d = a.design.unwrap()[0][0];
    let v = beamlab::shaping::residual_vibration(&imp[0], d.freq_hz, d.damping_ratio);
    assert!(
        (v - 0.1).abs() < 0.005,
        "V at the design point {v}, want the scene's 0.1"
    );
}
