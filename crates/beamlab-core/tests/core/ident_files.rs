//! Identification on records in the files instruments write, made here
//! by the independent generator of `ident_world`: spreadsheet quirks,
//! camera jitter and gaps, missed reads, a printer firmware's dump, a phone
//! app's export with date-time stamps, a USB logger's counter, rows out of
//! order or twice, bad cells named by line and column, rates as people
//! write them.

use std::f64::consts::PI;

use super::ident_world::*;
use beamlab_core::ident::analysis::OutputKind;
use beamlab_core::ident::record::{CsvColumns, read_csv};

/// Writes a record as a CSV with the given quirks.
fn csv(
    t: &[f64],
    hub: Option<&[f64]>,
    y: &[f64],
    sep: &str,
    decimal_comma: bool,
    ms: bool,
) -> String {
    let num = |v: f64| {
        let s = format!("{v:.9}");
        if decimal_comma {
            s.replace('.', ",")
        } else {
            s
        }
    };
    let mut s = String::from("\u{feff}# exported by a spreadsheet\r\n");
    let tname = if ms { "time [ms]" } else { "time" };
    match hub {
        Some(_) => s += &format!("{tname}{sep}hub [mm]{sep}tip [mm]\r\n"),
        None => s += &format!("{tname}{sep}tip [mm]\r\n"),
    }
    for i in 0..t.len() {
        let tt = if ms { 1e3 * t[i] } else { t[i] };
        s += &num(tt);
        if let Some(h) = hub {
            s += sep;
            s += &num(1e3 * h[i]);
        }
        s += sep;
        s += &num(1e3 * y[i]);
        s += "\r\n";
        if i == 10 {
            s += "# a comment in the middle\r\n";
        }
    }
    s
}

fn cols(hub: bool) -> CsvColumns {
    CsvColumns {
        time: "time".into(),
        input: hub.then(|| "hub".into()),
        outputs: vec!["tip".into()],
        time_scale: None,
        input_scale: None,
        output_scale: None,
        rate_hz: None,
    }
}

#[test]
fn spreadsheet_quirks_read_the_same_record() {
    let modes = strip();
    let hub = quintic(0.03, 0.08);
    let rec = generate(&modes, Some(&hub), 100.0, 4.0);
    let reference = read_csv(
        &csv(&rec.t, Some(&rec.hub), &rec.defl, ",", false, false),
        "plain.csv",
        &cols(true),
    )
    .unwrap();
    assert!((reference.rate_hz - 100.0).abs() < 1e-9);
    assert!(reference.warnings.is_empty());
    for (sep, comma, ms) in [(";", true, false), ("\t", false, true), (";", false, true)] {
        let text = csv(&rec.t, Some(&rec.hub), &rec.defl, sep, comma, ms);
        let r = read_csv(&text, "quirky.csv", &cols(true))
            .unwrap_or_else(|e| panic!("sep {sep:?}, comma {comma}, ms {ms}: {e}"));
        assert_eq!(r.t_s.len(), reference.t_s.len());
        for (a, b) in r.outputs[0].1.iter().zip(&reference.outputs[0].1) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        for (a, b) in r
            .input
            .as_ref()
            .unwrap()
            .iter()
            .zip(reference.input.as_ref().unwrap())
        {
            assert!((a - b).abs() < 1e-12);
        }
        assert!((r.rate_hz - 100.0).abs() < 1e-6, "rate {}", r.rate_hz);
        // deflection in mm came back in metres
        assert!((r.outputs[0].1[200] - rec.defl[200]).abs() < 1e-9);
    }
    // --time-units ms for a header that does not say
    let text = csv(&rec.t, None, &rec.defl, ",", false, true).replace("time [ms]", "time");
    let r = read_csv(
        &text,
        "ms.csv",
        &CsvColumns {
            time_scale: Some(1e-3),
            ..cols(false)
        },
    )
    .unwrap();
    assert!((r.rate_hz - 100.0).abs() < 1e-6 && r.input.is_none());
}

