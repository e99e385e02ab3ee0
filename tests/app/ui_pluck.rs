//! Plucking with the mouse: a Ctrl+drag from the beam's tip holds it at the
//! deflection under the pointer (read back here through the camera, on the
//! level plane through the straight beam's tip) with the load a cantilever
//! needs for it (3EI x / L³, the closed form), its words on the status
//! line, the clock stopped; let go, it rings from there. A Ctrl+drag that
//! starts away from the tip says where to start and moves nothing (a
//! challenge's sealed beam is not pulled: `ui_challenge`).

use egui_kittest::kittest::Queryable as _;

use egui_kittest::Harness;

use crate::common::{TestApp, ctrl_drag, frames_until, harness, release_ctrl};

/// The seed beam's sandbox, drawn, and its tip on screen (points).
fn seed_beam_and_its_tip() -> (Harness<'static, TestApp>, egui::Pos2) {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(3);
    // the window draws the picture each frame, which places the tips
    h.state_mut().sandbox.frame();
    let tip = h.state().sandbox.tips_on_screen()[0];
    (h, tip)
}

#[test]
fn a_ctrl_drag_from_the_tip_pulls_it_aside_and_let_go_it_rings() {
    let (mut h, tip) = seed_beam_and_its_tip();
    let to = tip + egui::vec2(70.0, 0.0);
    let yaw = h.state().sandbox.camera.yaw_rad;
    ctrl_drag(&mut h, &[tip, tip + egui::vec2(20.0, 0.0), to]);
    // where the pointer is, on the level plane through the straight tip
    let app = h.state();
    let scene = app.scene();
    let (l, ei) = (scene.params.beam.length_m, scene.params.beam.ei_x_n_m2);
    let v = app.sandbox.view3d.rect;
    let local = to - v.min;
    let on_plane = app
        .sandbox
        .camera
        .pick_plane_z(
            local.x,
            local.y,
            v.width() as u32,
            v.height() as u32,
            l as f32,
        )
        .unwrap();
    let hub_x = app.sandbox.snapshot().point.hub_m[0];
    let want_m = (f64::from(on_plane.x) - hub_x) / app.sandbox.view.exaggeration;
    assert!(want_m > 0.01, "the pointer is {want_m} m aside");
    frames_until(&mut h, |a| {
        a.sandbox
            .snapshot()
            .pull
            .is_some_and(|p| (p.tip_m[0] - want_m).abs() < 1e-5)
    });
    let app = h.state();
    let snap = app.sandbox.snapshot();
    let pull = snap.pull.unwrap();
    let force_n = 3.0 * ei * pull.tip_m[0] / l.powi(3);
    assert!((pull.force_n[0] / force_n - 1.0).abs() < 1e-3, "{pull:?}");
    assert!(app.sandbox.pulling() && !snap.playing);
    assert_eq!(app.sandbox.camera.yaw_rad, yaw, "a pull does not orbit");
    let said = format!(
        "pulled {:.1} mm aside by {:.3} N at the tip",
        1e3 * pull.tip_m[0],
        pull.force_n[0]
    );
    h.step();
    assert!(
        h.query_by_label_contains(&format!("{said}; let go to pluck"))
            .is_some(),
        "the status line reads the pull"
    );
    let held_s = snap.t_s;
    release_ctrl(&mut h, to);
    frames_until(&mut h, |a| a.sandbox.snapshot().t_s > held_s + 0.2);
    let snap = h.state().sandbox.snapshot();
    assert!(snap.pull.is_none() && !h.state().sandbox.pulling());
    let first = snap.history_points().find(|p| p.t_s >= held_s).unwrap();
    assert!(
        (first.tip_deflection_m[0] - pull.tip_m[0]).abs() < 1e-9,
        "the ring starts at the pull: {} m",
        first.tip_deflection_m[0]
    );
    assert!(
        (snap.point.tip_deflection_m[0] - pull.tip_m[0]).abs() > 1e-3,
        "and moves"
    );
    h.step();
    assert!(
        h.query_by_label_contains(&format!("plucked: let go, {said}"))
            .is_some()
    );
}

#[test]
fn a_ctrl_drag_away_from_the_tips_says_where_to_start_and_moves_nothing() {
    let (mut h, tip) = seed_beam_and_its_tip();
    let away = tip + egui::vec2(0.0, 150.0);
    let yaw = h.state().sandbox.camera.yaw_rad;
    ctrl_drag(&mut h, &[away, away + egui::vec2(40.0, 0.0)]);
    h.run_steps(3);
    assert!(h.state().sandbox.snapshot().pull.is_none());
    assert_eq!(h.state().sandbox.camera.yaw_rad, yaw);
    assert!(
        h.query_by_label_contains("pluck: start the Ctrl+drag on a beam's tip")
            .is_some()
    );
    release_ctrl(&mut h, away);
}
