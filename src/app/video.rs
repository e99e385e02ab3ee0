//! The Identify panel's video: a clip (or a folder of frames) opened to
//! its first frame with the markers found by themselves, tracked on a
//! thread of its own with the progress the panel shows, and its track
//! identified as `beamlab identify VIDEO` identifies it.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError};

use crate::setting::SaidAs;
use crate::track::detect::{MarkerSpec, detect};
use crate::track::{Scale, Track, TrackOptions, first_frame, track_path};
use crate::ui::IdentOutcome;
use crate::ui::video_setup::{FrameTexture, VideoSetup};
use crate::workflow::identify::Measured;

/// A capture rate the panel starts from when the clip does not say one
/// (a phone's slow motion).
const ASSUMED_FPS: f64 = 240.0;

/// Opens `path`'s first frame for the panel: its texture, the markers
/// detection finds, the rate and where it comes from, and the calibration
/// the clip gives: the line between the two markers found farthest apart
/// (the clamp's and the tip's), taken as `marker_span_mm` apart (the
/// sandbox gives its scene's beam length) until the user types the length
/// measured between them or draws another.
pub fn open_video(
    ctx: &egui::Context,
    path: &Path,
    marker_span_mm: f64,
) -> Result<VideoSetup, String> {
    let (frame, info, rate_note) = first_frame(path, None).map_err(|e| e.to_string())?;
    let image = egui::ColorImage::from_rgb([frame.width, frame.height], &frame.to_rgb8());
    let texture = ctx.load_texture(
        format!("first frame of {}", path.display()),
        image,
        egui::TextureOptions::LINEAR,
    );
    let found: Vec<((f64, f64), String)> = detect(&frame, frame.whole(), MarkerSpec::Auto, None)
        .map(|m| {
            m.iter()
                .map(|(model, p)| (*p, model.kind.name().to_string()))
                .collect()
        })
        .unwrap_or_default();
    let calibration = farthest_apart(&found);
    let frames = info
        .frames
        .map_or(String::new(), |n| format!(", {n} frames"));
    Ok(VideoSetup {
        path: path.to_path_buf(),
        texture: FrameTexture(texture),
        size_px: (frame.width, frame.height),
        about: format!("{}, {}×{} px{frames}", info.format, info.width, info.height),
        found,
        picks: Vec::new(),
        calibrating: false,
        calibration,
        calibration_mm: marker_span_mm,
        calibration_from_markers: calibration.is_some(),
        enlarged: false,
        fps: if rate_note.is_some() {
            ASSUMED_FPS
        } else {
            info.fps
        },
        clip_fps: info.fps,
        timing: rate_note.clone().unwrap_or(info.timing),
        fps_needed: rate_note.is_some(),
        progress: None,
        error: None,
        image_rect: None,
    })
}

/// Two points of the frame (px).
type Segment = ((f64, f64), (f64, f64));

/// The two of `found` farthest apart, if there are two.
fn farthest_apart(found: &[((f64, f64), String)]) -> Option<Segment> {
    let mut best: Option<(f64, Segment)> = None;
    for (i, (a, _)) in found.iter().enumerate() {
        for (b, _) in &found[i + 1..] {
            let d = (a.0 - b.0).hypot(a.1 - b.1);
            if best.is_none_or(|(m, _)| d > m) {
                best = Some((d, (*a, *b)));
            }
        }
    }
    best.map(|(_, pair)| pair)
}

/// A clip being tracked on its own thread.
pub struct VideoJob {
    done: Arc<AtomicUsize>,
    total: Arc<AtomicUsize>,
    result: Receiver<Result<Track, String>>,
}

/// Starts tracking the clip `v` shows, with its picks, calibration and
/// rate; `repaint` wakes the window as frames are done.
pub fn start(v: &VideoSetup, repaint: Box<dyn Fn() + Send>) -> VideoJob {
    let opts = TrackOptions {
        at: v.picks.clone(),
        scale: match (v.calibration, v.mm_per_px()) {
            (Some((from, to)), Some(_)) => Scale::Calibrated {
                from,
                to,
                mm: v.calibration_mm,
            },
            _ => Scale::Pixels,
        },
        // the rate is the clip's own unless it is unknown or the user changed it
        fps: (v.fps_needed || v.fps != v.clip_fps).then_some(v.fps),
        ..TrackOptions::default()
    };
    let (done, total) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
    let (tx, rx) = std::sync::mpsc::channel();
    let path = v.path.clone();
    let (d, n) = (done.clone(), total.clone());
    std::thread::spawn(move || {
        let mut last = 0;
        let r = track_path(&path, &opts, &mut |k, of| {
            d.store(k, Ordering::Relaxed);
            n.store(of.unwrap_or(0), Ordering::Relaxed);
            // a repaint every 16 frames is smooth enough for a bar
            if k >= last + 16 {
                last = k;
                repaint();
            }
        });
        let _ = tx.send(r.map_err(|e| e.to_string()));
        repaint();
    });
    VideoJob {
        done,
        total,
        result: rx,
    }
}

impl VideoJob {
    /// Frames done, and of how many.
    pub fn progress(&self) -> (usize, Option<usize>) {
        let n = self.total.load(Ordering::Relaxed);
        (self.done.load(Ordering::Relaxed), (n > 0).then_some(n))
    }

    /// The track, once it is done (or why it failed).
    pub fn poll(&self) -> Option<Result<Track, String>> {
        match self.result.try_recv() {
            Ok(r) => Some(r),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Err("tracking stopped unexpectedly".into())),
        }
    }
}

/// The track identified, as the panel shows it: what tracking found and
/// what reading its record found (the clip named by its file name), then
/// the modes.
pub fn identify_track(mut track: Track) -> IdentOutcome {
    let name = Path::new(&track.source_name).file_name().map_or_else(
        || track.source_name.clone(),
        |n| n.to_string_lossy().into_owned(),
    );
    track.source_name = name.clone();
    match Measured::of_track(track, &Default::default(), &name) {
        Ok(m) => super::identify::identified(&m, format!("{name} (tracked)")),
        Err(e) => IdentOutcome {
            source: name,
            error: Some(e.said_as(&super::said::Controls)),
            ..Default::default()
        },
    }
}