#[test]
fn camera_jitter_is_resampled_and_a_gap_is_refused_where_it_is() {
    let modes = vec![TrueMode {
        f_hz: 4.1,
        zeta: 0.009,
        gain: 0.02,
    }];
    // a 100 Hz camera whose frames come ±4 ms off the clock: each value was
    // taken at its own (jittered) time
    let mut g = Noise(41);
    let n = 1500;
    let times: Vec<f64> = (0..n)
        .map(|i| i as f64 * 0.01 + 0.008 * (g.uniform() - 0.5))
        .collect();
    let w = 2.0 * PI * 4.1;
    let wd = w * (1.0f64 - 0.009 * 0.009).sqrt();
    let exact = |t: f64| {
        // the free decay from q = 0.02 at rest, in closed form
        let s = 0.009 * w;
        0.02 * (-s * t).exp() * ((wd * t).cos() + s / wd * (wd * t).sin())
    };
    let y: Vec<f64> = times.iter().map(|&t| exact(t)).collect();
    let y = noisy(&y, 0.01, 42);
    let text = csv(&times, None, &y, ",", false, false);
    let r = read_csv(&text, "camera.csv", &cols(false)).unwrap();
    assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
    assert!(r.warnings[0].contains("resampled"), "{}", r.warnings[0]);
    assert!((r.rate_hz - 100.0).abs() < 0.5, "rate {}", r.rate_hz);
    check_record("camera jitter", &r, OutputKind::Deflection, &modes);
    // a gap of 8 sample periods: refused, and the message says where
    let mut t2: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
    for v in t2.iter_mut().skip(120) {
        *v += 0.07;
    }
    let text = csv(&t2, None, &vec![0.0; 200], ",", false, false);
    let e = read_csv(&text, "gap.csv", &cols(false))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("gap.csv") && e.contains("t = 1.19") && e.contains("t = 1.27"),
        "{e}"
    );
}

#[test]
fn missed_reads_are_bridged_or_split_and_said_by_line() {
    // a free decay from the generator, written as a logger that misses
    // reads: single empty cells, a "NaN", a "-", a pair of "n/a", and a
    // burst of 12 empty rows early on (the logger stalled)
    let modes = vec![TrueMode {
        f_hz: 3.56,
        zeta: 0.0075,
        gain: 0.02,
    }];
    let rec = generate(&modes, None, 200.0, 12.0);
    let y = noisy(&rec.defl, 0.01, 7);
    let text = csv(&rec.t, None, &y, ",", false, false);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // the data rows start after the comment and the header (line 3 is row
    // 0); row i is on line i + 3, and one more after the mid-file comment
    let line_of = |row: usize| if row > 10 { row + 4 } else { row + 3 };
    let blank = |lines: &mut Vec<String>, row: usize, with: &str| {
        let l = &mut lines[line_of(row) - 1];
        let (t, _) = l.split_once(',').unwrap();
        *l = format!("{t},{with}");
    };
    for (row, with) in [
        (500, ""),
        (901, "NaN"),
        (1300, "-"),
        (1700, "n/a"),
        (1701, "n/a"),
    ] {
        blank(&mut lines, row, with);
    }
    for row in 200..212 {
        blank(&mut lines, row, "");
    }
    let text = lines.join("\n");
    let r = read_csv(&text, "logger.csv", &cols(false)).unwrap();
    let said = r.warnings.join(" | ");
    assert!(
        said.contains(&format!(
            "lines {}–{}: 12 missed read(s)",
            line_of(200),
            line_of(211)
        )),
        "{said}"
    );
    assert!(said.contains("split there"), "{said}");
    assert!(said.contains("5 missed read(s) in \"tip [mm]\""), "{said}");
    // the longer piece, after the burst, is the one identified
    assert_eq!(r.t_s.len(), 2400 - 212);
    assert!((r.t_s[0] - 212.0 / 200.0).abs() < 1e-9, "{}", r.t_s[0]);
    // the bridged cell lies on the line between its neighbours
    let k = 500 - 212;
    assert!(
        (r.outputs[0].1[k] - 0.5 * (r.outputs[0].1[k - 1] + r.outputs[0].1[k + 1])).abs() < 1e-12
    );
    check_record("missed reads", &r, OutputKind::Deflection, &modes);
}

