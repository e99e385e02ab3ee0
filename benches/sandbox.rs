//! Sandbox latency (the target): a parameter typed into a panel is
//! visible in the picture within 100 ms for n ≤ 10. Measured here from the
//! edit request to the first snapshot of the re-run scene being readable
//! by the next frame: the document edit and re-validation, the mode table,
//! the shaper panel's design, the compare table, the physics threads
//! loaded with the new scene, and their first publish. The window adds at most one frame on
//! top of this (33 ms at 30 frames/s).

use std::time::{Duration, Instant};

use beamlab::app::Sandbox;
use beamlab::scene::edit::{Edit, SceneDoc};
use criterion::{Criterion, criterion_group, criterion_main};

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
        targets = bench
    }
}
use group::benches;
criterion_main!(benches);
