//! The sandbox driven through its panels by egui_kittest, with no window:
//! widgets are found by their labels, clicked and typed into, and pointer
//! events are sent to the path canvas; the physics threads run for real.

use crate::common;

use beamlab::motion::MotionSpec;
use beamlab::ui::action::Action;
use common::{TestApp, drag, frames_until, harness, plotted_residual_m, type_into};
use egui_kittest::Harness;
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

/// The plots: legends in a row of their own that can be hidden, a plot that
/// pops out into its own window, and exports of what is visible (CSV data,
/// SVG and PNG figures) that never overwrite an earlier file.
#[test]
fn plots_hide_legends_pop_out_and_export_what_is_visible() {
    let mut h = harness("seed-zv-shaped.toml");
    let dir = std::env::temp_dir().join(format!("beamlab-plots-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    h.state_mut().sandbox.view.plots.export_dir = dir.clone();
    // let the run fill the plots
    h.state_mut().sandbox.view.playing = true;
    frames_until(&mut h, |a| a.sandbox.view.plots.samples.len() > 200);
    h.state_mut().sandbox.view.playing = false;
    h.run_steps(2);
    assert!(
        h.query_by_label("— tip x").is_some(),
        "the legend row shows"
    );
    h.get_by_label("legends").click();
    h.run_steps(2);
    assert!(h.query_by_label("— tip x").is_none(), "and hides");
    // CSV of the tip plot (the first of the CSV buttons), twice: two files
    for _ in 0..2 {
        h.get_all_by_label("CSV").next().unwrap().click();
        h.run_steps(2);
    }
    let first = dir.join("beamlab-tip-deflection-1.csv");
    let text = std::fs::read_to_string(&first).unwrap();
    assert!(dir.join("beamlab-tip-deflection-2.csv").exists());
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("series,t [s],tip deflection [mm]"));
    let visible = h.state().sandbox.view.plots.visible_s.clone();
    let t = visible
        .iter()
        .find(|(n, _)| n == "tip deflection")
        .unwrap()
        .1;
    let rows: Vec<(String, f64, f64)> = lines
        .map(|l| {
            // from the right: a quoted name may hold a comma
            let f: Vec<&str> = l.rsplitn(3, ',').collect();
            (
                f[2].trim_matches('"').to_string(),
                f[1].parse().unwrap(),
                f[0].parse().unwrap(),
            )
        })
        .collect();
    assert!(rows.len() > 200, "{} rows", rows.len());
    assert!(
        rows.iter().any(|r| r.0 == "tip x, none"),
        "the ghost's curve, quoted"
    );
    assert!(rows.iter().all(|r| r.1 >= t[0] && r.1 <= t[1]));
    // the data are the plotted tip deflection in mm
    let tip_x: Vec<&(String, f64, f64)> = rows.iter().filter(|r| r.0 == "tip x").collect();
    let peak = tip_x.iter().fold(0.0f64, |m, r| m.max(r.2.abs()));
    let plotted = h
        .state()
        .sandbox
        .view
        .plots
        .samples
        .iter()
        .filter(|s| s.t_s >= t[0] && s.t_s <= t[1])
        .fold(0.0f64, |m, s| m.max(1e3 * s.tip_deflection_m[0].abs()));
    assert!((peak - plotted).abs() < 1e-9, "{peak} vs {plotted}");
    // SVG and PNG of the hub plot
    h.get_all_by_label("SVG").nth(1).unwrap().click();
    h.run_steps(2);
    h.get_all_by_label("PNG").nth(1).unwrap().click();
    h.run_steps(2);
    let svg = std::fs::read_to_string(dir.join("beamlab-hub-1.svg")).unwrap();
    assert!(svg.contains("hub x (mm)") && svg.contains("time (s)"));
    assert!(image::open(dir.join("beamlab-hub-1.png")).is_ok());
    // pop out: the plot in a window of its own, closed again by its button
    h.get_all_by_label("pop out").next().unwrap().click();
    h.run_steps(3);
    assert!(h.query_by_label("tip deflection (window)").is_some());
    assert_eq!(
        h.state().sandbox.view.plots.popped.as_deref(),
        Some("tip deflection")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Presentation mode from the keyboard: F11 hides the panels and shows the
/// readouts, each at least 4 % of the window's height, with the values in
/// use; 2 switches the shaper to ZV, 1 to none; Space pauses; F11 leaves.
#[test]
fn presentation_mode_is_driven_by_the_keyboard() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(3);
    assert!(h.query_by_label("Shaper").is_some(), "the side panel shows");
    h.key_press(egui::Key::F11);
    h.run_steps(3);
    assert!(h.state().sandbox.view.present);
    assert!(h.query_by_label("Shaper").is_none(), "the panels give way");
    let window_h = 1800.0 * 1.0; // the harness's height in points
    for label in ["tip", "residual", "shaper"] {
        let r = h.get_by_label(label).rect();
        // points at presentation zoom: the readout's share of the window
        assert!(
            r.height() * beamlab::app::sandbox::PRESENT_ZOOM >= 0.04 * window_h,
            "{label}: {} high",
            r.height()
        );
    }
    assert!(
        h.query_by_label("none (unshaped)").is_some(),
        "{:?}",
        h.state().sandbox.readouts()
    );
    // 2: ZV, designed at the model's mode 1, and the readout says so
    h.key_press(egui::Key::Num2);
    frames_until(&mut h, |a| a.scene().shaper.kind.is_some());
    h.run_steps(3);
    assert_eq!(h.state().scene().shaper.name(), "zv");
    let f1 = beamlab::model::frequencies::natural_modes(&h.state().scene().params).unwrap()[0]
        .modes[0]
        .freq_hz;
    assert!(
        h.query_by_label(&format!("ZV at {f1:.3} Hz")).is_some(),
        "{:?}",
        h.state().sandbox.readouts()
    );
    // Space pauses, 1 goes back to unshaped, F11 brings the panels back
    let playing = h.state().sandbox.view.playing;
    h.key_press(egui::Key::Space);
    h.run_steps(2);
    assert_eq!(h.state().sandbox.view.playing, !playing);
    h.key_press(egui::Key::Num1);
    frames_until(&mut h, |a| a.scene().shaper.kind.is_none());
    h.key_press(egui::Key::F11);
    h.run_steps(3);
    assert!(!h.state().sandbox.view.present);
    assert!(h.query_by_label("Shaper").is_some());
}

/// A lesson from the Lessons menu: its step's card over the 3D view, the
/// step's edits in the scene, Next and Back, and the arrow keys walking the
/// steps.
#[test]
fn a_lesson_opens_from_the_menu_and_walks_its_steps() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    h.get_by_label("Lessons").click();
    h.run_steps(2);
    h.get_by_label("1. Why a fast move rings").click();
    h.run_steps(3);
    assert_eq!(h.state().sandbox.view.lesson.error, None);
    assert!(
        h.query_by_label("A quick move, no shaping").is_some(),
        "the card shows step 1"
    );
    assert!(
        h.state().scene().shaper.kind.is_none(),
        "step 1 is unshaped"
    );
    let duration = |h: &Harness<'static, TestApp>| match &h.state().scene().motion {
        MotionSpec::Move { duration_s, .. } => duration_s.expect("a timed move"),
        other => panic!("{other:?}"),
    };
    assert!((duration(&h) - 0.1).abs() < 1e-12);
    h.get_by_label("Next").click();
    h.run_steps(3);
    assert!(h.query_by_label("The same move, twice as slow").is_some());
    assert!((duration(&h) - 0.3).abs() < 1e-12, "step 2 slows the move");
    // the arrows walk the steps while a lesson is open
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(3);
    assert_eq!(h.state().sandbox.view.lesson.step, 2);
    assert!(h.query_by_label("The shape of the ringing").is_some());
    h.key_press(egui::Key::ArrowLeft);
    h.run_steps(3);
    h.get_by_label("Back").click();
    h.run_steps(3);
    assert_eq!(h.state().sandbox.view.lesson.step, 0);
    assert!((duration(&h) - 0.1).abs() < 1e-12, "back to the quick move");
    h.get_by_label("Leave the lesson").click();
    h.run_steps(2);
    assert!(!h.state().sandbox.view.lesson.active());
    assert!(h.query_by_label("A quick move, no shaping").is_none());
}

