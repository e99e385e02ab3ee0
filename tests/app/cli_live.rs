//! `beamlab live` on the replay source, against a stream generated here:
//! a phone's accelerometer export (gravity on the axis, sensor noise,
//! jittered-free 500 samples/s) of a ruler plucked three times, each pluck
//! a closed-form damped ringing at the beam's f and ζ, the last cut by the
//! record's end. Each pluck is found between the quiet stretches and
//! identified as it ends; the cut one says so; bad addresses are refused
//! in words.

use crate::common::{beamlab, temp_file};

/// The beam's mode 1 (Hz, ζ) and the plucks' starts (s) of the record.
const F_HZ: f64 = 4.2;
const ZETA: f64 = 0.03;
const STARTS_S: [f64; 3] = [2.0, 12.0, 26.0];

/// The record, as a phone app exports it: 30 s at 500 samples/s, 9.81 m/s²
/// of gravity, 4 mm/s² of seeded noise (`beamlab_testkit::noise`),
/// each pluck 2 m/s² at its release.
fn plucked_ruler() -> String {
    let rate = 500.0;
    let w = 2.0 * std::f64::consts::PI * F_HZ;
    let wd = w * (1.0 - ZETA * ZETA).sqrt();
    let mut noise = beamlab_testkit::noise::Noise::new(0x9e37_79b9_7f4a_7c15);
    let mut csv = String::from("t [s],acc_x [m/s^2]\n");
    for k in 0..(30.0 * rate) as usize {
        let t = k as f64 / rate;
        let mut a = 9.81 + 0.004 * noise.normal();
        for s in STARTS_S.iter().filter(|s| t >= **s) {
            a += 2.0 * (-ZETA * w * (t - s)).exp() * (wd * (t - s)).cos();
        }
        csv.push_str(&format!("{t:.4},{a:.5}\n"));
    }
    csv
}

#[test]
fn each_pluck_of_a_replayed_record_is_identified_as_it_ends() {
    let path = temp_file("cli-live", "ruler.csv");
    std::fs::write(&path, plucked_ruler()).unwrap();
    let source = format!("replay://{}?speed=0", path.display());
    let out = beamlab(&["live", &source, "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.contains("500 samples/s") && said.contains("ended"),
        "{said}"
    );
    let plucks: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(plucks.len(), 3, "{plucks:?}");
    for (p, start) in plucks.iter().zip(STARTS_S) {
        // found at its release, to within the lead-in and a block
        let at = p["start_s"].as_f64().unwrap();
        assert!(
            (start - 0.15..=start).contains(&at),
            "starts at {at} s, released at {start}"
        );
        let m = &p["modes"][0];
        let (f, z) = (
            m["freq_hz"].as_f64().unwrap(),
            m["damping_ratio"].as_f64().unwrap(),
        );
        assert!((f / F_HZ - 1.0).abs() < 0.005, "{f} Hz");
        assert!((z / ZETA - 1.0).abs() < 0.2, "ζ {z}");
    }
    // the first two ring down to the floor before the next; the last is
    // cut by the record's end, identified on what arrived
    let ends: Vec<f64> = plucks
        .iter()
        .map(|p| p["end_s"].as_f64().unwrap())
        .collect();
    assert!(ends[0] < STARTS_S[1] && ends[1] < STARTS_S[2], "{ends:?}");
    let cut: Vec<bool> = plucks
        .iter()
        .map(|p| p["still_ringing"].as_bool().unwrap())
        .collect();
    assert_eq!(cut, [false, false, true]);
    // --duration stops mid-ring: the second pluck said to be cut
    let out = beamlab(&["live", &source, "--duration", "15"]);
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2, "{text}");
    assert!(
        lines[1].starts_with("pluck 2: 11.9") && lines[1].contains("still ringing"),
        "{text}"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("(--duration)"));
    let _ = std::fs::remove_dir_all(path.parent().unwrap());
}

#[test]
fn a_bad_address_is_refused_in_words() {
    for (address, words) in [
        ("ruler.csv", "an address is scheme://target"),
        (
            "phone://10.0.0.2",
            "no phone:// source; the sources are phyphox://HOST",
        ),
        ("replay://no/such/file.csv", "replay://no/such/file.csv: "),
        (
            "replay://x.csv?speed=fast",
            "speed=fast: expected a speed of 0 (at once) or more",
        ),
        (
            "replay://x.csv?rate=3",
            "no option \"rate\"; replay:// takes speed",
        ),
    ] {
        let out = beamlab(&["live", address]);
        assert_eq!(out.status.code(), Some(2), "{address}");
        let said = String::from_utf8_lossy(&out.stderr);
        assert!(said.contains(words), "{address}: {said}");
    }
    let out = beamlab(&["live", "replay://x.csv", "--duration", "0"]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--duration 0: expected seconds above 0")
    );
}

#[test]
fn ctrl_c_ends_a_stream_cleanly_and_its_record_reads_back() {
    let path = temp_file("cli-live-ctrl-c", "ruler.csv");
    std::fs::write(&path, plucked_ruler()).unwrap();
    let record = path.with_file_name("recorded.csv");
    // four times real time: the first pluck (2 s) rings when Ctrl+C comes
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_beamlab"))
        .args(["live", &format!("replay://{}?speed=4", path.display())])
        .args(["--record", &record.display().to_string()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let sent = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{said}");
    assert!(
        said.contains("stopped (Ctrl+C) after") && said.contains("recorded to"),
        "{said}"
    );
    let printed = String::from_utf8_lossy(&out.stdout);
    assert!(
        printed.starts_with("pluck 1: ") && printed.contains("still ringing"),
        "{printed}"
    );
    // the record so far, read back with no flag: the pluck's ringing
    let back = beamlab(&["identify", &record.display().to_string(), "--json"]);
    assert!(
        back.status.success(),
        "{}",
        String::from_utf8_lossy(&back.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&back.stdout).unwrap();
    let f = v["modes"][0]["freq_hz"].as_f64().unwrap();
    assert!((f / F_HZ - 1.0).abs() < 0.01, "{f} Hz");
    let _ = std::fs::remove_dir_all(path.parent().unwrap());
}
