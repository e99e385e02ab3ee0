//! Frame sequences: the tip's pixel where the camera puts the simulated tip
//! (within 2 px, at several times), golden images with measured tolerances,
//! byte-identical repeats, a GIF with the right frame count, and the render
//! command's bad-input errors.
//!
//! Golden images live in tests/golden/ (at most 320×240). Set BEAMLAB_BLESS=1
//! to rewrite them; on a mismatch the test writes `NAME.new.png` and
//! `NAME.diff.png` beside the golden (ignored by git).

use beamlab::frame::ColorBy;
use beamlab::headless::{Headless, SequenceOptions, record, recorded_frame, render_recording};
use beamlab::render::mesh::palette;
use std::path::{Path, PathBuf};

fn load(path: &str) -> beamlab::scene::Scene {
    beamlab::scene::load(Path::new(path), &[]).unwrap()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("beamlab-seq-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The tip marker's colour in the sRGB image: TIP = (1.0, 0.85, 0.2) linear, so
/// green close to red (the hub's orange has far less green), little blue,
/// whatever the shading.
fn is_marker(p: &image::Rgba<u8>) -> bool {
    let (r, g, b) = (p[0] as f32, p[1] as f32, p[2] as f32);
    r > 120.0 && g >= 0.86 * r && b < 0.7 * g
}

#[test]
fn tip_pixel_matches_the_projected_simulated_tip() {
    for (path, camera) in [
        ("scenes/seed-1d-beam.toml", "iso"),
        ("scenes/3d-circle-per-axis.toml", "front"),
    ] {
        let mut scene = load(path);
        scene.view.camera = beamlab::scene::CameraPreset::parse(camera).unwrap();
        scene.view.exaggeration = 3.0;
        let opts = SequenceOptions {
            from_s: 0.2,
            to_s: 1.2,
            fps: 4.0,
            trail_s: 0.0,
            paths: false,
            ..Default::default()
        };
        let rec = record(&scene, &opts).unwrap();
        let (w, h) = (320, 240);
        let mut hl = Headless::new(w, h).unwrap();
        for i in 0..rec.times_s.len() {
            let (frame, cam) = recorded_frame(&scene, &rec, &opts, i);
            let img = hl.render(&frame, &cam).unwrap();
            let tip = *frame.beams[0].centerline.last().unwrap();
            let (px, py) = cam.project(tip, w, h).unwrap();
            let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
            for (x, y, p) in img.enumerate_pixels() {
                if is_marker(p) {
                    sx += x as f64 + 0.5;
                    sy += y as f64 + 0.5;
                    n += 1.0;
                }
            }
            assert!(
                n >= 3.0,
                "{path} t={}: tip marker not found",
                rec.times_s[i]
            );
            let (cx, cy) = (sx / n, sy / n);
            let err = (cx - px as f64).hypot(cy - py as f64);
            assert!(
                err <= 2.0,
                "{path} t={}: marker at ({cx:.1}, {cy:.1}), projection ({px:.1}, {py:.1}): {err:.2} px",
                rec.times_s[i]
            );
        }
    }
    let _ = palette::TIP;
}

/// Fraction of pixels whose largest channel difference exceeds `level`, and the mean absolute difference.
fn difference(
    a: &image::RgbaImage,
    b: &image::RgbaImage,
    level: u8,
) -> (f64, f64, image::RgbaImage) {
    let mut over = 0usize;
    let mut sum = 0u64;
    let mut diff = image::RgbaImage::new(a.width(), a.height());
    for ((p, q), d) in a.pixels().zip(b.pixels()).zip(diff.pixels_mut()) {
        let m = (0..3).map(|i| p[i].abs_diff(q[i])).max().unwrap_or(0);
        sum += (0..3).map(|i| p[i].abs_diff(q[i]) as u64).sum::<u64>();
        if m > level {
            over += 1;
        }
        *d = image::Rgba([
            m.saturating_mul(4),
            m.saturating_mul(4),
            m.saturating_mul(4),
            255,
        ]);
    }
    let n = (a.width() * a.height()) as f64;
    (over as f64 / n, sum as f64 / (3.0 * n), diff)
}

/// Compares with tests/golden/NAME.png.
///
/// Tolerances, measured on llvmpipe (LLVM 15, 256-bit) between its Vulkan
/// (lavapipe) and GL backends, which rasterise edges differently: 0.85 % and
/// 0.90 % of pixels differ by more than 24 levels, mean differences 0.82 and
/// 0.86 levels (the same backend twice: 0 and 0). The bounds are 1.5 % and 1.5
/// levels, so a real change (a moved beam, a lost legend, another colour)
/// fails while backend noise passes.
fn assert_golden(name: &str, img: &image::RgbaImage) {
    let path = Path::new("tests/golden").join(format!("{name}.png"));
    if std::env::var_os("BEAMLAB_BLESS").is_some() {
        img.save(&path).unwrap();
        return;
    }
    let golden = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (BEAMLAB_BLESS=1 writes it)", path.display()))
        .to_rgba8();
    assert_eq!(golden.dimensions(), img.dimensions(), "{name}: size");
    let (over, mean, diff) = difference(&golden, img, 24);
    eprintln!(
        "{name}: {:.3} % of pixels over 24 levels, mean difference {mean:.3}",
        100.0 * over
    );
    if over > 0.015 || mean > 1.5 {
        img.save(path.with_file_name(format!("{name}.new.png")))
            .unwrap();
        diff.save(path.with_file_name(format!("{name}.diff.png")))
            .unwrap();
        panic!(
            "{name}: {:.3} % of pixels differ by more than 24 levels, mean difference {mean:.3}",
            100.0 * over
        );
    }
}

#[test]
fn golden_frames() {
    let (w, h) = (320, 240);
    let mut hl = Headless::new(w, h).unwrap();
    // the seed beam shaped by ZV with the unshaped run as a ghost, coloured by strain
    let scene = load("scenes/seed-paper-shapers.toml");
    let mut opts = SequenceOptions {
        from_s: 0.45,
        to_s: 0.45,
        fps: 1.0,
        color_by: ColorBy::Strain,
        ..Default::default()
    };
    let mut ghost = scene.shaper.clone();
    ghost.kind = None;
    opts.ghost = Some(ghost);
    let rec = record(&scene, &opts).unwrap();
    let (frame, cam) = recorded_frame(&scene, &rec, &opts, 0);
    assert_eq!(frame.beams.len(), 2);
    assert!(frame.legend.is_some());
    assert_golden("seed-zv-ghost-strain", &hl.render(&frame, &cam).unwrap());
    // the strip on its circle, mid-lap, with the paths and the trail
    let scene = load("scenes/3d-circle-per-axis.toml");
    let opts = SequenceOptions {
        from_s: 1.0,
        to_s: 1.0,
        fps: 1.0,
        color_by: ColorBy::Deflection,
        ..Default::default()
    };
    let rec = record(&scene, &opts).unwrap();
    let (frame, cam) = recorded_frame(&scene, &rec, &opts, 0);
    assert_eq!(frame.paths.len(), 3, "command, shaped path and trail");
    assert_golden("circle-per-axis", &hl.render(&frame, &cam).unwrap());
}

#[test]
fn sequences_repeat_byte_for_byte_and_gifs_decode() {
    let scene = load("scenes/seed-zv-shaped.toml");
    let opts = SequenceOptions {
        from_s: 0.2,
        to_s: 0.5,
        fps: 20.0,
        color_by: ColorBy::Deflection,
        ..Default::default()
    };
    let rec = record(&scene, &opts).unwrap();
    assert_eq!(rec.times_s.len(), 7);
    let dirs = [temp("a"), temp("b")];
    let gif = dirs[0].join("run.gif");
    let mut hl = Headless::with_samples(160, 120, 4).unwrap();
    for (k, d) in dirs.iter().enumerate() {
        let stats = render_recording(
            &mut hl,
            &scene,
            &rec,
            &opts,
            Some(d),
            (k == 0).then_some(gif.as_path()),
            &mut |_| {},
        )
        .unwrap();
        assert_eq!(stats.frames, 7);
    }
    for i in 0..7 {
        let name = format!("frame_{i:04}.png");
        let a = std::fs::read(dirs[0].join(&name)).unwrap();
        let b = std::fs::read(dirs[1].join(&name)).unwrap();
        assert!(a == b, "{name} differs between two renders");
    }
    // consecutive frames of a moving beam are not all the same picture
    assert_ne!(
        std::fs::read(dirs[0].join("frame_0002.png")).unwrap(),
        std::fs::read(dirs[0].join("frame_0004.png")).unwrap()
    );
    use image::AnimationDecoder;
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
        std::fs::File::open(&gif).unwrap(),
    ))
    .unwrap();
    let frames = decoder.into_frames().collect_frames().unwrap();
    assert_eq!(frames.len(), 7, "GIF frame count");
    assert_eq!(frames[0].buffer().dimensions(), (160, 120));
}

