//! `phyphox://` against a phone written here from phyphox's documentation
//! ("Remote-interface communication"): an HTTP server on 127.0.0.1 that
//! takes one connection at a time and closes each after its reply, serves
//! `/config` (the experiment's inputs and buffers, named as this phone
//! names them), `/get` (a buffer's last value, all of it, or what lies past
//! a threshold on a reference buffer, numbers in its `0.#######E0` form)
//! and `/control?cmd=start`. Behind it a ruler plucked twice
//! (`beamlab_testkit::ruler`), sampled at a phone's jittered 500 Hz, its
//! clock run fast so the test takes seconds. Faults: the measurement not
//! running at first, a reply late past the client's wait, a connection
//! dropped in the middle of a reply; and phones that have no accelerometer,
//! do not listen, or never answer.

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use beamlab_core::ident::open::{OpenOptions, open_record};
use beamlab_core::live::{Event, OpenWith, open};

use crate::live_streamed::{Streamed, assert_the_rulers_plucks, read, refused};
use beamlab_testkit::noise::Noise;
use beamlab_testkit::ruler::{PLUCKED_TWICE as R, Ruler};

/// What the phone does wrong, and what it saw.
#[derive(Default)]
struct Faults {
    /// This many-th `/get` (from 1) is answered 2.5 s late.
    slow: Option<usize>,
    /// This many-th `/get` is cut in the middle of its body.
    drop: Option<usize>,
    /// Its experiment has no accelerometer.
    no_accelerometer: bool,
    /// Its experiment is "Acceleration with g" (gravity on z).
    with_g: bool,
}

/// The phone's state.
struct Phone {
    /// The sensor's samples so far: time (s) and x, y, z (m/s²).
    samples: Vec<(f64, [f64; 3])>,
    ruler: Ruler,
    jitter: Noise,
    /// When its measurement started (wall clock), if it runs.
    started: Option<Instant>,
    gets: usize,
    faults: Faults,
    commands: Vec<String>,
}

impl Phone {
    /// Samples up to the phone's time now.
    fn catch_up(&mut self) {
        let Some(at) = self.started else { return };
        let now = (at.elapsed().as_secs_f64() * R.speedup).min(R.streamed_s + 2.0);
        while (self.samples.len() as f64) / R.rate_hz < now {
            let k = self.samples.len() as f64;
            // a phone's sensor stamps jitter by a fraction of a step
            let t = (k + 0.3 * (self.jitter.uniform() - 0.5)) / R.rate_hz;
            let v = self.ruler.read(t);
            self.samples.push((t, v));
        }
    }
}

/// phyphox's number form: 8 significant digits, `E` exponent.
fn num(v: f64) -> String {
    format!("{v:.7E}")
}

/// The buffers this phone names (not phyphox's usual names: the source
/// must read them from /config).
const T: &str = "t_acc";
const AXES: [&str; 3] = ["ax_lin", "ay_lin", "az_lin"];

fn config(faults: &Faults) -> String {
    let source = if faults.with_g {
        "accelerometer"
    } else {
        "linear_acceleration"
    };
    let input = if faults.no_accelerometer {
        r#"{"source": "audio", "outputs": [{"out": "recording"}]}"#.to_string()
    } else {
        format!(
            r#"{{"source": "{source}", "outputs": [{{"x": "{}"}}, {{"y": "{}"}}, {{"z": "{}"}}, {{"t": "{T}"}}]}}"#,
            AXES[0], AXES[1], AXES[2]
        )
    };
    format!(
        r#"{{"crc32": "1a2b3c4d", "title": "Acceleration (without g)", "localTitle": "Acceleration (without g)", "category": "Raw Sensors", "localCategory": "Raw Sensors", "buffers": [{{"name": "{T}", "size": 0}}], "inputs": [{input}], "export": []}}"#
    )
}