#[test]
fn a_printer_firmwares_accelerometer_dump_reads_its_commented_header() {
    // the layout of a 3D-printer firmware's raw accelerometer dump: `##`
    // status lines, the header behind a single `#`, absolute timestamps (the
    // printer's clock), mm/s², gravity on z; the beam's ringing on x
    let modes = vec![TrueMode {
        f_hz: 41.5,
        zeta: 0.04,
        gain: 0.002,
    }];
    let rate = 3200.0;
    let rec = generate(&modes, None, rate, 1.5);
    let acc = acceleration(&rec.defl, rate);
    let acc = noisy(&acc, 0.01, 77);
    let mut text =
        String::from("##start 2026-12-19 17:23:55\n##rate 3200\n#time,accel_x,accel_y,accel_z\n");
    let mut g = Noise(78);
    for (i, a) in acc.iter().enumerate() {
        let t = 8123.456789 + (i + 1) as f64 / rate;
        let y = 5.0 * g.normal();
        let z = 9806.65 + 5.0 * g.normal();
        text += &format!("{t:.6},{:.3},{y:.3},{z:.3}\n", 1e3 * a);
    }
    let r = read_csv(
        &text,
        "raw_data_x.csv",
        &CsvColumns {
            time: "time".into(),
            input: None,
            outputs: vec!["accel_x".into()],
            time_scale: None,
            input_scale: None,
            output_scale: Some(1e-3),
            rate_hz: None,
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        r.t_s.len(),
        acc.len(),
        "every data row, none taken as the header"
    );
    // the timestamps are printed to the microsecond
    assert!((r.rate_hz / rate - 1.0).abs() < 1e-5, "{}", r.rate_hz);
    check_record("printer dump", &r, OutputKind::Acceleration, &modes);
}

#[test]
fn a_phone_apps_export_with_date_time_stamps_and_g() {
    // a phone sensor app's export, as a European spreadsheet saves it: `;`,
    // decimal commas, quoted headers with units in parentheses, date-time
    // stamps, an accuracy column, the accelerations in g and in m/s²
    let modes = vec![TrueMode {
        f_hz: 2.9,
        zeta: 0.012,
        gain: 0.03,
    }];
    let rate = 100.0;
    let rec = generate(&modes, None, rate, 20.0);
    let acc = acceleration(&rec.defl, rate);
    let acc = noisy(&acc, 0.01, 91);
    let g = beamlab_core::ident::record::STANDARD_GRAVITY_M_S2;
    let mut text = String::from("\"Time\";\"Acceleration x (m/s^2)\";\"gFx\";\"Accuracy\"\r\n");
    let comma = |v: f64| format!("{v:.6}").replace('.', ",");
    for (i, a) in acc.iter().enumerate() {
        // 17:23:55.4640 plus i centiseconds, written to 1/10000 s (the
        // stamp keeps its point: the app writes it as text)
        let t = 55.464 + i as f64 / rate;
        let (min, sec) = (23 + (t / 60.0).floor() as i64, t % 60.0);
        let stamp = format!("2026-12-19 17:{min:02}:{sec:07.4}");
        text += &format!("{stamp};{};{};3\r\n", comma(*a), comma(a / g));
    }
    let read = |output: &str, scale: Option<f64>| {
        read_csv(
            &text,
            "phone.csv",
            &CsvColumns {
                time: "Time".into(),
                input: None,
                outputs: vec![output.into()],
                time_scale: None,
                input_scale: None,
                output_scale: scale,
                rate_hz: None,
            },
        )
        .unwrap_or_else(|e| panic!("{output}: {e}"))
    };
    for (output, scale) in [("Acceleration x", None), ("gFx", Some(g))] {
        let r = read(output, scale);
        assert_eq!(r.t_s.len(), acc.len());
        assert!(
            (r.rate_hz / rate - 1.0).abs() < 1e-4,
            "{output}: {}",
            r.rate_hz
        );
        for (x, y) in r.outputs[0].1.iter().zip(&acc).step_by(97) {
            assert!(
                (x - y).abs() < 1e-5 * (1.0 + y.abs()),
                "{output}: {x} against {y}"
            );
        }
        check_record(output, &r, OutputKind::Acceleration, &modes);
    }
}

#[test]
fn a_usb_imu_loggers_counter_is_timed_by_its_metadata_rate() {
    // a USB IMU logger: `#` metadata with the data rate and the range, a
    // sample counter instead of a time, accelerometer columns in g beside
    // the gyro's
    let modes = vec![TrueMode {
        f_hz: 7.3,
        zeta: 0.02,
        gain: 0.004,
    }];
    let rate = 400.0;
    let rec = generate(&modes, None, rate, 6.0);
    let g = beamlab_core::ident::record::STANDARD_GRAVITY_M_S2;
    let acc = acceleration(&rec.defl, rate);
    let acc = noisy(&acc, 0.01, 55);
    let body: String = acc
        .iter()
        .enumerate()
        .map(|(i, a)| format!("{},{:.6},0.0012,1.0003,0.01,-0.02,0.003\n", 1000 + i, a / g))
        .collect();
    let with_meta = format!(
        "# IMU logger v2.1\n# data rate: 400 Hz\n# range: +-16 g\nsample,ax,ay,az,gx,gy,gz\n{body}"
    );
    let cols = |rate_hz| CsvColumns {
        time: "sample".into(),
        input: None,
        outputs: vec!["ax".into()],
        time_scale: None,
        input_scale: None,
        output_scale: Some(g),
        rate_hz,
    };
    let r = read_csv(&with_meta, "imu.csv", &cols(None)).unwrap_or_else(|e| panic!("{e}"));
    assert!((r.rate_hz - rate).abs() < 1e-9, "{}", r.rate_hz);
    assert!((r.t_s[0] - 1000.0 / rate).abs() < 1e-12);
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("sample counter \"sample\" at 400 Hz")
                && w.contains("# data rate: 400 Hz")),
        "{:?}",
        r.warnings
    );
    check_record("imu logger", &r, OutputKind::Acceleration, &modes);
    // no metadata: the counter is a time in seconds unless a rate is given
    let bare = format!("sample,ax,ay,az,gx,gy,gz\n{body}");
    let r = read_csv(&bare, "bare.csv", &cols(None)).unwrap();
    assert!((r.rate_hz - 1.0).abs() < 1e-9, "{}", r.rate_hz);
    let r = read_csv(&bare, "bare.csv", &cols(Some(rate))).unwrap();
    assert!((r.rate_hz - rate).abs() < 1e-9);
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("at 400 Hz (as given)")),
        "{:?}",
        r.warnings
    );
}

