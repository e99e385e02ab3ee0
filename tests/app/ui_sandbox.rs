//! The sandbox driven through its panels by egui_kittest, with no window:
//! widgets are found by their labels, clicked and typed into, and pointer
//! events are sent to the path canvas; the physics threads run for real.

use crate::common;

use beamlab::motion::MotionSpec;
use beamlab::ui::action::Action;
use common::{drag, frames_until, harness, plotted_residual_m, type_into};
use egui_kittest::kittest::Queryable as _;

#[test]
fn choosing_a_shaper_changes_the_plotted_residual() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(3);
    // the move ends at 0.3 s; ZV adds half a period (0.14 s)
    let unshaped = plotted_residual_m(&mut h, 1.0);
    assert!(unshaped > 1e-3, "the unshaped move rings: {unshaped} m");
    h.get_by_label("kind").click();
    h.run_steps(2);
    h.get_by_label("zv").click();
    h.run_steps(2);
    // the button is below the fold of the side panel: scroll to it, then click
    h.get_by_label("Apply to the run").scroll_to_me();
    h.run_steps(3);
    h.get_by_label("Apply to the run").click();
    h.run_steps(3);
    assert_eq!(
        h.state().scene().shaper.kind.as_ref().map(|k| k.name()),
        Some("zv".to_string())
    );
    let shaped = plotted_residual_m(&mut h, 1.0);
    // ZV at the model's own frequency: the residual all but vanishes
    assert!(
        shaped < 0.02 * unshaped,
        "shaped {shaped} m vs unshaped {unshaped} m"
    );
    // and the panel says so
    assert!(h.query_by_label_contains("V at mode 1").is_some());
}

#[test]
fn a_typed_value_is_applied_or_refused_inline_and_reset_restores_the_preset() {
    let mut h = harness("seed-1d-beam.toml");
    let preset = h.state().scene().params.clone();
    h.run_steps(2);
    h.get_by_label("Beam").click();
    h.run_steps(2);
    // not a number: refused before the loader, the scene kept
    type_into(&mut h, "length", "abc");
    assert!(h.query_by_label_contains("is not a number").is_some());
    assert_eq!(h.state().scene().params, preset);
    // out of range: refused by the loader with what is allowed
    type_into(&mut h, "length", "-0.2");
    assert!(
        h.query_by_label_contains("is not allowed").is_some(),
        "{:?}",
        h.state().sandbox.view.scene.errors
    );
    assert_eq!(h.state().scene().params, preset);
    // a good value: applied, the modes recomputed (f1 ∝ 1/L²)
    type_into(&mut h, "length", "0.3");
    let s = h.state().scene();
    assert_eq!(s.params.beam.length_m, 0.3);
    let f1 = h.state().sandbox.view.scene.modes[0].freq_hz;
    let f1_preset = 3.564;
    assert!(
        (f1 / f1_preset - (0.45f64 / 0.3).powi(2)).abs() < 0.01,
        "f1 = {f1}"
    );
    assert!(h.state().sandbox.doc().modified);
    assert!(h.state().sandbox.doc().text().contains("length = 0.3"));
    // reset to preset: the file as it is on disk
    h.get_by_label("reset to preset").click();
    h.run_steps(3);
    assert_eq!(h.state().scene().params, preset);
    assert!(!h.state().sandbox.doc().modified);
}

