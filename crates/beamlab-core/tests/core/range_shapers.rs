//! SI shapers: over one band and over two bands at once, held to the
//! tolerance and against the EI family and the convolution of single-band
//! designs; on a scene's beam, designed for an uncertain payload
//! (`shaper.tip_mass_range`) and for two modes at once (`shaper.modes = 2`),
//! checked against what beamlab does not compute: the closed-form
//! frequency equation of a clamped cantilever carrying a tip mass.

use beamlab_core::scene::edit::{Edit, SceneDoc};
use beamlab_core::shaping::design::{ShaperKind, ShaperOptions};
use beamlab_core::shaping::duration_s;
use beamlab_core::shaping::residual_vibration;
use beamlab_core::shaping::si::{Band, design_si, design_si_bands, worst_v};
use beamlab_core::sim::command::{design_points, impulses_for, si_bands};

const SEED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenes/seed-1d-beam.toml"
);

/// The seed scene with `sets` applied.
fn scene(sets: &[&str]) -> beamlab_core::scene::Scene {
    let (mut doc, _) = SceneDoc::open(std::path::Path::new(SEED)).unwrap();
    let edits = Edit::from_set_pairs(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>());
    doc.apply(&edits).unwrap()
}

/// Mode 1 (Hz) of a uniform Euler–Bernoulli cantilever of length `l_m`,
/// stiffness `ei`, line density `rho`, with a point mass `tip_kg` at its
/// free end: the root of 1 + cos b cosh b + μ b (cos b sinh b − sin b cosh b)
/// = 0 (b = βL, μ = tip mass over beam mass) in (0, π), by bisection.
fn cantilever_f1_hz(l_m: f64, ei: f64, rho: f64, tip_kg: f64) -> f64 {
    let mu = tip_kg / (rho * l_m);
    let g = |b: f64| 1.0 + b.cos() * b.cosh() + mu * b * (b.cos() * b.sinh() - b.sin() * b.cosh());
    let (mut lo, mut hi) = (1e-6, std::f64::consts::PI);
    assert!(g(lo) > 0.0 && g(hi) < 0.0, "a root in (0, π)");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let b = 0.5 * (lo + hi);
    b * b * (ei / (rho * l_m.powi(4))).sqrt() / std::f64::consts::TAU
}

#[test]
fn a_payload_range_is_covered_at_every_tip_mass_in_it() {
    let s = scene(&[
        "shaper.kind=\"si\"",
        "shaper.tip_mass_range=[0.0, 0.05]",
        "shaper.tolerance=0.05",
    ]);
    let b = &s.params.beam;
    let (l, ei, rho) = (b.length_m, b.ei_x_n_m2, b.linear_density_kg_m);
    let points = design_points(&s, &s.shaper).unwrap();
    let bands = si_bands(&s, &s.shaper, &points).unwrap().unwrap();
    let band = bands[0][0];
    // the band's ends are the closed form's frequencies at the range's ends
    let (f_heavy, f_light) = (
        cantilever_f1_hz(l, ei, rho, 0.05),
        cantilever_f1_hz(l, ei, rho, 0.0),
    );
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    assert!(
        rel(band.lo_hz, f_heavy) < 1e-4 && rel(band.hi_hz, f_light) < 1e-4,
        "band {}..{} Hz, closed form {f_heavy}..{f_light} Hz",
        band.lo_hz,
        band.hi_hz
    );
    let imp = impulses_for(&s, &s.shaper).unwrap();
    let zeta = points[0][0].damping_ratio;
    // V ≤ 5 % at the closed-form frequency of 40 payloads across the range
    for k in 0..40 {
        let m = 0.05 * k as f64 / 39.0;
        let f = cantilever_f1_hz(l, ei, rho, m);
        let v = residual_vibration(&imp[0], f, zeta);
        assert!(v <= 0.05 + 1e-6, "tip mass {m} kg, f {f} Hz: V {v}");
    }
    // while a ZV for the empty beam leaves far more at the heavy end
    let zv = beamlab_core::shaping::ShaperKind::Zv
        .design(f_light, zeta)
        .unwrap();
    assert!(residual_vibration(&zv, f_heavy, zeta) > 0.3);
    assert!(worst_v(&imp[0], band.lo_hz, band.hi_hz, zeta) <= 0.05 + 1e-6);
}

#[test]
fn two_mode_si_is_one_list_over_both_modes_bands() {
    let one = scene(&["shaper.kind=\"si\"", "shaper.range=[0.85, 1.15]"]);
    let two = scene(&[
        "shaper.kind=\"si\"",
        "shaper.range=[0.85, 1.15]",
        "shaper.modes=2",
    ]);
    let modes = beamlab_core::model::frequencies::natural_modes(&two.params).unwrap();
    let (f1, f2) = (modes[0].modes[0].freq_hz, modes[0].modes[1].freq_hz);
    let zeta = design_points(&two, &two.shaper).unwrap()[0][0].damping_ratio;
    let imp = impulses_for(&two, &two.shaper).unwrap();
    for f in [f1, f2] {
        let w = worst_v(&imp[0], 0.85 * f, 1.15 * f, zeta);
        assert!(w <= 0.05 + 1e-6, "mode at {f} Hz: worst V {w}");
    }
    // one programme over both bands: no longer than mode 1's SI convolved
    // with mode 2's
    let single = impulses_for(&one, &one.shaper).unwrap();
    let mode2 = beamlab_core::shaping::si::design_si(0.85 * f2, 1.15 * f2, zeta, 0.05).unwrap();
    let conv = beamlab_core::shaping::convolve(&single[0], &mode2);
    let (d2, dc) = (
        beamlab_core::shaping::duration_s(&imp[0]),
        beamlab_core::shaping::duration_s(&conv),
    );
    assert!(d2 <= dc + 1e-9, "two-mode {d2} s, convolved {dc} s");
    eprintln!(
        "seed beam two-mode SI: {d2:.4} s against {dc:.4} s convolved ({:.1} % shorter)",
        100.0 * (1.0 - d2 / dc)
    );
}

