//! Identification methods on signals with known answers: the seed's log
//! decrement, a made-up two-mode frequency response, a synthetic noisy decay,
//! and the CSV reader's errors.

use beamlab_core::ident::decay::{decay_fit, log_decrement};
use beamlab_core::ident::fit::{FittedMode, fit_modes, model_at};
use beamlab_core::ident::frf::{InputKind, h1};
use beamlab_core::ident::record::read_csv;
use rustfft::num_complex::Complex64;

#[test]
fn seed_log_decrement() {
    // the seed's two successive peaks, 33.19 and 31.67 (mm)
    let z = log_decrement(33.19, 31.67, 1);
    assert!((z - 0.0074608).abs() < 5e-8, "ζ = {z}");
}

#[test]
fn modal_fit_returns_a_made_up_two_mode_system() {
    let truth = [
        FittedMode {
            freq_hz: 2.0,
            damping_ratio: 0.02,
            residue: -3.0,
        },
        FittedMode {
            freq_hz: 9.0,
            damping_ratio: 0.01,
            residue: -40.0,
        },
    ];
    let freqs: Vec<f64> = (0..2500).map(|i| i as f64 * 0.01).collect();
    let h: Vec<Complex64> = freqs
        .iter()
        .map(|&f| {
            model_at(
                &truth,
                Complex64::new(0.0, 0.0),
                2.0 * std::f64::consts::PI * f,
            )
        })
        .collect();
    let (modes, c) = fit_modes(&freqs, &h, 0.5, 20.0, 2).unwrap();
    assert_eq!(modes.len(), 2);
    for (m, t) in modes.iter().zip(&truth) {
        assert!((m.freq_hz / t.freq_hz - 1.0).abs() < 1e-6, "{m:?} vs {t:?}");
        assert!(
            (m.damping_ratio / t.damping_ratio - 1.0).abs() < 1e-5,
            "{m:?} vs {t:?}"
        );
        assert!((m.residue / t.residue - 1.0).abs() < 1e-5, "{m:?} vs {t:?}");
    }
    assert!(c.norm() < 1e-6, "residual constant {c}");
}

/// A seeded normal sample by Box–Muller on a tiny LCG (independent of the library's generator).
fn noise(seed: &mut u64) -> f64 {
    let mut u = || {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (-2.0 * u().ln()).sqrt() * (2.0 * std::f64::consts::PI * u()).cos()
}

#[test]
fn decay_fit_on_a_noisy_damped_sine() {
    let (f, z, rate) = (3.5642, 0.0075, 100.0);
    let wn = 2.0 * std::f64::consts::PI * f;
    let wd = wn * (1.0f64 - z * z).sqrt();
    let mut seed = 7;
    for noise_level in [0.0, 0.01] {
        let x: Vec<f64> = (0..3000)
            .map(|i| {
                let t = i as f64 / rate;
                0.02 * (-z * wn * t).exp() * (wd * t).cos()
                    + noise_level * 0.02 * 0.5 * noise(&mut seed)
            })
            .collect();
        let fit = decay_fit(0.0, rate, &x, None, 200).unwrap();
        assert!(
            (fit.freq_hz / f - 1.0).abs() < 5e-4,
            "noise {noise_level}: f {}",
            fit.freq_hz
        );
        assert!(
            (fit.damping_ratio / z - 1.0).abs() < 0.05,
            "noise {noise_level}: ζ {}",
            fit.damping_ratio
        );
    }
}

#[test]
fn transient_frf_of_a_single_mode() {
    // y'' + 2ζω y' + ω² y = −a: H = −1/(ω² − Ω² + 2iζωΩ); a short pulse excites it
    let (f, z, rate) = (5.0, 0.02, 200.0);
    let w = 2.0 * std::f64::consts::PI * f;
    let n = 8000;
    let dt = 1.0 / rate;
    let a: Vec<f64> = (0..n)
        .map(|i| if (10..14).contains(&i) { 1.0 } else { 0.0 })
        .collect();
    // exact discrete response by fine integration (RK4 at dt/20) with a held input
    let mut y = vec![0.0; n];
    let (mut p, mut v) = (0.0, 0.0);
    for i in 0..n {
        y[i] = p;
        let h = dt / 20.0;
        for _ in 0..20 {
            let acc = |p: f64, v: f64| -a[i] - 2.0 * z * w * v - w * w * p;
            let (k1p, k1v) = (v, acc(p, v));
            let (k2p, k2v) = (v + 0.5 * h * k1v, acc(p + 0.5 * h * k1p, v + 0.5 * h * k1v));
            let (k3p, k3v) = (v + 0.5 * h * k2v, acc(p + 0.5 * h * k2p, v + 0.5 * h * k2v));
            let (k4p, k4v) = (v + h * k3v, acc(p + h * k3p, v + h * k3v));
            p += h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
    }
    let frf = h1(&a, &y, rate, InputKind::Acceleration, 1).unwrap();
    let (modes, _) = fit_modes(&frf.freqs_hz, &frf.h, 1.0, 20.0, 1).unwrap();
    assert!((modes[0].freq_hz / f - 1.0).abs() < 2e-3, "{:?}", modes[0]);
    assert!(
        (modes[0].damping_ratio / z - 1.0).abs() < 0.05,
        "{:?}",
        modes[0]
    );
}

#[test]
fn csv_errors_name_the_line_and_column() {
    let cols = beamlab_core::ident::record::CsvColumns {
        time: "t".into(),
        input: Some("hub".into()),
        outputs: vec!["defl".into()],
        time_scale: None,
        input_scale: None,
        output_scale: None,
        rate_hz: None,
    };
    let read = |text: &str| read_csv(text, "a.csv", &cols);
    let err = |text: &str| read(text).unwrap_err().to_string();
    let good = (0..40)
        .map(|i| format!("{},{},{}", i as f64 * 0.01, 0.0, 1.0))
        .collect::<Vec<_>>()
        .join("\n");
    let r = read(&format!("t,hub,defl[mm]\n{good}")).unwrap();
    assert!((r.rate_hz - 100.0).abs() < 1e-9);
    assert!((r.outputs[0].1[0] - 1e-3).abs() < 1e-15, "mm suffix");
    let cases = [
        (
            format!("t,hub,x\n{good}"),
            vec!["no column \"defl\"", "t, hub, x"],
        ),
        (
            "t,hub,defl\n0,0,1\n0.01,inf,1\n".to_string(),
            vec!["line 3", "not a finite number"],
        ),
        (
            "t,hub,defl\n0,0,1\n0.01,0,x\n".to_string(),
            vec!["line 3, column 3 (\"defl\")", "\"x\" is not a number"],
        ),
        (
            "t,hub,defl\n1,0,1\n1.01,0,1\n1.02,0,1\n0,0,1\n".to_string(),
            vec!["line 5", "jumps back", "reset"],
        ),
        (
            "t,hub,defl\n0,0,1\n0.01,0,1\n".to_string(),
            vec!["too short"],
        ),
    ];
    for (text, needles) in cases {
        let e = err(&text);
        for n in needles {
            assert!(e.contains(n), "'{n}' not in {e}");
        }
    }
}
