//! A finished track: each marker's path in pixels, and what it means for
//! the beam. The clamp's marker (`--hub`, or found: the marker at an end of
//! the line of markers that moves less than 3 % of the most moving one, or
//! less than 30 % out of step with the beam, as a camera's sway does) is
//! the hub: its motion is subtracted from the others' (a camera that is
//! not perfectly still), and where it moves more than camera shake it is
//! the record's hub column. The tip is the marker that moves most against
//! the hub; its path, a line or a slight curve in the image (perspective),
//! is projected on its principal direction: the deflection. Pixels become
//! mm by `--scale` or `--calibrate`; without them the record is in pixels.

use super::error::TrackError;
use super::flicker::flicker;
use super::frame::{Frame, Roi};
use super::marker::{MarkerModel, Sample};
use super::options::{HubChoice, Scale, TrackOptions};
use super::source::SourceInfo;
use crate::ident::lines::Line;

/// One marker's path.
#[derive(Debug, Clone, PartialEq)]
pub struct PointTrack {
    /// The marker as the first frame showed it.
    pub model: MarkerModel,
    /// Position x (px, image axes), `NaN` where lost.
    pub x_px: Vec<f64>,
    /// Position y (px, image axes, down), `NaN` where lost.
    pub y_px: Vec<f64>,
    /// Confidence 0–1 (0 where lost).
    pub confidence: Vec<f64>,
}

impl PointTrack {
    pub(super) fn new(model: MarkerModel) -> Self {
        Self {
            model,
            x_px: Vec::new(),
            y_px: Vec::new(),
            confidence: Vec::new(),
        }
    }

    pub(super) fn push(&mut self, s: Option<Sample>) {
        let (x, y, c) = s.map_or((f64::NAN, f64::NAN, 0.0), |s| {
            (s.x_px, s.y_px, s.confidence)
        });
        self.x_px.push(x);
        self.y_px.push(y);
        self.confidence.push(c);
    }

    /// Frames in which the marker was lost.
    pub fn lost(&self) -> usize {
        self.x_px.iter().filter(|v| v.is_nan()).count()
    }

    /// The first position found (px).
    pub fn start_px(&self) -> (f64, f64) {
        self.x_px
            .iter()
            .zip(&self.y_px)
            .find(|(x, _)| !x.is_nan())
            .map_or((f64::NAN, f64::NAN), |(x, y)| (*x, *y))
    }
}

/// A tracked clip and the record it makes.
#[derive(Debug, Clone)]
pub struct Track {
    /// The clip or folder.
    pub source_name: String,
    /// What the source is.
    pub info: SourceInfo,
    /// The region tracked (px).
    pub roi: Roi,
    /// The first frame (for the figure and the sandbox).
    pub first_frame: Frame,
    /// Each frame's time (s).
    pub t_s: Vec<f64>,
    /// Each marker's path.
    pub points: Vec<PointTrack>,
    /// Pixels to mm.
    pub scale: Scale,
    /// The clamp's marker (index), if one.
    pub hub: Option<usize>,
    /// The hub in words.
    pub hub_said: String,
    /// The hub moves more than camera shake: its column is the record's
    /// hub.
    pub hub_is_input: bool,
    /// The tip's marker (index).
    pub tip: usize,
    /// The tip's principal direction (unit, x right and y up).
    pub direction: [f64; 2],
    /// The tip's deflection along it (mm or px), `NaN` where lost.
    pub deflection: Vec<f64>,
    /// The clamp's motion along it (mm or px), if there is a clamp marker.
    pub hub_motion: Option<Vec<f64>>,
    /// Lighting flicker, as a line.
    pub flicker: Option<Line>,
}

/// The clamp moves less than this share of the most moving marker: a
/// point on the beam 15 % of its length from the clamp moves about 3 %
/// of the tip (the first mode's shape), a tripod's shake well under 1 %.
const HUB_STILL: f64 = 0.03;

/// A marker moving less than this share of the most moving one is still
/// the clamp's if its motion is not the beam's ([`SWAY_CORRELATION`]): a
/// camera's sway is slow and unlike the ringing.
const HUB_SWAY: f64 = 0.3;

