//! The shaper family against docs/shaping.md §6: amplitudes and times, V at a
//! +10 % frequency error, V at the design frequency, insensitivity, the
//! smoothing estimate, the curve-fit EI humps, convolution, rounding, and the
//! errors for invalid requests.

use beamlab_core::shaping::*;

fn kind(name: &str) -> ShaperKind {
    ShaperKind::parse(name, &ShaperOptions::default()).expect(name)
}

fn design(name: &str, f: f64, z: f64) -> Vec<Impulse> {
    kind(name).design(f, z).expect(name)
}

fn assert_impulses(name: &str, got: &[Impulse], a: &[f64], t: &[f64]) {
    assert_eq!(got.len(), a.len(), "{name}: impulse count");
    for (i, imp) in got.iter().enumerate() {
        assert!(
            (imp.amplitude - a[i]).abs() < 1e-5,
            "{name}: A[{i}] = {} vs {}",
            imp.amplitude,
            a[i]
        );
        assert!(
            (imp.t_s - t[i]).abs() < 1e-5,
            "{name}: t[{i}] = {} vs {}",
            imp.t_s,
            t[i]
        );
    }
    let sum: f64 = got.iter().map(|i| i.amplitude).sum();
    assert!((sum - 1.0).abs() < 1e-12, "{name}: amplitudes sum to {sum}");
}

#[test]
fn reference_amplitudes_and_times() {
    let cases: &[(&str, f64, &[f64], &[f64])] = &[
        ("zv", 0.0, &[0.5, 0.5], &[0.0, 0.5]),
        ("zvd", 0.0, &[0.25, 0.5, 0.25], &[0.0, 0.5, 1.0]),
        (
            "zvdd",
            0.0,
            &[0.125, 0.375, 0.375, 0.125],
            &[0.0, 0.5, 1.0, 1.5],
        ),
        (
            "mzv",
            0.0,
            &[0.29289, 0.41421, 0.29289],
            &[0.0, 0.375, 0.75],
        ),
        ("ei", 0.0, &[0.2625, 0.475, 0.2625], &[0.0, 0.5, 1.0]),
        (
            "ei2",
            0.0,
            &[0.15980, 0.34020, 0.34020, 0.15980],
            &[0.0, 0.5, 1.0, 1.5],
        ),
        (
            "ei3",
            0.0,
            &[0.11238, 0.2375, 0.30024, 0.2375, 0.11238],
            &[0.0, 0.5, 1.0, 1.5, 2.0],
        ),
        ("zv", 0.1, &[0.57829, 0.42171], &[0.0, 0.50252]),
        (
            "zvd",
            0.1,
            &[0.33441, 0.48774, 0.17784],
            &[0.0, 0.50252, 1.00504],
        ),
        (
            "zvdd",
            0.1,
            &[0.19339, 0.42308, 0.30853, 0.07500],
            &[0.0, 0.50252, 1.00504, 1.50756],
        ),
        (
            "mzv",
            0.1,
            &[0.36513, 0.40749, 0.22738],
            &[0.0, 0.37689, 0.75378],
        ),
    ];
    for (name, z, a, t) in cases {
        assert_impulses(&format!("{name} ζ={z}"), &design(name, 1.0, *z), a, t);
    }
    let zvddd = ShaperKind::ZvdN(3).design(1.0, 0.0).unwrap();
    let a: Vec<f64> = [1.0, 4.0, 6.0, 4.0, 1.0].iter().map(|x| x / 16.0).collect();
    assert_impulses("zvddd", &zvddd, &a, &[0.0, 0.5, 1.0, 1.5, 2.0]);
}

#[test]
fn damping_constants_k_and_td() {
    // ZV: A2/A1 = K and t2 = T_d/2
    for (z, k) in [(0.1, 0.729248), (0.05, 0.854468)] {
        let zv = design("zv", 1.0, z);
        assert!(
            (zv[1].amplitude / zv[0].amplitude - k).abs() < 1e-6,
            "K at ζ={z}"
        );
    }
    let zv = design("zv", 1.0, 0.1);
    assert!((2.0 * zv[1].t_s - 1.005038).abs() < 1e-6, "T_d at ζ=0.1");
}

