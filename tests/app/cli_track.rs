//! `beamlab track` and `identify VIDEO` through the command line, on frames
//! filmed by the independent camera (`camera.rs`, shared with the core's
//! tests): a folder of frames, an H.264 clip through ffmpeg (slow motion
//! timed by its metadata), the figure, and each bad input's exit 2.

use std::path::Path;
use std::process::Command;
use std::sync::{Arc, Mutex, Weak};

use crate::common::{Frames, beamlab, shared_frames, temp_file};
use beamlab_testkit::camera::Shot;

/// A clip's shot: a sticker near the tip and one on the clamp.
fn shot() -> Shot {
    let mut s = Shot::with_clamp();
    s.noise = 2.0;
    s
}

/// Frames of `shot()` (4 s at 240 fps), filmed once for the tests that
/// run together: they only read them.
fn filmed() -> Arc<Frames> {
    static SHOT: Mutex<Weak<Frames>> = Mutex::new(Weak::new());
    shared_frames(&SHOT, "track-shot", |dir| {
        shot().film(dir, 960, &[], None);
    })
}

/// Whether ffmpeg is here; under CI it must be (`.ci/run` installs it).
fn have_ffmpeg() -> bool {
    let ok = Command::new("ffmpeg")
        .arg("-version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI installs ffmpeg (.ci/run); the video path must be tested there"
        );
        eprintln!("ffmpeg is not installed: the video path is not tested on this machine");
    }
    ok
}

/// Encodes the PNG frames in `dir` as H.264 playing at 30 fps, with the
/// phone's capture-rate tag if `capture` is given. x264's `veryfast`
/// preset, nearer a phone's hardware encoder than its slow default, and
/// the encode in half the time.
fn encode(dir: &Path, out: &Path, capture: Option<f64>) {
    let mut c = Command::new("ffmpeg");
    c.args([
        "-v",
        "error",
        "-y",
        "-framerate",
        "30",
        "-pattern_type",
        "glob",
        "-i",
    ])
    .arg(dir.join("*.png"))
    .args(["-c:v", "libx264", "-preset", "veryfast"])
    .args(["-pix_fmt", "yuv420p", "-crf", "18"]);
    if let Some(fps) = capture {
        c.args(["-metadata", &format!("com.android.capture.fps={fps:.6}")])
            .args(["-movflags", "use_metadata_tags"]);
    }
    let status = c.arg(out).status().expect("ffmpeg runs");
    assert!(status.success(), "ffmpeg encodes the frames");
}

/// The clip `from` without its metadata (the capture-rate tag gone, as a
/// clip shared through a messenger loses it), its stream copied as it is.
fn strip_tags(from: &Path, out: &Path) {
    let status = Command::new("ffmpeg")
        .args(["-v", "error", "-y", "-i"])
        .arg(from)
        .args(["-map_metadata", "-1", "-c", "copy"])
        .arg(out)
        .status()
        .expect("ffmpeg runs");
    assert!(status.success(), "ffmpeg copies the stream");
}

/// The first mode of `identify --json`'s answer (f Hz, ζ).
fn mode1(out: &std::process::Output) -> (f64, f64, serde_json::Value) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let m = &v["modes"][0];
    (
        m["freq_hz"].as_f64().unwrap(),
        m["damping_ratio"].as_f64().unwrap(),
        v,
    )
}