#[test]
fn a_path_drawn_on_the_canvas_becomes_the_motion_and_moves_the_hub() {
    let mut h = harness("seed-1d-beam.toml");
    h.state_mut().sandbox.view.canvas.open = true;
    h.state_mut().sandbox.view.canvas.snap = false;
    // a ±150 mm view (the scene's 50 mm move is framed tighter on opening)
    h.state_mut().sandbox.view.canvas.half_extent_m = 0.15;
    h.state_mut().sandbox.view.canvas.center_m = [0.05, 0.0];
    h.run_steps(3);
    let area = h
        .state()
        .sandbox
        .view
        .canvas
        .area
        .expect("the canvas is drawn");
    // a stroke from the left of the centre to the right, rising: X and Y
    let c = area.center();
    let stroke: Vec<egui::Pos2> = (0..=30)
        .map(|i| {
            let u = i as f32 / 30.0;
            egui::pos2(c.x - 80.0 + 160.0 * u, c.y + 40.0 - 80.0 * u * u)
        })
        .collect();
    drag(&mut h, &stroke);
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.sandbox.view.canvas.error, None);
    let MotionSpec::Drawn { points_m, .. } = &app.scene().motion else {
        panic!("the motion is {:?}", app.scene().motion);
    };
    assert!(points_m.len() >= 10, "{} points", points_m.len());
    let last = *points_m.last().unwrap();
    // the path leaves the X axis: the model became spatial
    assert_eq!(app.scene().params.kind, beamlab::model::ModelKind::Spatial);
    assert!(last[1] - points_m[0][1] > 0.02, "{points_m:?}");
    // the run is long enough for the drawn path, and the hub ends at its end
    let end = app.scene().duration_s;
    h.state_mut().sandbox.view.ask(Action::Seek(end));
    frames_until(&mut h, |a| a.sandbox.snapshot().t_s >= end - 0.01);
    let hub = h.state().sandbox.snapshot().point.hub_m;
    assert!(
        (hub[0] - last[0]).hypot(hub[1] - last[1]) < 1e-3,
        "hub {hub:?}, drawn end {last:?}"
    );
    // Ctrl+Z takes the stroke back: no path, the hub holds
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(3);
    assert!(h.state().sandbox.view.canvas.points.is_empty());
    assert!(
        matches!(&h.state().scene().motion, MotionSpec::Hold { .. }),
        "{:?}",
        h.state().scene().motion
    );
    // and Ctrl+Shift+Z brings it back
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run_steps(3);
    assert!(matches!(
        &h.state().scene().motion,
        MotionSpec::Drawn { .. }
    ));
}

#[test]
fn waypoints_are_added_moved_and_undone_with_the_keyboard() {
    let mut h = harness("seed-1d-beam.toml");
    h.state_mut().sandbox.view.canvas.open = true;
    h.state_mut().sandbox.view.canvas.tool = beamlab::ui::Tool::Waypoints;
    h.run_steps(3);
    let area = h.state().sandbox.view.canvas.area.unwrap();
    let c = area.center();
    for p in [
        c + egui::vec2(-60.0, 0.0),
        c + egui::vec2(0.0, 0.0),
        c + egui::vec2(0.0, -60.0),
    ] {
        drag(&mut h, &[p]);
        h.run_steps(2);
    }
    let app = h.state();
    let MotionSpec::Path { points_m, .. } = &app.scene().motion else {
        panic!("the motion is {:?}", app.scene().motion);
    };
    assert_eq!(points_m.len(), 3);
    // snapped to the 10 mm grid
    for p in points_m {
        for v in p {
            assert!((v / 0.01 - (v / 0.01).round()).abs() < 1e-9, "{p:?}");
        }
    }
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(3);
    let MotionSpec::Path { points_m, .. } = &h.state().scene().motion else {
        panic!()
    };
    assert_eq!(points_m.len(), 2);
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run_steps(3);
    let MotionSpec::Path { points_m, .. } = &h.state().scene().motion else {
        panic!()
    };
    assert_eq!(points_m.len(), 3);
}

