//! `klipper://` against a printer written here from Klipper's
//! docs/API_Server.md and its accelerometer's dump endpoint: a Unix socket
//! of JSON messages each ended by 0x03; `info` answers the printer's state;
//! `adxl345/dump_adxl345` with `sensor` answers `{"header": [...]}` and
//! then sends batches `{"params": {"data": [[time, x, y, z], …], "errors",
//! "overflows"}}` (MCU seconds, mm/s², counts since the start) every 0.1 s
//! of printer time. Behind it a toolhead's ADXL345 at 3.2 kHz on a beam
//! plucked twice, ringing in the xy plane, gravity on z. Faults: a batch
//! that lost samples (its overflows grow), the socket closed in the middle
//! of a message while the last pluck still rings, a sensor the printer does
//! not have, and no socket at all.

use std::io::{Read, Write};
use std::os::unix::net::{UnixListener, UnixStream};
use std::path::PathBuf;
use std::time::Duration;

use beamlab_core::ident::open::{OpenOptions, open_record};
use beamlab_core::live::{OpenWith, open};

use crate::live_streamed::{Streamed, read, refused};
use beamlab_testkit::ruler::Ruler;
use serde_json::{Value, json};

const F_HZ: f64 = 11.0;
const ZETA: f64 = 0.05;
const PLUCKS: [(f64, f64); 2] = [(0.5, 3.0), (3.2, 3.0)];
const RATE_HZ: f64 = 3200.0;
/// The printer time streamed (s): the second pluck still rings at its end.
const STREAMED_S: f64 = 3.6;
/// The batch whose samples overflowed, and how many it lost.
const LOST_BATCH: usize = 20;
const LOST: usize = 40;

/// One 0x03-ended message from the client.
fn read_message(s: &mut UnixStream) -> Option<Value> {
    let mut bytes = Vec::new();
    let mut b = [0u8; 1];
    loop {
        if s.read(&mut b).ok()? == 0 {
            return None;
        }
        if b[0] == 0x03 {
            return serde_json::from_slice(&bytes).ok();
        }
        bytes.push(b[0]);
    }
}

fn send(s: &mut UnixStream, v: &Value) {
    let mut b = serde_json::to_vec(v).unwrap();
    b.push(0x03);
    let _ = s.write_all(&b);
}

