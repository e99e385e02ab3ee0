//! RepRapFirmware's accelerometer files, as its `M956` command writes them
//! (its `src/Accelerometers/Accelerometers.cpp`): a header naming the axes
//! asked for (`Sample,X,Y,Z`, or a subset), a row per sample (its number,
//! then each axis in g, to the converter's decimals), and the trailer
//! `Rate <Hz>, overflows <n>`, the one place the rate is written. The
//! firmware's failure words end a capture that never began or broke off.
//!
//! The generator here is independent of beamlab: a closed-form ringing
//! beam (two modes) on a sensor's axis, gravity on z, seeded noise,
//! written in the firmware's format with its faults.

use std::f64::consts::TAU;
use std::path::PathBuf;

use beamlab_core::ident::analysis::{IdentifyOptions, identify};
use beamlab_core::ident::open::{OpenOptions, open_record};
use beamlab_core::ident::psd::resonance_spectra_of_csv;
use beamlab_core::ident::recognise::Choices;
use beamlab_core::setting::SaidAs;

/// A temporary file of this test's own.
fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("beamlab-rrf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The beam's first mode: f (Hz) and ζ.
const F1: (f64, f64) = (23.5, 0.012);

/// The accelerometer's rate (Hz), as the trailer states it.
const RATE: f64 = 1344.0;

/// The rows of an M956 capture of `n` samples of a beam ringing along x
/// (and a little along y), in g to three decimals, for the axes `axes`
/// (some of "XYZ", in order).
fn rows(n: usize, axes: &str, seed: u64) -> String {
    let mut state = seed;
    let mut noise = move || {
        state = state
            .wrapping_mul(2862933555777941757)
            .wrapping_add(3037000493);
        ((state >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 0.004
    };
    let mut out = String::new();
    for k in 0..n {
        let t = k as f64 / RATE;
        let ring = |f: f64, z: f64, a: f64| {
            let wd = TAU * f * (1.0 - z * z).sqrt();
            a * (-z * TAU * f * t).exp() * (wd * t).cos()
        };
        let x = ring(F1.0, F1.1, 0.8) + ring(147.0, 0.02, 0.1);
        let values = [x + noise(), 0.2 * x + noise(), 1.0 + noise()];
        out += &k.to_string();
        for (letter, v) in ['X', 'Y', 'Z'].iter().zip(values) {
            if axes.contains(*letter) {
                out += &format!(",{v:.3}");
            }
        }
        out.push('\n');
    }
    out
}

/// The header line for `axes`.
fn header(axes: &str) -> String {
    let mut h = String::from("Sample");
    for c in axes.chars() {
        h += &format!(",{c}");
    }
    h + "\n"
}

/// Writes `text` to a temporary file named `name`.
fn file(name: &str, text: &str) -> PathBuf {
    let p = temp(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The refusal opening `path` gives, as the Python package words it.
fn refusal(path: &std::path::Path, choices: Choices) -> String {
    let opts = OpenOptions {
        choices,
        ..OpenOptions::default()
    };
    open_record(path, &opts)
        .map(|_| ())
        .unwrap_err()
        .said_as(&beamlab_core::setting::Keywords)
}

#[test]
fn a_capture_is_read_with_no_flag_its_rate_from_the_trailer_its_values_in_g() {
    let n = 4000;
    let text = header("XYZ") + &rows(n, "XYZ", 1) + "Rate 1344, overflows 0\n";
    let path = file("full.csv", &text);
    let opened = open_record(&path, &OpenOptions::default()).unwrap();
    let r = &opened[0];
    assert_eq!(r.report.format, "RepRapFirmware accelerometer file (M956)");
    assert_eq!(r.rate_hz, RATE);
    assert_eq!(r.t_s.len(), n);
    assert!((r.t_s[n - 1] - (n - 1) as f64 / RATE).abs() < 1e-9);
    assert!(r.report.units.starts_with("g"), "{}", r.report.units);
    let said = r.report.lines().join("\n");
    assert!(
        said.contains("RepRapFirmware's trailer \"Rate 1344, overflows 0\", line"),
        "{said}"
    );
    // the beam identified in it: f within 0.5 %, ζ within 20 %
    let opts = IdentifyOptions {
        modes: 1,
        output_kind: r.output_kind,
        ..IdentifyOptions::default()
    };
    let id = identify(&r.t_s, None, &r.output, r.rate_hz, &opts).unwrap();
    let m = &id.modes[0];
    assert!((m.freq_hz / F1.0 - 1.0).abs() < 0.005, "{m:?}");
    assert!((m.damping_ratio / F1.1 - 1.0).abs() < 0.2, "{m:?}");
}

#[test]
fn a_subset_of_axes_is_read_as_the_header_names_it() {
    let text = header("Y") + &rows(3000, "Y", 2) + "Rate 1344, overflows 0\n";
    let r = &open_record(&file("y.csv", &text), &OpenOptions::default()).unwrap()[0];
    assert_eq!(r.rate_hz, RATE);
    assert!(
        r.report.channel.contains('y') || r.report.channel.contains('Y'),
        "{}",
        r.report.channel
    );
    let text = header("XZ") + &rows(3000, "XZ", 3) + "Rate 1344, overflows 0\n";
    let s = resonance_spectra_of_csv(text.as_bytes(), "xz.csv").unwrap();
    assert!(s.axis('x').is_some() && s.axis('z').is_some() && s.axis('y').is_none());
}

#[test]
fn overflows_are_reported_as_lost_samples() {
    let text = header("XYZ") + &rows(3000, "XYZ", 4) + "Rate 1344, overflows 3\n";
    let r = &open_record(&file("over.csv", &text), &OpenOptions::default()).unwrap()[0];
    let said = r.report.lines().join("\n");
    assert!(
        said.contains("overflowed 3 times")
            && said.contains("at least 3 samples were lost, anywhere among the 3000 rows"),
        "{said}"
    );
}

#[test]
fn a_capture_that_never_began_is_refused_in_the_firmware_words() {
    // the firmware's own file: its header, then the failure
    let both = file(
        "failed.csv",
        &(header("XYZ") + "Failed to start accelerometer\n"),
    );
    // and the failure alone
    let alone = file("failed-alone.csv", "Failed to start accelerometer\n");
    for p in [both, alone] {
        let e = refusal(&p, Choices::default());
        assert!(e.contains("\"Failed to start accelerometer\""), "{e}");
        assert!(e.contains("never began") && e.contains("M955"), "{e}");
    }
}

#[test]
fn a_capture_that_broke_off_keeps_its_rows_and_asks_for_the_rate() {
    for words in [
        "Failed to collect data from accelerometer",
        "Received bad data",
        "Received mismatched data",
    ] {
        let text = header("XYZ") + &rows(2500, "XYZ", 5) + words + "\n";
        let p = file("cut.csv", &text);
        let e = refusal(&p, Choices::default());
        assert!(
            e.contains(&format!("broke off at line 2502 (\"{words}\")")),
            "{e}"
        );
        assert!(e.contains("the 2500 samples before it are kept"), "{e}");
        assert!(e.contains("give the sample rate: rate=HZ"), "{e}");
        // given the rate, the rows before it are the record
        let opts = OpenOptions {
            choices: Choices {
                rate_hz: Some(RATE),
                ..Choices::default()
            },
            ..OpenOptions::default()
        };
        let r = &open_record(&p, &opts).unwrap()[0];
        assert_eq!(r.t_s.len(), 2500);
        assert_eq!(r.rate_hz, RATE);
    }
}

#[test]
fn a_bad_trailer_or_mixed_firmwares_are_refused_never_timed_wrong() {
    let body = rows(2000, "XYZ", 6);
    // a rate of 0: refused, the rate asked for
    let e = refusal(
        &file(
            "zero.csv",
            &(header("XYZ") + &body + "Rate 0, overflows 0\n"),
        ),
        Choices::default(),
    );
    assert!(e.contains("a rate of 0 Hz") && e.contains("rate=HZ"), "{e}");
    // a trailer with no rate
    let e = refusal(
        &file(
            "norate.csv",
            &(header("XYZ") + &body + "Rate , overflows 0\n"),
        ),
        Choices::default(),
    );
    assert!(e.contains("is not RepRapFirmware's trailer"), "{e}");
    // a file cut short, with no trailer: the rate is asked for
    let e = refusal(
        &file("short.csv", &(header("XYZ") + &body)),
        Choices::default(),
    );
    assert!(
        e.contains("no \"Rate …\" trailer") && e.contains("rate=HZ"),
        "{e}"
    );
    // the printer firmware Klipper's header with RepRapFirmware's trailer
    let klipper: String = (0..500)
        .map(|k| format!("{:.6},1.0,2.0,9806.0\n", k as f64 / 3200.0))
        .collect();
    let text = format!("#time,accel_x,accel_y,accel_z\n{klipper}Rate 1344, overflows 0\n");
    let e = refusal(&file("mixed.csv", &text), Choices::default());
    assert!(e.contains("mixes two programs' output"), "{e}");
}

#[test]
fn a_file_cut_mid_row_leaves_its_cut_row_out_and_says_so() {
    // a printer's dump copied while it was written: the last row stops in
    // the middle of its last number, with no line end
    let rows: String = (0..3000)
        .map(|k| {
            let t = k as f64 / 3200.0;
            let x = 4000.0 * (-0.1 * t).exp() * (TAU * 41.0 * t).cos();
            format!("{:.6},{x:.3},{:.3},{:.3}\n", 100.0 + t, 0.1 * x, -9806.65)
        })
        .collect();
    let whole = format!("#time,accel_x,accel_y,accel_z\n{rows}");
    let cut = &whole[..whole.len() - 5];
    assert!(cut.ends_with(",-9806"), "{}", &cut[cut.len() - 20..]);
    let r = &open_record(&file("cut-row.csv", cut), &OpenOptions::default()).unwrap()[0];
    assert_eq!(r.t_s.len(), 2999);
    let said = r.report.lines().join("\n");
    assert!(
        said.contains("the last row (line 3001,") && said.contains("the row is left out"),
        "{said}"
    );
    // a whole last row without a line end is a row like any other
    let r = &open_record(
        &file("no-end.csv", whole.trim_end()),
        &OpenOptions::default(),
    )
    .unwrap()[0];
    assert_eq!(r.t_s.len(), 3000);
    assert!(!r.report.lines().join("\n").contains("left out"));
}
