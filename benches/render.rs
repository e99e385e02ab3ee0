//! Rendering speed on whatever adapter wgpu picks (issue targets, on CI's
//! 2-core software rasterizer at 1280×720): rendering alone ≥ 30 frames/s,
//! with PNG writing ≥ 15 frames/s; rebuilding and uploading the beam's vertex
//! buffers for a new state < 0.2 ms.

use beamlab::frame::{BeamState, ColorBy, PictureExtras, picture, scene_camera};
use beamlab::headless::{Headless, save_png};
use beamlab::model::BeamModel;
use beamlab::scene;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let s = scene::load(std::path::Path::new("scenes/seed-paper-shapers.toml"), &[]).unwrap();
    let model = BeamModel::new(&s.params, s.dt_s).unwrap();
    let mut line = Vec::new();
    model.centerline_into(&mut line);
    // a bent beam, so the strain colouring has something to show
    for (i, p) in line.iter_mut().enumerate() {
        p[0] = 0.05 * (i as f64 / 64.0).powi(2);
    }
    let extras = PictureExtras {
        color_by: ColorBy::Strain,
        color_full_scale: 1e-3,
        tip_marker: true,
        ..Default::default()
    };
    let frame = picture(
        &s,
        BeamState {
            centerline_rel: &line,
            hub_m: [0.01, 0.0],
        },
        &extras,
    );
    let cam = scene_camera(&s);
    let Ok(mut hl) = Headless::with_samples(1280, 720, 1) else {
        eprintln!("no graphics adapter: render benchmarks skipped");
        return;
    };
    eprintln!("adapter: {}", hl.gpu.adapter_summary());
    let mut g = c.benchmark_group("render 1280x720");
    g.sample_size(20);
    g.bench_function("prepare (frame data + vertices + upload + submit)", |b| {
        b.iter(|| {
            let f = picture(
                &s,
                BeamState {
                    centerline_rel: black_box(&line),
                    hub_m: [0.01, 0.0],
                },
                &extras,
            );
            hl.renderer
                .prepare(&hl.gpu.device, &hl.gpu.queue, &f, &cam, (1280, 720));
        })
    });
    g.bench_function("empty submit (the fixed cost of any frame)", |b| {
        b.iter(|| hl.gpu.queue.submit([]))
    });
    g.bench_function("picture (frame data)", |b| {
        b.iter(|| {
            picture(
                &s,
                BeamState {
                    centerline_rel: black_box(&line),
                    hub_m: [0.01, 0.0],
                },
                &extras,
            )
        })
    });
    let mut mesh = beamlab::render::mesh::FrameMesh::default();
    g.bench_function("build_frame (vertices)", |b| {
        b.iter(|| beamlab::render::mesh::build_frame(black_box(&frame), 16.0 / 9.0, &mut mesh))
    });
    g.bench_function("render + readback", |b| {
        b.iter(|| hl.render(black_box(&frame), &cam).unwrap())
    });
    let dir = std::env::temp_dir().join("beamlab-bench-render");
    g.bench_function("render + readback + PNG", |b| {
        b.iter(|| {
            let img = hl.render(black_box(&frame), &cam).unwrap();
            save_png(&img, &dir, "bench.png").unwrap();
        })
    });
    let mut hl4 = Headless::with_samples(1280, 720, 4).unwrap();
    g.bench_function("render + readback, 4x MSAA", |b| {
        b.iter(|| hl4.render(black_box(&frame), &cam).unwrap())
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