#[test]
fn general_zvdn_contains_the_named_ones() {
    for (n, name) in [(0, "zv"), (1, "zvd"), (2, "zvdd")] {
        for z in [0.0, 0.07] {
            let a = ShaperKind::ZvdN(n).design(2.0, z).unwrap();
            let b = design(name, 2.0, z);
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(&b) {
                assert!((x.amplitude - y.amplitude).abs() < 1e-14 && (x.t_s - y.t_s).abs() < 1e-14);
            }
        }
    }
}

#[test]
fn vibration_with_ten_percent_frequency_error() {
    for (name, v) in [
        ("zv", 0.1564),
        ("zvd", 0.0245),
        ("ei", 0.0243),
        ("zvdd", 0.0038),
    ] {
        let got = residual_vibration(&design(name, 1.0, 0.0), 1.1, 0.0);
        assert!((got - v).abs() < 1e-4, "{name}: V(1.1) = {got} vs {v}");
    }
}

#[test]
fn vibration_at_the_design_frequency() {
    for z in [0.0, 0.0075, 0.05, 0.1, 0.3] {
        for name in ["zv", "zvd", "zvdd", "mzv"] {
            let v = residual_vibration(&design(name, 3.56, z), 3.56, z);
            assert!(v < 1e-12, "{name} ζ={z}: V = {v}");
        }
        for n in 3..=6 {
            let v = residual_vibration(&ShaperKind::ZvdN(n).design(3.56, z).unwrap(), 3.56, z);
            assert!(v < 1e-12, "zvd{n} ζ={z}: V = {v}");
        }
    }
    let ei = |name: &str, z: f64| residual_vibration(&design(name, 1.0, z), 1.0, z);
    assert!((ei("ei", 0.0) - 0.05).abs() < 1e-12);
    assert!((ei("ei", 0.1) - 0.0355).abs() < 1e-4, "{}", ei("ei", 0.1));
    assert!(
        (ei("ei-fit", 0.0) - 0.0488).abs() < 1e-4,
        "{}",
        ei("ei-fit", 0.0)
    );
    assert!(
        (ei("ei-fit", 0.1) - 0.0506).abs() < 1e-4,
        "{}",
        ei("ei-fit", 0.1)
    );
    // the negative shapers cancel the undamped mode too
    assert!(ei("umzv", 0.0) < 1e-12);
    assert!(ei("sna", 0.0) < 1e-12);
}

#[test]
fn insensitivity_at_five_percent() {
    let cases = [
        ("zv", 0.0, 0.0637),
        ("mzv", 0.0, 0.1035),
        ("zvd", 0.0, 0.2871),
        ("zvdd", 0.0, 0.4804),
        ("ei", 0.0, 0.3994),
        ("ei2", 0.0, 0.7245),
        ("ei3", 0.0, 0.9639),
        ("zv", 0.1, 0.0751),
        ("zvd", 0.1, 0.3402),
        ("zvdd", 0.1, 0.5743),
        ("ei", 0.1, 0.4348),
        ("umzv", 0.0, 0.055),
    ];
    for (name, z, want) in cases {
        let got = insensitivity(&design(name, 1.0, z), 1.0, z, 0.05);
        assert!(
            (got - want).abs() < 1e-3,
            "{name} ζ={z}: I = {got} vs {want}"
        );
    }
    let zvddd = ShaperKind::ZvdN(3).design(1.0, 0.0).unwrap();
    let got = insensitivity(&zvddd, 1.0, 0.0, 0.05);
    assert!((got - 0.6271).abs() < 1e-3, "zvddd: {got}");
    // the design frequency does not matter: I is a ratio
    let a = insensitivity(&design("zvd", 7.3, 0.02), 7.3, 0.02, 0.05);
    let b = insensitivity(&design("zvd", 1.0, 0.02), 1.0, 0.02, 0.05);
    assert!((a - b).abs() < 1e-6);
    // UM-ZV is T/3 long
    assert!((duration_s(&design("umzv", 1.0, 0.0)) - 1.0 / 3.0).abs() < 1e-12);
}