/// The picture is painted in egui's own pass (the custom-3D pattern): the
/// central panel paints the app's paint callback over its whole rectangle,
/// under the overlay text, and nothing in its place without one.
#[test]
fn the_3d_view_paints_the_picture_callback_over_the_central_panel() {
    use std::sync::Arc;
    let mut h = harness("seed-1d-beam.toml");
    // the app's callback is an egui-wgpu one; any value stands in for it here
    let marker: Arc<dyn std::any::Any + Send + Sync> = Arc::new(4242_u32);
    h.state_mut().sandbox.view3d.picture = Some(marker.clone());
    h.run_steps(3);
    // the picture's frame (the window makes one before each egui pass)
    // gives the view its overlay text
    let app = h.state_mut();
    let _ = app.sandbox.frame();
    h.run_steps(1);
    let rect = h.state().sandbox.view3d.rect;
    let ours = |c: &egui::epaint::ClippedShape| match &c.shape {
        egui::Shape::Callback(cb) if Arc::ptr_eq(&cb.callback, &marker) => Some(cb.rect),
        _ => None,
    };
    let painted: Vec<egui::Rect> = h.output().shapes.iter().filter_map(ours).collect();
    assert_eq!(painted, [rect], "one callback, over the view's rectangle");
    // it comes before the overlay text, so the text is drawn over the picture
    let shapes = &h.output().shapes;
    let at = shapes.iter().position(|c| ours(c).is_some()).unwrap();
    let text_after = shapes[at..]
        .iter()
        .any(|c| matches!(&c.shape, egui::Shape::Text(t) if t.galley.text().contains("grid")));
    assert!(text_after, "the grid's scale is painted over the picture");
    h.state_mut().sandbox.view3d.picture = None;
    h.run_steps(2);
    assert!(!h.output().shapes.iter().any(|c| ours(c).is_some()));
}