/// The printer's batches, then the socket closed mid-message.
fn stream_batches(s: &mut UnixStream) {
    let mut ruler = Ruler::new(F_HZ, ZETA, &PLUCKS, [0.6, 0.8, 0.0], 0.02, 0x6b6c_0001);
    let per_batch = (0.1 * RATE_HZ) as usize;
    let mut overflows = 0;
    let mut k = 0usize;
    for batch in 0.. {
        let mut data = Vec::new();
        for i in 0..per_batch {
            let t = 1234.5 + (k as f64) / RATE_HZ;
            k += 1;
            if batch == LOST_BATCH && i < LOST {
                continue;
            }
            let a = ruler.read(t - 1234.5);
            data.push(json!([t, a[0] * 1e3, a[1] * 1e3, a[2] * 1e3]));
        }
        if batch == LOST_BATCH {
            overflows += LOST;
        }
        if k as f64 / RATE_HZ > STREAMED_S {
            // the socket closes in the middle of this batch's message
            let b = serde_json::to_vec(&json!({"params": {"data": data}})).unwrap();
            let _ = s.write_all(&b[..b.len() / 2]);
            return;
        }
        send(
            s,
            &json!({"params": {"data": data, "errors": 0, "overflows": overflows}}),
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// A printer listening on a socket of its own; the socket's path.
fn printer(name: &str) -> PathBuf {
    let path =
        std::env::temp_dir().join(format!("beamlab-klippy-{}-{name}.sock", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let listener = UnixListener::bind(&path).unwrap();
    std::thread::spawn(move || {
        let Ok((mut s, _)) = listener.accept() else {
            return;
        };
        while let Some(m) = read_message(&mut s) {
            let id = m["id"].clone();
            match m["method"].as_str() {
                Some("info") => send(
                    &mut s,
                    &json!({"id": id, "result": {
                    "state": "ready", "state_message": "Printer is ready",
                    "software_version": "v0.13.0-123-gabcdef"}}),
                ),
                Some("adxl345/dump_adxl345") if m["params"]["sensor"] == "adxl345" => {
                    send(
                        &mut s,
                        &json!({"id": id, "result": {"header":
                        ["time", "x_acceleration", "y_acceleration", "z_acceleration"]}}),
                    );
                    stream_batches(&mut s);
                    return;
                }
                Some(method) => send(
                    &mut s,
                    &json!({"id": id, "error": {
                    "error": "WebRequestError",
                    "message": format!("The value '{}' is not valid for sensor", m["params"]["sensor"].as_str().unwrap_or(method))}}),
                ),
                None => {}
            }
        }
    });
    path
}

#[test]
fn a_printer_streams_its_accelerometer_through_an_overflow_and_a_closed_socket() {
    let path = printer("stream");
    let record = path.with_extension("csv");
    let with = OpenWith {
        record: Some(record.clone()),
        ..OpenWith::default()
    };
    let mut source = open(&format!("klipper://{}", path.display()), &with).unwrap();
    let stream = source.stream().clone();
    assert!(stream.about.contains("adxl345"), "{}", stream.about);
    assert!(
        (stream.rate_hz / RATE_HZ - 1.0).abs() < 1e-6,
        "{}",
        stream.rate_hz
    );
    let Streamed {
        plucks: found,
        said,
        ended,
        samples,
    } = read(source.as_mut(), None);
    let ended = ended.unwrap_or_default();
    assert!(
        said.contains(&format!("reports {LOST} overflows")),
        "{said}"
    );
    assert!(said.contains(&format!("about {LOST} lost")), "{said}");
    assert!(ended.contains("closed its socket"), "{ended}");
    // everything before the cut arrived: the batches sent whole, the lost
    // samples bridged
    let sent = (STREAMED_S / 0.1).round() as usize * (0.1 * RATE_HZ) as usize;
    assert!(
        samples.abs_diff(sent) <= 1,
        "{samples} of {sent}: {ended} {said}"
    );
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(!found[0].still_ringing && found[1].still_ringing);
    for p in &found {
        let m = &p.modes[0];
        assert!((m.freq_hz / F_HZ - 1.0).abs() < 0.005, "{m:?}");
    }
    // the first, rung down whole, gives its damping too; along the
    // direction it rings in, which no axis holds alone
    assert!(
        (found[0].modes[0].damping_ratio / ZETA - 1.0).abs() < 0.2,
        "{:?}",
        found[0]
    );
    assert!(stream.channel.starts_with("auto"), "{}", stream.channel);
    // what came in was written as it came: every row the printer sent, and
    // the samples it lost a gap that a file's reader names, as it names
    // any record's gap (a stream bridges it; a record is split there)
    let rows = std::fs::read_to_string(&record).unwrap().lines().count() - 1;
    assert_eq!(rows, sent - LOST);
    let e = open_record(&record, &OpenOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("a gap of 0.0128") && e.contains("split the record there"),
        "{e}"
    );
    let _ = std::fs::remove_file(record);
}

#[test]
fn a_printer_without_that_sensor_or_without_a_socket_is_refused_in_words() {
    let path = printer("sensor");
    let e = refused(&format!("klipper://{}?sensor=bed", path.display()));
    assert!(
        e.contains("the printer refused: The value 'bed' is not valid for sensor")
            && e.contains("printer.cfg"),
        "{e}"
    );
    let e = refused("klipper:///nonexistent/klippy.sock");
    assert!(
        e.contains("no Klipper API socket there") && e.contains("ssh -N -L"),
        "{e}"
    );
}