fn beamlab(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_beamlab"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn render_command_sequence_and_bad_input() {
    let out = temp("cli");
    let gif = out.join("a.gif");
    let o = beamlab(&[
        "render",
        "scenes/seed-1d-beam.toml",
        "--out",
        out.to_str().unwrap(),
        "--size",
        "96x64",
        "--fps",
        "10",
        "--from",
        "0.2",
        "--to",
        "0.6",
        "--gif",
        gif.to_str().unwrap(),
        "--msaa",
        "1",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(
        line.contains("rendered 5 frames") && line.contains("frames/s"),
        "{line}"
    );
    assert!(out.join("frame_0004.png").exists() && !out.join("frame_0005.png").exists());
    let s = out.to_str().unwrap();
    let bad: &[(&[&str], &str)] = &[
        (&["--size", "0x10"], "at least 1 pixel"),
        (&["--size", "100000x10"], "at most"),
        (&["--fps", "0"], "--fps"),
        (&["--from", "2", "--to", "1"], "after --to"),
        (&["--to", "99"], "sim.duration"),
        (&["--color", "rainbow"], "strain"),
        (&["--ghost", "zz"], "--ghost"),
    ];
    for (extra, needle) in bad {
        let mut args = vec!["render", "scenes/seed-1d-beam.toml", "--out", s];
        args.extend_from_slice(extra);
        let o = beamlab(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    // an output folder that cannot be created: a path under a regular file
    let file = out.join("plain-file");
    std::fs::write(&file, b"x").unwrap();
    let o = beamlab(&[
        "render",
        "scenes/seed-1d-beam.toml",
        "--out",
        file.join("sub").to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot write"));
}

/// The caption and time overlays: crisp text in the frame's top band only,
/// the caption at the left and the time at the right, sized to the frame.
#[test]
fn caption_and_time_are_written_in_the_top_band() {
    let (w, h) = (1280u32, 720u32);
    let blank = image::RgbaImage::from_pixel(w, h, image::Rgba([20, 20, 30, 255]));
    let mut img = blank.clone();
    let opts = SequenceOptions {
        caption: Some("ZV against unshaped".into()),
        time_overlay: true,
        ..Default::default()
    };
    beamlab::headless::overlay(&mut img, &opts, 0.45);
    let changed: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .filter(|(x, y, p)| **p != *blank.get_pixel(*x, *y))
        .map(|(x, y, _)| (x, y))
        .collect();
    assert!(changed.len() > 500, "{} pixels written", changed.len());
    assert!(
        changed.iter().all(|(_, y)| *y < h / 12),
        "only the top band"
    );
    let left = changed.iter().filter(|(x, _)| *x < w / 3).count();
    let right = changed.iter().filter(|(x, _)| *x > 2 * w / 3).count();
    assert!(left > 100 && right > 100, "{left} {right}");
    // anti-aliased: some pixels part-way between the ink and the background
    assert!(img.pixels().any(|p| p.0[0] > 60 && p.0[0] < 200));
}
