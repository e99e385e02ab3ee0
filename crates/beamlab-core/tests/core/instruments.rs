//! Records as instruments write them, opened with no flag. The fixtures in
//! assets/records/instruments/ (synthetic, labelled so) come from an
//! independent Python generator (assets/records/generate_instruments.py:
//! closed-form modal decays, its own seeded noise, no beamlab code), which
//! writes each file's truth to manifest.json; a second generator here (a
//! phone taped at an angle in 3-D, other numbers) checks the direction.
//!
//! Each record: f within 0.5 %, ζ within 20 %, exactly one mode (a clipped
//! record's spurious mode, a mains line taken for a mode, would fail),
//! and the repair its fault needs said in the report. Bad files: the exact
//! refusal.

use std::path::{Path, PathBuf};

use beamlab_core::ident::analysis::{IdentifyOptions, identify};
use beamlab_core::ident::axis::AxisChoice;
use beamlab_core::ident::frf::InputKind;
use beamlab_core::ident::open::{OpenOptions, Opened, open_record};
use beamlab_core::ident::recognise::Choices;
use beamlab_core::setting::SaidAs;

/// The fixtures' folder.
fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/records/instruments")
}

/// A temporary file of this test's own.
fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("beamlab-instruments-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Identifies one opened record as the command line does: its own output
/// kind, two modes asked for.
fn identified(r: &Opened) -> beamlab_core::ident::analysis::Identification {
    let opts = IdentifyOptions {
        modes: 2,
        band_hz: None,
        input_kind: InputKind::Position,
        output_kind: r.output_kind,
    };
    identify(&r.t_s, r.input.as_deref(), &r.output, r.rate_hz, &opts)
        .unwrap_or_else(|e| panic!("{}: {e}", r.report.format))
}

/// The modes found, with the ones above those asked for.
fn all_modes(id: &beamlab_core::ident::analysis::Identification) -> Vec<(f64, f64)> {
    id.modes
        .iter()
        .chain(&id.more_modes)
        .map(|m| (m.freq_hz, m.damping_ratio))
        .collect()
}

#[test]
fn every_instrument_record_identifies_with_no_flag() {
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixtures().join("manifest.json")).unwrap())
            .unwrap();
    assert_eq!(manifest["synthetic"], true);
    let records = manifest["records"].as_array().unwrap();
    assert!(records.len() >= 13, "{} records", records.len());
    for rec in records {
        let file = rec["file"].as_str().unwrap();
        if !file.ends_with(".stdata") {
            let text = std::fs::read_to_string(fixtures().join(file)).unwrap();
            let first = text.lines().next().unwrap_or("");
            assert!(first.contains("SYNTHETIC"), "{file} is labelled synthetic");
        }
        let opened = open_record(&fixtures().join(file), &OpenOptions::default())
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        let r = match rec["run"].as_str() {
            Some(run) => opened
                .iter()
                .find(|o| o.report.run.as_deref() == Some(run))
                .unwrap_or_else(|| panic!("{file}: no run {run}")),
            None => &opened[0],
        };
        let said = r.report.lines().join("\n");
        let id = identified(r);
        let modes = all_modes(&id);
        let (tf, tz) = (
            rec["freq_hz"].as_f64().unwrap(),
            rec["damping_ratio"].as_f64().unwrap(),
        );
        assert_eq!(modes.len(), 1, "{file}: {modes:?}\n{said}");
        let (f, z) = modes[0];
        assert!((f / tf - 1.0).abs() < 0.005, "{file}: {f} Hz vs {tf}");
        assert!((z / tz - 1.0).abs() < 0.2, "{file}: ζ {z} vs {tz}");
        if let Some(format) = rec["format"].as_str() {
            assert_eq!(r.report.format, format, "{file}");
        }
        if let Some(axis) = rec["axis"].as_str() {
            assert!(
                r.report.channel.starts_with(&format!("column \"{axis}\"")),
                "{file}: {}",
                r.report.channel
            );
        }
        if let Some(d) = rec["direction"].as_array() {
            let got = r.report.direction.as_ref().expect("a principal direction");
            let dot: f64 = got
                .iter()
                .zip(d)
                .map(|(a, b)| a * b.as_f64().unwrap())
                .sum();
            assert!(dot > 0.999, "{file}: direction {got:?}");
        }
        let expect = rec["expect"].as_str().unwrap_or("");
        let needle = match expect {
            "saturation" => "saturation",
            "missed" => "missed read",
            "order" => "out of time order",
            "offset" => "offset step",
            _ => "",
        };
        assert!(said.contains(needle), "{file}: no '{needle}' in\n{said}");
        if expect == "offset" {
            let at = format!("at {:.3} s", rec["step_s"].as_f64().unwrap());
            assert!(said.contains(&at), "{file}: {said}");
        }
        if expect == "line" {
            let line = rec["line_hz"].as_f64().unwrap();
            assert_eq!(id.lines.len(), 1, "{file}: {:?}", id.lines);
            assert!((id.lines[0].freq_hz / line - 1.0).abs() < 1e-3);
            assert!(id.lines[0].source.contains("mains"));
        } else {
            assert!(id.lines.is_empty(), "{file}: {:?}", id.lines);
        }
        // only what was repaired is said as repaired
        if expect.is_empty() || expect == "line" {
            assert!(
                !said.contains("saturation") && !said.contains("offset step"),
                "{file}: {said}"
            );
        }
    }
}