/// One buffer's reply to `/get`'s `name=value`.
fn buffer(phone: &Phone, name: &str, value: &str) -> Option<String> {
    let col = |n: &str| -> Option<Vec<f64>> {
        if n == T {
            return Some(phone.samples.iter().map(|s| s.0).collect());
        }
        let k = AXES.iter().position(|a| *a == n)?;
        Some(phone.samples.iter().map(|s| s.1[k]).collect())
    };
    let data = col(name)?;
    let (mode, picked): (&str, Vec<f64>) = if value.is_empty() {
        ("single", data.last().copied().into_iter().collect())
    } else if value == "full" {
        ("full", data)
    } else {
        let (th, reference) = value.split_once('|').unwrap_or((value, name));
        let mut th: f64 = th.parse().ok()?;
        // the server's nudge past the 8-digit value it printed
        th += 10f64.powf((th.abs() / 1e7).log10().floor());
        let r = col(reference)?;
        let kept = data
            .iter()
            .zip(&r)
            .filter(|(_, r)| **r > th)
            .map(|(v, _)| *v);
        ("partial", kept.collect())
    };
    let values: Vec<String> = picked.iter().map(|v| num(*v)).collect();
    Some(format!(
        r#""{name}":{{"size":0,"updateMode":"{mode}", "buffer":[{}]}}"#,
        if values.is_empty() && mode == "single" {
            "null".into()
        } else {
            values.join(",")
        }
    ))
}

/// The reply to one request path; how long to wait first and whether to
/// cut it.
fn reply(phone: &mut Phone, path: &str) -> (String, Duration, bool) {
    let (doc, query) = path.split_once('?').unwrap_or((path, ""));
    let params: Vec<(&str, &str)> = query
        .split('&')
        .filter(|p| !p.is_empty())
        .map(|p| p.split_once('=').unwrap_or((p, "")))
        .collect();
    match doc {
        "/config" => (config(&phone.faults), Duration::ZERO, false),
        "/control" => {
            let cmd = params.iter().find(|(k, _)| *k == "cmd").map_or("", |p| p.1);
            phone.commands.push(cmd.to_string());
            if cmd == "start" && phone.started.is_none() {
                phone.started = Some(Instant::now());
            }
            (r#"{"result": true}"#.into(), Duration::ZERO, false)
        }
        "/get" => {
            phone.gets += 1;
            phone.catch_up();
            let bufs: Vec<String> = params
                .iter()
                .filter_map(|(k, v)| buffer(phone, k, v))
                .collect();
            let body = format!(
                "{{\"buffer\":{{\n{}\n}},\n\"status\":{{\n\"session\":\"5e1f0a\", \"measuring\":{}, \"timedRun\":false, \"countDown\":0\n}}\n}}\n",
                bufs.join(",\n"),
                phone.started.is_some()
            );
            let late = if phone.faults.slow == Some(phone.gets) {
                Duration::from_millis(2500)
            } else {
                Duration::ZERO
            };
            (body, late, phone.faults.drop == Some(phone.gets))
        }
        _ => ("{\"error\": \"Unknown\"}".into(), Duration::ZERO, false),
    }
}

/// Serves one request on `s`, then closes it (the phone breaks kept-alive
/// connections).
fn serve(phone: &Arc<Mutex<Phone>>, s: TcpStream) {
    let mut r = BufReader::new(s.try_clone().unwrap());
    let mut line = String::new();
    if r.read_line(&mut line).is_err() {
        return;
    }
    let path = line.split_whitespace().nth(1).unwrap_or("/").to_string();
    loop {
        let mut h = String::new();
        if r.read_line(&mut h).unwrap_or(0) == 0 || h == "\r\n" {
            break;
        }
    }
    let (body, late, cut) = reply(&mut phone.lock().unwrap(), &path);
    std::thread::sleep(late);
    let mut s = s;
    let head = format!(
        "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: {}\r\nAccess-Control-Allow-Origin: *\r\n\r\n",
        body.len()
    );
    let sent = if cut {
        &body[..body.len() / 2]
    } else {
        &body[..]
    };
    let _ = s
        .write_all(head.as_bytes())
        .and_then(|_| s.write_all(sent.as_bytes()));
}

/// A phone on 127.0.0.1; its address and state.
fn phone(faults: Faults) -> (String, Arc<Mutex<Phone>>) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let mut ruler = Ruler::new(
        R.f_hz,
        R.zeta,
        &R.plucks,
        [0.0, 0.0, 1.0],
        0.004,
        0x5eed_0001,
    );
    if !faults.with_g {
        ruler.gravity = [0.0; 3];
    }
    let phone = Arc::new(Mutex::new(Phone {
        samples: Vec::new(),
        ruler,
        jitter: Noise::new(0x5eed_0002),
        started: None,
        gets: 0,
        faults,
        commands: Vec::new(),
    }));
    let p = phone.clone();
    std::thread::spawn(move || {
        // one connection at a time, as the phone's server takes them
        for s in listener.incoming().flatten() {
            serve(&p, s);
        }
    });
    (format!("phyphox://{addr}"), phone)
}

