//! Where `beamlab simulate` spends its time, phase by phase, on the shipped
//! seed scene with a ZV shaper (3 s): reading and resolving the scene (which
//! builds the model once to check buckling), the modes, the shaper design,
//! one run, and the whole evaluation (the shaped run, the unshaped twin,
//! the metrics). And the same evaluation over 800 s, whose cost per
//! simulated second must match the 3 s one's (a high mode rung out into
//! subnormal floats once made it 20× dearer).

use std::hint::black_box;
use std::path::Path;

use beamlab::model::frequencies::natural_modes;
use beamlab::sim::command::shaper_impulses;
use beamlab::sim::{evaluate, run_with};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/seed-zv-shaped.toml");
    let scene = beamlab::scene::load(&path, &[]).unwrap();
    let impulses = shaper_impulses(&scene).unwrap();
    let mut g = c.benchmark_group("simulate seed-zv-shaped (3 s)");
    g.bench_function("load + resolve the scene", |b| {
        b.iter(|| beamlab::scene::load(black_box(&path), &[]).unwrap())
    });
    g.bench_function("natural modes", |b| {
        b.iter(|| natural_modes(black_box(&scene.params)).unwrap())
    });
    g.bench_function("shaper design", |b| {
        b.iter(|| shaper_impulses(black_box(&scene)).unwrap())
    });
    g.bench_function("one run", |b| {
        b.iter(|| run_with(black_box(&scene), &impulses).unwrap())
    });
    g.bench_function("evaluate (two runs + metrics)", |b| {
        b.iter(|| evaluate(black_box(&scene)).unwrap())
    });
    g.finish();
    let long = beamlab::scene::load(&path, &["sim.duration=800".to_string()]).unwrap();
    let mut g = c.benchmark_group("simulate seed-zv-shaped (800 s)");
    g.sample_size(10);
    g.bench_function("evaluate (two runs + metrics)", |b| {
        b.iter(|| evaluate(black_box(&long)).unwrap())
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
