//! Snapshots of the panels, rendered by egui_kittest through wgpu (lavapipe
//! or llvmpipe here) and compared with the PNGs in tests/snapshots/.
//!
//! Each panel is shown with state computed from a preset scene, never from
//! a running thread, so the pictures are deterministic. Tolerances were
//! measured: the snapshots were made on lavapipe (Vulkan) and compared on
//! llvmpipe (GL); see `options`. `UPDATE_SNAPSHOTS=1 cargo test --test
//! ui_snapshots` rewrites them.

use std::path::Path;

use beamlab::app::{
    command_paths, compare_rows, mode_rows, panel_from_scene, scene_values, shaper_info,
};
use beamlab::scene::edit::SceneDoc;
use beamlab::ui::action::Action;
use beamlab::ui::{Canvas, ComparePanel, ScenePanel, beam_ui, compare_ui, shaper_ui};
use egui_kittest::kittest::Queryable as _;
use egui_kittest::{Harness, SnapshotOptions};

/// Per-pixel YIQ distance (kittest's default) and the pixels allowed past
/// it. Measured: the snapshots made on lavapipe (Vulkan) and the same panels
/// rendered on llvmpipe (GL, `WGPU_BACKEND=gl`) are byte-identical, so 0
/// pixels differ here; the 8 allowed are for another Mesa's anti-aliasing,
/// far fewer than a moved separator or a changed digit would fail.
fn options() -> SnapshotOptions {
    SnapshotOptions::new().threshold(0.6).max_failed_pixels(8)
}

fn open(name: &str) -> (SceneDoc, beamlab::scene::Scene) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    SceneDoc::open(&path).expect("the preset opens")
}

#[test]
fn beam_panel_snapshot() {
    let (doc, scene) = open("seed-1d-beam.toml");
    let mut panel = ScenePanel::default();
    panel.refresh(scene_values(&scene, &doc));
    panel.modes = mode_rows(&beamlab::sim::Analysis::of(&scene));
    let mut h = Harness::builder()
        .with_size(egui::vec2(330.0, 560.0))
        .wgpu()
        .build_ui_state(
            |ui, (p, out): &mut (ScenePanel, Vec<Action>)| beam_ui(ui, p, out),
            (panel, Vec::new()),
        );
    h.get_by_label("Beam").click();
    h.run();
    // the typed-value fields show the scene's values
    assert_eq!(h.get_by_label("length").value().as_deref(), Some("0.45"));
    h.remove_cursor();
    h.run();
    h.snapshot_options("beam_panel", &options());
}

#[test]
fn shaper_panel_snapshot() {
    let (_, scene) = open("seed-zv-shaped.toml");
    let mut p = panel_from_scene(&scene);
    p.info = shaper_info(&scene, &beamlab::sim::Analysis::of(&scene), &p);
    let mut h = Harness::builder()
        .with_size(egui::vec2(330.0, 540.0))
        .wgpu()
        .build_ui_state(
            |ui, (p, out): &mut (beamlab::ui::ShaperPanel, Vec<Action>)| shaper_ui(ui, p, out),
            (p, Vec::new()),
        );
    h.run();
    h.remove_cursor();
    h.run();
    h.snapshot_options("shaper_panel", &options());
}

#[test]
fn canvas_snapshot() {
    let (_, scene) = open("3d-circle-per-axis.toml");
    let mut c = Canvas::default();
    let (planned, shaped) = command_paths(&scene, &beamlab::sim::Analysis::of(&scene));
    c.planned = planned;
    c.shaped = shaped;
    c.center_m = [0.0, 0.0];
    c.half_extent_m = 0.08;
    c.tool = beamlab::ui::Tool::Waypoints;
    c.kind = "path".into();
    c.points = vec![[-0.05, -0.05], [0.05, -0.05], [0.05, 0.05]];
    let mut h = Harness::builder()
        .with_size(egui::vec2(420.0, 460.0))
        .wgpu()
        .build_ui_state(
            |ui, (c, out): &mut (Canvas, Vec<Action>)| {
                beamlab::ui::canvas::canvas_contents_ui(ui, c, out)
            },
            (c, Vec::new()),
        );
    h.run();
    h.remove_cursor();
    h.run();
    h.snapshot_options("canvas", &options());
}

