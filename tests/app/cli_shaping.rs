//! `beamlab shaper`, `compare` and `simulate` on the shaping scenes: the
//! JSON shapes of docs/formats.md, the seed's experiment (docs/shaping.md §7), the
//! two-mode shaper, per-axis against common shaping on a circle, and exit
//! code 2 with a message for every kind of bad shaper or motion input.

use std::process::{Command, Output};

fn beamlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_beamlab"))
        .args(args)
        .output()
        .unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = beamlab(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn refused(args: &[&str], needles: &[&str]) {
    let out = beamlab(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.starts_with("error: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: '{n}' not in: {err}");
    }
}

#[test]
fn shaper_json_has_the_documented_fields() {
    let v = json(&["shaper", "zvd", "--freq", "2", "--damping", "0", "--json"]);
    assert_eq!(v["kind"], "zvd");
    assert_eq!(v["freq_hz"], 2.0);
    let imp = v["impulses"].as_array().unwrap();
    assert_eq!(imp.len(), 3);
    assert!((imp[1]["t"].as_f64().unwrap() - 0.25).abs() < 1e-12);
    assert!((imp[1]["a"].as_f64().unwrap() - 0.5).abs() < 1e-12);
    assert!((v["duration_s"].as_f64().unwrap() - 0.5).abs() < 1e-12);
    assert!((v["insensitivity"].as_f64().unwrap() - 0.2871).abs() < 1e-3);
    assert!(v["vibration_at"]["1.0"].as_f64().unwrap() < 1e-12);
    assert!((v["vibration_at"]["1.1"].as_f64().unwrap() - 0.0245).abs() < 1e-4);
    let c = json(&[
        "shaper",
        "custom",
        "--times",
        "0,0.25",
        "--amplitudes",
        "0.5,0.5",
        "--freq",
        "2",
        "--json",
    ]);
    assert!(
        c["vibration_at"]["1.0"].as_f64().unwrap() < 1e-12,
        "a custom ZV at 2 Hz"
    );
    let r = json(&[
        "shaper",
        "zv",
        "--freq",
        "3.5642",
        "--rounding",
        "0.01",
        "--json",
    ]);
    assert!((r["impulses"][1]["t"].as_f64().unwrap() - 0.14).abs() < 1e-12);
    assert!(
        r["vibration_at"]["1.0"].as_f64().unwrap() > 1e-3,
        "rounding costs vibration"
    );
}

#[test]
fn bad_shaper_requests_exit_2() {
    refused(&["shaper", "zv", "--freq", "0"], &["frequency", "> 0"]);
    refused(&["shaper", "zv", "--freq", "-3"], &["frequency"]);
    refused(&["shaper", "zv", "--freq", "NaN"], &["frequency"]);
    refused(
        &["shaper", "zvd", "--freq", "1", "--damping", "1.2"],
        &["damping", "[0, 1)"],
    );
    refused(
        &["shaper", "ei3-fit", "--freq", "1", "--damping", "0.25"],
        &["[0, 0.2)"],
    );
    refused(
        &["shaper", "umzv", "--freq", "1", "--damping", "0.05"],
        &["undamped"],
    );
    refused(
        &["shaper", "wobble", "--freq", "1"],
        &["unknown shaper", "zvd"],
    );
    refused(
        &[
            "shaper",
            "custom",
            "--times",
            "0,-0.1",
            "--amplitudes",
            "0.5,0.5",
        ],
        &["times", "≥ 0"],
    );
    refused(
        &[
            "shaper",
            "custom",
            "--times",
            "0,0.1",
            "--amplitudes",
            "0.5,0.7",
        ],
        &["sum to 1"],
    );
    refused(
        &["shaper", "zv", "--freq", "1", "--rounding", "0"],
        &["rounding"],
    );
}

#[test]
fn compare_reproduces_the_seed_experiment() {
    let rows = json(&["compare", "scenes/seed-paper-shapers.toml", "--json"]);
    let rows = rows.as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["shaper"].as_str().unwrap()).collect();
    assert_eq!(names, ["none", "zv", "zvd", "zvdd"]);
    for r in rows {
        for key in [
            "residual_m",
            "residual_pct",
            "settling_s",
            "delay_s",
            "peak_m",
        ] {
            assert!(r.get(key).is_some(), "{key} missing in {r}");
        }
    }
    let pct = |i: usize| rows[i]["residual_pct"].as_f64().unwrap();
    let unshaped = rows[0]["residual_m"].as_f64().unwrap();
    // docs/shaping.md §7 (the independent oracle, residual as defined in §5):
    // 69.30 mm unshaped; ZV, ZVD and ZVDD leave 2.07, 1.74 and 1.47 % of it
    assert!(
        (unshaped - 0.06930).abs() < 0.01 * 0.06930,
        "unshaped {unshaped}"
    );
    for (i, name, want) in [(1, "ZV", 2.07), (2, "ZVD", 1.74), (3, "ZVDD", 1.47)] {
        assert!(
            (pct(i) - want).abs() < 0.01 * want,
            "{name} {} % against §7's {want} %",
            pct(i)
        );
    }
    assert!(
        pct(1) > pct(2) && pct(2) > pct(3),
        "more robust shapers leave less"
    );
    // delays: the shaper durations T_d/2, T_d, 3T_d/2 of mode 1 (3.5642 Hz)
    let td = 1.0 / (3.5642 * (1.0f64 - 0.0075 * 0.0075).sqrt());
    for (i, k) in [(1, 0.5), (2, 1.0), (3, 1.5)] {
        let d = rows[i]["delay_s"].as_f64().unwrap();
        assert!((d - k * td).abs() < 1e-3, "delay {d}");
    }
    // a settling time exists for every shaped move and none for the unshaped one
    assert!(rows[0]["settling_s"].is_null());
    assert!(rows[1..].iter().all(|r| r["settling_s"].as_f64().is_some()));
}

