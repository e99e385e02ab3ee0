//! The Identify panel on a video: a folder of frames dropped on the window
//! (filmed by the independent camera, `camera.rs`) shows its first frame
//! with the markers found; tracking runs with its progress and identifies
//! the shot's mode 1, which goes to the shaper; a marker clicked on the
//! frame is tracked instead of those found, and a dragged calibration
//! length scales the track to mm.

use std::path::Path;
use std::sync::{Arc, Mutex, Weak};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

use crate::common::{Dropped, Frames, TestApp, drag, harness_sized, shared_frames};
use beamlab_testkit::camera::Shot;

/// The shot's frames (3 s at 240 fps), filmed once for the tests that run
/// together: they only read them.
fn filmed() -> Arc<Frames> {
    static SHOT: Mutex<Weak<Frames>> = Mutex::new(Weak::new());
    shared_frames(&SHOT, "ui-video", |dir| {
        Shot::with_clamp().film(dir, 720, &[], None);
    })
}

/// Opens `dir` by dropping it on a sandbox.
fn opened(dir: &Path) -> Harness<'static, TestApp> {
    // tall enough for the frame, the outcome and its button unscrolled
    let mut h = harness_sized("seed-zv-shaped.toml", egui::vec2(1280.0, 2600.0));
    h.run_steps(2);
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(dir.to_path_buf())));
    crate::common::opened(&mut h);
    h
}

/// Clicks "Track and identify" and waits for the outcome.
fn track(h: &mut Harness<'static, TestApp>) -> beamlab::ui::IdentOutcome {
    h.get_by_label("Track and identify").click();
    // the click's frame asks, the next one starts the thread
    h.run_steps(2);
    // the button gives way to the progress bar while the thread tracks
    let v = &video_step(h);
    assert!(v.progress.is_some(), "tracking shows its progress");
    h.state_mut().sandbox.features.video.finish();
    h.run_steps(2);
    h.state()
        .sandbox
        .features
        .video
        .panel
        .outcome
        .clone()
        .expect("an outcome")
}

/// The video panel's setup, as it is now.
fn video_step(h: &Harness<'static, TestApp>) -> beamlab::ui::video_setup::VideoSetup {
    h.state()
        .sandbox
        .features
        .video
        .panel
        .setup
        .clone()
        .expect("the video step")
}

#[test]
fn a_dropped_folder_of_frames_is_tracked_identified_and_used() {
    let frames = filmed();
    let dir = &frames.dir;
    let mut h = opened(dir);
    let v = video_step(&h);
    assert_eq!(v.size_px, (400, 300));
    assert_eq!(v.found.len(), 2, "both stickers found: {:?}", v.found);
    assert!(
        !v.fps_needed && (v.fps / 240.0 - 1.0).abs() < 1e-5,
        "{} {}",
        v.fps,
        v.timing
    );
    assert!(h.query_by_label_contains("2 marker(s) found").is_some());
    // the calibration from the clip: the line between the two stickers
    // found, taken as the scene's beam length apart until typed
    let ends = v.calibration.expect("a calibration from the markers");
    let (a, b) = (v.found[0].0, v.found[1].0);
    assert!(ends == (a, b) || ends == (b, a), "{ends:?} {:?}", v.found);
    let l_mm = 1e3 * h.state().scene().params.beam.length_m;
    assert!(v.calibration_from_markers && (v.calibration_mm - l_mm).abs() < 1e-9);
    assert!(
        h.query_by_label_contains("assumed: the markers found")
            .is_some(),
        "the panel says the length is assumed"
    );
    let o = track(&mut h);
    assert!(o.error.is_none(), "{:?}", o.error);
    let m = &o.modes[0];
    let (f0, z0) = (Shot::with_clamp().modes[0].0, Shot::with_clamp().modes[0].1);
    assert!(
        (m.freq_hz / f0 - 1.0).abs() < 0.005 && (m.damping_ratio / z0 - 1.0).abs() < 0.2,
        "{m:?}"
    );
    assert!(
        o.read.iter().any(|l| l.contains("marker 2 is the clamp's")),
        "{:?}",
        o.read
    );
    assert_eq!(o.y_label, "w (m)");
    assert!(
        o.read
            .iter()
            .any(|l| l.contains(&format!("mm/px ({l_mm:.0} mm between"))),
        "{:?}",
        o.read
    );
    assert!(o.poor.is_none(), "{:?}", o.poor);
    h.get_by_label("Use f1, ζ1 for the shaper").click();
    h.run_steps(3);
    assert!((crate::common::designed_mode(&h).0 - m.freq_hz).abs() < 1e-9);
}