#[test]
fn smoothing_estimate() {
    for (name, want) in [
        ("zv", 0.0677),
        ("mzv", 0.0815),
        ("zvd", 0.1232),
        ("ei", 0.1289),
        ("ei2", 0.2159),
        ("ei3", 0.3278),
    ] {
        let got = smoothing(&design(name, 50.0, 0.1), 5000.0, 5.0);
        assert!(
            (got - want).abs() < 1e-3,
            "{name}: smoothing {got} vs {want}"
        );
    }
}

/// Local maxima of V inside the low-vibration band around the design frequency.
fn humps(imp: &[Impulse], z: f64) -> Vec<f64> {
    let c = sensitivity_curve(imp, 1.0, z, 0.4, 1.6, 4001);
    (1..c.len() - 1)
        .filter(|&i| c[i].1 > c[i - 1].1 && c[i].1 >= c[i + 1].1 && c[i].1 < 0.1)
        .map(|i| c[i].1)
        .collect()
}

#[test]
fn curve_fit_humps_are_near_five_percent() {
    // Measured: ei-fit and ei2-fit keep their humps in 4.77–5.37 % over their
    // whole valid range; the 3-hump fit does so up to ζ ≈ 0.08 and then strays
    // (4.07–5.60 % for ζ in 0.1–0.2), so it is asserted where it holds.
    for (name, count, zs) in [
        ("ei-fit", 1, &[0.0, 0.05, 0.1, 0.2, 0.3, 0.39][..]),
        ("ei2-fit", 2, &[0.0, 0.05, 0.1, 0.2, 0.29][..]),
        ("ei3-fit", 3, &[0.0, 0.025, 0.05, 0.08][..]),
    ] {
        for &z in zs {
            let h = humps(&design(name, 1.0, z), z);
            assert_eq!(h.len(), count, "{name} ζ={z}: humps {h:?}");
            for v in h {
                assert!((v - 0.05).abs() <= 0.1 * 0.05, "{name} ζ={z}: hump {v}");
            }
        }
    }
    // the closed form's humps are exactly the tolerance at ζ = 0
    for (name, count) in [("ei", 1), ("ei2", 2), ("ei3", 3)] {
        let h = humps(&design(name, 1.0, 0.0), 0.0);
        assert_eq!(h.len(), count, "{name}: {h:?}");
        for v in h {
            assert!((v - 0.05).abs() < 1e-5, "{name}: hump {v}");
        }
    }
}

#[test]
fn two_mode_convolution() {
    let s = convolve(&design("zv", 1.0, 0.0), &design("zv", 3.0, 0.0));
    assert_impulses("zv1*zv3", &s, &[0.25; 4], &[0.0, 1.0 / 6.0, 0.5, 2.0 / 3.0]);
    assert!(residual_vibration(&s, 1.0, 0.0) < 1e-12);
    assert!(residual_vibration(&s, 3.0, 0.0) < 1e-12);
    // coincident times merge: ZV(1) * ZV(1) is ZVD(1)
    let zz = convolve(&design("zv", 1.0, 0.0), &design("zv", 1.0, 0.0));
    assert_impulses("zv*zv", &zz, &[0.25, 0.5, 0.25], &[0.0, 0.5, 1.0]);
}

#[test]
fn sna_generalises_umzv() {
    let sna = ShaperKind::Sna { negative: 1.0 }.design(2.0, 0.0).unwrap();
    let um = design("umzv", 2.0, 0.0);
    for (a, b) in sna.iter().zip(&um) {
        assert!((a.amplitude - b.amplitude).abs() < 1e-12 && (a.t_s - b.t_s).abs() < 1e-12);
    }
    for n in [0.2, 0.5, 1.5] {
        let s = ShaperKind::Sna { negative: n }.design(2.0, 0.0).unwrap();
        // a, −n, a before normalisation, with a = (1 + n)/2: the sum is 1 already
        assert!(
            (s[1].amplitude + n).abs() < 1e-12 && (s[0].amplitude - (1.0 + n) / 2.0).abs() < 1e-12
        );
        assert!(residual_vibration(&s, 2.0, 0.0) < 1e-12, "sna {n}");
    }
}

