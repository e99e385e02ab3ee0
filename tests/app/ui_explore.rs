//! The sandbox's Explore window driven through egui_kittest: its maps
//! against the spec's seed residuals, and a click on the map that sets the
//! run's true beam while the shaper stays designed for the nominal one.

use crate::common;

use common::{frames_until, harness};

#[test]
fn a_click_on_the_map_runs_that_true_beam_under_the_nominal_design() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(3);
    let before = h.state().sandbox.view.shaper.info.clone();
    let nominal_f1 = before.mode1_hz;
    {
        let e = &mut h.state_mut().sandbox.features.explore.panel;
        e.grid = (11, 9);
        e.open = true;
    }
    frames_until(&mut h, |a| a.sandbox.features.explore.panel.maps.is_some());
    h.run_steps(2);
    let e = &h.state().sandbox.features.explore.panel;
    let maps = e.maps.as_ref().unwrap();
    assert_eq!(e.shaper, "zv", "the scene's shaper is mapped first");
    // the design point is a grid point: x = 0 (the middle), tip mass 0 (the
    // first row); its residuals are docs/shaping.md §7's seed values
    assert_eq!(maps.x[5], 0.0);
    assert_eq!(maps.design, [0.0, 0.0]);
    let at = |kind: &str| maps.maps.iter().find(|(n, _)| n == kind).unwrap().1[0][5];
    for (kind, spec) in [("zv", 2.07), ("zvd", 1.74), ("zvdd", 1.47)] {
        let v = at(kind);
        assert!(
            (v - spec).abs() < 0.01 * spec,
            "{kind}: {v} %, spec {spec} %"
        );
    }
    // more mass and a stiffer beam cancel: ZV stays small along that line,
    // and is large where both push the frequency down
    let zv = &maps.maps.iter().find(|(n, _)| n == "zv").unwrap().1;
    assert!(zv[8][0] > 25.0, "heavy and soft: {} %", zv[8][0]);
    // click at +10 %, 0.006 kg
    let (rect, xr, yr) = e.plot_at.expect("the map was drawn");
    let (x, y) = (0.10, 0.006);
    let pos = egui::pos2(
        rect.left() + ((x - xr[0]) / (xr[1] - xr[0])) as f32 * rect.width(),
        rect.bottom() - ((y - yr[0]) / (yr[1] - yr[0])) as f32 * rect.height(),
    );
    h.input_mut().events.push(egui::Event::PointerMoved(pos));
    h.step();
    for pressed in [true, false] {
        h.input_mut().events.push(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.step();
    }
    h.run_steps(3);
    let app = h.state();
    // one screen point is 0.1 % of frequency error and 6e-5 kg here
    assert!(
        (app.scene().freq_error - x).abs() < 0.002,
        "{}",
        app.scene().freq_error
    );
    let m = app.scene().params.beam.tip_mass_kg;
    assert!((m - y).abs() < 1.2e-4, "true tip mass {m} kg");
    assert_eq!(app.scene().design_tip_mass_kg, Some(0.0));
    assert!(app.sandbox.doc().text().contains("true_tip_mass"));
    // the design is the nominal beam's; the beam now rings elsewhere
    assert_eq!(app.sandbox.view.shaper.info.impulses, before.impulses);
    let f1 = beamlab::model::frequencies::natural_modes(&app.scene().params).unwrap()[0].modes[0]
        .freq_hz;
    assert!(
        (f1 / nominal_f1 - 1.0).abs() > 0.01,
        "the true beam's mode 1 moved: {f1} Hz against {nominal_f1} Hz"
    );
    assert_eq!(
        app.sandbox.features.explore.panel.truth,
        [app.scene().freq_error, m]
    );
    // back to the design beam: the true-beam keys are gone
    h.state_mut()
        .sandbox
        .view
        .ask(beamlab::ui::action::Action::Explore(
            beamlab::ui::action::ExploreAction::Pick([0.0, 0.0]),
        ));
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.scene().freq_error, 0.0);
    assert_eq!(app.scene().design_tip_mass_kg, None);
    assert!(!app.sandbox.doc().text().contains("true_tip_mass"));
}
