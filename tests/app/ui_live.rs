//! The Live panel in the sandbox: a replay of a plucked ruler (the
//! records' generator's, `assets/records/plucked-ruler.csv`) connected to
//! from the panel streams on a worker thread; each pluck is listed with its
//! modes, the spread of f1 and ζ1 over them is shown, "Use f1, ζ1" designs
//! the scene's shaper at their mean, and "Save the record" writes what came
//! in as a record that reads back with no flag. A phone that never answers
//! leaves the window drawing while the worker waits, and is said in words.

use egui_kittest::kittest::Queryable as _;
use egui_kittest::{Harness, SnapshotOptions};

use crate::common::{TestApp, harness_sized, temp_file};
use beamlab::ui::action::Action;
use beamlab::ui::live_panel::{LivePanel, live_panel_ui, spread};

/// A sandbox with the Live section open and `address` typed.
fn with_address(address: &str) -> Harness<'static, TestApp> {
    let mut h = harness_sized("seed-zv-shaped.toml", egui::vec2(1280.0, 2400.0));
    beamlab::ui::open_sections(&h.ctx, &[("live".to_string(), true)]);
    h.run_steps(2);
    h.state_mut().sandbox.features.live.panel.address = address.to_string();
    h.run_steps(1);
    h
}

#[test]
fn a_replayed_ruler_streams_its_plucks_into_the_panel_and_their_mean_designs_the_shaper() {
    // a path relative to the repository (the tests' working folder), so
    // that the picture is the same wherever it is cloned
    let mut h = with_address("replay://assets/records/plucked-ruler.csv?speed=0");
    h.get_by_label("Connect").click();
    h.run_steps(2);
    h.state_mut().sandbox.features.live.finish();
    h.run_steps(2);
    let panel = h.state().sandbox.features.live.panel.clone();
    let view = panel.view.clone().expect("the stream's view");
    assert!(
        view.status.starts_with("connected: a replay of"),
        "{}",
        view.status
    );
    assert!(
        view.ended
            .as_deref()
            .is_some_and(|e| e.contains("all 4800 samples played")),
        "{:?}",
        view.ended
    );
    assert_eq!(view.plucks.len(), 3, "{:?}", view.plucks);
    assert_eq!(panel.recent, std::slice::from_ref(&panel.address));
    // the trace is the last 10 s, the spectrum peaks at the ruler's mode 1
    assert!((view.trace.last().unwrap()[0] - 24.0).abs() < 0.1 && view.trace[0][0] > 13.9);
    let peak = view
        .spectrum
        .iter()
        .fold([0.0, 0.0], |m, p| if p[1] > m[1] { *p } else { m });
    assert!((peak[0] - 5.1).abs() < 0.3, "{peak:?}");
    let s = spread(&view.plucks).unwrap();
    let ((f, fs), (z, _)) = (s.f_hz, s.zeta);
    assert_eq!(s.plucks, 3);
    assert!(
        (f / 5.1 - 1.0).abs() < 0.002 && fs < 0.01 && (z / 0.02 - 1.0).abs() < 0.05,
        "{f} ± {fs}, ζ {z}"
    );
    h.get_by_label_contains("over 3 plucks: f1 5.1000").click();
    h.get_by_label(&format!("Use f1 {f:.3} Hz, ζ1 {z:.4} for the shaper"))
        .click();
    h.run_steps(3);
    assert!((crate::common::designed_mode(&h).0 - f).abs() < 1e-9);
    // what came in, saved, reads back as a record with no flag
    let saved = temp_file("ui-live", "saved.csv");
    h.state_mut().sandbox.features.live.panel.save_to = saved.display().to_string();
    h.run_steps(1);
    h.get_by_label("Save the record").click();
    h.run_steps(3);
    let back = beamlab::ident::open::open_record(&saved, &Default::default())
        .unwrap()
        .remove(0);
    assert!(
        (back.rate_hz - 200.0).abs() < 1e-9 && back.report.units.starts_with("m/s²"),
        "{:?}",
        back.report
    );
    let _ = std::fs::remove_dir_all(saved.parent().unwrap());
    snapshot(panel);
}

/// The panel as it stands after the replay, alone, as a picture.
fn snapshot(panel: LivePanel) {
    let mut h = Harness::builder()
        .with_size(egui::vec2(392.0, 900.0))
        .wgpu()
        .build_ui_state(
            |ui, (s, out): &mut (LivePanel, Vec<Action>)| live_panel_ui(ui, s, out),
            (panel, Vec::new()),
        );
    beamlab::ui::open_sections(&h.ctx, &[("live".to_string(), true)]);
    h.run();
    h.remove_cursor();
    h.run();
    h.snapshot_options(
        "live_panel",
        &SnapshotOptions::new().threshold(0.6).max_failed_pixels(8),
    );
}

#[test]
fn a_phone_that_never_answers_leaves_the_window_drawing_and_is_said_in_words() {
    let mute = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = mute.local_addr().unwrap();
    let held = std::thread::spawn(move || mute.accept().map(|(s, _)| s));
    let mut h = with_address(&format!("phyphox://{addr}"));
    h.get_by_label("Connect").click();
    // frames go on while the worker waits on the phone
    h.run_steps(5);
    let view = h.state().sandbox.features.live.panel.view.clone().unwrap();
    assert!(
        view.status.starts_with("connecting to phyphox://"),
        "{}",
        view.status
    );
    assert!(h.query_by_label("Disconnect").is_some());
    h.state_mut().sandbox.features.live.finish();
    h.run_steps(2);
    let view = h.state().sandbox.features.live.panel.view.clone().unwrap();
    let ended = view.ended.unwrap_or_default();
    assert!(
        ended.contains("not connected") && ended.contains("did not answer within 2.0 s"),
        "{ended}"
    );
    assert!(h.query_by_label("Connect").is_some());
    drop(held);
}
