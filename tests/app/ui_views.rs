//! The sandbox's views driven through kittest, with no window: the plots
//! (legends, pop-out, export), presentation mode, a lesson from the menu,
//! the 3D view's picture and pointer, the mistune slider, and the one
//! place that applies what the controls queue.

use crate::common;

use beamlab::motion::MotionSpec;
use beamlab::ui::action::Action;
use common::{TestApp, drag, frames_until, harness, plotted_residual_m};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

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

/// In presentation mode a lesson step whose words name the 'tip
/// deflection' plot shows it below the view; the scene alone shows none.
#[test]
fn presentation_mode_shows_the_plot_a_lesson_step_names() {
    use beamlab::ui::lesson_card::LessonRequest;
    let mut h = harness("seed-1d-beam.toml");
    h.state_mut().sandbox.view.present = true;
    h.run_steps(3);
    assert!(h.query_by_label("tip deflection").is_none(), "no plots");
    let lesson = common::scene_path("lessons/1-why-a-fast-move-rings.toml");
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Lesson(LessonRequest::Open(lesson)));
    h.run_steps(4);
    assert!(h.state().sandbox.view.present);
    let lessons = &h.state().sandbox.features.lessons;
    assert!(lessons.step_quotes("tip deflection"), "the step names it");
    assert!(h.query_by_label("tip deflection").is_some(), "and it shows");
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
    assert_eq!(h.state().sandbox.features.lessons.view.error, None);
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
    assert_eq!(h.state().sandbox.features.lessons.view.step, 2);
    assert!(h.query_by_label("The shape of the ringing").is_some());
    h.key_press(egui::Key::ArrowLeft);
    h.run_steps(3);
    h.get_by_label("Back").click();
    h.run_steps(3);
    assert_eq!(h.state().sandbox.features.lessons.view.step, 0);
    assert!((duration(&h) - 0.1).abs() < 1e-12, "back to the quick move");
    h.get_by_label("Leave the lesson").click();
    h.run_steps(2);
    assert!(!h.state().sandbox.features.lessons.view.active());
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

#[test]
fn the_readout_names_the_shaper_the_run_uses_not_an_edit_before_it_is_applied() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(3);
    let before = h.state().sandbox.readouts().shaper;
    assert!(before.starts_with("ZV at "), "{before}");
    // 47.4 Hz typed into f: edited, not applied
    let s = &mut h.state_mut().sandbox.view.shaper;
    s.freq_auto = false;
    s.freq_hz = 47.4;
    h.state_mut().sandbox.view.ask(Action::ShaperEdited);
    h.run_steps(3);
    assert!(h.state().sandbox.view.shaper.pending, "the edit waits");
    assert_eq!(h.state().sandbox.readouts().shaper, before);
    assert!(h.query_by_label(&before).is_some(), "on screen: {before}");
    // applied, the readout follows the run
    h.state_mut().sandbox.view.ask(Action::ApplyShaper);
    h.run_steps(3);
    assert_eq!(h.state().sandbox.readouts().shaper, "ZV at 47.40 Hz");
}

/// A design value typed into its field and committed with Enter applies
/// at once, as the help says: the run, the readout and the panel then
/// show the same design, and nothing waits.
#[test]
fn a_typed_design_value_applies_on_enter() {
    use egui::accesskit::Role;
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(3);
    h.get_by_label("auto f").click();
    h.run_steps(3);
    let field = h.get_by_role_and_label(Role::SpinButton, "auto f");
    field.focus();
    h.run_steps(1);
    h.get_by_role_and_label(Role::SpinButton, "auto f")
        .type_text("47.4");
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(4);
    assert!(!h.state().sandbox.view.shaper.pending, "nothing waits");
    assert_eq!(h.state().sandbox.readouts().shaper, "ZV at 47.40 Hz");
    let designed = h.state().sandbox.analysis().design.as_ref().unwrap()[0][0].freq_hz;
    assert_eq!(designed, 47.4, "the run's shaper is designed there");
    assert!(h.query_by_label_contains("edited, not applied").is_none());
}

/// The help window fits the smallest window it is meant for, with its
/// keys list opened, and scrolls the rest.
#[test]
fn the_help_window_fits_1024_by_700_with_everything_opened() {
    let size = egui::vec2(1024.0, 700.0);
    let mut h = common::harness_sized("seed-zv-shaped.toml", size);
    h.run_steps(2);
    h.key_press(egui::Key::F1);
    h.run_steps(3);
    h.get_by_label("Keys and mouse").click();
    h.run_steps(4);
    let rect = h
        .ctx
        .memory(|m| m.area_rect(egui::Id::unique(beamlab::ui::help::HELP_WINDOW)))
        .expect("the help window");
    let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, size);
    assert!(screen.contains_rect(rect), "{rect:?} in {screen:?}");
    assert!(rect.height() < size.y, "{rect:?}");
}

/// The impulse diagram follows the shaper's span: after ZVD and EI (keys
/// 3 and 4) every impulse is in sight, and after ZV again the axis shrinks
/// back to ZV's half period.
#[test]
fn the_impulse_plot_follows_the_shapers_span() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(3);
    let last = |h: &Harness<'static, TestApp>| {
        h.state()
            .sandbox
            .view
            .shaper
            .info
            .impulses
            .last()
            .map(|i| i.0)
            .unwrap()
    };
    for key in [egui::Key::Num3, egui::Key::Num4, egui::Key::Num2] {
        h.key_press(key);
        h.run_steps(4);
        let [lo, hi] = h.state().sandbox.view.shaper.impulses_shown_s;
        let t = last(&h);
        assert!(
            lo <= 0.0 && t < hi,
            "{key:?}: last impulse {t} s in [{lo}, {hi}]"
        );
        assert!(
            hi < 1.5 * t,
            "{key:?}: the axis fits the span: {hi} s for {t} s"
        );
    }
}

/// F3 and the picture options' checkbox show and hide the frame rate
/// readout; the window measures what it took per frame.
#[test]
fn f3_shows_and_hides_the_frame_rate() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    assert!(!h.state().sandbox.view.show_frame_rate);
    h.key_press(egui::Key::F3);
    h.run_steps(2);
    assert!(h.state().sandbox.view.show_frame_rate);
    let boxed = h.get_by_label("frame rate (F3)");
    boxed.click();
    h.run_steps(2);
    assert!(!h.state().sandbox.view.show_frame_rate);
}
