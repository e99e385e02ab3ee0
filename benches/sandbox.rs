//! Sandbox latency (the target): a parameter typed into a panel is
//! visible in the picture within 100 ms for n ≤ 10. Measured here from the
//! edit request to the first snapshot of the re-run scene being readable
//! by the next frame: the document edit and re-validation, the mode table,
//! the shaper panel's design, the compare table, the physics threads
//! loaded with the new scene, and their first publish. The window adds at most one frame on
//! top of this (33 ms at 30 frames/s).
//!
//! And one frame of the window's work on the CPU at 1280×800 (the
//! sandbox's update, every panel laid out with the Live section open, and
//! egui's tessellation; the GPU's drawing is the window's on top), with no
//! source and while a 3.2 kHz stream is read: the stream's worker runs on
//! its own thread, so the frame should not grow by more than the Live
//! panel's two plots.

use std::time::{Duration, Instant};

use beamlab::app::Sandbox;
use beamlab::scene::edit::{Edit, SceneDoc};
use criterion::{Criterion, criterion_group, criterion_main};

/// A 60 s record at 3.2 kHz (one axis, a pluck every 10 s), written once
/// to the bench's target folder, for a replay at its own rate.
fn stream_record() -> std::path::PathBuf {
    let path = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("live-60s-3200hz.csv");
    if !path.exists() {
        let mut text = String::from("time [s],acc_x [m/s^2]\n");
        let w = std::f64::consts::TAU * 47.0;
        for k in 0..60 * 3200 {
            let t = k as f64 / 3200.0;
            let s = t % 10.0 - 2.0;
            let ring = if s > 0.0 {
                3.0 * (-0.03 * w * s).exp() * (w * s).cos()
            } else {
                0.0
            };
            let noise = 0.01 * ((k as f64 * 12.9898).sin() * 43758.5453).fract();
            text += &format!("{t:.6},{:.5}\n", 9.81 + ring + noise);
        }
        std::fs::write(&path, text).unwrap();
    }
    path
}

/// One frame of the sandbox's CPU work at 1280×800.
fn frame(sb: &mut Sandbox, ctx: &egui::Context, name: &str) -> usize {
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1280.0, 800.0),
        )),
        ..Default::default()
    };
    let out = ctx.run_ui(input, |ui| {
        sb.update();
        sb.ui(ui, name);
    });
    ctx.tessellate(out.shapes, out.pixels_per_point).len()
}

fn frames(c: &mut Criterion) {
    let mut g = c.benchmark_group("frame at 1280x800");
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/seed-zv-shaped.toml"
    ));
    for streaming in [false, true] {
        let (doc, scene) = SceneDoc::open(path).unwrap();
        let ctx = egui::Context::default();
        let mut sb = Sandbox::new(doc, scene, ctx.clone(), None);
        beamlab::ui::open_sections(&ctx, &[("live".to_string(), true)]);
        if streaming {
            sb.features.live.panel.address =
                format!("replay://{}?speed=1", stream_record().display());
            sb.view.ask(beamlab::ui::action::Action::Live(
                beamlab::ui::action::LiveAction::Connect,
            ));
            sb.update();
            // the stream under way: its trace and spectrum drawn
            std::thread::sleep(Duration::from_secs(3));
        }
        let name = sb.scene().name.clone();
        let label = if streaming {
            "while a 3.2 kHz stream is read"
        } else {
            "no source"
        };
        g.bench_function(label, |b| b.iter(|| frame(&mut sb, &ctx, &name)));
    }
    g.finish();
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("edit to picture");
    for (name, modes) in [
        ("seed-paper-shapers.toml", 6),
        ("seed-paper-shapers.toml", 10),
        ("3d-rect-strip.toml", 10),
    ] {
        let path =
            std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes")).join(name);
        let (mut doc, _) = SceneDoc::open(&path).unwrap();
        let scene = doc
            .apply(&[Edit::set("beam.modes", modes.to_string())])
            .unwrap();
        let mut sb = Sandbox::new(doc, scene, egui::Context::default(), None);
        let mut flip = false;
        g.bench_function(format!("{name} n={modes}"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    flip = !flip;
                    let len = if flip { "0.46" } else { "0.45" };
                    let start = Instant::now();
                    sb.view
                        .ask(beamlab::ui::action::Action::Edit(vec![Edit::set(
                            "beam.length",
                            len,
                        )]));
                    sb.update();
                    // every thread published its new run's first state: the
                    // next frame draws it
                    while !sb.runs_current() {
                        std::thread::yield_now();
                    }
                    sb.update();
                    let _ = sb.frame();
                    total += start.elapsed();
                }
                total
            })
        });
    }
    g.finish();
}

// criterion generates an undocumented `benches` function
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group! {
        name = benches;
        config = Criterion::default().sample_size(20).measurement_time(Duration::from_secs(4));
        targets = bench, frames
    }
}
use group::benches;
criterion_main!(benches);
