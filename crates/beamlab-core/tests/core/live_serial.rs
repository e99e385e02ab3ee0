//! `serial://` against a microcontroller written here: a pseudo-terminal
//! pair (openpty), its far end written as an Arduino sketch prints a
//! sensor (`Serial.println`: a header, then `millis(),ax,ay,az` in g, each
//! line ended by CR LF, at 500 lines a second), the sensor on a ruler
//! plucked twice (`beamlab_testkit::ruler`), its clock run fast. Faults: a
//! line cut short, bytes of noise, the cable pulled in the middle of a
//! line; a line at the wrong baud rate (nothing but noise), lines with no
//! header, and a port that is not there.

use std::io::Write;
use std::os::fd::RawFd;
use std::time::Duration;

use beamlab_core::live::{OpenWith, open};

use crate::live_streamed::{assert_the_rulers_plucks, read, refused};
use beamlab_testkit::noise::Noise;
use beamlab_testkit::ruler::{PLUCKED_TWICE as R, Ruler};
use nix::sys::termios::{SetArg, cfmakeraw, tcgetattr, tcsetattr};

const G: f64 = 9.80665;

/// A pseudo-terminal's far end, written as a device writes its line.
struct Far(RawFd);

impl Write for Far {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        nix::unistd::write(self.0, b).map_err(std::io::Error::from)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Drop for Far {
    fn drop(&mut self) {
        let _ = nix::unistd::close(self.0);
    }
}

/// A pseudo-terminal pair, raw (no echo back to the far end): the far end
/// to write, the near end's path. The near end's own descriptor stays open
/// so that the line exists until the source opens it by its path.
fn pty() -> (Far, String) {
    let p = nix::pty::openpty(None, None).expect("openpty");
    let mut t = tcgetattr(p.slave).unwrap();
    cfmakeraw(&mut t);
    tcsetattr(p.slave, SetArg::TCSANOW, &t).unwrap();
    let path = nix::unistd::ttyname(p.slave).unwrap();
    (Far(p.master), path.display().to_string())
}

/// The sketch's lines, paced: `line(k)` for sample k; `faults` at the
/// lines they name; the far end closed mid-line after `R.streamed_s`.
fn sketch(
    mut far: Far,
    header: Option<&'static str>,
    mut line: impl FnMut(usize, f64) -> String + Send + 'static,
) {
    std::thread::spawn(move || {
        if let Some(h) = header {
            let _ = far.write_all(format!("{h}\r\n").as_bytes());
        }
        let n = (R.streamed_s * R.rate_hz) as usize;
        let per_tick = (R.rate_hz * R.speedup * 0.01) as usize;
        for k in 0..n {
            let t = k as f64 / R.rate_hz;
            let mut l = line(k, t);
            if k == 2000 {
                // a line cut short, as a reset or a full buffer leaves it
                l = l[..l.len() / 3].to_string();
            }
            if k == 3000 {
                // noise on the line
                let _ = far.write_all(&[0xff, 0xfe, 0x13, 0x80, b'\r', b'\n']);
            }
            let _ = far.write_all(format!("{l}\r\n").as_bytes());
            if k % per_tick == 0 {
                std::thread::sleep(Duration::from_millis(10));
            }
        }
        // the cable pulled in the middle of a line
        let _ = far.write_all(b"9001,0.01");
    });
}

/// Streams `address` to its end: the plucks, the notices, the end's words,
/// and the stream's words.
fn stream_all(
    address: &str,
) -> (
    Vec<beamlab_core::live::pluck::Pluck>,
    String,
    String,
    String,
) {
    let mut source = open(address, &OpenWith::default()).unwrap();
    let stream = source.stream().clone();
    let s = read(source.as_mut(), None);
    assert!(
        (stream.rate_hz / R.rate_hz - 1.0).abs() < 1e-6,
        "{}",
        stream.rate_hz
    );
    (
        s.plucks,
        s.said,
        s.ended.unwrap_or_default(),
        format!("{}: {}", stream.about, stream.channel),
    )
}

fn ruler() -> Ruler {
    Ruler::new(
        R.f_hz,
        R.zeta,
        &R.plucks,
        [0.0, 1.0, 0.0],
        0.003,
        0x5e41_0001,
    )
}

#[test]
fn a_sketch_printing_its_sensor_streams_plucks_through_a_cut_line_noise_and_a_pulled_cable() {
    let (far, path) = pty();
    let mut r = ruler();
    sketch(far, Some("time_ms,ax,ay,az"), move |k, t| {
        let a = r.read(t);
        format!("{},{:.5},{:.5},{:.5}", 2 * k, a[0] / G, a[1] / G, a[2] / G)
    });
    let (found, said, ended, about) = stream_all(&format!("serial://{path}?baud=921600"));
    assert!(
        about.contains("921600 baud")
            && about.contains("g (from gravity's magnitude)")
            && about.contains("auto:"),
        "{about}"
    );
    assert!(
        said.contains("1 cut short") && said.contains("1 not numbers"),
        "{said}"
    );
    assert!(ended.contains("serial line"), "{ended}");
    assert_the_rulers_plucks(&found, &R);
}

#[test]
fn lines_without_a_header_are_read_by_their_count_and_said_so() {
    let (far, path) = pty();
    let mut r = ruler();
    sketch(far, None, move |k, t| {
        let a = r.read(t);
        format!(
            "{:.3}\t{:.5}\t{:.5}\t{:.5}",
            k as f64 / R.rate_hz,
            a[0],
            a[1],
            a[2]
        )
    });
    let (found, _, _, about) = stream_all(&format!("serial://{path}"));
    assert!(
        about.contains("no header: read as time in s and three axes in m/s²"),
        "{about}"
    );
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(
        (found[0].modes[0].freq_hz / R.f_hz - 1.0).abs() < 0.005,
        "{found:?}"
    );
}

#[test]
fn a_wrong_baud_rate_or_a_missing_port_is_refused_in_words() {
    let (mut far, path) = pty();
    std::thread::spawn(move || {
        // at a baud rate not the device's, lines are bytes of noise
        let mut noise = Noise::new(7);
        for _ in 0..300 {
            let b: Vec<u8> = (0..25)
                .map(|k| {
                    if k == 24 {
                        b'\n'
                    } else {
                        (noise.uniform() * 256.0) as u8 | 0x80
                    }
                })
                .collect();
            let _ = far.write_all(&b);
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_secs(4));
    });
    let e = refused(&format!("serial://{path}?baud=9600"));
    assert!(e.contains("is 9600 the device's baud rate"), "{e}");
    let e = refused("serial:///dev/ttyNOPE0");
    assert!(
        e.contains("cannot open the serial port") && e.contains("dialout"),
        "{e}"
    );
    let e = refused("serial:///dev/ttyUSB0?baud=fast");
    assert!(e.contains("baud=fast: expected a baud rate"), "{e}");
}

#[test]
fn a_sample_counter_is_timed_by_the_rate_the_address_gives() {
    let (far, path) = pty();
    let mut r = ruler();
    // a sketch that counts its samples instead of stamping them
    sketch(far, Some("sample,ax,ay,az"), move |k, t| {
        let a = r.read(t);
        format!("{k} {:.5} {:.5} {:.5}", a[0], a[1], a[2])
    });
    let (found, _, _, about) = stream_all(&format!("serial://{path}?rate=500"));
    assert!(
        about.contains("921600") || about.contains("115200 baud"),
        "{about}"
    );
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(
        (found[1].modes[0].freq_hz / R.f_hz - 1.0).abs() < 0.005,
        "{found:?}"
    );
    let e = refused(&format!("serial://{path}?rate=-5"));
    assert!(
        e.contains("rate=-5: expected the sample counter's rate in Hz"),
        "{e}"
    );
}
