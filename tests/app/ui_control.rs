//! The Hub panel's feedback controls driven through egui_kittest: the
//! controller kind and its gain go into the scene, and the closed loop's
//! poles shown under the controls are the model's.

use crate::common;

use beamlab::ui::action::Action;
use common::{harness, type_into};
use egui_kittest::kittest::Queryable as _;

/// The status line of the closed loop's pole `label` ("mode 1", ...).
fn pole_line(h: &egui_kittest::Harness<'static, common::TestApp>, label: &str) -> String {
    h.state()
        .sandbox
        .view
        .status
        .iter()
        .find(|l| l.trim_start().starts_with(label))
        .cloned()
        .unwrap_or_else(|| panic!("no line for {label}: {:?}", h.state().sandbox.view.status))
}

#[test]
fn tip_rate_feedback_is_chosen_tuned_and_its_spillover_shown() {
    let mut h = harness("feedback-pd.toml");
    beamlab::ui::open_sections(&h.ctx, &[("hub".to_string(), true)]);
    h.run_steps(3);
    // PD alone: docs/control.md's 3.5508 Hz, ζ 0.0127
    assert!(
        pole_line(&h, "mode 1").contains("3.5508") && pole_line(&h, "mode 1").contains("+0.0127")
    );
    h.get_by_label("pd+srf").click();
    h.run_steps(3);
    let app = h.state();
    assert!(app.sandbox.doc().text().contains("pd+srf"));
    let Some(beamlab::model::Servo {
        tip_rate_gain_n_s_per_m: g,
        ..
    }) = (match app.scene().params.hub.drive {
        beamlab::model::Drive::Force { servo } => servo,
        _ => None,
    })
    else {
        panic!("a servo");
    };
    assert_eq!(g, 10.0, "the panel's default gain is the lesson's");
    assert!(
        pole_line(&h, "mode 1").contains("+0.0736"),
        "{}",
        pole_line(&h, "mode 1")
    );
    // the pole map's poles in use are the closed loop's (Re λ, damped f)
    let map = h
        .state()
        .sandbox
        .view
        .scene
        .pole_map
        .clone()
        .expect("a pole map");
    assert!(map.swept.contains("tip-rate gain 10"));
    let want = beamlab::model::feedback::closed_loop_poles(&h.state().scene().params)
        .unwrap()
        .unwrap();
    let m1 = &want[0];
    let (re, fd) = (
        -m1.damping_ratio * std::f64::consts::TAU * m1.freq_hz,
        m1.freq_hz * (1.0 - m1.damping_ratio.powi(2)).sqrt(),
    );
    assert!(
        map.now
            .iter()
            .any(|p| (p[0] - re).abs() < 1e-9 && (p[1] - fd).abs() < 1e-9),
        "{:?} against ({re}, {fd})",
        map.now
    );
    // the sweep from 0 to twice the gain holds every gain's poles
    assert!(map.path.len() >= 24 * map.now.len());
    // 20 N·s/m: mode 3 unstable, and the warning says so
    type_into(&mut h, "tip-rate gain", "20");
    let app = h.state();
    assert!(app.sandbox.doc().text().contains("gain = 20"));
    assert!(
        app.sandbox
            .view
            .warnings
            .iter()
            .any(|l| l.contains("closed loop is unstable") && l.contains("62.72 Hz")),
        "{:?}",
        app.sandbox.view.warnings
    );
    // on screen: amber, signed, at the top of the side panel and over the view
    let shown = h
        .query_all_by_label_contains("⚠ warning: the closed loop is unstable")
        .count();
    assert_eq!(shown, 2, "the side panel's line and the view's");
    // LQR: its weights appear, and every pole is stable
    h.get_by_label("lqr").click();
    h.run_steps(3);
    assert!(h.query_by_label("weight: force").is_some());
    let poles = beamlab::model::feedback::closed_loop_poles(&h.state().scene().params)
        .unwrap()
        .unwrap();
    assert!(poles.iter().all(|p| !p.unstable()));
    assert!(
        !h.state()
            .sandbox
            .view
            .status
            .iter()
            .any(|l| l.contains("unstable"))
    );
}

#[test]
fn tap_the_tip_knocks_the_running_beam() {
    let mut h = harness("feedback-pd.toml");
    h.run_steps(3);
    // at rest before the move: the tip is straight
    let before = h.state().sandbox.snapshot().point.tip_deflection_m[0];
    assert_eq!(before, 0.0);
    h.get_by_label("Tap the tip").click();
    h.run_steps(2);
    assert!(h.state().sandbox.view.playing, "tapping plays the run");
    // the knock (beam mass 0.09 kg × 0.25 m/s = 22.5 mN·s) sets the tip moving
    // before the move starts at 0.2 s: the beam rings on its own
    common::frames_until(&mut h, |a| {
        let s = a.sandbox.snapshot();
        s.t_s > 0.05 && s.point.tip_deflection_m[0].abs() > 1e-3
    });
    let s = h.state().sandbox.snapshot();
    assert!(
        s.t_s < 0.2,
        "the ringing came before the move, at {} s",
        s.t_s
    );
    assert!(
        h.state()
            .sandbox
            .view
            .status
            .iter()
            .any(|l| l.contains("tapped the tip: 22.5 mN·s")),
        "{:?}",
        h.state().sandbox.view.status
    );
}

