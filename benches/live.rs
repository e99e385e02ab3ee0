//! Live streams (`live`), in the records' bench binary (one link of the
//! app for both): how long from the end of a pluck's ringing to its modes,
//! for a phone at 500 Hz and a printer's accelerometer at 3.2 kHz (the
//! target: at most 1 s); and ten minutes of a 3.2 kHz three-axis stream
//! through the whole path a device takes (stamped rows, the even stream,
//! the axis picked, the plucks found and identified): its time beside the
//! ten minutes it would take to arrive, every sample accounted for, and
//! the heap's peak while it runs over what was in use before (printed;
//! `peak_alloc` counts it).

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;

use beamlab::ident::analysis::OutputKind;
use beamlab::ident::axis::AxisChoice;
use beamlab::live::pluck::Plucks;
use beamlab::live::rows::{Delivery, Device, Row, Rows};
use beamlab::live::sampled::Sampled;
use beamlab::live::{Chunk, Event, LiveError, Source, Stream};

/// A ruler's ringing after `since_s`, plucked with `a` m/s².
fn ring(f_hz: f64, zeta: f64, a: f64, since_s: f64) -> f64 {
    if since_s < 0.0 {
        return 0.0;
    }
    let w = std::f64::consts::TAU * f_hz;
    a * (-zeta * w * since_s).exp() * (w * since_s).cos()
}

/// A seeded noise in ±`amp`.
struct Noise(u64);

impl Noise {
    fn next(&mut self, amp: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        amp * 2.0 * (((self.0 >> 11) as f64) / (1u64 << 53) as f64 - 0.5)
    }
}

/// A pluck finder fed up to the block before the one that ends a pluck
/// (`f_hz`, `zeta`, released at 1 s after a quiet second), and that block.
fn before_the_end(rate_hz: f64, f_hz: f64, zeta: f64) -> (Plucks, Chunk) {
    let stream = Stream {
        about: "bench".into(),
        channel: "x".into(),
        unit: "m/s²".into(),
        output_kind: OutputKind::Acceleration,
        rate_hz,
    };
    let mut noise = Noise(5);
    let samples: Vec<f64> = (0..(30.0 * rate_hz) as usize)
        .map(|k| ring(f_hz, zeta, 2.0, k as f64 / rate_hz - 1.0) + noise.next(0.01))
        .collect();
    let block = (0.02 * rate_hz).round() as usize;
    // find the block that ends it, then feed everything before it
    let mut probe = Plucks::new(&stream);
    let end = samples
        .chunks(block)
        .position(|c| {
            !probe
                .push(&Chunk {
                    t0_s: 0.0,
                    values: c.to_vec(),
                })
                .is_empty()
        })
        .expect("the pluck ends");
    let mut plucks = Plucks::new(&stream);
    for c in samples.chunks(block).take(end) {
        plucks.push(&Chunk {
            t0_s: 0.0,
            values: c.to_vec(),
        });
    }
    let last = Chunk {
        t0_s: 0.0,
        values: samples[end * block..(end + 1) * block].to_vec(),
    };
    (plucks, last)
}

/// Ten minutes of a printer's accelerometer as its socket delivers them:
/// batches of 0.1 s of stamped 3-axis rows at 3.2 kHz, a pluck every 20 s.
struct Printer {
    device: Device,
    next: usize,
    noise: Noise,
}

/// Rows of the stream: 600 s at 3.2 kHz.
const STREAM_ROWS: usize = 600 * 3200;

impl Rows for Printer {
    fn device(&self) -> &Device {
        &self.device
    }

    fn poll_rows(&mut self, _: Duration) -> Result<Delivery, LiveError> {
        if self.next >= STREAM_ROWS {
            return Ok(Delivery::Ended("all rows sent".into()));
        }
        let rows = (self.next..(self.next + 320).min(STREAM_ROWS))
            .map(|k| {
                let t = k as f64 / 3200.0;
                let r = ring(47.0, 0.03, 3.0, t % 20.0 - 5.0);
                Row {
                    t_s: 1000.0 + t,
                    values: [
                        0.6 * r + self.noise.next(0.02),
                        0.8 * r + self.noise.next(0.02),
                        9.81 + self.noise.next(0.02),
                    ],
                }
            })
            .collect::<Vec<_>>();
        self.next += rows.len();
        Ok(Delivery::Rows(rows))
    }
}

/// The whole stream through the path a device takes: the samples out and
/// the plucks found.
fn stream_ten_minutes() -> (usize, usize) {
    let printer = Printer {
        device: Device {
            about: "bench".into(),
            axes: vec!['x', 'y', 'z'],
            output_kind: OutputKind::Acceleration,
        },
        next: 0,
        noise: Noise(9),
    };
    let mut source = Sampled::open(Box::new(printer), AxisChoice::Auto, None).unwrap();
    let mut plucks = Plucks::new(source.stream());
    let (mut samples, mut found) = (0, 0);
    loop {
        match source.poll(Duration::ZERO).unwrap() {
            Event::Samples(c) => {
                samples += c.values.len();
                found += plucks.push(&c).len();
            }
            Event::Ended(_) => break,
            _ => {}
        }
    }
    (samples, found + plucks.finish().map_or(0, |_| 1))
}

/// The live benches.
pub fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("live");
    g.sample_size(10);
    for (name, rate, f, z) in [
        ("a phone at 500 Hz, 6.5 Hz at ζ 0.04", 500.0, 6.5, 0.04),
        ("a printer at 3.2 kHz, 47 Hz at ζ 0.03", 3200.0, 47.0, 0.03),
    ] {
        let (plucks, last) = before_the_end(rate, f, z);
        // the pluck it ends is identified, at the ruler's own frequency
        let once = plucks.clone().push(&last);
        let m = &once[0].modes[0];
        assert!((m.freq_hz / f - 1.0).abs() < 0.01, "{}", once[0].describe());
        println!("{name}: {}", once[0].describe());
        g.bench_function(format!("a pluck's end to its modes: {name}"), |b| {
            b.iter_batched(
                || plucks.clone(),
                |mut p| {
                    let found = p.push(black_box(&last));
                    assert_eq!(found.len(), 1);
                    found
                },
                criterion::BatchSize::LargeInput,
            )
        });
    }
    let before = super::PEAK.current_usage();
    super::PEAK.reset_peak_usage();
    let (samples, found) = stream_ten_minutes();
    let peak = super::PEAK.peak_usage().saturating_sub(before);
    // every sample accounted for (the last row may fall a rounding short
    // of the even stream's last step)
    assert!(
        samples.abs_diff(STREAM_ROWS) <= 1,
        "{samples} of {STREAM_ROWS}"
    );
    println!(
        "10 minutes at 3.2 kHz, 3 axes: {samples} samples of {STREAM_ROWS}, {found} plucks, heap peak {:.1} MB over the start",
        peak as f64 / 1e6
    );
    g.bench_function(
        "10 minutes of a 3.2 kHz 3-axis stream (1.92 M rows, 30 plucks)",
        |b| b.iter(stream_ten_minutes),
    );
    g.finish();
}