#[test]
fn rows_out_of_order_and_written_twice_are_put_right_and_said() {
    // a logger that flushes its buffer late (a few rows swapped with their
    // neighbours) and writes some reads twice
    let modes = vec![TrueMode {
        f_hz: 5.2,
        zeta: 0.01,
        gain: 0.01,
    }];
    let rec = generate(&modes, None, 250.0, 8.0);
    let y = noisy(&rec.defl, 0.01, 17);
    let mut rows: Vec<(f64, f64)> = rec.t.iter().copied().zip(y.iter().copied()).collect();
    for k in [100, 640, 1333] {
        rows.swap(k, k + 1);
    }
    for k in [400, 900, 1500] {
        let again = rows[k];
        rows.insert(k + 1, again);
    }
    let text: String = std::iter::once("t,tip\n".to_string())
        .chain(rows.iter().map(|(t, v)| format!("{t:.6},{v:.9}\n")))
        .collect();
    let r = read_csv(
        &text,
        "buffered.csv",
        &CsvColumns {
            time: "t".into(),
            outputs: vec!["tip".into()],
            ..cols(false)
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let said = r.warnings.join(" | ");
    assert!(said.contains("6 row(s) out of time order"), "{said}");
    assert!(
        said.contains("3 row(s) repeat an earlier row's timestamp"),
        "{said}"
    );
    assert_eq!(r.t_s.len(), rec.t.len(), "every read once");
    assert!(
        (r.rate_hz - 250.0).abs() < 1e-6,
        "uniform again: {}",
        r.rate_hz
    );
    for (a, b) in r.outputs[0].1.iter().zip(&y).step_by(50) {
        assert!((a - b).abs() < 1e-8);
    }
    check_record("buffered logger", &r, OutputKind::Deflection, &modes);
}

#[test]
fn bad_cells_name_line_and_column() {
    let text = "t;hub;tip\n0;0;0\n0,01;0;x\n";
    let e = read_csv(
        text,
        "bad.csv",
        &CsvColumns {
            time: "t".into(),
            ..cols(true)
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("bad.csv: line 3, column 3 (\"tip\")") && e.contains("\"x\""),
        "{e}"
    );
}

#[test]
fn rates_read_as_people_write_them() {
    assert_eq!(beamlab_core::ident::format_rate(200.00000000000003), "200");
    assert_eq!(beamlab_core::ident::format_rate(99.99999999), "100");
    assert_eq!(beamlab_core::ident::format_rate(29.97002997), "29.97");
    assert_eq!(beamlab_core::ident::format_rate(1000.0), "1000");
}