#[test]
fn two_mode_shaper_removes_what_mode_one_leaves() {
    let one = json(&["simulate", "scenes/seed-paper-shapers.toml", "--json"]);
    let two = json(&["simulate", "scenes/seed-two-mode.toml", "--json"]);
    assert!(one["residual_pct"].as_f64().unwrap() > 1.0);
    let p = two["residual_pct"].as_f64().unwrap();
    assert!(p < 1.0, "two-mode ZV leaves {p} % (at least 99 % removed)");
    // mistuned by +10 %: close to the ZV's 15.6 % sensitivity plus mode 2's share
    let mis = json(&["simulate", "scenes/seed-mistuned.toml", "--json"]);
    let m = mis["residual_pct"].as_f64().unwrap();
    assert!((13.0..19.0).contains(&m), "mistuned ZV {m} %");
}

#[test]
fn per_axis_shaping_distorts_a_circle_more_than_common() {
    let per = json(&["simulate", "scenes/3d-circle-per-axis.toml", "--json"]);
    let common = json(&["simulate", "scenes/3d-circle-common.toml", "--json"]);
    let (ep, ec) = (
        per["contour_error_m"].as_f64().unwrap(),
        common["contour_error_m"].as_f64().unwrap(),
    );
    assert!(
        ep > 2.0 * ec && ec > 0.0,
        "contour error per-axis {ep}, common {ec}"
    );
    // both remove the vibration of the weak direction
    for v in [&per, &common] {
        assert!(v["residual_pct"].as_f64().unwrap() < 5.0, "{v}");
    }
    // a straight move along one axis has no contour error at all
    let line = json(&["simulate", "scenes/seed-paper-shapers.toml", "--json"]);
    assert!(line["contour_error_m"].as_f64().unwrap() < 1e-12);
}