#[test]
fn the_compare_panel_holds_controllers_beside_shapers() {
    use beamlab::ui::compare_panel::VariantSpec;
    // "ZV on PD" (the scene, shaped) against "PD+SRF", "LQR" and "ZV + LQR"
    let mut h = harness("feedback-pd.toml");
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Edit(vec![beamlab::scene::edit::Edit::set(
            "shaper.kind",
            "\"zv\"",
        )]));
    common::frames_until(&mut h, |a| a.scene().shaper.name() == "zv");
    let c = &mut h.state_mut().sandbox.view.compare;
    c.extra = ["none@pd+srf", "none@lqr", "zv@lqr"]
        .iter()
        .map(|s| VariantSpec::parse(s).unwrap())
        .collect();
    h.state_mut().sandbox.view.ask(Action::CompareChanged);
    common::frames_until(&mut h, |a| {
        a.sandbox
            .view
            .compare
            .table
            .as_ref()
            .is_ok_and(|t| t.len() == 4)
    });
    let app = h.state();
    let rows = app.sandbox.view.compare.table.as_ref().unwrap();
    let labels: Vec<&str> = rows.iter().map(|r| r.shaper.as_str()).collect();
    assert_eq!(labels, ["zv", "none @ pd+srf", "none @ lqr", "zv @ lqr"]);
    // every variant runs, on its own thread, under its own label
    let snaps = app.sandbox.variant_snapshots();
    assert_eq!(snaps.len(), 4);
    for (label, s) in &snaps {
        assert!(s.error.is_none(), "{label}: {:?}", s.error);
    }
    // each row is the run of the scene file with the same keys set on the
    // command line (a path through the loader, not the panel's)
    let path = common::scene_path("feedback-pd.toml");
    for (row, sets) in rows.iter().zip([
        vec!["shaper.kind=\"zv\""],
        vec![
            "hub.controller.kind=\"pd+srf\"",
            "hub.controller.sensor=\"tip\"",
            "hub.controller.gain=10",
        ],
        vec![
            "hub.controller.kind=\"lqr\"",
            "hub.controller.q_hub=1e6",
            "hub.controller.q_beam=1e4",
            "hub.controller.r_force=1e-2",
            "hub.controller.observer=\"kalman\"",
        ],
        vec![
            "shaper.kind=\"zv\"",
            "hub.controller.kind=\"lqr\"",
            "hub.controller.q_hub=1e6",
            "hub.controller.q_beam=1e4",
            "hub.controller.r_force=1e-2",
            "hub.controller.observer=\"kalman\"",
        ],
    ]) {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let scene = beamlab::scene::load(&path, &sets).unwrap();
        let (_, m) = beamlab::sim::evaluate(&scene).unwrap();
        for (what, got, want) in [
            ("residual", row.residual_m, m.residual_m),
            ("peak", row.peak_m, m.peak_m),
            ("peak force", row.peak_force_n, m.peak_force_n),
        ] {
            assert!(
                (got - want).abs() <= 1e-9 * want.abs(),
                "{}: {what} {got} against {want}",
                row.shaper
            );
        }
    }
    // the loop damps the knock the shaper cannot: ZV on PD never settles
    // after it, tip-rate feedback does, LQR sooner
    let settles = |i: usize| rows[i].settling_s.unwrap_or(f64::INFINITY);
    assert!(settles(0).is_infinite(), "{rows:?}");
    assert!(
        settles(2) < settles(1) && settles(1).is_finite(),
        "{rows:?}"
    );
    // and the panel shows the table with the force column
    h.run_steps(2);
    beamlab::ui::open_sections(&h.ctx, &[("compare".to_string(), true)]);
    h.run_steps(3);
    h.get_by_label("peak force");
    h.get_by_label("zv @ lqr");
}

#[test]
fn a_force_drive_starts_at_control_mds_servo_and_the_fields_say_its_units() {
    // the seed beam on a position-driven hub; the Hub panel switches it to force
    let mut h = harness("seed-1d-beam.toml");
    beamlab::ui::open_sections(&h.ctx, &[("hub".to_string(), true)]);
    h.run_steps(3);
    h.get_by_label("force").click();
    h.run_steps(3);
    let app = h.state();
    let beamlab::model::Drive::Force { servo: Some(s) } = app.scene().params.hub.drive else {
        panic!(
            "not a force-driven hub with a servo: {:?}",
            app.scene().params.hub.drive
        );
    };
    // docs/control.md §3: k_p = 2000 N/m, k_d = 80 N·s/m
    assert_eq!((s.kp_n_per_m, s.kd_n_s_per_m), (2000.0, 80.0));
    // the servo fields now shown carry the schema's units
    for key in ["hub.servo.kp", "hub.servo.kd", "hub.mass"] {
        let k = beamlab::scene::schema::key(key).unwrap();
        assert!(
            h.query_by_label(&k.label()).is_some(),
            "{key}: no field labelled {:?}",
            k.label()
        );
        assert!(
            h.query_by_label(k.unit).is_some(),
            "{key}: its unit {:?} is not shown",
            k.unit
        );
    }
}