/// Below this correlation with the beam's motion against it, a marker's
/// motion is the camera's, not the beam's (a point on the beam moves in
/// step with the tip: a correlation near 1).
const SWAY_CORRELATION: f64 = 0.3;

/// The correlation of `end`'s motion with `other`'s motion against it,
/// along the latter's principal direction.
fn sway_correlation(end: &[[f64; 2]], other: &[[f64; 2]]) -> f64 {
    let rel: Vec<[f64; 2]> = other
        .iter()
        .zip(end)
        .map(|(o, e)| [o[0] - e[0], o[1] - e[1]])
        .collect();
    let u = principal(&rel);
    let pairs: Vec<(f64, f64)> = rel
        .iter()
        .zip(end)
        .map(|(r, e)| (r[0] * u[0] + r[1] * u[1], e[0] * u[0] + e[1] * u[1]))
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    let n = pairs.len().max(1) as f64;
    let (ma, mb) = pairs
        .iter()
        .fold((0.0, 0.0), |s, p| (s.0 + p.0 / n, s.1 + p.1 / n));
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (a, b) in &pairs {
        sab += (a - ma) * (b - mb);
        saa += (a - ma).powi(2);
        sbb += (b - mb).powi(2);
    }
    sab / (saa * sbb).sqrt().max(1e-300)
}

/// A point in the record's axes (x right, y up, px) from image axes.
fn up(x: f64, y: f64, height: usize) -> [f64; 2] {
    [x, height as f64 - y]
}

/// The RMS distance of a path from its mean (px), over the samples found.
fn motion_rms(p: &[[f64; 2]]) -> f64 {
    let ok: Vec<&[f64; 2]> = p.iter().filter(|q| !q[0].is_nan()).collect();
    let n = ok.len().max(1) as f64;
    let m = ok
        .iter()
        .fold([0.0, 0.0], |a, q| [a[0] + q[0] / n, a[1] + q[1] / n]);
    (ok.iter()
        .map(|q| (q[0] - m[0]).powi(2) + (q[1] - m[1]).powi(2))
        .sum::<f64>()
        / n)
        .sqrt()
}

/// The median of the finite values of `v`.
fn median(v: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = v.filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, f64::total_cmp).1
}

/// The unit principal direction of a path (its largest spread), signed so
/// that its larger component is positive.
fn principal(p: &[[f64; 2]]) -> [f64; 2] {
    let ok: Vec<&[f64; 2]> = p.iter().filter(|q| !q[0].is_nan()).collect();
    let n = ok.len().max(1) as f64;
    let m = ok
        .iter()
        .fold([0.0, 0.0], |a, q| [a[0] + q[0] / n, a[1] + q[1] / n]);
    let (mut a, mut c, mut d) = (0.0, 0.0, 0.0);
    for q in &ok {
        let (dx, dy) = (q[0] - m[0], q[1] - m[1]);
        a += dx * dx;
        c += dy * dy;
        d += dx * dy;
    }
    let angle = 0.5 * (2.0 * d).atan2(a - c);
    let u = [angle.cos(), angle.sin()];
    if u[0].abs() >= u[1].abs() && u[0] < 0.0 || u[1].abs() > u[0].abs() && u[1] < 0.0 {
        [-u[0], -u[1]]
    } else {
        u
    }
}

/// The clamp's marker: the one `choice` names, or (`Auto`) the marker at
/// an end of the line that moves less than [`HUB_STILL`] of the most
/// moving, or less than [`HUB_SWAY`] of it and out of step with the beam.
fn choose_hub(paths: &[Vec<[f64; 2]>], choice: HubChoice) -> Result<Option<usize>, TrackError> {
    let n = paths.len();
    match choice {
        HubChoice::None => Ok(None),
        HubChoice::Point(k) if k > n => Err(crate::setting::BadSetting::new(
            "hub",
            k,
            &format!(
                "only {n} marker{} found",
                if n == 1 { " was" } else { "s were" }
            ),
        )
        .into()),
        HubChoice::Point(_) if n < 2 => Err(crate::setting::BadSetting::said(
            "hub",
            " needs a second marker on the beam: only one was found",
        )
        .into()),
        HubChoice::Point(k) => Ok(Some(k - 1)),
        HubChoice::Auto if n < 2 => Ok(None),
        HubChoice::Auto => {
            let rms: Vec<f64> = paths.iter().map(|p| motion_rms(p)).collect();
            let most = rms.iter().cloned().fold(0.0, f64::max);
            let end = if rms[0] <= rms[n - 1] { 0 } else { n - 1 };
            let other = if end == 0 { n - 1 } else { 0 };
            let still = rms[end] < HUB_STILL * most;
            let swaying = rms[end] < HUB_SWAY * most
                && sway_correlation(&paths[end], &paths[other]).abs() < SWAY_CORRELATION;
            Ok((still || swaying).then_some(end))
        }
    }
}

