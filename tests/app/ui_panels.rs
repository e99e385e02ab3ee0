//! The sandbox panels' logic without a window: the shaper panel built from a
//! scene, what it shows (impulses, sensitivity curve, true modes, V, delay,
//! insensitivity), a mistuned design, and refused settings.

use beamlab::app::{panel_choice, panel_from_scene, shaper_info};

fn scene() -> beamlab::scene::Scene {
    beamlab::scene::load(std::path::Path::new("scenes/seed-paper-shapers.toml"), &[]).unwrap()
}

#[test]
fn shaper_panel_shows_the_designed_shaper() {
    let s = scene();
    let p = panel_from_scene(&s);
    assert_eq!(p.kind, "zv");
    assert!(p.freq_auto && p.damping_auto);
    let info = shaper_info(&s, &beamlab::sim::Analysis::of(&s), &p);
    assert!(info.error.is_none(), "{:?}", info.error);
    // auto: tuned to the model's mode 1, which sits at ratio 1 and is cancelled
    assert_eq!(info.impulses.len(), 2);
    assert!((info.true_ratios[0] - 1.0).abs() < 1e-12);
    assert!(info.vibration_pct < 1e-9, "{}", info.vibration_pct);
    let td = 1.0 / (3.56424 * (1.0f64 - 0.0075 * 0.0075).sqrt());
    assert!((info.delay_s - 0.5 * td).abs() < 1e-4, "{}", info.delay_s);
    assert_eq!(info.curve.len(), 300);
    assert!(
        (info.insensitivity - 0.064).abs() < 0.002,
        "{}",
        info.insensitivity
    );
    // the same curve is V at each ratio: 100 % at zero frequency for ZV
    assert!((info.curve[0][1] - 100.0).abs() < 1e-9);
    // designed 10 % high: about the ZV's 15.6 % left on mode 1
    let mut off = p.clone();
    off.freq_auto = false;
    off.freq_hz = 1.1 * info.mode1_hz;
    let mis = shaper_info(&s, &beamlab::sim::Analysis::of(&s), &off);
    assert!(
        (mis.vibration_pct - 14.9).abs() < 1.0,
        "{}",
        mis.vibration_pct
    );
    assert!((mis.true_ratios[0] - 1.0 / 1.1).abs() < 1e-9);
    // every shown mode is marked with the shaper's V at it: mode 1's is the
    // panel's "V at mode 1", and each is V of the impulses at that mode
    assert_eq!(mis.mode_v_pct.len(), mis.true_ratios.len());
    assert!((mis.mode_v_pct[0] - mis.vibration_pct).abs() < 1e-9);
    let imp: Vec<beamlab::shaping::Impulse> = mis
        .impulses
        .iter()
        .map(|&(t_s, amplitude)| beamlab::shaping::Impulse { t_s, amplitude })
        .collect();
    let modes = beamlab::model::frequencies::natural_modes(&s.params).unwrap();
    for (k, v) in mis.mode_v_pct.iter().enumerate() {
        let m = modes[0].modes[k];
        let want = 100.0 * beamlab::shaping::residual_vibration(&imp, m.freq_hz, m.damping_ratio);
        assert!((v - want).abs() < 1e-9, "mode {}: {v} vs {want}", k + 1);
    }
}

#[test]
fn shaper_panel_refuses_bad_settings() {
    let s = scene();
    let mut p = panel_from_scene(&s);
    p.modes = 7;
    assert!(panel_choice(&p, &s).unwrap_err().contains("modes 7"));
    assert!(
        shaper_info(&s, &beamlab::sim::Analysis::of(&s), &p)
            .error
            .is_some()
    );
    let mut p = panel_from_scene(&s);
    p.kind = "ei3-fit".into();
    p.damping_auto = false;
    p.damping = 0.25;
    let e = shaper_info(&s, &beamlab::sim::Analysis::of(&s), &p)
        .error
        .unwrap();
    assert!(e.contains("[0, 0.2)"), "{e}");
    let mut p = panel_from_scene(&s);
    p.kind = "none".into();
    let c = panel_choice(&p, &s).unwrap();
    assert!(c.kind.is_none());
    // rounding reaches the design
    let mut p = panel_from_scene(&s);
    p.rounding = true;
    p.rounding_ms = 10.0;
    let info = shaper_info(&s, &beamlab::sim::Analysis::of(&s), &p);
    assert!((info.impulses[1].0 - 0.14).abs() < 1e-12);
    assert!(
        info.vibration_pct > 0.1,
        "rounding to 10 ms costs vibration: {}",
        info.vibration_pct
    );
}