#[test]
fn every_motion_kind_runs_from_a_scene() {
    let s = "scenes/seed-1d-beam.toml";
    let kinds: &[&[&str]] = &[
        &["--set", "motion.profile=\"trapezoid\""],
        &["--set", "motion.profile=\"scurve\""],
        &[
            "--set",
            "motion.profile=\"scurve\"",
            "--set",
            "motion.max_velocity=1.0",
            "--set",
            "motion.max_acceleration=20.0",
            "--set",
            "motion.max_jerk=2000.0",
            "--set",
            "motion.duration=0.15",
        ],
        &[
            "--set",
            "motion.kind=\"path\"",
            "--set",
            "motion.points=[[0,0],[0.05,0],[0.02,0]]",
            "--set",
            "motion.max_velocity=0.5",
            "--set",
            "motion.max_acceleration=5.0",
            "--set",
            "motion.corner=0.005",
        ],
        &[
            "--set",
            "motion.kind=\"drawn\"",
            "--set",
            "motion.points=[[0,0],[0.01,0.0],[0.03,0],[0.05,0]]",
            "--set",
            "motion.max_velocity=0.5",
            "--set",
            "motion.max_acceleration=5.0",
        ],
        &[
            "--set",
            "motion.kind=\"chirp\"",
            "--set",
            "motion.amplitude=0.002",
            "--set",
            "motion.f0=0.5",
            "--set",
            "motion.f1=30.0",
            "--set",
            "motion.duration=2.5",
        ],
        &[
            "--set",
            "motion.kind=\"multisine\"",
            "--set",
            "motion.freqs=[1.0, 3.5, 22.0]",
            "--set",
            "motion.duration=2.5",
        ],
        &[
            "--set",
            "motion.kind=\"hold\"",
            "--set",
            "beam.initial={tip_x = 0.01}",
        ],
    ];
    for extra in kinds {
        let mut args = vec!["simulate", s, "--json"];
        args.extend_from_slice(extra);
        let v = json(&args);
        assert!(v["peak_m"].as_f64().unwrap() > 0.0, "{extra:?}: {v}");
    }
    json(&[
        "simulate",
        "scenes/3d-circle-common.toml",
        "--json",
        "--set",
        "motion.kind=\"figure8\"",
        "--set",
        "motion.size=[0.08,0.04]",
    ]);
}

