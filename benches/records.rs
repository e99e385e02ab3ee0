//! Reading long instrument records: ten minutes of a printer firmware's
//! 3-axis accelerometer dump at 3.2 kHz (1.92 M rows, about 80 MB), one
//! pluck in the middle of it, opened with no flag and identified.
//!
//! The file is written once to the bench's target folder (its path is
//! printed), so the whole process can be timed on it too:
//! `cargo build --release && time target/release/beamlab identify PATH`.
//! And a printer's resonance test of 304,000 rows (95 s at 3.2 kHz, 3
//! axes, 11 MB), stage by stage: its table read, its spectra, the
//! firmware's fit on them (`time target/release/beamlab tune PATH --method
//! firmware` for the whole process, beside `time python3
//! scripts/calibrate_shaper.py PATH --csv OUT` of the firmware's own tree
//! on the same file). And live streams (`live.rs`, one binary with this):
//! a pluck's end to its modes, ten minutes of a 3.2 kHz stream and the
//! heap's peak while it runs.

use std::hint::black_box;
use std::io::Write;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};

#[path = "live.rs"]
mod live;

use beamlab::ident::analysis::{IdentifyOptions, identify};
use beamlab::ident::open::{OpenOptions, open_record};
use beamlab::ident::psd::resonance_spectra_of_csv;
use beamlab::ident::table::read_table;
use beamlab::shaping::firmware::{FitOptions, tune};

/// The allocator, counting the heap in use and its peak (the live
/// stream's memory is reported from it).
#[global_allocator]
static PEAK: peak_alloc::PeakAlloc = peak_alloc::PeakAlloc;

/// Rows of the long record: 600 s at 3200 Hz.
const ROWS: usize = 600 * 3200;

/// Writes the long record (if it is not there yet) and returns its path.
fn long_record() -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("long-dump-600s-3200hz.csv");
    if path.exists() {
        return path;
    }
    let mut w = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    writeln!(w, "##status: ok\n#time,accel_x,accel_y,accel_z").unwrap();
    let mut seed = 11u64;
    let mut noise = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        40.0 * (((seed >> 11) as f64) / (1u64 << 53) as f64 - 0.5)
    };
    let (f, z) = (47.0f64, 0.02f64);
    let w0 = 2.0 * std::f64::consts::PI * f;
    for k in 0..ROWS {
        let t = k as f64 / 3200.0;
        let s = t - 300.0;
        let ring = if s >= 0.0 {
            6000.0 * (-z * w0 * s).exp() * (w0 * s).cos()
        } else {
            0.0
        };
        writeln!(
            w,
            "{:.6},{:.3},{:.3},{:.3}",
            1000.0 + t,
            ring + noise(),
            noise(),
            -9806.65 + noise()
        )
        .unwrap();
    }
    w.flush().unwrap();
    path
}

/// Rows of the resonance test: 95 s at 3200 Hz.
const SWEEP_ROWS: usize = 304_000;

/// Writes a 95 s resonance test at 3.2 kHz (a sweep from 5 to 133 Hz):
/// the steady response of a toolhead with modes at 38 and 61 Hz to a sine
/// sweep, in closed form, with noise.
fn resonance_test() -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("resonance-304000-rows-3200hz.csv");
    if path.exists() {
        return path;
    }
    let mut w = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    writeln!(w, "#time,accel_x,accel_y,accel_z").unwrap();
    let mut seed = 23u64;
    let mut noise = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        200.0 * (((seed >> 11) as f64) / (1u64 << 53) as f64 - 0.5)
    };
    let modes = [(38.0f64, 0.07f64, 0.8f64), (61.0, 0.1, 0.6)];
    let hz_per_s = 128.0 / 95.0;
    for k in 0..SWEEP_ROWS {
        let t = k as f64 / 3200.0;
        let f = 5.0 + hz_per_s * t;
        let phase = std::f64::consts::TAU * (5.0 * t + 0.5 * hz_per_s * t * t);
        // the toolhead's acceleration: the command's, and each mode's
        // base-excited response r² / (1 − r² + 2iζr)
        let (mut re, mut im) = (1.0, 0.0);
        for (fm, z, share) in modes {
            let r = f / fm;
            let (a, b) = (1.0 - r * r, 2.0 * z * r);
            let d = a * a + b * b;
            re += share * r * r * a / d;
            im -= share * r * r * b / d;
        }
        let amp = 60.0 * f;
        let x = amp * (re * phase.sin() + im * phase.cos());
        writeln!(
            w,
            "{:.6},{:.3},{:.3},{:.3}",
            t,
            x + noise(),
            noise(),
            -9806.65 + noise()
        )
        .unwrap();
    }
    w.flush().unwrap();
    path
}

fn bench(c: &mut Criterion) {
    let path = long_record();
    println!(
        "long record: {} ({:.1} MB)",
        path.display(),
        std::fs::metadata(&path).unwrap().len() as f64 / 1e6
    );
    let mut g = c.benchmark_group("records");
    g.sample_size(10);
    g.bench_function("open a 10-minute 3-axis 3.2 kHz dump (80 MB)", |b| {
        b.iter(|| open_record(black_box(&path), &OpenOptions::default()).unwrap())
    });
    g.bench_function("open and identify it", |b| {
        b.iter(|| {
            let r = &open_record(black_box(&path), &OpenOptions::default()).unwrap()[0];
            let opts = IdentifyOptions {
                output_kind: r.output_kind,
                ..IdentifyOptions::default()
            };
            identify(&r.t_s, None, &r.output, r.rate_hz, &opts).unwrap()
        })
    });
    let sweep = resonance_test();
    println!("resonance test: {}", sweep.display());
    let text = std::fs::read(&sweep).unwrap();
    g.bench_function("read a 304,000-row resonance test's table", |b| {
        b.iter(|| read_table(black_box(&text[..]), "sweep").unwrap())
    });
    g.bench_function("its spectra (table, recognition, assembly, Welch)", |b| {
        b.iter(|| resonance_spectra_of_csv(black_box(&text[..]), "sweep").unwrap())
    });
    let s = resonance_spectra_of_csv(&text[..], "sweep")
        .unwrap()
        .normalised_sum();
    g.bench_function("the firmware's fit on its spectrum (master's rules)", |b| {
        b.iter(|| tune(black_box(&s), &FitOptions::default()).unwrap())
    });
    g.finish();
}

// criterion generates an undocumented `benches` function
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group!(benches, bench, live::bench);
}
use group::benches;
criterion_main!(benches);