#[test]
fn a_clicked_marker_and_a_dragged_length_are_what_is_tracked() {
    let frames = filmed();
    let dir = &frames.dir;
    let mut h = opened(dir);
    let v = video_step(&h);
    let rect = v.image_rect.expect("the frame is drawn");
    // click the tip's sticker only
    let tip = v
        .found
        .iter()
        .map(|f| f.0)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    drag(&mut h, &[v.to_screen(rect, tip)]);
    h.run_steps(1);
    let picks = &video_step(&h).picks.clone();
    assert_eq!(picks.len(), 1);
    assert!(
        (picks[0].0 - tip.0).abs() < 2.0 && (picks[0].1 - tip.1).abs() < 2.0,
        "{picks:?} {tip:?}"
    );
    // a known length: 200 px of the frame, called 50 mm
    h.get_by_label("Draw the calibration length").click();
    h.run_steps(1);
    let (a, b) = ((100.0, 40.0), (300.0, 40.0));
    let steps: Vec<egui::Pos2> = (0..=8)
        .map(|k| {
            let s = k as f64 / 8.0;
            v.to_screen(rect, (a.0 + s * (b.0 - a.0), a.1))
        })
        .collect();
    drag(&mut h, &steps);
    h.run_steps(1);
    let v = h
        .state_mut()
        .sandbox
        .features
        .video
        .panel
        .setup
        .as_mut()
        .unwrap();
    let ((x1, _), (x2, _)) = v.calibration.expect("a calibration drawn");
    assert!(((x2 - x1) - 200.0).abs() < 2.0, "{x1} {x2}");
    assert!(!v.calibration_from_markers, "a drawn line is not assumed");
    v.calibration_mm = 50.0;
    let o = track(&mut h);
    assert!(o.error.is_none(), "{:?}", o.error);
    assert!(
        o.read
            .iter()
            .any(|l| l.contains("marker 1: coloured sticker")),
        "{:?}",
        o.read
    );
    assert!(
        !o.read.iter().any(|l| l.contains("marker 2")),
        "only the pick: {:?}",
        o.read
    );
    assert!(
        o.read.iter().any(|l| l.contains("mm/px (50 mm between")),
        "{:?}",
        o.read
    );
    assert_eq!(o.y_label, "w (m)");
}

/// "enlarge" shows the first frame in a window of its own, as large as the
/// window holds, where a click picks the marker under it as on the preview.
#[test]
fn the_first_frame_enlarges_to_pick_on() {
    let frames = filmed();
    let dir = &frames.dir;
    let mut h = opened(dir);
    let preview = video_step(&h).image_rect.unwrap();
    h.get_by_label("enlarge the frame").click();
    // a window is invisible its first frame
    h.run_steps(3);
    assert!(
        h.query_by_label_contains("first frame, 400×300 px")
            .is_some()
    );
    let v = video_step(&h);
    let big = v.image_rect.unwrap();
    assert!(
        big.width() > 2.5 * preview.width()
            && (big.width() / big.height() - 4.0 / 3.0).abs() < 0.01,
        "{big:?} beside the preview's {preview:?}"
    );
    let tip = v.found[0].0;
    drag(&mut h, &[v.to_screen(big, tip)]);
    h.run_steps(1);
    let picks = video_step(&h).picks;
    assert!(
        picks.len() == 1 && (picks[0].0 - tip.0).abs() < 1.0 && (picks[0].1 - tip.1).abs() < 1.0,
        "{picks:?} for {tip:?}"
    );
}

/// The panel on a tracked folder, rendered through wgpu and compared with
/// tests/snapshots/video_panel.png (the tolerance of the other
/// panels' snapshots: the frame is the camera's, drawn the same each run).
#[test]
fn video_panel_snapshot() {
    use beamlab::ui::action::Action;
    use beamlab::ui::video_setup::{VideoPanel, video_panel_ui};
    let frames = filmed();
    let dir = &frames.dir;
    let mut h = Harness::builder()
        .with_size(egui::vec2(392.0, 1180.0))
        .wgpu()
        .build_ui_state(
            |ui, (s, out): &mut (VideoPanel, Vec<Action>)| video_panel_ui(ui, s, out),
            (VideoPanel::default(), Vec::new()),
        );
    // its markers taken as the seed beam's 450 mm apart, as the sandbox would
    let setup = beamlab::app::video::open_video(&h.ctx, dir, 450.0).expect("the folder opens");
    let opts = beamlab::track::TrackOptions::default();
    let track = beamlab::track::track_path(dir, &opts, &mut |_, _| {}).expect("tracked");
    let outcome = beamlab::app::video::identify_track(track);
    h.state_mut().0.setup = Some(setup);
    h.state_mut().0.outcome = Some(outcome);
    h.run();
    h.remove_cursor();
    h.run();
    let options = egui_kittest::SnapshotOptions::new()
        .threshold(0.6)
        .max_failed_pixels(8);
    h.snapshot_options("video_panel", &options);
}