impl Track {
    /// The record of the markers' paths: hub, tip, direction, deflection.
    pub(super) fn new(
        info: SourceInfo,
        roi: Roi,
        first_frame: Frame,
        t_s: Vec<f64>,
        points: Vec<PointTrack>,
        brightness: Vec<f64>,
        opts: &TrackOptions,
    ) -> Result<Self, TrackError> {
        let h = info.height;
        let paths: Vec<Vec<[f64; 2]>> = points
            .iter()
            .map(|p| {
                p.x_px
                    .iter()
                    .zip(&p.y_px)
                    .map(|(x, y)| up(*x, *y, h))
                    .collect()
            })
            .collect();
        let hub = choose_hub(&paths, opts.hub)?;
        let shift: Vec<[f64; 2]> = match hub {
            Some(k) => {
                let (mx, my) = (
                    median(paths[k].iter().map(|q| q[0])),
                    median(paths[k].iter().map(|q| q[1])),
                );
                paths[k].iter().map(|q| [q[0] - mx, q[1] - my]).collect()
            }
            None => vec![[0.0, 0.0]; t_s.len()],
        };
        let relative: Vec<Vec<[f64; 2]>> = paths
            .iter()
            .map(|p| {
                p.iter()
                    .zip(&shift)
                    .map(|(q, s)| [q[0] - s[0], q[1] - s[1]])
                    .collect()
            })
            .collect();
        let tip = (0..points.len())
            .filter(|k| Some(*k) != hub)
            .max_by(|a, b| motion_rms(&relative[*a]).total_cmp(&motion_rms(&relative[*b])))
            .unwrap_or(0);
        let u = principal(&relative[tip]);
        let s = opts.scale.mm_per_px().unwrap_or(1.0);
        let along = |p: &[[f64; 2]]| -> Vec<f64> {
            let (mx, my) = (
                median(p.iter().map(|q| q[0])),
                median(p.iter().map(|q| q[1])),
            );
            p.iter()
                .map(|q| s * ((q[0] - mx) * u[0] + (q[1] - my) * u[1]))
                .collect()
        };
        let deflection = along(&relative[tip]);
        let hub_motion = hub.map(|k| along(&paths[k]));
        let range = |v: &[f64]| {
            let f = v.iter().filter(|x| x.is_finite());
            f.clone().cloned().fold(f64::MIN, f64::max) - f.cloned().fold(f64::MAX, f64::min)
        };
        let hub_is_input = hub_motion
            .as_ref()
            .is_some_and(|m| range(m) > (3.0 * s).max(0.2 * range(&deflection)));
        let unit = opts.scale.unit();
        let hub_said = match (hub, &hub_motion) {
            (Some(k), Some(m)) if hub_is_input => format!(
                "marker {} is the clamp's; it moves {:.2} {unit} end to end: the hub column, and subtracted from the beam's",
                k + 1,
                range(m)
            ),
            (Some(k), _) => format!(
                "marker {} is the clamp's; it moved {:.2} px RMS, the camera's shake, subtracted from the beam's",
                k + 1,
                motion_rms(&paths[k])
            ),
            _ => "none found (a still camera and clamp: the tip's motion is the deflection)".into(),
        };
        let flicker = flicker(&brightness, info.fps);
        Ok(Self {
            source_name: String::new(),
            info,
            roi,
            first_frame,
            t_s,
            points,
            scale: opts.scale,
            hub,
            hub_said,
            hub_is_input,
            tip,
            direction: u,
            deflection,
            hub_motion,
            flicker,
        })
    }
}