#[test]
fn an_archive_gives_every_run_or_the_one_asked_for() {
    let path = fixtures().join("shaketune-runs.stdata");
    let all = open_record(&path, &OpenOptions::default()).unwrap();
    let runs: Vec<&str> = all.iter().filter_map(|r| r.report.run.as_deref()).collect();
    assert_eq!(runs, ["tap_x", "tap_y"]);
    let one = OpenOptions {
        run: Some("tap_y".into()),
        ..OpenOptions::default()
    };
    let r = open_record(&path, &one).unwrap();
    assert_eq!(r.len(), 1);
    assert!(r[0].report.channel.contains("accel_y"));
    let none = OpenOptions {
        run: Some("tap_z".into()),
        ..OpenOptions::default()
    };
    let e = open_record(&path, &none).unwrap_err().to_string();
    assert!(
        e.contains("no run \"tap_z\"") && e.contains("tap_x, tap_y"),
        "{e}"
    );
}

/// A phone taped at an angle in 3-D: the beam shakes it along `dir`, which
/// no axis is; gravity along z. 250 Hz, 5 s, 6.1 Hz, ζ 1.5 %.
fn taped_phone(dir: [f64; 3]) -> String {
    let (f, z, rate) = (6.1f64, 0.015f64, 250.0);
    let w = 2.0 * std::f64::consts::PI * f;
    let mut seed = 7u64;
    let mut noise = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        0.004 * (((seed >> 11) as f64) / (1u64 << 53) as f64 - 0.5)
    };
    let mut text = String::from("time_ms,accX,accY,accZ\n");
    for k in 0..(5.0 * rate) as usize {
        let t = k as f64 / rate;
        let a = 2.0 * (-z * w * t).exp() * (w * (1.0 - z * z).sqrt() * t).cos();
        let g = [0.0, 0.0, 9.80665];
        let v: Vec<f64> = (0..3).map(|i| dir[i] * a + g[i] + noise()).collect();
        text += &format!("{},{:.5},{:.5},{:.5}\n", 4 * k, v[0], v[1], v[2]);
    }
    text
}

