//! Rendering speed on whatever adapter wgpu picks (the targets, on CI's
//! 2-core software rasterizer at 1280×720): rendering alone ≥ 30 frames/s,
//! with PNG writing ≥ 15 frames/s; rebuilding and uploading the beam's vertex
//! buffers for a new state < 0.2 ms.
//!
//! The whole sandbox: a `render --ui` frame at 1280×720 (seek,
//! six egui passes, the 3D view, the panels, readback) ≥ 10 frames/s; a
//! presentation-mode frame at 1920×1080 with one sample per pixel (one egui
//! pass, as the window runs, plus a readback the window does not do)
//! ≥ 30 frames/s.

use beamlab::frame::{BeamState, ColorBy, PictureExtras, picture, scene_camera};
use beamlab::headless::{Headless, save_png};
use beamlab::model::BeamModel;
use beamlab::scene;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let s = scene::load(
        std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../scenes/seed-paper-shapers.toml"
        )),
        &[],
    )
    .unwrap();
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
            hl.renderer.draw_data(&mut hl.draw, &f, &cam, (1280, 720));
            hl.renderer.upload(&hl.gpu.device, &hl.gpu.queue, &hl.draw);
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
    sandbox_frames(c);
}

fn sandbox_frames(c: &mut Criterion) {
    use beamlab::app::capture::{SETTLE_PASSES, UiCapture, UiRenderer};
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/seed-zv-shaped.toml"
    ));
    let open = |size: (u32, u32), present: bool| {
        let (doc, scene) = beamlab::scene::edit::SceneDoc::open(path).unwrap();
        let c = UiCapture {
            size,
            times_s: Vec::new(),
            out_dir: std::env::temp_dir(),
            lesson: None,
            present,
            scene_path: Some(path.into()),
            gif: None,
            open: Vec::new(),
            compare: Vec::new(),
            identify: None,
        };
        UiRenderer::new(doc, scene, &c).unwrap()
    };
    let mut g = c.benchmark_group("sandbox frame");
    g.sample_size(20);
    let mut ui = open((1280, 720), false);
    let mut flip = false;
    g.bench_function("render --ui 1280x720 (seek + 6 passes)", |b| {
        b.iter(|| {
            // another time each frame: the seek is real work, as in a sequence
            flip = !flip;
            ui.frame(if flip { 0.45 } else { 0.5 }, SETTLE_PASSES)
                .unwrap()
        })
    });
    let mut present = open((1920, 1080), true);
    let _ = present.frame(0.45, SETTLE_PASSES).unwrap();
    g.bench_function("presentation 1920x1080, 1 sample, 1 pass", |b| {
        b.iter(|| present.frame(0.45, 1).unwrap())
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
