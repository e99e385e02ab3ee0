//! Identification speed (the target: 60 s of 1 kHz data with three
//! modes in under 200 ms for the whole process). Two records, made here in
//! closed form: a hub-at-rest decay and a move-then-decay, each with 1 %
//! noise; `identify` on the samples, and the CSV reader on the text.

use beamlab::ident::analysis::{IdentifyOptions, identify};
use beamlab::ident::record::{CsvColumns, read_csv};
use criterion::{Criterion, criterion_group, criterion_main};
use std::f64::consts::PI;
use std::hint::black_box;

/// Three damped modes released at rest (closed form), with seeded noise.
fn decay(rate: f64, seconds: f64) -> (Vec<f64>, Vec<f64>) {
    let modes = [
        (4.1, 0.009, 0.02),
        (25.0, 0.015, 0.004),
        (61.0, 0.01, 0.002),
    ];
    let mut seed = 5u64;
    let n = (rate * seconds) as usize;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
    let y = t
        .iter()
        .map(|&t| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            modes
                .iter()
                .map(|&(f, z, a)| {
                    let w = 2.0 * PI * f;
                    a * (-z * w * t).exp() * (w * (1.0f64 - z * z).sqrt() * t).cos()
                })
                .sum::<f64>()
                + 2e-4 * u
        })
        .collect();
    (t, y)
}

fn bench(c: &mut Criterion) {
    let (t, y) = decay(1000.0, 60.0);
    let opts = IdentifyOptions {
        modes: 3,
        ..Default::default()
    };
    let mut g = c.benchmark_group("identify 60 s at 1 kHz, 3 modes");
    g.sample_size(10);
    g.bench_function("hub at rest", |b| {
        b.iter(|| identify(black_box(&t), None, black_box(&y), 1000.0, &opts).unwrap())
    });
    // a hub that moved 30 mm in the first 80 ms: the decay plus the transient FRF
    let hub: Vec<f64> = t
        .iter()
        .map(|&t| {
            let s = (t / 0.08).min(1.0);
            0.03 * (10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5))
        })
        .collect();
    g.bench_function("move then decay", |b| {
        b.iter(|| identify(black_box(&t), Some(&hub), black_box(&y), 1000.0, &opts).unwrap())
    });
    let text: String = std::iter::once("t,y\n".to_string())
        .chain(t.iter().zip(&y).map(|(t, y)| format!("{t},{y}\n")))
        .collect();
    let cols = CsvColumns {
        time: "t".into(),
        input: None,
        outputs: vec!["y".into()],
        time_scale: None,
        input_scale: None,
        output_scale: None,
        rate_hz: None,
    };
    g.bench_function("read 60000-row CSV", |b| {
        b.iter(|| read_csv(black_box(&text), "bench.csv", &cols).unwrap())
    });
    g.finish();
}

// criterion generates an undocumented `benches` function
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group!(benches, bench);
}
use group::benches;
criterion_main!(benches);