/// The 3D view is the central panel's widget: egui's pointer drives the
/// camera (drag orbits, right-drag pans, scroll zooms) and Shift+drag jogs
/// the hub to the point of the floor under the pointer.
#[test]
fn the_3d_view_takes_the_pointer_orbit_pan_zoom_and_shift_drag_jog() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(3);
    let rect = h.state().sandbox.view3d.rect;
    assert!(
        rect.width() > 400.0 && rect.height() > 300.0,
        "the view takes the central panel: {rect:?}"
    );
    let c = rect.center();
    let before = h.state().sandbox.camera;
    drag(
        &mut h,
        &[c, c + egui::vec2(30.0, 0.0), c + egui::vec2(60.0, 10.0)],
    );
    let after = h.state().sandbox.camera;
    assert!(
        (after.yaw_rad - before.yaw_rad).abs() > 0.2,
        "a drag orbits: yaw {} -> {}",
        before.yaw_rad,
        after.yaw_rad
    );
    // a drag that starts on a side panel does not move the camera
    let side = egui::pos2(100.0, 900.0);
    drag(&mut h, &[side, side + egui::vec2(60.0, 0.0)]);
    assert_eq!(h.state().sandbox.camera.yaw_rad, after.yaw_rad);
    // scroll over the view zooms in
    let d0 = h.state().sandbox.camera.distance_m;
    h.input_mut().events.push(egui::Event::PointerMoved(c));
    h.input_mut().events.push(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, 200.0),
        modifiers: egui::Modifiers::NONE,
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
    });
    h.run_steps(20);
    let d1 = h.state().sandbox.camera.distance_m;
    assert!(d1 < 0.95 * d0, "scrolling zooms in: {d0} -> {d1}");
    // Shift+drag: the hub is sent to the floor point under the pointer
    let target = c + egui::vec2(80.0, 0.0);
    let shift = egui::Modifiers::SHIFT;
    h.input_mut().events.push(egui::Event::PointerMoved(c));
    h.input_mut()
        .events
        .push(egui::Event::ModifiersChanged(shift));
    h.step();
    h.input_mut().events.push(egui::Event::PointerButton {
        pos: c,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: shift,
    });
    h.step();
    h.input_mut().events.push(egui::Event::PointerMoved(target));
    frames_until(&mut h, |a| a.sandbox.snapshot().jog_target_m.is_some());
    let goal = h.state().sandbox.snapshot().jog_target_m.unwrap();
    let cam = h.state().sandbox.camera;
    let v = h.state().sandbox.view3d.rect;
    let local = target - v.min;
    let want = cam
        .pick_plane_z(local.x, local.y, v.width() as u32, v.height() as u32, 0.0)
        .unwrap();
    assert!(
        (goal[0] - f64::from(want.x)).abs() < 1e-4 && (goal[1] - f64::from(want.y)).abs() < 1e-4,
        "jog target {goal:?}, floor point under the pointer {want:?}"
    );
}

