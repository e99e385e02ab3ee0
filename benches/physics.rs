//! Physics speed: simulated seconds per wall-clock second for the planar and
//! spatial models (the targets: planar n = 6 ≥ 20 000×, spatial linear n = 10
//! ≥ 10 000×, spatial nonlinear n = 10, n_NL = 3 ≥ 1 000×, the closed loop
//! with an observer ≥ 10 000×). Each iteration
//! steps one simulated second at dt = 1 ms along a quintic move; the long
//! run steps 1000 s (the move, then the beam ringing out to nothing), whose
//! cost per simulated second must stay within 20 % of the 1 s run's: a mode
//! decayed into subnormal floats would make it many times slower.

use beamlab::model::{BeamModel, HubInput, ModelKind, ModelParams};
use beamlab::motion::{Move, Profile, Trajectory};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn params(kind: ModelKind, n: usize, nonlinear: bool) -> ModelParams {
    let mut p = ModelParams::p0_planar();
    p.kind = kind;
    p.beam.modes = n;
    p.nonlinear = nonlinear;
    p.nonlinear_modes = 3;
    p
}

/// docs/control.md §3's loop: a force-driven hub under PD (2000 N/m, 80 N·s/m)
/// with tip-rate feedback g_v = 10 N·s/m, n = 6 (the target: ≥ 10 000× real time).
fn closed_loop() -> ModelParams {
    let mut p = params(ModelKind::Planar, 6, false);
    p.hub.drive = beamlab::model::Drive::Force {
        servo: Some(beamlab::model::Servo {
            kp_n_per_m: 2000.0,
            kd_n_s_per_m: 80.0,
            tip_rate_gain_n_s_per_m: 10.0,
            root_rate_gain_n_s_m: 0.0,
            lqr: None,
            ppf: None,
            observer: None,
        }),
    };
    p
}

/// scenes/feedback-lqr.toml's loop (the seed beam, n = 6, under docs/control.md's
/// PD): LQR on a steady-state Kalman observer's estimate from the hub
/// encoder and a tip sensor (the target: with an observer, ≥ 10 000× real time).
fn lqg() -> ModelParams {
    let scene = beamlab::scene::load(
        std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../scenes/feedback-lqr.toml"
        )),
        &[],
    )
    .unwrap();
    let mut p = scene.params;
    p.disturbance = None;
    p
}

fn one_second(model: &mut BeamModel, inputs: &[HubInput]) {
    model.reset(0.0, inputs[0]);
    for i in &inputs[1..] {
        model.step(i).unwrap();
    }
    black_box(model.outputs());
}

fn bench(c: &mut Criterion) {
    let dt = 1e-3;
    let mv = Move {
        from_m: [0.0; 2],
        to_m: [0.05, 0.03],
        start_s: 0.1,
        duration_s: 0.2,
        profile: Profile::Quintic,
    };
    let inputs: Vec<HubInput> = (0..=1000)
        .map(|k| {
            let s = mv.sample(k as f64 * dt);
            HubInput {
                pos_m: s.pos_m,
                vel_m_s: s.vel_m_s,
                acc_m_s2: s.acc_m_s2,
                force_n: [0.0; 2],
            }
        })
        .collect();
    let mut g = c.benchmark_group("simulate 1 s at dt 1 ms");
    for (name, p) in [
        ("planar n=6", params(ModelKind::Planar, 6, false)),
        ("spatial linear n=10", params(ModelKind::Spatial, 10, false)),
        (
            "spatial nonlinear n=10 nNL=3",
            params(ModelKind::Spatial, 10, true),
        ),
        ("planar n=6 closed loop pd+srf", closed_loop()),
        ("planar n=6 closed loop lqr + observer", lqg()),
    ] {
        let mut m = BeamModel::new(&p, dt).unwrap();
        g.bench_function(name, |b| b.iter(|| one_second(&mut m, &inputs)));
    }
    g.finish();
    // the move, then 999 s at rest: the high modes ring out to nothing
    let mut long_inputs = inputs.clone();
    let rest = *inputs.last().expect("samples");
    long_inputs.resize(1_000_001, rest);
    let mut g = c.benchmark_group("simulate 1000 s at dt 1 ms");
    g.sample_size(10);
    let mut m = BeamModel::new(&params(ModelKind::Planar, 6, false), dt).unwrap();
    g.bench_function("planar n=6", |b| {
        b.iter(|| one_second(&mut m, &long_inputs))
    });
    g.finish();
    c.bench_function("build model + modes n=30", |b| {
        b.iter(|| {
            beamlab::model::frequencies::natural_modes(black_box(&params(
                ModelKind::Planar,
                30,
                false,
            )))
            .unwrap()
        })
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