#[test]
fn a_phone_streams_its_plucks_through_a_late_reply_and_a_dropped_connection() {
    let (address, phone) = phone(Faults {
        slow: Some(6),
        drop: Some(3),
        ..Faults::default()
    });
    let record = std::env::temp_dir().join(format!("beamlab-phone-{}.csv", std::process::id()));
    let with = OpenWith {
        record: Some(record.clone()),
        ..OpenWith::default()
    };
    let mut source = open(&address, &with).unwrap();
    let stream = source.stream().clone();
    assert!(
        stream.about.contains("Acceleration (without g)")
            && stream.about.contains("acceleration without g"),
        "{}",
        stream.about
    );
    assert!(
        (stream.rate_hz / R.rate_hz - 1.0).abs() < 0.01,
        "{}",
        stream.rate_hz
    );
    // the measurement was not running: the source started it
    assert_eq!(phone.lock().unwrap().commands, ["start"]);
    let most = (R.streamed_s * stream.rate_hz) as usize;
    let Streamed {
        plucks: found,
        said,
        ended,
        samples,
    } = read(source.as_mut(), Some(most));
    assert_eq!(ended, None);
    assert!(said.contains("did not answer within 2.0 s"), "{said}");
    assert!(said.contains("closed the connection"), "{said}");
    assert!(said.contains("the phone answers again"), "{said}");
    assert!(!said.contains("gap"), "nothing is lost: {said}");
    assert_the_rulers_plucks(&found, &R);
    // what came in was written as it came, and reads back as a record with
    // no flag: the phone's three axes in m/s², each row once, its plucks
    drop(source);
    let opts = OpenOptions {
        whole: true,
        ..OpenOptions::default()
    };
    let back = open_record(&record, &opts).unwrap().remove(0);
    let _ = std::fs::remove_file(&record);
    assert!(back.report.units.starts_with("m/s²"), "{:?}", back.report);
    assert!(back.report.channel.contains('z'), "{:?}", back.report);
    // (the stream was read to its end, the record to the last batch)
    assert!(
        back.report.samples + 2 >= samples,
        "{} rows for {samples} streamed",
        back.report.samples
    );
}

#[test]
fn a_phone_without_an_accelerometer_or_that_does_not_answer_is_refused_in_words() {
    let (address, _) = phone(Faults {
        no_accelerometer: true,
        ..Faults::default()
    });
    let e = refused(&address);
    assert!(
        e.contains("no accelerometer input (its inputs: audio)")
            && e.contains("\"Acceleration (without g)\""),
        "{e}"
    );
    // nothing listens: refused at once, with what to check
    let free = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap();
    let e = refused(&format!("phyphox://{free}"));
    assert!(
        e.contains("no connection") && e.contains("Allow remote access"),
        "{e}"
    );
    // it listens and never answers: the wait is bounded
    let mute = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = mute.local_addr().unwrap();
    let held = std::thread::spawn(move || mute.accept().map(|(s, _)| s));
    let e = refused(&format!("phyphox://{addr}"));
    assert!(e.contains("did not answer within 2.0 s"), "{e}");
    drop(held);
    let e = refused("phyphox://127.0.0.1:8080?rate=3");
    assert!(e.contains("no option \"rate\""), "{e}");
}

#[test]
fn a_phone_measuring_with_g_streams_the_ringing_without_it() {
    let (address, _) = phone(Faults {
        with_g: true,
        ..Faults::default()
    });
    let mut source = open(&address, &OpenWith::default()).unwrap();
    assert!(
        source.stream().about.contains("acceleration with g"),
        "{}",
        source.stream().about
    );
    // the quiet before the first pluck: gravity is in the slow mean, not
    // in what is streamed
    let mut quiet = Vec::new();
    while quiet.len() < (0.8 * R.rate_hz) as usize {
        if let Event::Samples(c) = source.poll(Duration::from_millis(100)).unwrap() {
            quiet.extend(c.values);
        }
    }
    let tail = &quiet[quiet.len() / 2..];
    let rms = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt();
    assert!(rms < 0.02, "the quiet streams at {rms} m/s² RMS");
}
