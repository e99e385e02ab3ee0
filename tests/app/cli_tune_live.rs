//! `beamlab tune klipper://SOCKET --axis x` against a printer written here
//! from Klipper's docs/API_Server.md: a Unix socket of JSON messages ended
//! by 0x03; `info`; `adxl345/dump_adxl345` answering its header; and
//! `gcode/script` running `TEST_RESONANCES AXIS=X`, during which the
//! accelerometer's batches (`params.data`, MCU seconds and mm/s²) carry a
//! toolhead's response to the firmware's sweep (closed form: modes at 38
//! and 61 Hz, 5 to 133 Hz), answered when the sweep ends. The same sweep
//! written by the test as the firmware's own dump gives the same fit; the
//! printer is not moved without a yes.

use std::io::{Read, Write};
use std::os::unix::net::{UnixListener, UnixStream};
use std::sync::{Arc, Mutex};

use serde_json::{Value, json};

use crate::common::{beamlab, temp_file};

const RATE_HZ: f64 = 3200.0;
/// The sweep's length (printer time, s) and its band (Hz).
const SWEEP_S: f64 = 24.0;
const F0_HZ: f64 = 5.0;
const F1_HZ: f64 = 133.0;

/// The toolhead's acceleration at sample `k` (mm/s², x, y, z): the
/// sweep's command and each mode's base-excited response, seeded noise.
fn toolhead(k: usize, noise: &mut beamlab_testkit::noise::Noise) -> [f64; 3] {
    let t = k as f64 / RATE_HZ;
    let rate = (F1_HZ - F0_HZ) / SWEEP_S;
    let f = F0_HZ + rate * t;
    let phase = std::f64::consts::TAU * (F0_HZ * t + 0.5 * rate * t * t);
    let (mut re, mut im) = (1.0, 0.0);
    for (fm, z, share) in [(38.0f64, 0.07f64, 0.8f64), (61.0, 0.1, 0.6)] {
        let r = f / fm;
        let (a, b) = (1.0 - r * r, 2.0 * z * r);
        let d = a * a + b * b;
        re += share * r * r * a / d;
        im -= share * r * r * b / d;
    }
    let x = 60.0 * f * (re * phase.sin() + im * phase.cos());
    [
        x + 50.0 * noise.normal(),
        50.0 * noise.normal(),
        -9806.65 + 50.0 * noise.normal(),
    ]
}

fn read_message(s: &mut UnixStream) -> Option<Value> {
    let mut bytes = Vec::new();
    let mut b = [0u8; 1];
    while s.read(&mut b).ok()? == 1 {
        if b[0] == 0x03 {
            return serde_json::from_slice(&bytes).ok();
        }
        bytes.push(b[0]);
    }
    None
}

fn send(s: &mut UnixStream, v: &Value) {
    let mut b = serde_json::to_vec(v).unwrap();
    b.push(0x03);
    let _ = s.write_all(&b);
}

/// One client: answers its requests; the sweep's batches while its
/// script runs.
fn serve(mut s: UnixStream, scripts: &Mutex<Vec<String>>) {
    while let Some(m) = read_message(&mut s) {
        let id = m["id"].clone();
        match m["method"].as_str().unwrap_or("") {
            "info" => send(&mut s, &json!({"id": id, "result": {"state": "ready"}})),
            "adxl345/dump_adxl345" => send(
                &mut s,
                &json!({"id": id, "result": {"header":
                ["time", "x_acceleration", "y_acceleration", "z_acceleration"]}}),
            ),
            "gcode/script" => {
                let script = m["params"]["script"].as_str().unwrap_or("").to_string();
                scripts.lock().unwrap().push(script);
                let mut noise = beamlab_testkit::noise::Noise::new(31);
                let n = (SWEEP_S * RATE_HZ) as usize;
                for start in (0..n).step_by(320) {
                    let data: Vec<Value> = (start..(start + 320).min(n))
                        .map(|k| {
                            let a = toolhead(k, &mut noise);
                            json!([500.0 + k as f64 / RATE_HZ, a[0], a[1], a[2]])
                        })
                        .collect();
                    send(
                        &mut s,
                        &json!({"params": {"data": data, "errors": 0, "overflows": 0}}),
                    );
                }
                send(&mut s, &json!({"id": id, "result": {}}));
            }
            _ => {}
        }
    }
}

/// A printer on a socket of its own: its path, and the scripts it ran.
fn printer() -> (std::path::PathBuf, Arc<Mutex<Vec<String>>>) {
    let path = temp_file("tune-live", "klippy.sock");
    let _ = std::fs::remove_file(&path);
    let listener = UnixListener::bind(&path).unwrap();
    let scripts = Arc::new(Mutex::new(Vec::new()));
    let ran = scripts.clone();
    std::thread::spawn(move || {
        for s in listener.incoming().flatten() {
            serve(s, &ran);
        }
    });
    (path, scripts)
}

/// The same sweep as the firmware writes its dump.
fn dump() -> std::path::PathBuf {
    let path = temp_file("tune-live", "dump.csv");
    let mut noise = beamlab_testkit::noise::Noise::new(31);
    let mut text = String::from("#time,accel_x,accel_y,accel_z\n");
    for k in 0..(SWEEP_S * RATE_HZ) as usize {
        let a = toolhead(k, &mut noise);
        text += &format!(
            "{:.6},{:.3},{:.3},{:.3}\n",
            500.0 + k as f64 / RATE_HZ,
            a[0],
            a[1],
            a[2]
        );
    }
    std::fs::write(&path, text).unwrap();
    path
}

/// The recommended shaper of `tune … --method firmware --json`.
fn recommended(args: &[&str]) -> (String, f64) {
    let out = beamlab(&[&["tune"], args, &["--method", "firmware", "--json"]].concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = &v["recommended"];
    (
        r["name"].as_str().unwrap().to_string(),
        r["freq_hz"].as_f64().unwrap(),
    )
}

#[test]
fn a_printers_resonance_test_is_run_recorded_and_fitted_as_its_dump_would_be() {
    let (sock, scripts) = printer();
    let address = format!("klipper://{}", sock.display());
    // no terminal to ask on and no --yes: the printer is not moved
    let out = beamlab(&["tune", &address, "--axis", "x"]);
    assert_eq!(out.status.code(), Some(2));
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.contains("sends \"TEST_RESONANCES AXIS=X\"") && said.contains("give --yes"),
        "{said}"
    );
    assert!(scripts.lock().unwrap().is_empty());
    let record = temp_file("tune-live", "recorded.csv");
    let record_arg = record.display().to_string();
    let live = recommended(&[&address, "--axis", "x", "--yes", "--record", &record_arg]);
    assert_eq!(*scripts.lock().unwrap(), ["TEST_RESONANCES AXIS=X"]);
    let file = recommended(&[&dump().display().to_string()]);
    assert_eq!(live.0, file.0);
    assert!(
        (live.1 - file.1).abs() < 0.15,
        "{live:?} against the dump's {file:?}"
    );
    // the record kept reads back as the test it was
    assert_eq!(recommended(&[&record_arg]), live);
    let out = beamlab(&["tune", &address, "--axis", "z", "--yes"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--axis z: expected x or y"));
    let _ = std::fs::remove_dir_all(sock.parent().unwrap());
}