#[test]
fn a_payload_range_is_refused_where_it_cannot_apply() {
    let (doc, _) = SceneDoc::open(std::path::Path::new(SEED)).unwrap();
    for (sets, says) in [
        (
            vec!["shaper.kind=\"zv\"", "shaper.tip_mass_range=[0, 0.1]"],
            "kind = \"si\"",
        ),
        (
            vec![
                "shaper.kind=\"si\"",
                "shaper.tip_mass_range=[0, 0.1]",
                "shaper.range=[0.9, 1.1]",
            ],
            "one of the two",
        ),
        (
            vec!["shaper.kind=\"si\"", "shaper.tip_mass_range=[0.2, 0.1]"],
            "0 ≤ low < high",
        ),
    ] {
        let edits = Edit::from_set_pairs(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        let e = doc.clone().apply(&edits).unwrap_err().to_string();
        assert!(
            e.contains("shaper.tip_mass_range") && e.contains(says),
            "{sets:?}: {e}"
        );
    }
}

/// The shortest EI-family shaper (EI, EI2, EI3 at 5 %, any design
/// frequency) whose V stays ≤ `vtol` over the range: its duration.
fn ei_family_duration(lo: f64, hi: f64, zeta: f64, vtol: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    for name in ["ei", "ei2", "ei3"] {
        let kind = ShaperKind::parse(name, &ShaperOptions::default()).unwrap();
        // the design frequency scanned across and beyond the range
        for k in 0..=200 {
            let f = lo * 0.7 + (hi * 1.3 - lo * 0.7) * k as f64 / 200.0;
            let Ok(imp) = kind.design(f, zeta) else {
                continue;
            };
            if worst_v(&imp, lo, hi, zeta) <= vtol {
                let d = duration_s(&imp);
                best = Some(best.map_or(d, |b: f64| b.min(d)));
            }
        }
    }
    best
}

#[test]
fn si_holds_the_tolerance_over_its_range_and_is_no_longer_than_ei() {
    for (f, lo, hi, zeta) in [
        (1.0, 0.85, 1.15, 0.0),
        (3.5642, 0.8, 1.2, 0.0075),
        (2.0, 0.7, 1.3, 0.02),
    ] {
        let (lo_hz, hi_hz) = (lo * f, hi * f);
        let si = design_si(lo_hz, hi_hz, zeta, 0.05).unwrap();
        let sum: f64 = si.iter().map(|i| i.amplitude).sum();
        assert!((sum - 1.0).abs() < 1e-12);
        assert!(si.iter().all(|i| i.amplitude > 0.0), "positive amplitudes");
        let worst = worst_v(&si, lo_hz, hi_hz, zeta);
        assert!(worst <= 0.05 + 1e-6, "V {worst} over {lo_hz}..{hi_hz} Hz");
        let d = duration_s(&si);
        if let Some(ei) = ei_family_duration(lo_hz, hi_hz, zeta, 0.05) {
            assert!(d <= ei * (1.0 + 1e-9), "SI {d} s, EI family {ei} s");
            eprintln!(
                "{lo_hz:.3}..{hi_hz:.3} Hz, ζ {zeta}: SI {d:.4} s ({} impulses), EI family {ei:.4} s, {:.1} % shorter",
                si.len(),
                100.0 * (1.0 - d / ei)
            );
        }
    }
}

#[test]
fn a_two_band_si_covers_both_modes_and_beats_the_convolution() {
    // a uniform cantilever's first two modes (ratio 6.267), ±15 %
    let bands = [
        Band {
            lo_hz: 0.85 * 3.5642,
            hi_hz: 1.15 * 3.5642,
            zeta: 0.0075,
        },
        Band {
            lo_hz: 0.85 * 22.34,
            hi_hz: 1.15 * 22.34,
            zeta: 0.0075,
        },
    ];
    let two = design_si_bands(&bands, 0.05).unwrap();
    assert!(two.iter().all(|i| i.amplitude > 0.0));
    for b in &bands {
        let w = worst_v(&two, b.lo_hz, b.hi_hz, b.zeta);
        assert!(w <= 0.05 + 1e-6, "V {w} over {}..{} Hz", b.lo_hz, b.hi_hz);
    }
    let conv = beamlab_core::shaping::convolve(
        &design_si(bands[0].lo_hz, bands[0].hi_hz, 0.0075, 0.05).unwrap(),
        &design_si(bands[1].lo_hz, bands[1].hi_hz, 0.0075, 0.05).unwrap(),
    );
    let (d2, dc) = (duration_s(&two), duration_s(&conv));
    assert!(d2 <= dc * (1.0 + 1e-9), "two-band {d2} s, convolved {dc} s");
    eprintln!(
        "two bands: {d2:.4} s ({} impulses), convolved single bands {dc:.4} s, {:.1} % shorter",
        two.len(),
        100.0 * (1.0 - d2 / dc)
    );
}