#[test]
fn jogging_on_the_canvas_moves_the_hub_with_the_shaper_delay() {
    let mut h = harness("seed-zv-shaped.toml");
    h.state_mut().sandbox.view.canvas.open = true;
    h.state_mut().sandbox.view.canvas.tool = beamlab::ui::Tool::Jog;
    h.run_steps(3);
    let area = h.state().sandbox.view.canvas.area.unwrap();
    let c = area.center();
    // press and hold 40 points to the right of the centre
    let target = c + egui::vec2(40.0, 0.0);
    h.input_mut().events.push(egui::Event::PointerMoved(c));
    h.step();
    h.input_mut().events.push(egui::Event::PointerButton {
        pos: c,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.step();
    h.input_mut().events.push(egui::Event::PointerMoved(target));
    frames_until(&mut h, |a| a.sandbox.snapshot().jog_target_m.is_some());
    let goal = h.state().sandbox.snapshot().jog_target_m.unwrap();
    assert!(
        goal[0] > 0.0,
        "the target is right of where the hub was: {goal:?}"
    );
    // hold it there: the hub follows the tracking filter to the target
    let start = h.state().sandbox.snapshot().t_s;
    frames_until(&mut h, |a| a.sandbox.snapshot().t_s > start + 1.5);
    let snap = h.state().sandbox.snapshot();
    let hub = snap.point.hub_m;
    assert!(
        (hub[0] - goal[0]).hypot(hub[1] - goal[1]) < 1e-4,
        "hub {hub:?} goal {goal:?}"
    );
    // the shaped command lags the unshaped one: ZV's half period
    let lag = snap
        .history_points()
        .filter(|p| p.t_s > start)
        .map(|p| (p.cmd_m[0] - p.ref_m[0]).abs())
        .fold(0.0f64, f64::max);
    assert!(lag > 1e-4, "the shaper delay is visible: {lag}");
}

#[test]
fn a_failing_file_leaves_the_scene_and_says_why() {
    let mut h = harness("seed-1d-beam.toml");
    let before = h.state().scene().params.clone();
    let dir = std::env::temp_dir().join(format!("beamlab-ui-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[beam]\nlength = -3\n").unwrap();
    h.state_mut().sandbox.view.ask(Action::Open(bad.clone()));
    h.run_steps(3);
    assert_eq!(h.state().scene().params, before);
    let notice = h.state().sandbox.view.notice.clone().expect("a notice");
    assert!(notice.problem, "a file not opened is a problem");
    let notice = notice.text;
    assert!(
        notice.contains("bad.toml") && notice.contains("beam.length"),
        "{notice}"
    );
    assert!(h.query_by_label_contains("not opened").is_some());
    // saving over an existing file asks first; then the text is written whole
    let target = dir.join("saved.toml");
    std::fs::write(&target, "keep me").unwrap();
    h.state_mut().sandbox.view.ask(Action::Save(target.clone()));
    h.run_steps(2);
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    h.get_by_label("Overwrite").click();
    h.run_steps(3);
    let saved = std::fs::read_to_string(&target).unwrap();
    assert_eq!(saved, h.state().sandbox.doc().text());
    assert_eq!(
        beamlab::scene::load(&target, &[]).unwrap().params,
        h.state().scene().params
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_that_diverges_shows_a_banner_whose_undo_recovers() {
    use beamlab::scene::edit::Edit;
    let mut h = harness("3d-round-rod.toml");
    let good = h.state().scene().params.clone();
    // a 3 m hub jump in 50 ms: far past what the cubic model can follow
    h.state_mut().sandbox.view.ask(Action::Edit(vec![
        Edit::set("motion.to", "[3.0, 0.0]"),
        Edit::set("motion.duration", "0.05"),
    ]));
    h.run_steps(2);
    h.state_mut().sandbox.view.ask(Action::Seek(2.0));
    frames_until(&mut h, |a| a.sandbox.view.error.is_some());
    h.run_steps(2);
    assert!(h.query_by_label_contains("The run stopped").is_some());
    // the status says it stopped, and when, instead of a frozen deflection
    let status = h.state().sandbox.view.status.join("\n");
    assert!(status.contains("tip: stopped at t = "), "{status}");
    assert!(!status.contains("tip = "), "{status}");
    // Reset runs the same scene: it fails again, still reported, nothing crashed
    h.get_by_label("Reset the run").click();
    h.run_steps(2);
    h.state_mut().sandbox.view.ask(Action::Seek(2.0));
    frames_until(&mut h, |a| a.sandbox.view.error.is_some());
    // undo the change: the scene before it, running cleanly
    h.get_by_label("Undo the last change").click();
    h.run_steps(3);
    assert_eq!(h.state().scene().params, good);
    h.state_mut().sandbox.view.ask(Action::Seek(2.0));
    frames_until(&mut h, |a| a.sandbox.snapshot().t_s >= 2.0 - 1e-9);
    h.run_steps(2);
    assert_eq!(h.state().sandbox.view.error, None);
    assert!(h.query_by_label_contains("The run stopped").is_none());
}

#[test]
fn compare_runs_up_to_four_variants_drawn_plotted_and_tabled() {
    let mut h = harness("seed-paper-shapers.toml");
    h.run_steps(2);
    // a shaped preset starts beside its unshaped run
    assert_eq!(h.state().sandbox.variant_snapshots().len(), 2);
    h.get_by_label("Compare").click();
    h.run_steps(2);
    h.get_by_label("add a variant").click();
    h.run_steps(2);
    h.get_by_label("add a variant").click();
    h.run_steps(3);
    let labels: Vec<String> = h
        .state()
        .sandbox
        .variant_snapshots()
        .into_iter()
        .map(|(l, _)| l)
        .collect();
    assert_eq!(labels, ["zv", "none", "zvd", "ei"]);
    // no fifth
    h.get_by_label("add a variant").click();
    h.run_steps(2);
    assert_eq!(h.state().sandbox.variant_snapshots().len(), 4);
    // every variant is a beam in the picture and a curve in the tip plot
    let end = h.state().scene().duration_s;
    h.state_mut().sandbox.view.ask(Action::Seek(end));
    frames_until(&mut h, |a| {
        a.sandbox
            .variant_snapshots()
            .iter()
            .all(|(_, s)| s.t_s >= end - 1e-9)
    });
    h.run_steps(2);
    let app = h.state_mut();
    let frame = app.sandbox.frame();
    assert_eq!(frame.beams.len(), 4);
    // each beam is labelled by its shaper at its tip
    let labels = app.sandbox.beam_labels();
    let names: Vec<&str> = labels.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["zv", "none", "zvd", "ei"]);
    for ((_, at), beam) in labels.iter().zip(&frame.beams) {
        assert_eq!(Some(at), beam.centerline.last());
    }
    assert_eq!(app.sandbox.view.plots.variants.len(), 3);
    // the table: the unshaped row is the 100 % reference, the shapers far below it
    let rows = app.sandbox.view.compare.table.clone().unwrap();
    assert_eq!(rows.len(), 4);
    assert!((rows[1].residual_pct - 100.0).abs() < 1e-9);
    for r in [&rows[0], &rows[2], &rows[3]] {
        assert!(r.residual_pct < 10.0, "{r:?}");
    }
    // and the plotted curves agree with the table: the unshaped tip rings longest
    let late = |pts: &[[f64; 2]]| {
        pts.iter()
            .filter(|p| p[0] > 1.5)
            .fold(0.0f64, |m, p| m.max(p[1].abs()))
    };
    let v = &app.sandbox.view.plots.variants;
    assert!(late(&v[0].1) > 10.0 * late(&v[1].1), "none vs zvd");
}

#[test]
fn closing_with_unsaved_edits_asks_and_saves_or_discards() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    // nothing edited: the window may close at once
    assert!(h.state_mut().sandbox.request_close());
    h.get_by_label("Beam").click();
    h.run_steps(2);
    type_into(&mut h, "length", "0.4");
    assert!(h.state().sandbox.doc().modified);
    // edited: asked first; Cancel stays
    assert!(!h.state_mut().sandbox.request_close());
    h.run_steps(2);
    assert!(h.query_by_label_contains("not saved").is_some());
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert!(!h.state().sandbox.quit);
    assert!(h.query_by_label_contains("not saved").is_none());
    // Save and quit writes the edits to the file field's path, then quits
    let dir = std::env::temp_dir().join(format!("beamlab-close-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let target = dir.join("edited.toml");
    h.state_mut().sandbox.view.scene.file_path = target.display().to_string();
    assert!(!h.state_mut().sandbox.request_close());
    h.run_steps(2);
    h.get_by_label("Save and quit").click();
    h.run_steps(2);
    assert!(h.state().sandbox.quit);
    let back = beamlab::scene::load(&target, &[]).unwrap();
    assert_eq!(back.params.beam.length_m, 0.4);
    // Quit without saving leaves the file as it was
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    h.get_by_label("Beam").click();
    h.run_steps(2);
    type_into(&mut h, "length", "0.35");
    h.state_mut().sandbox.view.scene.file_path = target.display().to_string();
    assert!(!h.state_mut().sandbox.request_close());
    h.run_steps(2);
    h.get_by_label("Quit without saving").click();
    h.run_steps(2);
    assert!(h.state().sandbox.quit);
    assert_eq!(
        beamlab::scene::load(&target, &[])
            .unwrap()
            .params
            .beam
            .length_m,
        0.4
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The shaper panel's "auto f" and "auto ζ" show the design values in use,
/// read from the model, not the panel's defaults: mode 1 of the seed beam;
/// per axis on the strip, whose two bending directions differ.
#[test]
fn auto_f_and_zeta_show_the_values_the_shaper_is_designed_at() {
    use beamlab::model::frequencies::natural_modes;
    for (scene, per_axis) in [
        ("seed-zv-shaped.toml", false),
        ("3d-circle-per-axis.toml", true),
    ] {
        let mut h = harness(scene);
        h.run_steps(3);
        let modes = natural_modes(&h.state().scene().params).unwrap();
        let hz = |a: usize| {
            let f = modes[a].modes[0].freq_hz;
            let digits = (3 - f.log10().floor() as i32).clamp(0, 6) as usize;
            format!("{f:.digits$} Hz")
        };
        let zeta = |a: usize| format!("{:.4}", modes[a].modes[0].damping_ratio.min(0.19));
        let (f_text, z_text) = if per_axis {
            (
                format!("x {} · y {}", hz(0), hz(1)),
                format!("x {} · y {}", zeta(0), zeta(1)),
            )
        } else {
            (hz(0), zeta(0))
        };
        assert!(
            f_text != "3.500 Hz",
            "the model's value is not the panel default"
        );
        h.get_by_label(&f_text);
        h.get_by_label(&z_text);
        // turning auto off starts the field from the value in use
        h.get_by_label("auto f").click();
        h.run_steps(3);
        let f1 = modes[0].modes[0].freq_hz;
        let shown = h.state().sandbox.view.shaper.freq_hz;
        assert!((shown - f1).abs() < 1e-9, "{scene}: {shown} vs {f1}");
    }
}

/// A quarter circle drawn on the canvas with "snap to grid" on (the
/// default) is not a staircase: the planned hub path stays within 1 mm of
/// the circle the pointer traced.
#[test]
fn a_quarter_circle_drawn_with_snap_on_stays_a_circle() {
    let mut h = harness("seed-1d-beam.toml");
    h.state_mut().sandbox.view.canvas.open = true;
    assert!(
        h.state().sandbox.view.canvas.snap,
        "snapping is on by default"
    );
    h.run_steps(3);
    let canvas = &h.state().sandbox.view.canvas;
    let area = canvas.area.expect("the canvas is drawn");
    // the canvas's own mapping: the shorter side spans ±half_extent_m
    let scale_px_per_m = 0.5 * area.width().min(area.height()) as f64 / canvas.half_extent_m;
    let (center_m, c) = (canvas.center_m, area.center());
    let to_world = |p: egui::Pos2| {
        [
            center_m[0] + (p.x - c.x) as f64 / scale_px_per_m,
            center_m[1] - (p.y - c.y) as f64 / scale_px_per_m,
        ]
    };
    // a quarter circle of 70 screen points about a centre left of the middle
    let (ox, oy, r_px) = (c.x - 40.0, c.y + 30.0, 70.0f32);
    let stroke: Vec<egui::Pos2> = (0..=60)
        .map(|i| {
            let a = std::f32::consts::FRAC_PI_2 * i as f32 / 60.0;
            egui::pos2(ox + r_px * a.cos(), oy - r_px * a.sin())
        })
        .collect();
    drag(&mut h, &stroke);
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.sandbox.view.canvas.error, None);
    assert!(matches!(&app.scene().motion, MotionSpec::Drawn { .. }));
    let o = to_world(egui::pos2(ox, oy));
    let r_m = r_px as f64 / scale_px_per_m;
    let (planned, _) = beamlab::app::command_paths(app.scene(), app.sandbox.analysis());
    assert!(planned.len() > 100);
    let worst = planned
        .iter()
        .map(|p| ((p[0] - o[0]).hypot(p[1] - o[1]) - r_m).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-3,
        "the planned path leaves the circle by {worst} m"
    );
}
