//! `beamlab render SCENE --ui`: the whole sandbox offscreen. The frames are
//! the same bytes run after run (one sample per pixel, paused physics sought
//! to each time), they change as the beam moves, a lesson step and
//! presentation mode are captured, and a step the lesson lacks is refused.

use std::path::PathBuf;
use std::process::Command;

fn beamlab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_beamlab"))
        .args(args)
        .output()
        .unwrap()
}

fn out(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("beamlab-ui-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn frames(dir: &PathBuf) -> Vec<Vec<u8>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "png"))
        .collect();
    files.sort();
    files.iter().map(|f| std::fs::read(f).unwrap()).collect()
}

/// The PNG bytes of one `render --ui` frame of the seed paper scene at
/// t = 1 s, 640×400, with `extra` options (its folder named `name`).
fn shot(extra: &[&str], name: &str) -> Vec<u8> {
    let d = out(name);
    let mut args = vec![
        "render",
        "scenes/seed-paper-shapers.toml",
        "--ui",
        "--out",
        d.to_str().unwrap(),
        "--time",
        "1.0",
        "--size",
        "640x400",
    ];
    args.extend_from_slice(extra);
    let o = beamlab(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let f = frames(&d).remove(0);
    let _ = std::fs::remove_dir_all(d);
    f
}

#[test]
fn ui_frames_are_deterministic_and_follow_the_run() {
    let (a, b) = (out("a"), out("b"));
    for d in [&a, &b] {
        let o = beamlab(&[
            "render",
            "scenes/seed-zv-shaped.toml",
            "--ui",
            "--out",
            d.to_str().unwrap(),
            "--from",
            "0.3",
            "--to",
            "0.4",
            "--fps",
            "20",
            "--size",
            "640x400",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (fa, fb) = (frames(&a), frames(&b));
    assert_eq!(fa.len(), 3);
    assert_eq!(fa, fb, "the same bytes run after run");
    assert_ne!(fa[0], fa[2], "the beam moves between frames");
    let img = image::load_from_memory(&fa[0]).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (640, 400));
    // panels and a 3D view, not a blank frame: many distinct colours
    let mut colours: Vec<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 100, "{} colours", colours.len());
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_lesson_step_and_presentation_mode_are_captured() {
    let lesson = "scenes/lessons/3-robustness-mistuned.toml";
    let step1 = shot(&["--lesson", lesson, "--step", "1"], "s1");
    let step2 = shot(&["--lesson", lesson, "--step", "2"], "s2");
    let plain = shot(&[], "plain");
    let present = shot(&["--present"], "present");
    assert_ne!(step1, step2, "another step, another picture");
    assert_ne!(step1, plain, "the lesson's card and edits show");
    assert_ne!(present, plain, "presentation mode hides the panels");
    let d = out("bad");
    let o = beamlab(&[
        "render",
        "scenes/seed-paper-shapers.toml",
        "--ui",
        "--out",
        d.to_str().unwrap(),
        "--lesson",
        lesson,
        "--step",
        "9",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--step 9") && err.contains("steps 1 to 4"),
        "{err}"
    );
}

/// `--gif` with `--ui`: the GIF holds the PNG frames, in order, at the
/// frame rate asked (the same writer as the window's Record GIF).
#[test]
fn ui_frames_also_go_to_a_gif() {
    use image::AnimationDecoder as _;
    let d = out("gif");
    let gif = d.join("run.gif");
    let o = beamlab(&[
        "render",
        "scenes/seed-zv-shaped.toml",
        "--ui",
        "--out",
        d.to_str().unwrap(),
        "--size",
        "480x300",
        "--fps",
        "5",
        "--from",
        "0.2",
        "--to",
        "0.6",
        "--gif",
        gif.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pngs: Vec<image::RgbaImage> = frames(&d)
        .iter()
        .map(|b| image::load_from_memory(b).unwrap().to_rgba8())
        .collect();
    let dec = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
        std::fs::File::open(&gif).unwrap(),
    ))
    .unwrap();
    let gifs = dec.into_frames().collect_frames().unwrap();
    assert_eq!(pngs.len(), 3);
    assert_eq!(gifs.len(), pngs.len());
    for (g, p) in gifs.iter().zip(&pngs) {
        let (n, den) = g.delay().numer_denom_ms();
        assert_eq!(n / den, 200, "5 frames/s");
        assert_eq!(g.buffer().dimensions(), p.dimensions());
        // a 256-colour palette: close to the PNG, pixel by pixel on average
        let mean = g
            .buffer()
            .pixels()
            .zip(p.pixels())
            .map(|(a, b)| (0..3).map(|i| f64::from(a[i].abs_diff(b[i]))).sum::<f64>())
            .sum::<f64>()
            / (3.0 * f64::from(p.width() * p.height()));
        assert!(
            mean < 6.0,
            "GIF frame off its PNG by {mean:.2} levels on average"
        );
    }
    assert_ne!(pngs[0], pngs[2], "the frames follow the run");
    let _ = std::fs::remove_dir_all(d);
}

/// `--open`, `--compare` and `--identify` set the sandbox up for a picture
/// of a given panel; what they cannot follow is refused, naming what is
/// allowed (exit 2).
#[test]
fn panels_are_opened_for_the_picture_and_bad_names_are_refused() {
    let plain = shot(&[], "p0");
    let canvas = shot(&["--open", "canvas"], "p1");
    let compare = shot(
        &["--open", "compare,-shaper", "--compare", "none,zvd"],
        "p2",
    );
    assert_ne!(plain, canvas, "the canvas window shows");
    assert_ne!(plain, compare, "the compare section and its beams show");
    for (args, says) in [
        (
            &["--open", "bogus"][..],
            "canvas, explore or a section: beam, hub",
        ),
        (
            &["--compare", "zv,wobble"][..],
            "--compare wobble: expected one of none, zv",
        ),
        (&["--identify", "hammer"][..], "expected decay or chirp"),
    ] {
        let d = out("bad-option");
        let mut a = vec!["render", "scenes/seed-paper-shapers.toml", "--ui", "--out"];
        a.push(d.to_str().unwrap());
        a.extend_from_slice(args);
        let o = beamlab(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        let _ = std::fs::remove_dir_all(d);
    }
}
