//! The shared use cases (`workflow`): a caller's arrays read as a file's
//! columns are, to the same modes; a jittered clock and missed reads in
//! arrays repaired as in a file; a refused setting said with a flag or a
//! keyword; a shaper request's checks.

use beamlab_core::ident::axis::AxisChoice;
use beamlab_core::ident::open::{OpenOptions, open_record};
use beamlab_core::ident::recognise::Choices;
use beamlab_core::workflow::BadSetting;
use beamlab_core::workflow::identify::{Measured, Settings, from_arrays, identify_measured};
use beamlab_core::workflow::shaper::{DesignError, Request, design};

/// A free decay of one mode in closed form: f (Hz), ζ, at `rate_hz` for
/// `seconds`, the clock jittered by up to `jitter_s` (a seeded LCG).
fn decay(f_hz: f64, zeta: f64, rate_hz: f64, seconds: f64, jitter_s: f64) -> (Vec<f64>, Vec<f64>) {
    let n = (rate_hz * seconds) as usize;
    let mut state = 7u64;
    let mut jitter = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        jitter_s * (2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0)
    };
    let w = std::f64::consts::TAU * f_hz;
    let t: Vec<f64> = (0..n)
        .map(|k| {
            if k == 0 {
                0.0
            } else {
                k as f64 / rate_hz + jitter()
            }
        })
        .collect();
    let y = t
        .iter()
        .map(|t| 3e-3 * (-zeta * w * t).exp() * (w * (1.0 - zeta * zeta).sqrt() * t).cos())
        .collect();
    (t, y)
}

fn deflection_choices() -> Choices {
    Choices {
        time_scale: Some(1.0),
        output_scale: Some(1.0),
        output_kind: beamlab_core::ident::analysis::OutputKind::parse("deflection"),
        ..Default::default()
    }
}

fn first_mode(m: &Measured) -> (f64, f64) {
    let id = identify_measured(m, &Settings::default()).expect("identified");
    (id.modes[0].freq_hz, id.modes[0].damping_ratio)
}

