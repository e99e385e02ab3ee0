//! Tracking a phone's slow-motion clip: 10 s at 240 fps in 1080p (2,400
//! frames, H.264), decoded by the system's ffmpeg and tracked, frame by
//! frame in a pipeline (the bound: 20 s on 2 cores);
//! and a folder of 960 JPEG frames (400 × 300), decoded on every core.
//!
//! The clip is made once by ffmpeg (a red sticker swinging on a wall, the
//! decay in the overlay's expression) in the bench's target folder, so the
//! whole process can be timed on it too: `cargo build --release && time
//! target/release/beamlab track PATH --fps 240 --csv /tmp/t.csv`.

use std::path::PathBuf;
use std::process::Command;

use criterion::{Criterion, criterion_group, criterion_main};

use beamlab::track::{TrackOptions, track_path};

/// The 1080p clip (made by ffmpeg on the first run).
fn clip() -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("slowmo-1080p-240fps-10s.mp4");
    if path.exists() {
        return path;
    }
    let status = Command::new("ffmpeg")
        .args(["-v", "error", "-y", "-f", "lavfi", "-i"])
        .arg("color=c=0xc8c4bc:s=1920x1080:r=240:d=10")
        .args(["-f", "lavfi", "-i", "color=c=0xd82828:s=14x14:r=240:d=10"])
        .args([
            "-filter_complex",
            "[0][1]overlay=x='953+60*exp(-0.3*t)*cos(2*PI*3.2*t)':y=400",
        ])
        .args([
            "-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p",
        ])
        .arg(&path)
        .status()
        .expect("the video benchmark needs ffmpeg (apt install ffmpeg)");
    assert!(status.success(), "ffmpeg made the clip");
    path
}

/// A folder of 960 JPEG frames of a sticker's decay (400 × 300).
fn frames() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("frames-400x300-960-jpeg");
    if dir.join("f00959.jpg").exists() {
        return dir;
    }
    std::fs::create_dir_all(&dir).unwrap();
    for k in 0..960 {
        let t = k as f64 / 240.0;
        let cx = 200.0 + 30.0 * (-0.3 * t).exp() * (std::f64::consts::TAU * 3.2 * t).cos();
        let img = image::RgbImage::from_fn(400, 300, |x, y| {
            let r = (x as f64 + 0.5 - cx).hypot(y as f64 + 0.5 - 120.0);
            let a = (6.5 - r).clamp(0.0, 1.0);
            let mix = |bg: f64, fg: f64| ((1.0 - a) * bg + a * fg) as u8;
            image::Rgb([mix(200.0, 215.0), mix(196.0, 35.0), mix(188.0, 40.0)])
        });
        img.save(dir.join(format!("f{k:05}.jpg"))).unwrap();
    }
    dir
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("video");
    g.sample_size(10);
    let path = clip();
    println!("clip: {}", path.display());
    let opts = TrackOptions {
        fps: Some(240.0),
        ..TrackOptions::default()
    };
    g.bench_function("track 10 s of 1080p at 240 fps (2400 H.264 frames)", |b| {
        b.iter(|| track_path(&path, &opts, &mut |_, _| {}).unwrap())
    });
    let dir = frames();
    g.bench_function("track a folder of 960 JPEG frames (400 x 300)", |b| {
        b.iter(|| track_path(&dir, &opts, &mut |_, _| {}).unwrap())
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
