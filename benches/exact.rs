//! The exact beam's speed: simulated seconds per wall-clock
//! second, planar (a move along X: only the X coordinates step) and spatial
//! (a diagonal move: both directions and twist), on the discretisation that
//! gives f1 to 0.1 % (10 links: 7.4e-4; 6 modes per direction; docs/exact.md), with
//! the implicit midpoint step at the sandbox's dt = 1 ms and at 2 ms (where
//! the discretisation as a whole still gives f1 to 0.1 %); and beside it, a
//! straightforward explicit RK4 integration of the same chain at the largest
//! step it is stable at (0.1 ms planar, 20 µs spatial: the twist's third
//! shape at 1.2 kHz), timed over 0.1 simulated seconds. Targets: planar
//! ≥ 500×, spatial ≥ 100× real time. The ratio of the two is the implicit
//! step's gain.
//!
//! Pulling the tip aside (`BeamModel::pull_tip`, the sandbox's Ctrl+drag):
//! one drag's step (the tip moved 2 mm, from the last shape) on the
//! sandbox's exact beam (24 links) and on the linear model, and a pull from
//! straight to 60 % of L in stages. The target: a drag's step within a
//! frame (≤ 10 ms), so the pulled beam follows the pointer.

use beamlab::model::{BeamModel, Damping, HubInput, ModelKind, ModelParams};
use beamlab::motion::{Move, Profile, Trajectory};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn exact() -> ModelParams {
    let mut p = ModelParams::p0_planar();
    p.kind = ModelKind::Exact;
    p.segments = 10;
    p.beam.damping = Damping::Ratio(0.0075);
    p
}

/// A 100 mm move in 0.15 s (the tip swings to 30 % of L) along `to`.
fn inputs(to: [f64; 2], dt: f64, seconds: f64) -> Vec<HubInput> {
    let mv = Move {
        from_m: [0.0; 2],
        to_m: to,
        start_s: 0.05,
        duration_s: 0.15,
        profile: Profile::Quintic,
    };
    (0..=(seconds / dt).round() as usize)
        .map(|k| beamlab::sim::stepper::to_input(mv.sample(k as f64 * dt)))
        .collect()
}

fn bench(c: &mut Criterion) {
    // the sandbox's default step, and twice it: at 2 ms the midpoint rule
    // adds (ω₁dt)²/12 = 1.7e-4 to f1's error, and with the links' 7.4e-4 it
    // stays within 0.1 % (measured by the test
    // `at_the_benchmarks_discretisation_f1_is_within_a_tenth_of_a_percent`)
    for (label, dt) in [("1 ms", 1e-3), ("2 ms", 2e-3)] {
        let mut g = c.benchmark_group(format!("exact beam: 1 simulated s, implicit at {label}"));
        for (name, to) in [("planar", [0.1, 0.0]), ("spatial", [0.08, 0.06])] {
            let inputs = inputs(to, dt, 1.0);
            let mut m = BeamModel::new(&exact(), dt).unwrap();
            g.bench_function(name, |b| {
                b.iter(|| {
                    m.reset(0.0, inputs[0]);
                    for i in &inputs[1..] {
                        m.step(i).unwrap();
                    }
                    black_box(m.outputs())
                })
            });
        }
        g.finish();
    }
    let mut g = c.benchmark_group("exact beam: 0.1 simulated s, explicit RK4 reference");
    g.sample_size(10);
    for (name, to, step) in [
        ("planar", [0.1, 0.0], 1e-4),
        ("spatial", [0.08, 0.06], 2e-5),
    ] {
        let inputs = inputs(to, step, 0.1);
        let m = BeamModel::new(&exact(), 1e-3).unwrap();
        let start = m.exact().unwrap().clone();
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut e = start.clone();
                for i in &inputs[1..] {
                    e.step_explicit(step, i.acc_m_s2, [0.0; 2]).unwrap();
                }
                black_box(e.tip_deflection_m())
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("pull the tip aside");
    for (name, kind, links) in [
        ("exact planar, 24 links", ModelKind::Exact, 24),
        ("linear planar", ModelKind::Planar, 24),
    ] {
        let mut p = exact();
        p.kind = kind;
        p.segments = links;
        let mut m = BeamModel::new(&p, 1e-3).unwrap();
        m.pull_tip([0.1, 0.0]).unwrap();
        let mut to = 0.1;
        g.bench_function(format!("{name}: a drag's 2 mm step"), |b| {
            b.iter(|| {
                to = if to > 0.1 { 0.1 } else { 0.102 };
                black_box(m.pull_tip([to, 0.0]).unwrap())
            })
        });
    }
    let mut p = exact();
    p.segments = 24;
    let l = p.beam.length_m;
    let straight = BeamModel::new(&p, 1e-3).unwrap();
    g.sample_size(10);
    g.bench_function("exact planar, 24 links: straight to 60 % of L", |b| {
        b.iter(|| {
            let mut m = straight.clone();
            black_box(m.pull_tip([0.6 * l, 0.0]).unwrap())
        })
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
