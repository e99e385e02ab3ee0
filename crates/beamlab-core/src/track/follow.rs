//! Running the frames: the markers found in the first frame, then each
//! measured in a window around where its last two positions put it. A
//! marker not found is a lost sample (no position, confidence 0), never an
//! invented one, and its window doubles each lost frame until it is found
//! again or covers the region.

use std::path::Path;

use super::detect::{Found, MarkerSpec, detect};
use super::error::TrackError;
use super::frame::Roi;
use super::marker::{MarkerKind, MarkerModel, measure};
use super::open::open_source;
use super::options::TrackOptions;
use super::result::{PointTrack, Track};
use super::source::FrameSource;

/// How far around a picked point a marker is looked for (px).
const PICK_RADIUS_PX: f64 = 40.0;

/// Tracks the clip or folder at `path`; `progress(done, total)` after each
/// frame.
pub fn track_path(
    path: &Path,
    opts: &TrackOptions,
    progress: &mut dyn FnMut(usize, Option<usize>),
) -> Result<Track, TrackError> {
    let mut source = open_source(path, opts.fps)?;
    let mut track = track_source(source.as_mut(), opts, progress)?;
    track.source_name = path.display().to_string();
    Ok(track)
}

/// The markers of the first frame: near each picked point, or all those
/// detection finds in the region.
fn first_markers(
    frame: &super::frame::Frame,
    roi: Roi,
    opts: &TrackOptions,
) -> Result<Vec<Found>, TrackError> {
    if opts.at.is_empty() {
        return detect(frame, roi, opts.marker, opts.points);
    }
    let mut out = Vec::new();
    for &(x, y) in &opts.at {
        let near = roi.around(x, y, PICK_RADIUS_PX).ok_or_else(|| {
            TrackError::Options(format!(
                "the point ({x:.0}, {y:.0}) px is outside the frame's region {}",
                roi.describe()
            ))
        })?;
        let mut found = detect(frame, near, opts.marker, None).map_err(|_| {
            TrackError::from(crate::setting::Refusal::new(
                format!("no marker found within {PICK_RADIUS_PX:.0} px of ({x:.0}, {y:.0}) px"),
                format!(
                    "pick the marker's centre, or say what it is ({})",
                    MarkerSpec::NAMES
                ),
                &[super::error::ASK_MARKER],
            ))
        })?;
        let d2 = |p: &(f64, f64)| (p.0 - x).powi(2) + (p.1 - y).powi(2);
        found.sort_by(|a, b| d2(&a.1).total_cmp(&d2(&b.1)));
        out.push(found.swap_remove(0));
    }
    Ok(out)
}

/// Tracks every frame of `source`.
pub fn track_source(
    source: &mut dyn FrameSource,
    opts: &TrackOptions,
    progress: &mut dyn FnMut(usize, Option<usize>),
) -> Result<Track, TrackError> {
    let info = source.info().clone();
    let roi = match opts.roi {
        None => Roi {
            x: 0,
            y: 0,
            w: info.width,
            h: info.height,
        },
        Some(r) => r.clip(info.width, info.height).ok_or_else(|| {
            TrackError::from(crate::setting::BadSetting::new(
                "roi",
                r.describe(),
                &format!("outside the {}×{} px frame", info.width, info.height),
            ))
        })?,
    };
    let first = match source.next_frame() {
        Some(f) => f?,
        None => return Err(TrackError::Source("the clip holds no frame".into())),
    };
    let markers = first_markers(&first.1, roi, opts)?;
    let mut points: Vec<PointTrack> = markers
        .iter()
        .map(|(m, _)| PointTrack::new(m.clone()))
        .collect();
    let mut state: Vec<Follow> = markers.iter().map(|(m, p)| Follow::new(m, *p)).collect();
    let (mut t_s, mut brightness) = (Vec::new(), Vec::new());
    let mut scratch = super::marker::Scratch::default();
    let frame0 = first.1.clone();
    let mut next = Some(Ok(first));
    let mut done = 0usize;
    while let Some(item) = next {
        let (t, frame) = item?;
        t_s.push(t);
        brightness.push(frame.mean_luma(roi));
        for (p, s) in points.iter_mut().zip(&mut state) {
            let found = measure(
                &frame,
                roi,
                &p.model,
                s.predicted(),
                s.half_px(),
                &mut scratch,
            );
            s.update(found.map(|f| (f.x_px, f.y_px)));
            p.push(found);
        }
        done += 1;
        progress(done, info.frames);
        source.recycle(frame);
        next = source.next_frame();
    }
    Track::new(info, roi, frame0, t_s, points, brightness, opts)
}

/// One marker's motion state: its last positions and how long it has
/// been lost.
struct Follow {
    last: (f64, f64),
    before: Option<(f64, f64)>,
    lost: u32,
    base_half_px: f64,
}

impl Follow {
    fn new(m: &MarkerModel, at: (f64, f64)) -> Self {
        let base = match m.kind {
            MarkerKind::Tip => (3.0 * m.radius_px + 4.0).max(16.0),
            _ => 3.0 * m.radius_px + 4.0,
        };
        Self {
            last: at,
            before: None,
            lost: 0,
            base_half_px: base,
        }
    }

    /// Where the marker should be: the last position plus the last step.
    fn predicted(&self) -> (f64, f64) {
        match (self.before, self.lost) {
            (Some(b), 0) => (2.0 * self.last.0 - b.0, 2.0 * self.last.1 - b.1),
            _ => self.last,
        }
    }

    /// The search window's half-width: the marker's size and its last
    /// step, doubled for each frame it was lost.
    fn half_px(&self) -> f64 {
        let step = self
            .before
            .map_or(0.0, |b| (self.last.0 - b.0).hypot(self.last.1 - b.1));
        (self.base_half_px + 2.0 * step) * 2f64.powi(self.lost.min(12) as i32)
    }

    fn update(&mut self, found: Option<(f64, f64)>) {
        match found {
            Some(p) => {
                self.before = (self.lost == 0).then_some(self.last);
                self.last = p;
                self.lost = 0;
            }
            None => self.lost += 1,
        }
    }
}