/// A folder of frames: `track` writes the CSV (the tip, the clamp, each
/// marker) and a figure; `identify FOLDER` gives the shot's mode 1.
#[test]
fn a_folder_of_frames_is_tracked_and_identified() {
    let frames = filmed();
    let dir = &frames.dir;
    let csv = temp_file("track-folder", "track.csv");
    let png = temp_file("track-folder", "track.png");
    let svg = temp_file("track-folder", "track.svg");
    let d = dir.to_str().unwrap();
    let out = beamlab(&[
        "track",
        d,
        "--scale",
        "0.5",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("marker 2 is the clamp's"), "{text}");
    let written = std::fs::read_to_string(&csv).unwrap();
    let header = written.lines().find(|l| !l.starts_with('#')).unwrap();
    assert_eq!(
        header,
        "t [s],tip_deflection [mm],clamp [mm],p1_x [mm],p1_y [mm],p1_conf,p2_x [mm],p2_y [mm],p2_conf"
    );
    assert_eq!(written.lines().filter(|l| !l.starts_with('#')).count(), 961);
    let img = image::open(&png).expect("a PNG figure").to_rgb8();
    assert!(
        img.width() >= 900 && img.height() > 600,
        "{:?}",
        img.dimensions()
    );
    let out = beamlab(&["track", d, "--plot", svg.to_str().unwrap()]);
    assert!(out.status.success());
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(
        s.contains("data:image/png;base64,") && s.matches("<svg").count() == 2,
        "the frame over the curves"
    );

    let (f, z, v) = mode1(&beamlab(&["identify", d, "--json", "--scale", "0.5"]));
    let (f0, z0) = (shot().modes[0].0, shot().modes[0].1);
    println!("folder: f1 {f} Hz (truth {f0}), ζ1 {z} (truth {z0})");
    assert!(
        (f / f0 - 1.0).abs() < 0.005 && (z / z0 - 1.0).abs() < 0.2,
        "{f} {z}"
    );
    assert_eq!(v["track"]["markers"].as_array().unwrap().len(), 2);
    assert_eq!(v["read"]["units"], "mm (the header)");
    let _ = std::fs::remove_dir_all(csv.parent().unwrap());
}

/// An H.264 clip playing at 30 fps, filmed at 240: the capture rate comes
/// from the metadata and mode 1 from the video; without the tag the rate
/// is asked for, and `--fps` gives it.
#[test]
fn a_slow_motion_clip_is_timed_by_its_capture_rate() {
    if !have_ffmpeg() {
        return;
    }
    let frames = filmed();
    let dir = &frames.dir;
    let tagged = temp_file("track-video", "slowmo.mp4");
    let plain = temp_file("track-video", "plain.mp4");
    encode(dir, &tagged, Some(240.0));
    strip_tags(&tagged, &plain);
    let (f, z, v) = mode1(&beamlab(&["identify", tagged.to_str().unwrap(), "--json"]));
    let (f0, z0) = (shot().modes[0].0, shot().modes[0].1);
    println!("H.264 8× slow motion: f1 {f} Hz (truth {f0}), ζ1 {z} (truth {z0})");
    assert!(
        (f / f0 - 1.0).abs() < 0.005 && (z / z0 - 1.0).abs() < 0.2,
        "{f} {z}"
    );
    assert_eq!(v["track"]["video"]["fps"], 240.0);
    assert!(
        v["track"]["video"]["timing"]
            .as_str()
            .unwrap()
            .contains("com.android.capture.fps")
    );

    let out = beamlab(&["identify", plain.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("plays at 30 fps") && err.contains("240 fps") && err.contains("--fps FPS"),
        "{err}"
    );
    let (f, _, _) = mode1(&beamlab(&[
        "identify",
        plain.to_str().unwrap(),
        "--fps",
        "240",
        "--json",
    ]));
    assert!((f / f0 - 1.0).abs() < 0.005, "{f}");

    // a file ffmpeg cannot read, and no ffmpeg at all
    let junk = temp_file("track-video", "junk.mp4");
    std::fs::write(&junk, b"not a video at all").unwrap();
    let out = beamlab(&["track", junk.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("ffmpeg cannot read it"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = Command::new(env!("CARGO_BIN_EXE_beamlab"))
        .args(["track", tagged.to_str().unwrap(), "--json"])
        .env("PATH", "")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("apt install ffmpeg"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(tagged.parent().unwrap());
}

/// Bad input exits 2 with what to change, and writes nothing.
#[test]
fn bad_track_input_exits_2_and_says_why() {
    let empty = temp_file("track-bad", "empty");
    std::fs::create_dir_all(&empty).unwrap();
    let csv = temp_file("track-bad", "out.csv");
    let e = empty.to_str().unwrap();
    let c = csv.to_str().unwrap();
    let cases: [(Vec<&str>, &str); 6] = [
        (vec!["track", e, "--csv", c], "no PNG or JPEG frames"),
        (vec!["track", e], "nothing to write"),
        (
            vec!["track", e, "--roi", "1,2,3", "--csv", c],
            "--roi 1,2,3: expected X,Y,W,H",
        ),
        (
            vec!["track", e, "--marker", "purple", "--csv", c],
            "--marker purple: expected",
        ),
        (
            vec!["track", e, "--calibrate", "0,0,0,0,10", "--csv", c],
            "--calibrate",
        ),
        (vec!["track", "no/such/clip.mp4", "--csv", c], "cannot read"),
    ];
    for (args, says) in cases {
        let out = beamlab(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!csv.exists(), "{args:?} wrote nothing");
    }
    // a wall with no marker on it: where it looked, and --roi
    let wall = temp_file("track-bad", "wall");
    let mut s = Shot::clean();
    s.dots.clear();
    s.film(&wall, 3, &[], None);
    let out = beamlab(&[
        "track",
        wall.to_str().unwrap(),
        "--roi",
        "10,10,200,100",
        "--csv",
        c,
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("the region 200×100 px at (10, 10)") && err.contains("--roi X,Y,W,H"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(empty.parent().unwrap());
}
