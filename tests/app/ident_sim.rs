//! Identification on the simulated P0 beam (the targets): a free decay
//! and a chirp, sampled at 100 Hz like the seed's camera, noiseless and with
//! 1 % noise, against the model's own natural frequencies and damping.

use beamlab::ident::analysis::{IdentifyOptions, identify};
use beamlab::ident::frf::InputKind;
use beamlab::model::frequencies::natural_modes;
use beamlab::motion::Sweep;
use beamlab::sim::experiment::{Experiment, Sensor, run_experiment};

fn scene() -> beamlab::scene::Scene {
    beamlab::scene::load(std::path::Path::new("scenes/seed-1d-beam.toml"), &[]).unwrap()
}

fn truth(s: &beamlab::scene::Scene) -> (f64, f64, f64) {
    let m = &natural_modes(&s.params).unwrap()[0].modes;
    (m[0].freq_hz, m[0].damping_ratio, m[1].freq_hz)
}

/// One method's estimate of mode `mode`.
fn find<'a>(
    modes: &'a [beamlab::ident::IdentifiedMode],
    method: &str,
    mode: usize,
) -> &'a beamlab::ident::MethodEstimate {
    modes
        .iter()
        .find(|m| m.mode == mode)
        .and_then(|m| m.estimate(method))
        .unwrap_or_else(|| panic!("{method} mode {mode} in {modes:?}"))
}

#[test]
fn decay_and_chirp_recover_the_model() {
    let s = scene();
    let (f1, z1, f2) = truth(&s);
    for (noise, tol_f1, tol_z1, tol_f2) in [(0.0, 5e-4, 0.02, 0.01), (0.01, 5e-3, 0.15, 0.01)] {
        let sensor = Sensor {
            noise,
            seed: 3,
            ..Default::default()
        };
        // free decay: the decrement
        let rec = run_experiment(&s, Experiment::Decay, &sensor, None).unwrap();
        let id = identify(
            &rec.t_s,
            Some(&rec.hub_m),
            &rec.outputs[0].1,
            rec.rate_hz,
            &IdentifyOptions {
                modes: 1,
                ..Default::default()
            },
        )
        .unwrap();
        let m = find(&id.modes, "log-decrement", 1);
        eprintln!(
            "decay noise {noise}: f1 {:.5} (model {f1:.5}), ζ1 {:.5} (model {z1:.5})",
            m.freq_hz, m.damping_ratio
        );
        assert!(
            (m.freq_hz / f1 - 1.0).abs() < tol_f1,
            "decay noise {noise}: f1 {}",
            m.freq_hz
        );
        assert!(
            (m.damping_ratio / z1 - 1.0).abs() < tol_z1,
            "decay noise {noise}: ζ1 {}",
            m.damping_ratio
        );
        // chirp 0.5–30 Hz: the modal fit, and the decrement on its tail
        let rec = run_experiment(&s, Experiment::Chirp(Sweep::Linear), &sensor, None).unwrap();
        let opts = IdentifyOptions {
            modes: 2,
            band_hz: None,
            input_kind: InputKind::Position,
            ..Default::default()
        };
        let id = identify(
            &rec.t_s,
            Some(&rec.hub_m),
            &rec.outputs[0].1,
            rec.rate_hz,
            &opts,
        )
        .unwrap();
        eprintln!(
            "chirp noise {noise}: left out {:?}; {:?}",
            id.left_out, id.notes
        );
        let m1 = find(&id.modes, "modal-fit", 1);
        let m2 = find(&id.modes, "modal-fit", 2);
        eprintln!(
            "chirp noise {noise}: f1 {:.5}, ζ1 {:.5}, f2 {:.4} (model {f2:.4})",
            m1.freq_hz, m1.damping_ratio, m2.freq_hz
        );
        assert!(
            (m1.freq_hz / f1 - 1.0).abs() < tol_f1,
            "chirp noise {noise}: f1 {}",
            m1.freq_hz
        );
        assert!(
            (m1.damping_ratio / z1 - 1.0).abs() < tol_z1,
            "chirp noise {noise}: ζ1 {}",
            m1.damping_ratio
        );
        assert!(
            (m2.freq_hz / f2 - 1.0).abs() < tol_f2,
            "chirp noise {noise}: f2 {}",
            m2.freq_hz
        );
        // the free-decay tail after the sweep: used when it is a clean decay (it
        // is noiseless; with 1 % noise mode 1 has decayed below the noise by then)
        let tail = id.modes[0].estimate("log-decrement");
        if noise == 0.0 {
            assert!(tail.is_some(), "noiseless tail analysed");
        }
        if let Some(t) = tail {
            assert!(
                (t.freq_hz / f1 - 1.0).abs() < tol_f1,
                "tail f1 {}",
                t.freq_hz
            );
            assert!(
                (t.damping_ratio / z1 - 1.0).abs() < tol_z1,
                "tail ζ1 {}",
                t.damping_ratio
            );
        }
    }
}

#[test]
fn a_band_above_nyquist_is_refused() {
    let s = scene();
    let rec = run_experiment(&s, Experiment::Decay, &Sensor::default(), Some(5.0)).unwrap();
    let e = identify(
        &rec.t_s,
        Some(&rec.hub_m),
        &rec.outputs[0].1,
        rec.rate_hz,
        &IdentifyOptions {
            band_hz: Some((1.0, 80.0)),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("Nyquist frequency 50"), "{e}");
}

#[test]
fn the_app_panel_experiment_finds_the_modes_and_draws_the_fit() {
    use beamlab::ui::{IdentExperiment, IdentState};
    let s = scene();
    let (f1, z1, f2) = truth(&s);
    for experiment in [IdentExperiment::Decay, IdentExperiment::Chirp] {
        let state = IdentState {
            experiment,
            noise: 0.0,
            ..Default::default()
        };
        let o = beamlab::app::run_ident(&s, &state);
        assert!(o.error.is_none(), "{:?}", o.error);
        let m1 = &o.modes[0];
        assert!(
            m1.mode == 1
                && (m1.freq_hz / f1 - 1.0).abs() < 5e-4
                && (m1.damping_ratio / z1 - 1.0).abs() < 0.02,
            "{experiment:?}: {m1:?}"
        );
        assert!(
            !o.measured.is_empty() && o.fit.len() == o.measured.len(),
            "{experiment:?}: curves"
        );
        assert_eq!(o.log_y, experiment == IdentExperiment::Chirp);
        if experiment == IdentExperiment::Chirp {
            assert!(
                o.modes
                    .iter()
                    .any(|m| m.mode == 2 && (m.freq_hz / f2 - 1.0).abs() < 0.01)
            );
        }
    }
}