#[test]
fn a_phone_at_an_angle_is_read_along_its_principal_direction_or_the_axis_asked_for() {
    let dir = [0.36, 0.48, 0.8];
    let path = temp("taped.csv");
    std::fs::write(&path, taped_phone(dir)).unwrap();
    let r = &open_record(&path, &OpenOptions::default()).unwrap()[0];
    let got = r.report.direction.clone().expect("principal");
    let dot: f64 = got.iter().zip(dir).map(|(a, b)| a * b).sum();
    assert!(dot > 0.999, "{got:?}");
    assert!(
        (r.rate_hz - 250.0).abs() < 1e-9,
        "time in ms: {}",
        r.rate_hz
    );
    let (f, z) = all_modes(&identified(r))[0];
    assert!((f / 6.1 - 1.0).abs() < 0.005 && (z / 0.015 - 1.0).abs() < 0.2);
    // --axis y: that axis, whatever holds more
    let y = OpenOptions {
        axis: AxisChoice::Axis('y'),
        ..OpenOptions::default()
    };
    let r = &open_record(&path, &y).unwrap()[0];
    assert!(
        r.report.channel.starts_with("column \"accY\""),
        "{}",
        r.report.channel
    );
    // --output names one column: it, as it is
    let x = OpenOptions {
        choices: Choices {
            output: Some("accX".into()),
            ..Choices::default()
        },
        ..OpenOptions::default()
    };
    let r = &open_record(&path, &x).unwrap()[0];
    assert!(r.report.channel.contains("accX"));
}

