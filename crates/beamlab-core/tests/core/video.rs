//! Tracking markers in frames filmed by the independent camera of
//! `camera.rs` (closed-form motion, supersampled drawing, the faults of a
//! phone's camera): sub-pixel accuracy on clean frames, the modes of a
//! phone's clip, the tip of a dark beam, and each bad input's error.

use std::path::PathBuf;

use beamlab_core::ident::analysis::{IdentifyOptions, OutputKind, identify};
use beamlab_core::ident::frf::InputKind;
use beamlab_core::ident::open::OpenOptions;
use beamlab_core::setting::{Keywords, SaidAs};
use beamlab_core::track::{TrackError, TrackOptions, chain, track_path};

use beamlab_testkit::camera::{Beam, Shot};

/// A fresh folder for one test's frames.
fn folder(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("beamlab-video-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The modes identified from a track (free decay, two modes asked).
fn modes_of(track: &beamlab_core::track::Track) -> Vec<(f64, f64)> {
    let rec = chain::opened(track, &OpenOptions::default()).expect("the track reads as a record");
    let opts = IdentifyOptions {
        modes: 2,
        band_hz: None,
        input_kind: InputKind::Position,
        output_kind: OutputKind::Deflection,
    };
    let id = identify(
        &rec.t_s,
        rec.input.as_deref(),
        &rec.output,
        rec.rate_hz,
        &opts,
    )
    .expect("the track identifies");
    let found: Vec<(f64, f64)> = id
        .modes
        .iter()
        .map(|m| (m.freq_hz, m.damping_ratio))
        .collect();
    println!("{}: modes (f Hz, ζ) {found:?}", track.source_name);
    found
}

/// Asserts the identified modes equal the shot's: f within 0.5 %, ζ within
/// 20 %.
fn assert_modes(found: &[(f64, f64)], shot: &Shot) {
    assert_eq!(found.len(), shot.modes.len(), "modes found: {found:?}");
    for (&(f, z), &(f0, z0, _, _)) in found.iter().zip(&shot.modes) {
        assert!((f / f0 - 1.0).abs() < 0.005, "f {f} Hz against {f0} Hz");
        assert!((z / z0 - 1.0).abs() < 0.2, "ζ {z} against {z0}");
    }
}

/// Clean frames (no noise, blur or compression): the track is within
/// 0.2 px RMS of the true centre, every sample found with full confidence.
#[test]
fn a_clean_clip_is_tracked_to_a_fraction_of_a_pixel() {
    let shot = Shot::clean();
    let dir = folder("clean");
    let times = shot.film(&dir, 240, &[], None);
    let track = track_path(&dir, &TrackOptions::default(), &mut |_, _| {}).expect("tracked");
    assert_eq!(track.points.len(), 1);
    let p = &track.points[0];
    let mut sq = 0.0;
    for (i, t) in times.iter().enumerate() {
        let (x, y) = shot.centre(0, *t);
        sq += (p.x_px[i] - x).powi(2) + (p.y_px[i] - y).powi(2);
        assert!(
            p.confidence[i] > 0.9,
            "frame {i}: confidence {}",
            p.confidence[i]
        );
    }
    let rms = (sq / times.len() as f64).sqrt();
    println!(
        "clean track: RMS error {rms:.4} px over {} frames",
        times.len()
    );
    assert!(rms < 0.2, "RMS error {rms} px");
    // the names give each time to 1 µs
    let rate = track.info.fps;
    assert!(
        (rate / 240.0 - 1.0).abs() < 1e-5,
        "timed from the names: {rate} fps"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A phone's clip: JPEG, noise, blur, rolling shutter, perspective, a
/// swaying camera (a sticker on the clamp), 100 Hz flicker and two frames
/// dropped. Both modes come out (f within 0.5 %, ζ within 20 %), the clamp
/// is found and its sway subtracted, the flicker and the dropped frames are
/// said.
#[test]
fn a_phone_clip_identifies_to_the_modes_it_was_filmed_with() {
    let mut shot = Shot::with_clamp();
    shot.seed = 11;
    (shot.curve, shot.exposure_s, shot.readout_s) = (0.002, 1.0 / 960.0, 0.003);
    (shot.sway_px, shot.flicker, shot.noise) = (1.5, 0.03, 4.0);
    let dir = folder("phone");
    shot.film(&dir, 960, &[300, 301], Some(80));
    let track = track_path(&dir, &TrackOptions::default(), &mut |_, _| {}).expect("tracked");
    let report = track.lines().join("\n");
    println!("{report}");
    assert_eq!(track.points.len(), 2, "{report}");
    assert_eq!(
        track.hub,
        Some(1),
        "the clamp's sticker is marker 2: {report}"
    );
    assert!(!track.hub_is_input, "sway is not a hub motion: {report}");
    assert!(report.contains("2 frames dropped"), "{report}");
    let flicker = track.flicker.as_ref().expect("the flicker is found");
    assert_eq!(flicker.freq_hz, 100.0, "{report}");
    assert_modes(&modes_of(&track), &shot);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The tip of a thin dark ruler against a light wall, no marker on it:
/// the tip is found and the modes come out of it.
#[test]
fn the_tip_of_a_dark_beam_is_tracked() {
    let mut shot = Shot::clean();
    shot.dots.clear();
    shot.beam = Some(Beam {
        root: (0.0, 150.0),
        length: 300.0,
        width: 7.0,
    });
    // the tip moves across the beam (y) here: x in `modes` is the tip's
    // motion, drawn by `beam_y` across the frame's rows
    shot.noise = 2.0;
    let dir = folder("tip");
    shot.film(&dir, 960, &[], None);
    let track = track_path(&dir, &TrackOptions::default(), &mut |_, _| {}).expect("tracked");
    let report = track.lines().join("\n");
    println!("{report}");
    assert_eq!(track.points.len(), 1, "{report}");
    assert!(report.contains("beam tip"), "{report}");
    assert!(
        track.direction[1].abs() > 0.99,
        "moves across the frame's rows: {report}"
    );
    assert_modes(&modes_of(&track), &shot);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bad frames get errors that say what to change: an empty folder, no
/// time, frames of different sizes, and a blank wall with no marker.
#[test]
fn bad_frames_are_refused_with_what_to_change() {
    let none = |dir: &PathBuf, opts: &TrackOptions| {
        track_path(dir, opts, &mut |_, _| {}).expect_err("refused")
    };
    let empty = folder("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let e = none(&empty, &TrackOptions::default());
    assert!(
        matches!(e, TrackError::Source(_)) && e.to_string().contains("no PNG or JPEG"),
        "{e}"
    );

    let shot = Shot::clean();
    let untimed = folder("untimed");
    std::fs::create_dir_all(&untimed).unwrap();
    for k in 0..3u64 {
        let img = image::RgbImage::from_raw(400, 300, shot.frame(k, 0.0)).unwrap();
        img.save(untimed.join(format!("img{k}.png"))).unwrap();
    }
    let e = none(&untimed, &TrackOptions::default());
    // the refusal asks for the capture rate as data, for each front end to name
    assert!(
        matches!(&e, TrackError::Refused(r) if r.asks.iter().any(|a| a.setting == "fps")),
        "{e}"
    );
    assert!(e.said_as(&Keywords).ends_with(": fps=FPS"), "{e}");
    let sized = TrackOptions {
        fps: Some(240.0),
        ..TrackOptions::default()
    };
    image::RgbImage::new(200, 100)
        .save(untimed.join("img3.png"))
        .unwrap();
    let e = none(&untimed, &sized);
    assert!(
        e.to_string().contains("img3.png") && e.to_string().contains("same size"),
        "{e}"
    );

    let blank = folder("blank");
    std::fs::create_dir_all(&blank).unwrap();
    let mut wall = Shot::clean();
    wall.dots.clear();
    for k in 0..3u64 {
        let img = image::RgbImage::from_raw(400, 300, wall.frame(k, 0.0)).unwrap();
        img.save(blank.join(format!("f{k}.png"))).unwrap();
    }
    let e = none(&blank, &sized);
    assert!(
        matches!(&e, TrackError::Refused(r) if r.asks.iter().any(|a| a.setting == "roi")),
        "{e}"
    );
    assert!(
        e.to_string().contains("whole 400×300 px frame")
            && e.said_as(&Keywords).contains("roi=X,Y,W,H"),
        "{e}"
    );
    for d in [empty, untimed, blank] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// A hub that moves (a gantry, 60 px): named with `--hub`, it is the
/// record's hub column, and the tip's deflection is its motion against the
/// hub (within 0.2 px RMS of the truth on clean frames). Frames in which
/// the stickers are hidden are lost, left empty, never invented.
#[test]
fn a_moving_hub_is_subtracted_and_hidden_frames_are_left_empty() {
    let mut shot = Shot::with_clamp();
    shot.hub_move_px = 60.0;
    let dir = folder("hub");
    let times = shot.film(&dir, 480, &[], None);
    // a hand in front of the lens for five frames: the wall alone
    let mut wall = shot.clone();
    wall.dots.clear();
    for k in 200..205u64 {
        let t = times[k as usize];
        let img = image::RgbImage::from_raw(400, 300, wall.frame(k, t)).unwrap();
        img.save(dir.join(format!("frame_{k:05}_{:.3}ms.png", 1e3 * t)))
            .unwrap();
    }
    let opts = TrackOptions {
        hub: beamlab_core::track::HubChoice::Point(2),
        ..TrackOptions::default()
    };
    let track = track_path(&dir, &opts, &mut |_, _| {}).expect("tracked");
    let report = track.lines().join("\n");
    println!("{report}");
    assert!(track.hub_is_input, "{report}");
    assert!(report.contains("lost in 5 frames (left empty)"), "{report}");
    let csv = track.to_csv();
    let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
    assert!(
        header.starts_with("t [s],tip_deflection [px],hub [px],"),
        "{header}"
    );
    let row = csv
        .lines()
        .filter(|l| !l.starts_with('#'))
        .nth(1 + 202)
        .unwrap();
    assert!(
        row.split(',').nth(1) == Some(""),
        "a lost sample is an empty cell: {row}"
    );
    // the deflection is the tip against the hub: the closed form's, about
    // its median (the track's zero)
    let truth: Vec<f64> = times.iter().map(|t| shot.tip(*t)).collect();
    let found: Vec<(f64, f64)> = track
        .deflection
        .iter()
        .zip(&truth)
        .filter(|(d, _)| d.is_finite())
        .map(|(d, t)| (*d, *t))
        .collect();
    let offset = found.iter().map(|(d, t)| d - t).sum::<f64>() / found.len() as f64;
    let rms = (found
        .iter()
        .map(|(d, t)| (d - t - offset).powi(2))
        .sum::<f64>()
        / found.len() as f64)
        .sqrt();
    println!(
        "moving hub: deflection RMS error {rms:.4} px over {} frames",
        found.len()
    );
    assert_eq!(found.len(), 475);
    assert!(rms < 0.2, "{rms} px");
    let _ = std::fs::remove_dir_all(&dir);
}
