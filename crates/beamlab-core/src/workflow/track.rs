//! Track a clip, as one use case: what to track and how, from the words a
//! caller gives (a marker kind, a region `X,Y,W,H`, a scale or two points
//! and the length between them, the clamp's marker, points picked in the
//! first frame), each checked here with what is allowed. `beamlab track`,
//! `beamlab identify VIDEO` and the Python package's `track` read their
//! options through here, then follow the frames with `track::track_path`.

use super::BadSetting;
use crate::track::{HubChoice, MarkerSpec, Roi, Scale, TrackOptions};

/// What a caller says of the tracking, as words and numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Words {
    /// How many markers to keep (all found, up to 8, without it).
    pub points: Option<usize>,
    /// The region to look in: `X,Y,W,H` in pixels.
    pub roi: Option<String>,
    /// What the markers are (`MarkerSpec::NAMES`).
    pub marker: String,
    /// Points picked in the first frame, each `X,Y` in pixels.
    pub pick: Vec<String>,
    /// The scale (mm per pixel).
    pub scale_mm_per_px: Option<f64>,
    /// A calibration instead: `X1,Y1,X2,Y2,MM`.
    pub calibrate: Option<String>,
    /// The capture rate (frames per second), where the clip does not say
    /// it truly (a slow-motion clip played back at 30).
    pub fps: Option<f64>,
    /// Which marker is the clamp's: `auto`, `none` or its number.
    pub hub: String,
}

impl Default for Words {
    /// Every marker found, anywhere, of any kind, in pixels, the clamp
    /// found by itself.
    fn default() -> Self {
        Self {
            points: None,
            roi: None,
            marker: "auto".into(),
            pick: Vec::new(),
            scale_mm_per_px: None,
            calibrate: None,
            fps: None,
            hub: "auto".into(),
        }
    }
}

/// A point `X,Y` in pixels, both finite and not negative.
fn point(s: &str) -> Option<(f64, f64)> {
    let (x, y) = s.split_once(',')?;
    let p = (x.trim().parse::<f64>().ok()?, y.trim().parse::<f64>().ok()?);
    (p.0.is_finite() && p.1.is_finite() && p.0 >= 0.0 && p.1 >= 0.0).then_some(p)
}

/// The tracker's options the words give, each checked.
pub fn options(w: &Words) -> Result<TrackOptions, BadSetting> {
    let marker = MarkerSpec::parse(&w.marker).ok_or_else(|| {
        BadSetting::new(
            "marker",
            &w.marker,
            &format!("expected {}", MarkerSpec::NAMES),
        )
    })?;
    let roi = w
        .roi
        .as_deref()
        .map(|r| {
            Roi::parse(r).ok_or_else(|| {
                BadSetting::new(
                    "roi",
                    r,
                    "expected X,Y,W,H in pixels (whole numbers, W and H above 0)",
                )
            })
        })
        .transpose()?;
    let scale = match (w.scale_mm_per_px, w.calibrate.as_deref()) {
        (Some(s), _) if !(s.is_finite() && s > 0.0) => {
            return Err(BadSetting::new(
                "scale",
                s,
                "expected millimetres per pixel, above 0",
            ));
        }
        (Some(s), _) => Scale::MmPerPx(s),
        (None, Some(c)) => Scale::calibrate(c).ok_or_else(|| {
            BadSetting::new(
                "calibrate",
                c,
                "expected X1,Y1,X2,Y2,MM: two points at least 1 px apart and the length between them in mm, above 0",
            )
        })?,
        (None, None) => Scale::Pixels,
    };
    let hub = HubChoice::parse(&w.hub).ok_or_else(|| {
        BadSetting::new(
            "hub",
            &w.hub,
            "expected auto, none or a marker's number (1, 2, …)",
        )
    })?;
    if w.points == Some(0) {
        return Err(BadSetting::new("points", 0, "expected 1 or more"));
    }
    let at = w
        .pick
        .iter()
        .map(|p| point(p).ok_or_else(|| BadSetting::new("pick", p, "expected X,Y in pixels")))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(TrackOptions {
        points: w.points,
        roi,
        marker,
        scale,
        fps: w.fps,
        hub,
        at,
    })
}