#[test]
fn what_cannot_be_decided_or_read_is_refused_with_what_decides_it() {
    let rows: String = (0..100)
        .map(|k| {
            format!(
                "{},{},{}\n",
                k as f64 * 0.01,
                k as f64 * 0.02,
                (k as f64).sin()
            )
        })
        .collect();
    let cases: [(&str, Vec<u8>, &[&str]); 7] = [
        (
            "no-time.csv",
            format!(
                "left,right\n{}",
                (0..50)
                    .map(|k| format!("{k}.5,{k}.25\n"))
                    .collect::<String>()
            )
            .into_bytes(),
            &[
                "no column is a time",
                "left, right",
                "name the time column: time=COL",
            ],
        ),
        (
            "two-times.csv",
            format!("time,timestamp,acc_x\n{rows}").into_bytes(),
            &[
                "two columns could be the time",
                "\"time\"",
                "\"timestamp\"",
                "name the time column: time=COL",
            ],
        ),
        (
            "counter.csv",
            format!(
                "sample,ax\n{}",
                (0..100)
                    .map(|k| format!("{k},{}\n", (k as f64).sin()))
                    .collect::<String>()
            )
            .into_bytes(),
            &["sample counter \"sample\"", "give the sample rate: rate=HZ"],
        ),
        (
            "words.csv",
            "name,comment\nbeam,long\nruler,short\n".into(),
            &["no column holds numbers", "name, comment"],
        ),
        ("empty.csv", Vec::new(), &["the file is empty"]),
        (
            "garbage.bin",
            (0..4096u32)
                .map(|k| (k.wrapping_mul(2654435761) >> 24) as u8)
                .collect(),
            &["line 1 is not text", "a binary file?"],
        ),
        (
            "headerless.csv",
            rows.clone().into_bytes(),
            &["line 1 is numbers, not a header"],
        ),
    ];
    for (name, bytes, needles) in cases {
        let path = temp(name);
        std::fs::write(&path, bytes).unwrap();
        // said with the settings by their keywords, as Python names them
        let e = open_record(&path, &OpenOptions::default())
            .map(|_| ())
            .unwrap_err()
            .said_as(&beamlab_core::setting::Keywords);
        for n in needles {
            assert!(e.contains(n), "{name}: '{n}' not in {e}");
        }
        assert!(e.contains(name), "{name}: the message names the file: {e}");
    }
    // a truncated archive
    let whole = std::fs::read(fixtures().join("shaketune-runs.stdata")).unwrap();
    let path = temp("cut.stdata");
    std::fs::write(&path, &whole[..whole.len() / 2]).unwrap();
    let e = open_record(&path, &OpenOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("damaged or cut short"), "{e}");
    // a file of 2 GB (sparse: no disk is spent), refused before any read
    let path = temp("huge.csv");
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(2_000_000_000).unwrap();
    let e = open_record(&path, &OpenOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("is 2.00 GB") && e.contains("up to 1.07 GB"),
        "{e}"
    );
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn a_long_quiet_record_is_cut_to_its_ringing() {
    // two minutes of a logger at 200 Hz, one pluck at 61.3 s: 9.1 Hz, ζ 1 %
    let (f, z, rate) = (9.1f64, 0.01f64, 200.0);
    let w = 2.0 * std::f64::consts::PI * f;
    let mut seed = 3u64;
    let mut text = String::from("t [s],acc [m/s^2]\n");
    for k in 0..(120.0 * rate) as usize {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let noise = 0.02 * (((seed >> 11) as f64) / (1u64 << 53) as f64 - 0.5);
        let t = k as f64 / rate;
        let s = t - 61.3;
        let ring = if s >= 0.0 {
            4.0 * (-z * w * s).exp() * (w * s).cos()
        } else {
            0.0
        };
        text += &format!("{t:.3},{:.5}\n", ring + noise);
    }
    let path = temp("long.csv");
    std::fs::write(&path, text).unwrap();
    let r = &open_record(&path, &OpenOptions::default()).unwrap()[0];
    let used = r.report.used.clone().expect("cut to the ringing");
    assert!(used.starts_with("61.300 to "), "{used}");
    let duration = r.t_s.len() as f64 / rate;
    assert!(duration > 5.0 && duration < 20.0, "{duration} s kept");
    let modes = all_modes(&identified(r));
    assert_eq!(modes.len(), 1, "{modes:?}");
    assert!((modes[0].0 / f - 1.0).abs() < 0.005 && (modes[0].1 / z - 1.0).abs() < 0.2);
}

/// A 2.7 Hz decay at ζ 0.008, plucked so hard that a phone's sensor, which
/// saturates before its converter, clips its first 3.8 s at 60 % of the
/// first peak, its noise on the clipped tops too; 200 samples/s, 20 s,
/// gravity on the axis. `clip` false: the same decay, never reaching the
/// range.
fn hard_pluck(clip: bool) -> String {
    let (f, z, rate, a) = (2.7f64, 0.008f64, 200.0, 10.0);
    let w = 2.0 * std::f64::consts::PI * f;
    let wd = w * (1.0 - z * z).sqrt();
    let range = if clip { 0.6 * a } else { 2.0 * a };
    let mut noise = beamlab_testkit::noise::Noise::new(11);
    let mut text = String::from("t [s],acc_x [m/s^2]\n");
    for k in 0..(20.0 * rate) as usize {
        let t = k as f64 / rate;
        let ring = a * (-z * w * t).exp() * (wd * t).cos();
        let sensed = ring.clamp(-range, range) + 0.02 * noise.normal();
        text += &format!("{t:.3},{:.5}\n", 9.81 + sensed);
    }
    text
}

#[test]
fn a_sensor_that_saturates_before_its_converter_is_found_by_its_piled_tops() {
    let path = temp("hard-pluck.csv");
    std::fs::write(&path, hard_pluck(true)).unwrap();
    let r = &open_record(&path, &OpenOptions::default()).unwrap()[0];
    let said = r.report.repairs.join("\n");
    assert!(said.contains("piled (noisy, not flat)"), "{said}");
    // what follows the last clipped stretch: from about 3.8 s
    let from = r.t_s[0];
    assert!((3.6..4.3).contains(&from), "used from {from} s: {said}");
    let modes = all_modes(&identified(r));
    assert!(
        (modes[0].0 / 2.7 - 1.0).abs() < 0.005 && (modes[0].1 / 0.008 - 1.0).abs() < 0.2,
        "{modes:?}"
    );
    assert!(
        !modes.iter().any(|(f, _)| (4.0..12.0).contains(f)),
        "no mode of the clipping's harmonics: {modes:?}"
    );
    // the same decay within the sensor's range: nothing to repair
    std::fs::write(&path, hard_pluck(false)).unwrap();
    let r = &open_record(&path, &OpenOptions::default()).unwrap()[0];
    assert!(
        !r.report.repairs.iter().any(|l| l.contains("saturation")),
        "{:?}",
        r.report.repairs
    );
    std::fs::remove_file(&path).unwrap();
}