/// The mistune slider sets the true beam against the design: the shaper
/// keeps its design (auto f still shows the nominal 3.564 Hz and the delay
/// stays), the run's beam rings 10 % higher, the sensitivity curve's mode
/// mark moves to 1.1 × f_design and reads ZV's V there (the closed form
/// V(ω) of the impulses, computed here), and the plotted residual grows.
#[test]
fn the_mistune_slider_moves_the_true_beam_not_the_design() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(3);
    let tuned = plotted_residual_m(&mut h, 1.0);
    let before = h.state().sandbox.view.shaper.info.clone();
    assert!(
        h.query_by_label_contains("Apply to the run").is_some(),
        "the panel is shown"
    );
    assert!(
        h.query_all_by_label_contains("mistune").next().is_some(),
        "the slider is shown"
    );
    h.state_mut().sandbox.view.ask(Action::Mistune(10.0));
    h.run_steps(3);
    let app = h.state();
    assert!((app.scene().freq_error - 0.1).abs() < 1e-12);
    assert!((app.sandbox.view.shaper.mistune_pct - 10.0).abs() < 1e-9);
    let info = &app.sandbox.view.shaper.info;
    assert_eq!(info.impulses, before.impulses, "the design is unchanged");
    let r = info.true_ratios[0];
    assert!((r - 1.1).abs() < 1e-6, "mode 1 at {r} × f_design");
    // V of the shaper's impulses at the true mode 1, by its closed form
    let m1 = beamlab::model::frequencies::natural_modes(&app.scene().params).unwrap()[0].modes[0];
    assert!(
        (m1.freq_hz / before.mode1_hz - 1.1).abs() < 1e-6,
        "the beam rings 10 % higher"
    );
    let (f, z) = (m1.freq_hz, m1.damping_ratio);
    let w = 2.0 * std::f64::consts::PI * f;
    let wd = w * (1.0 - z * z).sqrt();
    let t_end = info.impulses.iter().map(|p| p.0).fold(0.0, f64::max);
    let (c, s) = info.impulses.iter().fold((0.0, 0.0), |(c, s), &(t, a)| {
        let e = a * (-z * w * (t_end - t)).exp();
        (c + e * (wd * t).cos(), s + e * (wd * t).sin())
    });
    let v = 100.0 * c.hypot(s);
    assert!(
        (info.mode_v_pct[0] - v).abs() < 1e-6 * v.max(1.0),
        "mark {} %, closed form {v} %",
        info.mode_v_pct[0]
    );
    assert!(v > 10.0, "ZV leaves {v} % at a 10 % error");
    let mistuned = plotted_residual_m(&mut h, 1.0);
    assert!(mistuned > 3.0 * tuned, "residual {tuned} → {mistuned} m");
}

#[test]
fn the_controls_queue_actions_that_one_place_applies_and_the_windows_stay_for_it() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    // the keyboard, handled in the sandbox: F12 twice queues one screenshot
    // for the window (the sandbox applies its own and keeps the window's)
    h.key_press(egui::Key::F12);
    h.key_press(egui::Key::F12);
    h.run_steps(2);
    let v = &h.state().sandbox.view;
    assert_eq!(
        v.actions
            .iter()
            .filter(|a| **a == Action::Screenshot)
            .count(),
        1,
        "{:?}",
        v.actions
    );
    // the window takes it; then it is gone
    assert!(
        h.state_mut()
            .sandbox
            .view
            .take(|a| *a == Action::Screenshot)
    );
    assert!(
        !h.state_mut()
            .sandbox
            .view
            .take(|a| *a == Action::Screenshot)
    );
    // a camera button asks for its view; applied, the camera looks from above
    let before = h.state().sandbox.camera.eye();
    h.get_by_label("top").click();
    h.run_steps(2);
    let after = h.state().sandbox.camera.eye();
    assert!(
        after != before && after.z > after.x.abs() && after.z > after.y.abs(),
        "{after:?}"
    );
    assert!(
        h.state().sandbox.view.actions.is_empty(),
        "{:?}",
        h.state().sandbox.view.actions
    );
}