#[test]
fn arrays_identify_as_the_same_numbers_in_a_file() {
    let (t, y) = decay(4.2, 0.015, 250.0, 8.0, 2e-4);
    let arrays = from_arrays(&t, None, &y, deflection_choices(), AxisChoice::default()).unwrap();
    let dir = std::env::temp_dir().join(format!("beamlab-workflow-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("same.csv");
    let mut text = String::from("t,signal\n");
    for (a, b) in t.iter().zip(&y) {
        text += &format!("{a:?},{b:?}\n");
    }
    std::fs::write(&path, text).unwrap();
    let mut choices = deflection_choices();
    choices.output = Some("signal".into());
    let opts = OpenOptions {
        choices,
        ..Default::default()
    };
    let file = Measured::of_opened(open_record(&path, &opts).unwrap().remove(0), "same.csv");
    let (fa, za) = first_mode(&arrays);
    assert_eq!(
        (fa, za),
        first_mode(&file),
        "the same steps, the same modes"
    );
    assert!(
        (fa / 4.2 - 1.0).abs() < 1e-3 && (za - 0.015).abs() < 5e-4,
        "{fa} {za}"
    );
    // the jitter was seen and repaired as a file's is
    let read = arrays.report.as_ref().unwrap();
    assert_eq!(read.repairs, file.report.as_ref().unwrap().repairs);
    assert_eq!(read.time, "the array t (s)");
    assert_eq!(read.channel, "the array y");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn arrays_of_different_lengths_are_refused_in_words() {
    let (t, y) = decay(4.2, 0.015, 250.0, 2.0, 0.0);
    let e = from_arrays(
        &t,
        None,
        &y[1..],
        deflection_choices(),
        AxisChoice::default(),
    )
    .unwrap_err()
    .to_string();
    assert_eq!(e, "the arrays differ in length: t has 500 samples, y 499");
}

#[test]
fn a_refused_setting_is_said_with_the_callers_name_for_it() {
    let e = Settings::checked(0, None, None).unwrap_err();
    assert_eq!(e.said_as(BadSetting::flag), "--modes 0: expected 1 to 6");
    assert_eq!(e.to_string(), "modes 0: expected 1 to 6");
    let whole = BadSetting::said("shapers", ": give at least one shaper");
    assert_eq!(
        whole.said_as(BadSetting::flag),
        "--shapers: give at least one shaper"
    );
    assert_eq!(BadSetting::flag("max_smoothing"), "--max-smoothing");
}

#[test]
fn a_shaper_request_is_checked_before_it_is_designed() {
    let mut r = Request::new("si", 10.0, 0.01);
    r.freq2_hz = Some(-1.0);
    match design(&r) {
        Err(DesignError::Setting(s)) => {
            assert_eq!(s.to_string(), "freq2 -1: expected a frequency > 0 Hz")
        }
        other => panic!("{other:?}"),
    }
    let r = Request::new("ei", 2.0, 0.45);
    assert!(
        matches!(design(&r), Err(DesignError::Design(_))),
        "ζ 0.45 is past EI's design"
    );
    let d = design(&Request::new("zvd", 2.0, 0.0)).unwrap();
    for (i, want) in d.impulses.iter().zip([0.0, 0.25, 0.5]) {
        assert!((i.t_s - want).abs() < 1e-12, "ZVD: a half period apart");
    }
}

/// The seed beam as a scene (every key at its default).
fn seed_scene() -> beamlab_core::scene::Scene {
    beamlab_core::scene::load_str("", "seed.toml", &[]).unwrap()
}

#[test]
fn a_virtual_decay_identifies_at_the_models_own_first_mode() {
    use beamlab_core::workflow::experiment::{ExperimentSettings, virtual_record};
    let scene = seed_scene();
    let (m, rec) = virtual_record(&scene, &ExperimentSettings::default()).unwrap();
    assert_eq!(rec.outputs.len(), 1, "the default sensor's one point");
    assert_eq!(m.output, rec.outputs[0].1);
    // another method: the model's eigenvalues, against the fit of its time series
    let f1 = beamlab_core::sim::Analysis::of(&scene)
        .mode1()
        .expect("a first mode")
        .freq_hz;
    let (f, zeta) = first_mode(&m);
    assert!(
        (f - f1).abs() / f1 < 0.005,
        "identified {f} Hz, modal {f1} Hz"
    );
    assert!(zeta > 0.0 && zeta < 0.05, "ζ {zeta}");
}

#[test]
fn a_virtual_experiments_settings_are_each_checked() {
    use beamlab_core::workflow::experiment::{
        ExperimentError, ExperimentSettings, experiment_of, virtual_record,
    };
    let scene = seed_scene();
    let fastest_hz = 1.0 / scene.dt_s;
    let refused = |s: ExperimentSettings| match virtual_record(&scene, &s) {
        Err(ExperimentError::Setting(b)) => b.setting,
        other => panic!("not refused as a setting: {:?}", other.map(|_| ())),
    };
    let d = ExperimentSettings::default;
    let cases = [
        (
            "rate",
            ExperimentSettings {
                rate_hz: Some(2.0 * fastest_hz),
                ..d()
            },
        ),
        (
            "rate",
            ExperimentSettings {
                rate_hz: Some(f64::NAN),
                ..d()
            },
        ),
        ("noise", ExperimentSettings { noise: 1.5, ..d() }),
        (
            "at",
            ExperimentSettings {
                from_tip_m: vec![scene.params.beam.length_m],
                ..d()
            },
        ),
        (
            "at",
            ExperimentSettings {
                from_tip_m: Vec::new(),
                ..d()
            },
        ),
        (
            "duration",
            ExperimentSettings {
                duration_s: Some(0.0),
                ..d()
            },
        ),
    ];
    for (setting, s) in cases {
        assert_eq!(refused(s), setting);
    }
    assert_eq!(
        experiment_of("hammer", "linear").unwrap_err().setting,
        "experiment"
    );
    assert_eq!(experiment_of("chirp", "log").unwrap_err().setting, "sweep");
}

#[test]
fn a_model_validated_against_its_own_record_fits_and_a_mistuned_one_less() {
    use beamlab_core::workflow::experiment::{
        ExperimentError, ExperimentSettings, validate, virtual_record,
    };
    let scene = seed_scene();
    let chirp = ExperimentSettings {
        experiment: experiment_of_chirp(),
        ..Default::default()
    };
    let (m, _) = virtual_record(&scene, &chirp).unwrap();
    let own = validate(&scene, &m, 0.01).unwrap();
    assert!(own.fit_pct > 95.0, "own model fits {} %", own.fit_pct);
    assert_eq!(own.measured_m, m.output);
    let stiffer =
        beamlab_core::scene::load_str("", "seed.toml", &["beam.freq_error=0.1".into()]).unwrap();
    let off = validate(&stiffer, &m, 0.01).unwrap();
    assert!(
        off.fit_pct < own.fit_pct - 5.0,
        "10 % off fits {} %, own {} %",
        off.fit_pct,
        own.fit_pct
    );
    // a record without a hub column cannot drive the model
    let free = Measured { input: None, ..m };
    assert!(matches!(
        validate(&scene, &free, 0.01),
        Err(ExperimentError::Setting(b)) if b.setting == "validate"
    ));
}

fn experiment_of_chirp() -> beamlab_core::sim::experiment::Experiment {
    beamlab_core::workflow::experiment::experiment_of("chirp", "linear").unwrap()
}

#[test]
fn a_mode_designs_its_shaper_in_closed_form_and_undamped_only_kinds_at_zero() {
    use beamlab_core::workflow::shaper::design_for_mode;
    let (f, zeta) = (3.5, 0.02);
    let zv = design_for_mode("zv", f, zeta).unwrap();
    // ZV in closed form: A1 = 1/(1+K), t2 = half the damped period
    let s = (1.0 - zeta * zeta).sqrt();
    let k = (-zeta * std::f64::consts::PI / s).exp();
    let t2 = 1.0 / (2.0 * f * s);
    assert_eq!(zv.impulses.len(), 2);
    assert!((zv.impulses[0].amplitude - 1.0 / (1.0 + k)).abs() < 1e-12);
    assert!((zv.impulses[1].t_s - t2).abs() < 1e-12);
    assert_eq!(zv.damping, zeta);
    let umzv = design_for_mode("umzv", f, zeta).unwrap();
    assert_eq!(umzv.damping, 0.0, "designed undamped");
    assert!(matches!(
        design_for_mode("bogus", f, zeta),
        Err(DesignError::Setting(b)) if b.setting == "kind"
    ));
}