#[test]
fn compare_panel_snapshot() {
    let (_, scene) = open("seed-paper-shapers.toml");
    let kinds: Vec<String> = ["zv", "none", "zvd", "ei"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let c = ComparePanel {
        extra: kinds[1..]
            .iter()
            .map(|k| beamlab::ui::compare_panel::VariantSpec::shaper(k))
            .collect(),
        scene_kind: kinds[0].clone(),
        table: compare_rows(&scene, &kinds),
        ..Default::default()
    };
    let rows = c.table.as_ref().unwrap();
    // the table is the compare command's: ZV leaves a small fraction of the unshaped residual
    assert_eq!(rows.len(), 4);
    assert!(rows[0].residual_pct < 5.0 && (rows[1].residual_pct - 100.0).abs() < 1e-9);
    let mut h = Harness::builder()
        .with_size(egui::vec2(420.0, 260.0))
        .wgpu()
        .build_ui_state(
            |ui, (c, out): &mut (ComparePanel, Vec<Action>)| compare_ui(ui, c, out),
            (c, Vec::new()),
        );
    h.get_by_label("Compare").click();
    h.run();
    h.remove_cursor();
    h.run();
    h.snapshot_options("compare_panel", &options());
}

#[test]
fn ident_panel_shows_the_values_in_use_and_asks_before_a_poor_result() {
    use beamlab::ui::{IdentExperiment, IdentState};
    let (_, scene) = open("seed-1d-beam.toml");
    let state = IdentState {
        experiment: IdentExperiment::Decay,
        noise: 0.01,
        ..Default::default()
    };
    let outcome = beamlab::app::run_ident(&scene, &state);
    assert!(outcome.error.is_none(), "{:?}", outcome.error);
    let m1 = outcome.modes[0].clone();
    let state = IdentState {
        outcome: Some(outcome.clone()),
        ..state
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(330.0, 440.0))
        .wgpu()
        .build_ui_state(ident_with_queue, (state, Vec::new()));
    h.get_by_label("Identify (experiment, record or video)")
        .click();
    h.run();
    // the row shows the mode in use, to the digits printed
    let row = format!(
        "mode 1  {:.4} Hz  ζ {:.5}  {}",
        m1.freq_hz,
        m1.damping_ratio,
        beamlab::ui::ident_panel::snr_text(m1.snr_db)
    );
    h.get_by_label(&row);
    h.get_by_label("Use f1, ζ1 for the shaper").click();
    h.run();
    assert_eq!(
        h.state().1,
        [Action::Identify(beamlab::ui::action::IdentifyAction::Use(
            m1.freq_hz,
            m1.damping_ratio
        ))],
        "a good identification is used at once"
    );
    h.remove_cursor();
    h.run();
    h.snapshot_options("ident_panel", &options());

    // a poor one asks first; Cancel keeps the shaper, Use anyway hands it over
    let mut poor = outcome;
    poor.poor = Some("mode 1 stands only 22.0 dB above the noise floor (under 30 dB)".into());
    let state = IdentState {
        outcome: Some(poor),
        ..Default::default()
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(330.0, 600.0))
        .build_ui_state(ident_with_queue, (state, Vec::new()));
    h.get_by_label("Identify (experiment, record or video)")
        .click();
    h.run();
    h.get_by_label("Use f1, ζ1 for the shaper").click();
    h.run();
    assert_eq!(h.state().1, []);
    assert!(h.state().0.confirm_use.is_some());
    h.get_by_label("Cancel").click();
    h.run();
    assert_eq!((&h.state().1[..], h.state().0.confirm_use), (&[][..], None));
    h.get_by_label("Use f1, ζ1 for the shaper").click();
    h.run();
    h.get_by_label("Use anyway").click();
    h.run();
    assert_eq!(
        h.state().1,
        [Action::Identify(beamlab::ui::action::IdentifyAction::Use(
            m1.freq_hz,
            m1.damping_ratio
        ))]
    );
}

/// The identify panel with the queue it asks on.
fn ident_with_queue(ui: &mut egui::Ui, (s, out): &mut (beamlab::ui::IdentState, Vec<Action>)) {
    beamlab::ui::ident_ui(ui, s, out)
}

#[test]
fn ident_panel_on_a_record_shows_what_was_read_and_repaired() {
    use beamlab::ui::IdentState;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/records/instruments/fault-saturation.csv");
    let opened = beamlab::app::run_record(&path, None);
    let outcome = opened.outcome;
    assert!(outcome.error.is_none(), "{:?}", outcome.error);
    assert!(opened.runs.is_empty());
    let state = IdentState {
        outcome: Some(outcome),
        record_path: "assets/records/instruments/fault-saturation.csv".into(),
        ..Default::default()
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(392.0, 760.0))
        .wgpu()
        .build_ui_state(ident_with_queue, (state, Vec::new()));
    h.get_by_label("Identify (experiment, record or video)")
        .click();
    h.run();
    h.get_by_label("what was read (1 repair)");
    h.remove_cursor();
    h.run();
    h.snapshot_options("ident_panel_record", &options());
}

#[test]
fn resonance_panel_shows_a_resonance_test_as_the_firmware_does() {
    use beamlab::ui::resonance_view::{ResonancePanel, resonance_panel_ui};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/records/instruments/klipper-adxl345-dump.csv");
    let view = beamlab::app::run_record(&path, None)
        .resonance
        .expect("an accelerometer's spectra");
    // the firmware's fit, the recommended one first, as `tune --method firmware` gives it
    let spectra = beamlab::ident::psd::resonance_spectra_of_csv(
        std::io::BufReader::new(std::fs::File::open(&path).unwrap()),
        "dump",
    )
    .unwrap();
    let t =
        beamlab::shaping::firmware::tune(&spectra.normalised_sum(), &Default::default()).unwrap();
    let best = &t.shapers[t.recommended];
    assert!(
        view.fits[0].starts_with(&format!(
            "recommended: {} at {:.1} Hz",
            best.name, best.freq_hz
        )),
        "{:?}",
        view.fits
    );
    assert_eq!(view.axes.len(), 4);
    let state = ResonancePanel {
        view: Some(view),
        ..Default::default()
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(392.0, 1000.0))
        .wgpu()
        .build_ui_state(
            |ui, (s, out): &mut (ResonancePanel, Vec<Action>)| resonance_panel_ui(ui, s, out),
            (state, Vec::new()),
        );
    h.run();
    // open by itself: a record with a resonance test is a printer's
    assert!(
        h.query_by_label_contains(&format!("Use {} at {:.1} Hz", best.name, best.freq_hz))
            .is_some()
    );
    h.remove_cursor();
    h.run();
    h.snapshot_options("resonance_panel", &options());
}