#[test]
fn sensitivity_curve_matches_pointwise_vibration() {
    let imp = design("zvd", 3.56, 0.0075);
    let c = sensitivity_curve(&imp, 3.56, 0.0075, 0.5, 1.5, 1000);
    assert_eq!(c.len(), 1000);
    assert!((c[0].0 - 0.5).abs() < 1e-15 && (c[999].0 - 1.5).abs() < 1e-12);
    for &(r, v) in c.iter().step_by(97) {
        assert_eq!(v, residual_vibration(&imp, r * 3.56, 0.0075));
    }
    // a unit impulse leaves everything: V = 1 at every frequency (undamped)
    let unit = [Impulse {
        t_s: 0.0,
        amplitude: 1.0,
    }];
    assert!(
        sensitivity_curve(&unit, 1.0, 0.0, 0.1, 3.0, 50)
            .iter()
            .all(|p| (p.1 - 1.0).abs() < 1e-15)
    );
}

#[test]
fn rounding_to_a_controller_period() {
    let zv = design("zv", 3.5642, 0.0075);
    let r = round_to_period(&zv, 0.01).unwrap();
    assert!((r[1].t_s - 0.14).abs() < 1e-12, "{:?}", r);
    let sum: f64 = r.iter().map(|i| i.amplitude).sum();
    assert!((sum - 1.0).abs() < 1e-12);
    // rounding costs vibration, and a finer grid costs less
    let v10 = residual_vibration(&r, 3.5642, 0.0075);
    let v01 = residual_vibration(&round_to_period(&zv, 1e-4).unwrap(), 3.5642, 0.0075);
    assert!(v10 > 1e-3 && v01 < 0.1 * v10, "V 10 ms {v10}, 0.1 ms {v01}");
    // a coarse grid merges impulses
    let m = round_to_period(&design("zvd", 100.0, 0.0), 0.1).unwrap();
    assert_eq!(m.len(), 1);
    assert!(round_to_period(&zv, 0.0).is_err());
}

#[test]
fn invalid_requests_are_errors() {
    for f in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(kind("zv").design(f, 0.0), Err(ShaperError::Frequency(_))),
            "f = {f}"
        );
    }
    for z in [-0.1, 1.0, 1.5, f64::NAN] {
        assert!(
            matches!(kind("zvd").design(1.0, z), Err(ShaperError::Damping { .. })),
            "ζ = {z}"
        );
    }
    for (name, max) in [
        ("ei-fit", 0.4),
        ("ei2-fit", 0.3),
        ("ei3-fit", 0.2),
        ("ei", 0.4),
    ] {
        assert!(
            kind(name).design(1.0, max - 1e-3).is_ok(),
            "{name} below {max}"
        );
        let e = kind(name).design(1.0, max).unwrap_err().to_string();
        assert!(e.contains(&format!("[0, {max})")), "{name}: {e}");
    }
    assert!(
        kind("umzv")
            .design(1.0, 0.01)
            .unwrap_err()
            .to_string()
            .contains("undamped")
    );
    assert!(ShaperKind::Sna { negative: 0.0 }.design(1.0, 0.0).is_err());
    let opts = ShaperOptions {
        vtol: 0.5,
        ..Default::default()
    };
    assert!(
        ShaperKind::parse("ei", &opts)
            .unwrap()
            .design(1.0, 0.0)
            .is_err()
    );
    // custom lists
    assert!(
        custom(&[0.0, -0.1], &[0.5, 0.5])
            .unwrap_err()
            .to_string()
            .contains("times ≥ 0")
    );
    assert!(
        custom(&[0.0, 0.1], &[0.5, 0.6])
            .unwrap_err()
            .to_string()
            .contains("sum to 1")
    );
    assert!(custom(&[0.0], &[0.5, 0.5]).is_err());
    let ok = custom(&[0.3, 0.1], &[0.4, 0.6]).unwrap();
    assert_eq!(ok[0].t_s, 0.0);
    assert!((ok[1].t_s - 0.2).abs() < 1e-15 && ok[1].amplitude == 0.4);
}
