//! The sandbox in challenge mode: a challenge file dropped on the window
//! opens its panel and nothing of the beam (no Beam, Shaper or Identify
//! panel, no plot, no hidden value on screen; a shaper key does nothing);
//! a tap is run and identified to the hidden f1 within 1 %; "Use f1, ζ1"
//! fills the design; Submit writes a submission the class key checks and
//! shows the score card; another scene leaves the mode.

use std::sync::Arc;

use beamlab::challenge::class;
use beamlab::challenge::level::Level;
use beamlab::challenge::score::true_modes;
use beamlab::challenge::submission::Submission;
use egui_kittest::kittest::Queryable as _;

use crate::common::{Dropped, harness, scene_path, temp_file};

#[test]
fn a_challenge_opens_sealed_and_is_probed_shaped_and_submitted() {
    let base = std::fs::read_to_string(scene_path("seed-paper-shapers.toml")).unwrap();
    let (key, chs) = class::make(21, 1, Level::Easy, &base, "seed-paper-shapers.toml").unwrap();
    let ch = &chs[0];
    let file = temp_file("ui-challenge", "challenge-01.toml");
    let _ = std::fs::remove_file(beamlab::challenge::experiment::log_path(&file));
    std::fs::write(&file, ch.to_text()).unwrap();
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(file.clone())));
    h.run_steps(4);
    assert!(h.state().sandbox.view.challenge.is_some(), "challenge mode");
    assert!(h.query_by_label_contains("Your beam is sealed").is_some());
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

    h.get_by_label("Tap").click();
    h.run_steps(3);
    let v = h.state().sandbox.view.challenge.clone().unwrap();
    let m = v.outcome.as_ref().expect("the tap identified").modes[0].clone();
    println!(
        "sandbox challenge: tap identifies f1 {} Hz (hidden {f1} Hz)",
        m.freq_hz
    );
    assert!(
        (m.freq_hz / f1 - 1.0).abs() < 0.01,
        "{} against {f1}",
        m.freq_hz
    );
    assert_eq!(v.used, 1);
    h.get_by_label("Use f1, ζ1 for the shaper").click();
    h.run_steps(2);
    let out = temp_file("ui-challenge", "ada.json");
    {
        let v = h.state_mut().sandbox.view.challenge.as_mut().unwrap();
        assert_eq!(v.freq_hz, m.freq_hz);
        v.student = "Ada".into();
        v.out_path = out.display().to_string();
    }
    h.run_steps(1);
    h.get_by_label("Submit").click();
    h.run_steps(3);
    let sub = Submission::read(&out).expect("written");
    assert!(sub.checks(&key), "signed with the class key");
    assert_eq!((sub.student.as_str(), sub.experiments), ("Ada", 1));
    assert!(
        h.query_by_label_contains("of the unshaped move's")
            .is_some(),
        "the score card"
    );

    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(scene_path("seed-1d-beam.toml"))));
    h.run_steps(4);
    assert!(
        h.state().sandbox.view.challenge.is_none(),
        "another scene leaves the mode"
    );
    let _ = std::fs::remove_dir_all(file.parent().unwrap());
}

/// The challenge panel after a tap, rendered through wgpu and compared
/// with tests/snapshots/challenge_panel.png (the other panels' tolerance).
#[test]
fn challenge_panel_snapshot() {
    use beamlab::ui::action::Action;
    use beamlab::ui::challenge_panel::{ChallengeView, challenge_ui};
    let base = std::fs::read_to_string(scene_path("seed-paper-shapers.toml")).unwrap();
    let (_, chs) = class::make(21, 1, Level::Medium, &base, "seed-paper-shapers.toml").unwrap();
    let ch = &chs[0];
    let kind = beamlab::challenge::experiment::Kind::Tap;
    let m = beamlab::challenge::experiment::run(ch, kind, None, None, 1).unwrap();
    let csv = m.to_csv(ch, kind);
    let opened = beamlab::ident::open::open_reader(
        std::io::BufReader::new(csv.as_bytes()),
        "tap experiment 1",
        false,
        &Default::default(),
    )
    .unwrap();
    let outcome = beamlab::app::identified(&opened[0], "tap experiment 1".into());
    let view = ChallengeView {
        title: format!("Challenge {} (medium)", ch.public.id),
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
