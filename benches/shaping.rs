//! Shaping speed (the targets): robustness maps (101 × 61 of 8
//! shapers ≤ 100 ms) and the SI design (≤ 50 ms); designing any shaper < 10 µs, a 1000-point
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
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/seed-paper-shapers.toml"
    ))
    .unwrap();
    let s = scene::load_str(&text, "seed-paper-shapers.toml", &[]).unwrap();
    c.bench_function("seed experiment zv: design + simulate 3 s", |b| {
        b.iter(|| run_scene(black_box(&s)).unwrap())
    });
    c.bench_function("si design 0.8..1.2 f at 5 %", |b| {
        b.iter(|| {
            beamlab::shaping::si::design_si(0.8 * 3.5642, 1.2 * 3.5642, black_box(0.0075), 0.05)
                .unwrap()
        })
    });
    robustness(c);
}

/// The target's map: 8 shapers over a 101 × 61 grid of the seed beam's
/// frequency error and damping (6 modes, per mode, both cores), ≤ 100 ms;
/// and the same map over tip mass, where each point is its own model.
fn robustness(c: &mut Criterion) {
    use beamlab::scene::edit::SceneDoc;
    use beamlab::sim::robustness::{MapAxis, robustness_map};
    let (doc, nominal) = SceneDoc::open(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/seed-paper-shapers.toml"
    )))
    .unwrap();
    let choices: Vec<_> = ["zv", "zvd", "zvdd", "mzv", "ei", "ei2", "ei3", "zvdn"]
        .iter()
        .map(|n| {
            let mut ch = nominal.shaper.clone();
            ch.kind = Some(ShaperKind::parse(n, &ShaperOptions::default()).unwrap());
            ch
        })
        .collect();
    let fe = MapAxis::parse("freq_error:-20%..20%").unwrap();
    let zeta = MapAxis::parse("beam.damping.ratio:0.0025..0.025").unwrap();
    let mass = MapAxis::parse("beam.tip_mass:0..0.02").unwrap();
    let mut g = c.benchmark_group("robustness map");
    g.sample_size(10);
    g.bench_function("8 shapers, 101x61, freq_error x damping", |b| {
        b.iter(|| robustness_map(&doc, &nominal, &choices, [&fe, &zeta], (101, 61)).unwrap())
    });
    g.bench_function(
        "8 shapers, 21x21, freq_error x tip mass (a model a point)",
        |b| b.iter(|| robustness_map(&doc, &nominal, &choices, [&fe, &mass], (21, 21)).unwrap()),
    );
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
