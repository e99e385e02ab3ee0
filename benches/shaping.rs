//! Shaping speed (issue targets): designing any shaper < 10 µs, a 1000-point
//! sensitivity curve < 1 ms, shaping and simulating the seed experiment
//! (3 s, n = 6) < 5 ms.

use beamlab::scene;
use beamlab::shaping::{ShaperKind, ShaperOptions, sensitivity_curve};
use beamlab::sim::run::run_scene;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let opts = ShaperOptions::default();
    let mut g = c.benchmark_group("design");
    for name in ["zv", "zvdd", "mzv", "ei", "ei3", "ei3-fit", "sna"] {
        let k = ShaperKind::parse(name, &opts).unwrap();
        let z = if k.undamped_only() { 0.0 } else { 0.0075 };
        g.bench_function(name, |b| {
            b.iter(|| k.design(black_box(3.5642), black_box(z)).unwrap())
        });
    }
    g.finish();
    let zvd = ShaperKind::Zvd.design(3.5642, 0.0075).unwrap();
    c.bench_function("sensitivity 1000 points zvd", |b| {
        b.iter(|| sensitivity_curve(black_box(&zvd), 3.5642, 0.0075, 0.0, 3.0, 1000))
    });
    let text = std::fs::read_to_string("scenes/seed-paper-shapers.toml").unwrap();
    let s = scene::load_str(&text, "seed-paper-shapers.toml", &[]).unwrap();
    c.bench_function("seed experiment zv: design + simulate 3 s", |b| {
        b.iter(|| run_scene(black_box(&s)).unwrap())
    });
}

// criterion generates an undocumented `benches` function
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group!(benches, bench);
}
use group::benches;
criterion_main!(benches);
