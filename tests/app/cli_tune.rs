//! `psd`, `tune` and `--export` as a printer owner meets them: the
//! firmware's report and JSON on a record, the spectrum CSV read back to
//! the same fit, the graph, the settings in each firmware's words, and
//! exit code 2 with the reason for what cannot be fitted or read. (The fit
//! itself is checked against the firmware's own numbers in the core's
//! `firmware_tune` tests.)

use crate::common::beamlab;
use beamlab_testkit::rrf::klipper_csv_as_m956 as as_m956;

fn temp(name: &str) -> std::path::PathBuf {
    crate::common::temp_file("tune", name)
}

/// A synthetic record from the independent generator's fixtures: a
/// printer firmware's accelerometer dump of a 41.3 Hz mode.
const DUMP: &str = "assets/records/instruments/klipper-adxl345-dump.csv";

#[test]
fn tune_reports_as_the_firmware_and_its_spectrum_csv_gives_the_same_fit() {
    let png = temp("tune.png");
    let o = beamlab(&[
        "tune",
        DUMP,
        "--method",
        "firmware",
        "--json",
        "--export",
        "klipper",
        "--png",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let shapers = v["shapers"].as_array().unwrap();
    let names: Vec<&str> = shapers
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["zv", "mzv", "ei", "2hump_ei", "3hump_ei"]);
    for s in shapers {
        for k in ["freq_hz", "vibrations", "smoothing", "max_accel"] {
            assert!(s[k].as_f64().unwrap().is_finite(), "{k}");
        }
        assert!((0.0..=1.0).contains(&s["vibrations"].as_f64().unwrap()));
    }
    let rec = &v["recommended"];
    let picked = shapers.iter().find(|s| s["name"] == rec["name"]).unwrap();
    assert_eq!(picked["freq_hz"], rec["freq_hz"]);
    let export = v["export"].as_str().unwrap();
    assert!(export.contains(&format!("shaper_type_x: {}", rec["name"].as_str().unwrap())));
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
    // the spectrum written as the firmware's CSV, read back: the same fit
    let csv = temp("spectrum.csv");
    let o = beamlab(&["psd", DUMP, "--csv", csv.to_str().unwrap()]);
    assert!(o.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("freq,psd_x,psd_y,psd_z,psd_xyz\n"));
    let o = beamlab(&[
        "tune",
        csv.to_str().unwrap(),
        "--method",
        "firmware",
        "--json",
    ]);
    let back: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(back["recommended"]["name"], rec["name"]);
    let f = back["recommended"]["freq_hz"].as_f64().unwrap();
    assert!(
        (f - rec["freq_hz"].as_f64().unwrap()).abs() <= 0.2 + 1e-9,
        "{f}"
    );
    // the text report is the firmware script's, line for line
    let o = beamlab(&["tune", DUMP, "--method", "firmware"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("Fitted shaper 'mzv' frequency = "), "{text}");
    assert!(text.contains("suggested max_accel <= "));
    assert!(text.contains("Recommended shaper is "));
}

/// beamlab's own choice beside the firmware's: never worse on its box
/// measure, and, under --export, one the firmware can express.
#[test]
fn the_model_choice_stands_beside_the_firmware_pick() {
    for export in [None, Some("klipper"), Some("rrf")] {
        let mut args = vec!["tune", DUMP, "--json"];
        if let Some(e) = export {
            args.extend(["--export", e]);
        }
        let o = beamlab(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["method"], "model");
        let m = &v["modes"][0];
        assert!(
            (m["freq_hz"].as_f64().unwrap() / 41.3 - 1.0).abs() < 0.05,
            "{m}"
        );
        let ours = v["recommended"]["box_residual"].as_f64().unwrap();
        let theirs = v["firmware"]["recommended"]["box_residual"]
            .as_f64()
            .unwrap();
        assert!(ours <= theirs + 1e-12, "{export:?}: {ours} vs {theirs}");
        if export.is_some() {
            assert!(v["export"].as_str().is_some_and(|e| !e.is_empty()));
        }
    }
}

#[test]
fn what_cannot_be_fitted_or_read_exits_2_with_the_reason() {
    // white noise: no resonance
    let mut seed = 17u64;
    let mut noise = String::from("#time,accel_x,accel_y,accel_z\n");
    for k in 0..8000 {
        let mut r = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 300.0
        };
        noise += &format!(
            "{:.6},{:.3},{:.3},{:.3}\n",
            k as f64 / 3200.0,
            r(),
            r(),
            r() - 9806.65
        );
    }
    let spectrum = |rows: &str| format!("freq,psd_x,psd_y,psd_z,psd_xyz\n{rows}");
    let cases: [(&str, String, &str); 4] = [
        ("noise.csv", noise, "no resonance to fit"),
        (
            "missing.csv",
            "freq,psd_x,psd_y,psd_xyz\n1.0,1,1,1\n".into(),
            "line 1: column 4 is \"psd_xyz\", where a spectrum file has \"psd_z\"",
        ),
        (
            "backwards.csv",
            spectrum("1.0,1,1,1,3\n3.0,1,1,1,3\n2.0,1,1,1,3\n"),
            "line 4: the frequency 2 Hz does not increase",
        ),
        (
            "bad-cell.csv",
            spectrum("1.0,1,x,1,3\n2.0,1,1,1,3\n"),
            "line 2, column 3 (\"psd_y\")",
        ),
    ];
    for (name, text, needle) in cases {
        let p = temp(name);
        std::fs::write(&p, text).unwrap();
        let png = temp(&format!("{name}.png"));
        let o = beamlab(&["tune", p.to_str().unwrap(), "--png", png.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(needle), "{name}: {err}");
        assert!(!png.exists(), "{name}: nothing drawn");
    }
    // a shaper a firmware cannot express: refused, with the nearest
    let o = beamlab(&[
        "shaper",
        "si",
        "--freq",
        "40",
        "--damping",
        "0.05",
        "--export",
        "klipper",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("the nearest it can is"), "{err}");
    let o = beamlab(&["shaper", "zvd", "--freq", "40", "--export", "octoprint"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("klipper, rrf, marlin or json"));
}

/// `recommend --export`: the fastest shaper within the tolerance, designed
/// at the scene's mode 1, in the firmware's words.
#[test]
fn recommend_exports_its_pick() {
    let scene = "scenes/seed-1d-beam.toml";
    let o = beamlab(&["recommend", scene, "--json", "--export", "rrf"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let kind = v["fastest"].as_str().unwrap();
    let text = v["export"].as_str().unwrap();
    let modes = beamlab(&["modes", scene, "--json"]);
    let m: serde_json::Value = serde_json::from_slice(&modes.stdout).unwrap();
    let f1 = m["x"][0]["freq_hz"].as_f64().unwrap();
    let m593 = text.lines().find(|l| l.starts_with("M593")).unwrap();
    let words: Vec<&str> = m593.split_whitespace().collect();
    // the teaching beam's 3.56 Hz is under the lowest M593 F RepRapFirmware
    // takes (5.72 Hz on a Duet 3): no family by name, its impulses instead,
    // the timing all in T, and a comment that says why
    assert!(f1 < 5.72, "{f1}");
    assert!(
        text.starts_with("; no F or S: RepRapFirmware takes F from 5.72 Hz"),
        "{text}"
    );
    assert_eq!(words[1], "P\"custom\"");
    assert!(
        !words
            .iter()
            .any(|w| w.starts_with('F') || w.starts_with('S')),
        "{m593}"
    );
    let list = |k: char| -> Vec<f64> {
        let w = words.iter().find_map(|w| w.strip_prefix(k)).unwrap();
        w.split(':').map(|v| v.parse().unwrap()).collect()
    };
    // the fastest pick is ZVD (the teaching beam is lightly damped): its
    // impulses half a damped period apart, amplitudes near 1/4, 1/2, 1/4
    assert_eq!(kind, "zvd");
    for t in list('T') {
        assert!((t * 2.0 * f1 - 1.0).abs() < 1e-4, "{t} s vs half of 1/{f1}");
    }
    let h = list('H');
    assert!(
        (h[0] - 0.25).abs() < 0.01 && (h[1] - 0.75).abs() < 0.01,
        "{h:?}"
    );
}

#[test]
fn identify_calls_a_raw_resonance_test_one_and_gives_its_modes() {
    let path = temp("swept-raw.csv");
    std::fs::write(&path, crate::common::swept_printer_dump(42.0, 0.08)).unwrap();
    let file = path.to_str().unwrap();
    let o = beamlab(&["identify", file]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(text.contains("is a resonance test"), "{text}");
    assert!(!text.contains("R²"), "no free-decay fit is shown: {text}");
    let o = beamlab(&["identify", file, "--json", "--design", "zv"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let t = &v["resonance_test"];
    let swept = t["swept_hz"].as_array().unwrap();
    let (lo, hi) = (swept[0].as_f64().unwrap(), swept[1].as_f64().unwrap());
    assert!(lo < 10.0 && hi > 90.0, "swept {lo}–{hi} Hz");
    let m = &t["modes"][0];
    let f = m["freq_hz"].as_f64().unwrap();
    let zeta = m["damping_ratio"].as_f64().unwrap();
    assert!((f - 42.0).abs() < 0.05 * 42.0, "mode 1 at {f} Hz");
    assert!((0.04..0.16).contains(&zeta), "ζ {zeta}");
    // the shaper is designed at that mode, as `tune` found it
    assert_eq!(v["shaper"]["freq_hz"].as_f64().unwrap(), f);
    assert_eq!(v["read"]["format"], "printer firmware accelerometer dump");
    // a printer's free decay is still one (the shipped pluck record)
    let o = beamlab(&["identify", DUMP]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        !text.contains("resonance test") && text.contains("mode 1"),
        "{text}"
    );
    // a spectrum CSV written by `psd` is a resonance test too, the same modes
    let csv = temp("swept-spectrum.csv");
    assert!(
        beamlab(&["psd", file, "--csv", csv.to_str().unwrap()])
            .status
            .success()
    );
    let o = beamlab(&["identify", csv.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let fs = s["resonance_test"]["modes"][0]["freq_hz"].as_f64().unwrap();
    assert!((fs - f).abs() < 0.03 * f, "{fs} against {f} Hz");
    // --plot asks for a fit the test has not
    let o = beamlab(&["identify", file, "--plot", temp("x.png").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("beamlab tune"));
}

#[test]
fn a_reprapfirmware_capture_tunes_with_no_flag_and_a_cut_one_with_its_rate() {
    let klipper = crate::common::swept_printer_dump(42.0, 0.08);
    let whole = temp("m956.csv");
    std::fs::write(&whole, as_m956(&klipper, 1600.0, None)).unwrap();
    let theirs = temp("klipper.csv");
    std::fs::write(&theirs, &klipper).unwrap();
    let json = |args: &[&str]| -> serde_json::Value {
        let o = beamlab(args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let a = json(&[
        "tune",
        whole.to_str().unwrap(),
        "--method",
        "firmware",
        "--json",
    ]);
    let b = json(&[
        "tune",
        theirs.to_str().unwrap(),
        "--method",
        "firmware",
        "--json",
    ]);
    assert_eq!(a["recommended"]["name"], b["recommended"]["name"]);
    let (fa, fb) = (
        a["recommended"]["freq_hz"].as_f64().unwrap(),
        b["recommended"]["freq_hz"].as_f64().unwrap(),
    );
    assert!((fa - fb).abs() <= 0.2 + 1e-9, "{fa} vs {fb}");
    assert!(
        a["follows"]
            .as_str()
            .unwrap()
            .starts_with("Klipper master ")
    );
    // cut off: refused with the firmware's words and the flag that fixes it
    let cut = temp("m956-cut.csv");
    std::fs::write(
        &cut,
        as_m956(&klipper, 1600.0, Some("Received mismatched data")),
    )
    .unwrap();
    let o = beamlab(&["psd", cut.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("(\"Received mismatched data\")") && e.contains("--rate HZ"),
        "{e}"
    );
    // given the rate, the rows before the cut are fitted
    let c = json(&[
        "tune",
        cut.to_str().unwrap(),
        "--method",
        "firmware",
        "--json",
        "--rate",
        "1600",
    ]);
    assert!(c["recommended"]["freq_hz"].as_f64().unwrap() > 30.0);
    let o = beamlab(&["psd", cut.to_str().unwrap(), "--rate", "0"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("--rate 0: expected a rate in Hz above 0"));
}

#[test]
fn tune_follows_the_firmware_named_and_fits_several_files_together() {
    let o = beamlab(&[
        "tune",
        DUMP,
        "--method",
        "firmware",
        "--firmware",
        "klipper@0.13",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.starts_with("the firmware's fit (the rules of Klipper v0.13.0) on"),
        "{text}"
    );
    // v0.13.0's script on this file: zv at 41.4 Hz; master's: mzv at 42.6 Hz
    assert!(
        text.contains("Recommended shaper is zv @ 41.4 Hz"),
        "{text}"
    );
    let o = beamlab(&["tune", DUMP, "--method", "firmware"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.starts_with("the firmware's fit (the rules of Klipper master "),
        "{text}"
    );
    assert!(
        text.contains("Recommended shaper is mzv @ 42.6 Hz"),
        "{text}"
    );
    // two files of one axis: both named, one fit
    let sweep = temp("sweep-a.csv");
    std::fs::write(&sweep, crate::common::swept_printer_dump(47.0, 0.06)).unwrap();
    let o = beamlab(&[
        "tune",
        DUMP,
        sweep.to_str().unwrap(),
        "--method",
        "firmware",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains(DUMP) && text.contains("sweep-a.csv"),
        "{text}"
    );
    assert_eq!(text.matches("Fitted shaper '").count(), 5);
    for (args, needle) in [
        (
            vec!["--firmware", "klipper@0.12"],
            "--firmware klipper@0.12: expected klipper (its git master), klipper@master or klipper@0.13",
        ),
        (
            vec!["--firmware", "klipper@0.13", "--max-vibrations", "2"],
            "Klipper v0.13.0 has no cap",
        ),
        (
            vec!["--max-vibrations", "0.01"],
            "--max-vibrations 0.01: expected at least 0.1 %",
        ),
    ] {
        let mut all = vec!["tune", DUMP, "--method", "firmware"];
        all.extend(args);
        let o = beamlab(&all);
        assert_eq!(o.status.code(), Some(2));
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(needle), "{e}");
    }
}