#[test]
fn bad_motion_input_exits_2_with_the_key() {
    let s = "scenes/seed-1d-beam.toml";
    refused(
        &["simulate", s, "--set", "motion.to=[0.0,0.0]"],
        &["motion.to", "zero-length"],
    );
    refused(
        &[
            "simulate",
            s,
            "--set",
            "motion.kind=\"path\"",
            "--set",
            "motion.points=[[0,0],[0,0]]",
            "--set",
            "motion.max_velocity=0.5",
            "--set",
            "motion.max_acceleration=5.0",
        ],
        &["motion.points", "two distinct"],
    );
    refused(
        &[
            "simulate",
            s,
            "--set",
            "motion.profile=\"scurve\"",
            "--set",
            "motion.max_velocity=0.0",
        ],
        &["motion.max_velocity", "> 0"],
    );
    refused(
        &[
            "simulate",
            s,
            "--set",
            "motion.profile=\"scurve\"",
            "--set",
            "motion.max_velocity=0.5",
            "--set",
            "motion.max_acceleration=5.0",
            "--set",
            "motion.max_jerk=100.0",
            "--set",
            "motion.duration=0.1",
        ],
        &["motion.duration", "shortest", "0.256155"],
    );
    refused(
        &["simulate", s, "--set", "motion.profile=\"wobbly\""],
        &["motion.profile", "scurve"],
    );
    refused(
        &[
            "simulate",
            s,
            "--set",
            "shaper.kind=\"custom\"",
            "--set",
            "shaper.times=[0, 0.1]",
            "--set",
            "shaper.amplitudes=[0.5, 0.6]",
        ],
        &["shaper.amplitudes", "sum to 1"],
    );
    refused(
        &[
            "simulate",
            s,
            "--set",
            "shaper.kind=\"ei2-fit\"",
            "--set",
            "shaper.damping=0.35",
        ],
        &["damping", "[0, 0.3)"],
    );
    refused(
        &["compare", s, "--shapers", "none,zz"],
        &["unknown shaper zz"],
    );
    // a key from another motion kind in a file is refused (usually a typo'd kind)
    let dir = std::env::temp_dir().join(format!("beamlab-cli-shaping-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("mixed.toml");
    std::fs::write(
        &p,
        "[motion]\nkind = \"circle\"\nradius = 0.02\nto = [0.1, 0.0]\n",
    )
    .unwrap();
    refused(
        &["simulate", p.to_str().unwrap()],
        &["mixed.toml:4:", "motion.to", "radius"],
    );
}

/// `shaper si`: positive amplitudes summing to 1, V ≤ the tolerance at 400
/// frequencies across the range (V computed here from the impulses, by its
/// closed form, not by beamlab), and no longer than ZVD, whose one-period
/// duration covers about ±20 % at 5 %; a scene can use it, and a bad range
/// is refused.
#[test]
fn si_keeps_v_under_the_tolerance_over_its_range() {
    let (f, z, tol) = (3.5642f64, 0.0075f64, 0.05f64);
    let v = json(&[
        "shaper",
        "si",
        "--freq",
        "3.5642",
        "--range",
        "0.8,1.2",
        "--damping",
        "0.0075",
        "--tolerance",
        "0.05",
        "--json",
    ]);
    let imp: Vec<(f64, f64)> = v["impulses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| (i["t"].as_f64().unwrap(), i["a"].as_f64().unwrap()))
        .collect();
    assert!(imp.iter().all(|(_, a)| *a > 0.0));
    assert!((imp.iter().map(|(_, a)| a).sum::<f64>() - 1.0).abs() < 1e-12);
    let t_n = imp.iter().map(|p| p.0).fold(0.0, f64::max);
    let vib = |hz: f64| {
        let w = 2.0 * std::f64::consts::PI * hz;
        let wd = w * (1.0 - z * z).sqrt();
        let (c, s) = imp.iter().fold((0.0, 0.0), |(c, s), &(t, a)| {
            let e = a * (-z * w * (t_n - t)).exp();
            (c + e * (wd * t).cos(), s + e * (wd * t).sin())
        });
        c.hypot(s)
    };
    let (lo, hi) = (0.8 * f, 1.2 * f);
    let worst = (0..400)
        .map(|k| vib(lo + (hi - lo) * k as f64 / 399.0))
        .fold(0.0, f64::max);
    assert!(worst <= tol + 1e-6, "V {worst} over the range");
    assert!((v["worst_v_in_range"].as_f64().unwrap() - worst).abs() < 1e-9);
    let zvd = json(&[
        "shaper",
        "zvd",
        "--freq",
        "3.5642",
        "--damping",
        "0.0075",
        "--json",
    ]);
    assert!(v["duration_s"].as_f64().unwrap() <= zvd["duration_s"].as_f64().unwrap() + 1e-9);
    // in a scene, with the range and tolerance keys
    let out = beamlab(&[
        "simulate",
        "scenes/seed-paper-shapers.toml",
        "--set",
        "shaper.kind=si",
        "--set",
        "shaper.range=[0.9, 1.1]",
        "--set",
        "shaper.tolerance=0.02",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    refused(
        &[
            "simulate",
            "scenes/seed-paper-shapers.toml",
            "--set",
            "shaper.kind=si",
            "--set",
            "shaper.range=[1.2, 0.8]",
        ],
        &["shaper.range", "0 < low < high"],
    );
    refused(&["shaper", "si", "--range", "1.2,0.8"], &["--range"]);
}
