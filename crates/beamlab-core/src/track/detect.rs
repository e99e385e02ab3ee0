//! Finding the markers in the first frame: coloured stickers first (a
//! mask of saturated pixels), else bright or dark dots (a mask of pixels
//! far from the background's luma), else the end of a thin dark beam (the
//! longest dark, elongated region). A dot is compact: its area fills at
//! least half its box, the box at most 2.5 times longer than wide.

use super::error::TrackError;
use super::frame::{Frame, Roi, luma};
use super::marker::{MarkerKind, MarkerModel, border_median, measure};

/// Which markers to look for (`--marker`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MarkerSpec {
    /// Stickers, else dots, else a beam's tip.
    Auto,
    /// Stickers of about this colour (RGB).
    Colour([u8; 3]),
    /// Bright dots.
    Bright,
    /// Dark dots.
    Dark,
    /// A thin dark beam's tip.
    Tip,
}

impl MarkerSpec {
    /// What `--marker` takes.
    pub const NAMES: &'static str = "auto, bright, dark, tip, a colour (red, green, blue, yellow, orange, magenta, cyan) or #rrggbb";

    /// Parses `--marker`.
    pub fn parse(s: &str) -> Option<Self> {
        let named = |c: [u8; 3]| Some(Self::Colour(c));
        match s.trim().to_lowercase().as_str() {
            "auto" => Some(Self::Auto),
            "bright" | "white" => Some(Self::Bright),
            "dark" | "black" => Some(Self::Dark),
            "tip" => Some(Self::Tip),
            "red" => named([220, 30, 30]),
            "green" => named([30, 180, 60]),
            "blue" => named([30, 60, 220]),
            "yellow" => named([230, 210, 30]),
            "orange" => named([240, 130, 20]),
            "magenta" | "pink" => named([220, 40, 200]),
            "cyan" => named([30, 200, 220]),
            h if h.len() == 7 && h.starts_with('#') => {
                let v = u32::from_str_radix(&h[1..], 16).ok()?;
                named([(v >> 16) as u8, (v >> 8) as u8, v as u8])
            }
            _ => None,
        }
    }
}

/// A marker found in the first frame, and its position there (px).
pub type Found = (MarkerModel, (f64, f64));

/// A connected region of a mask: its pixels (frame indices) and moments.
struct Blob {
    pixels: Vec<usize>,
    bbox: [usize; 4],
}

impl Blob {
    fn compact(&self, max_area: usize) -> bool {
        let (w, h) = (
            self.bbox[2] - self.bbox[0] + 1,
            self.bbox[3] - self.bbox[1] + 1,
        );
        let n = self.pixels.len();
        n >= 5
            && n <= max_area
            && n as f64 >= 0.5 * (w * h) as f64
            && w.max(h) as f64 <= 2.5 * w.min(h) as f64
    }
}

/// The 4-connected regions of `mask` over `roi` (frame-wide indices).
fn blobs(mask: &[bool], frame_w: usize, roi: Roi) -> Vec<Blob> {
    let mut seen = vec![false; mask.len()];
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for y in roi.y..roi.y + roi.h {
        for x in roi.x..roi.x + roi.w {
            let start = y * frame_w + x;
            if !mask[start] || seen[start] {
                continue;
            }
            seen[start] = true;
            stack.push(start);
            let mut blob = Blob {
                pixels: Vec::new(),
                bbox: [x, y, x, y],
            };
            while let Some(i) = stack.pop() {
                let (px, py) = (i % frame_w, i / frame_w);
                blob.pixels.push(i);
                blob.bbox = [
                    blob.bbox[0].min(px),
                    blob.bbox[1].min(py),
                    blob.bbox[2].max(px),
                    blob.bbox[3].max(py),
                ];
                let mut visit = |j: usize| {
                    if mask[j] && !seen[j] {
                        seen[j] = true;
                        stack.push(j);
                    }
                };
                if px > roi.x {
                    visit(i - 1);
                }
                if px + 1 < roi.x + roi.w {
                    visit(i + 1);
                }
                if py > roi.y {
                    visit(i - frame_w);
                }
                if py + 1 < roi.y + roi.h {
                    visit(i + frame_w);
                }
            }
            out.push(blob);
        }
    }
    out
}

/// Each channel's median over a sparse grid of `roi`: the background.
fn background(frame: &Frame, roi: Roi) -> [f32; 3] {
    let step = ((roi.w * roi.h) as f64 / 20_000.0).sqrt().max(1.0) as usize;
    let mut ch: [Vec<f32>; 3] = Default::default();
    for y in (roi.y..roi.y + roi.h).step_by(step) {
        for x in (roi.x..roi.x + roi.w).step_by(step) {
            let c = frame.rgb_at(x, y);
            for k in 0..3 {
                ch[k].push(c[k]);
            }
        }
    }
    ch.map(|mut v| {
        let mid = v.len() / 2;
        *v.select_nth_unstable_by(mid, f32::total_cmp).1
    })
}

/// Saturation (0–1) and value (0–255) of a colour.
fn saturation(c: [f32; 3]) -> (f32, f32) {
    let max = c[0].max(c[1]).max(c[2]);
    let min = c[0].min(c[1]).min(c[2]);
    ((max - min) / max.max(1.0), max)
}

/// Chromaticity (the colour divided by its sum).
fn chroma(c: [f32; 3]) -> [f32; 3] {
    let s = (c[0] + c[1] + c[2]).max(1.0);
    c.map(|v| v / s)
}

/// A mask over `roi` of the pixels `keep` accepts.
fn mask_of(frame: &Frame, roi: Roi, keep: impl Fn([f32; 3]) -> bool) -> Vec<bool> {
    let mut mask = vec![false; frame.width * frame.height];
    for y in roi.y..roi.y + roi.h {
        for x in roi.x..roi.x + roi.w {
            mask[y * frame.width + x] = keep(frame.rgb_at(x, y));
        }
    }
    mask
}

/// The markers in `frame` within `roi` that `spec` asks for (at most
/// `points` of them, the strongest; all of them up to 8 without it), each
/// with its first position (px).
pub fn detect(
    frame: &Frame,
    roi: Roi,
    spec: MarkerSpec,
    points: Option<usize>,
) -> Result<Vec<Found>, TrackError> {
    let bg = background(frame, roi);
    let max_area = roi.w * roi.h / 50;
    let want = points.unwrap_or(8).max(1);
    let mut found: Vec<(MarkerKind, Blob)> = Vec::new();
    if matches!(spec, MarkerSpec::Auto | MarkerSpec::Colour(_)) && saturation(bg).0 < 0.3 {
        let target = match spec {
            MarkerSpec::Colour(c) => Some(chroma(c.map(f32::from))),
            _ => None,
        };
        let mask = mask_of(frame, roi, |p| {
            let (s, v) = saturation(p);
            let near = target.is_none_or(|t| {
                let c = chroma(p);
                (0..3).map(|k| (c[k] - t[k]).powi(2)).sum::<f32>().sqrt() < 0.15
            });
            s >= 0.4 && v >= 50.0 && near
        });
        let mut dots: Vec<Blob> = blobs(&mask, frame.width, roi)
            .into_iter()
            .filter(|b| b.compact(max_area))
            .collect();
        // one colour: the largest sticker's, and those like it
        dots.sort_by_key(|b| std::cmp::Reverse(b.pixels.len()));
        if let Some(first) = dots.first() {
            let c0 = chroma(mean_colour(frame, &first.pixels));
            dots.retain(|b| {
                let c = chroma(mean_colour(frame, &b.pixels));
                (0..3).map(|k| (c[k] - c0[k]).powi(2)).sum::<f32>().sqrt() < 0.1
            });
        }
        found.extend(dots.into_iter().map(|b| (MarkerKind::Colour, b)));
    }
    if found.is_empty() && !matches!(spec, MarkerSpec::Colour(_)) {
        found = contrast_markers(frame, roi, spec, bg, max_area);
    }
    if found.is_empty() {
        return Err(not_found(frame, roi, spec));
    }
    if let Some(n) = points
        && found.len() < n
    {
        return Err(crate::setting::Refusal::new(
            format!(
                "found {} {} in {}, and {n} are asked for",
                found.len(),
                if found.len() == 1 {
                    "marker"
                } else {
                    "markers"
                },
                where_looked(frame, roi)
            ),
            "give the region around the markers, or say what they are",
            &[super::error::ASK_ROI, super::error::ASK_MARKER],
        )
        .into());
    }
    found.truncate(want);
    let mut out: Vec<Found> = found
        .into_iter()
        .filter_map(|(kind, blob)| model_of(frame, roi, kind, &blob, bg))
        .collect();
    if out.is_empty() {
        return Err(not_found(frame, roi, spec));
    }
    order_along_line(&mut out);
    Ok(out)
}

/// Bright or dark dots (the larger group, for `Auto`), else a beam's tip.
fn contrast_markers(
    frame: &Frame,
    roi: Roi,
    spec: MarkerSpec,
    bg: [f32; 3],
    max_area: usize,
) -> Vec<(MarkerKind, Blob)> {
    let l0 = luma(bg);
    let threshold = 45.0f32.max(0.25 * l0.max(255.0 - l0));
    let mut out = Vec::new();
    for (kind, sign) in [(MarkerKind::Dark, -1.0f32), (MarkerKind::Bright, 1.0)] {
        let asked = match spec {
            MarkerSpec::Auto => true,
            MarkerSpec::Bright => kind == MarkerKind::Bright,
            MarkerSpec::Dark => kind == MarkerKind::Dark,
            _ => false,
        };
        if !asked {
            continue;
        }
        let mask = mask_of(frame, roi, |p| sign * (luma(p) - l0) > threshold);
        let mut dots: Vec<Blob> = blobs(&mask, frame.width, roi)
            .into_iter()
            .filter(|b| b.compact(max_area))
            .collect();
        dots.sort_by_key(|b| std::cmp::Reverse(b.pixels.len()));
        if dots.len() > out.len() {
            out = dots.into_iter().map(|b| (kind, b)).collect();
        }
    }
    if out.is_empty() && matches!(spec, MarkerSpec::Auto | MarkerSpec::Tip) {
        let mask = mask_of(frame, roi, |p| l0 - luma(p) > threshold);
        let beam = blobs(&mask, frame.width, roi)
            .into_iter()
            .filter(|b| elongation(b, frame.width).is_some_and(|(r, _)| r >= 4.0))
            .max_by_key(|b| b.pixels.len());
        out.extend(beam.map(|b| (MarkerKind::Tip, b)));
    }
    out
}

/// A region's length over its width, and its long axis (unit vector), from
/// its second moments.
fn elongation(b: &Blob, frame_w: usize) -> Option<(f64, [f64; 2])> {
    let n = b.pixels.len() as f64;
    if n < 20.0 {
        return None;
    }
    let (mut mx, mut my) = (0.0, 0.0);
    for &i in &b.pixels {
        mx += (i % frame_w) as f64;
        my += (i / frame_w) as f64;
    }
    (mx, my) = (mx / n, my / n);
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for &i in &b.pixels {
        let (dx, dy) = ((i % frame_w) as f64 - mx, (i / frame_w) as f64 - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    let (a, c, d) = (sxx / n, syy / n, sxy / n);
    let mean = 0.5 * (a + c);
    let root = (0.25 * (a - c).powi(2) + d * d).sqrt();
    let (l1, l2) = (mean + root, (mean - root).max(1e-6));
    let angle = 0.5 * (2.0 * d).atan2(a - c);
    Some(((l1 / l2).sqrt(), [angle.cos(), angle.sin()]))
}

/// The mean colour of `pixels`.
fn mean_colour(frame: &Frame, pixels: &[usize]) -> [f32; 3] {
    let mut s = [0.0f64; 3];
    for &i in pixels {
        let c = frame.rgb_at(i % frame.width, i / frame.width);
        for k in 0..3 {
            s[k] += c[k] as f64;
        }
    }
    s.map(|v| (v / pixels.len().max(1) as f64) as f32)
}

/// The model and first position of a found region.
fn model_of(frame: &Frame, roi: Roi, kind: MarkerKind, blob: &Blob, bg: [f32; 3]) -> Option<Found> {
    let n = blob.pixels.len() as f64;
    let (mut cx, mut cy) = (0.0, 0.0);
    for &i in &blob.pixels {
        cx += (i % frame.width) as f64 + 0.5;
        cy += (i / frame.width) as f64 + 0.5;
    }
    (cx, cy) = (cx / n, cy / n);
    let (mut radius, mut along) = ((n / std::f64::consts::PI).sqrt(), None);
    if kind == MarkerKind::Tip {
        let (_, axis) = elongation(blob, frame.width)?;
        let (at, dir, width) = tip_end(blob, frame.width, roi, axis);
        (cx, cy) = at;
        radius = 0.5 * width;
        along = Some(dir);
    }
    let half = 3.0 * radius + 4.0;
    let win = roi.around(cx, cy, half)?;
    let mut model = MarkerModel {
        kind,
        colour: mean_colour(frame, &blob.pixels),
        background: if kind == MarkerKind::Tip {
            bg
        } else {
            border_median(frame, win)
        },
        radius_px: radius,
        mass_px2: 1e-12,
        along,
    };
    let mut scratch = super::marker::Scratch::default();
    let s = measure(frame, roi, &model, (cx, cy), half, &mut scratch)?;
    model.mass_px2 = s.mass_px2;
    Some((model, (s.x_px, s.y_px)))
}

/// A beam's free end: the extreme of its long axis farther from the
/// region's border (the clamp is at the frame's edge or near it), the unit
/// vector toward it, and the beam's width (px).
fn tip_end(blob: &Blob, frame_w: usize, roi: Roi, axis: [f64; 2]) -> ((f64, f64), [f64; 2], f64) {
    let pos = |i: usize| ((i % frame_w) as f64 + 0.5, (i / frame_w) as f64 + 0.5);
    let s = |i: usize| {
        let (x, y) = pos(i);
        x * axis[0] + y * axis[1]
    };
    let lo = *blob
        .pixels
        .iter()
        .min_by(|a, b| s(**a).total_cmp(&s(**b)))
        .unwrap();
    let hi = *blob
        .pixels
        .iter()
        .max_by(|a, b| s(**a).total_cmp(&s(**b)))
        .unwrap();
    let edge = |i: usize| {
        let (x, y) = pos(i);
        let (x0, y0) = (roi.x as f64, roi.y as f64);
        (x - x0)
            .min(y - y0)
            .min(x0 + roi.w as f64 - x)
            .min(y0 + roi.h as f64 - y)
    };
    let (tip, dir) = if edge(hi) >= edge(lo) {
        (hi, axis)
    } else {
        (lo, [-axis[0], -axis[1]])
    };
    let length = s(hi) - s(lo) + 1.0;
    (pos(tip), dir, blob.pixels.len() as f64 / length)
}

/// Numbers the markers along the line they lie on (by the coordinate they
/// spread over most), so marker 1 is the topmost or leftmost.
fn order_along_line(found: &mut [Found]) {
    let spread = |k: usize| {
        let v: Vec<f64> = found
            .iter()
            .map(|(_, p)| if k == 0 { p.0 } else { p.1 })
            .collect();
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    let k = if spread(0) >= spread(1) { 0 } else { 1 };
    found.sort_by(|a, b| {
        let (pa, pb) = if k == 0 {
            (a.1.0, b.1.0)
        } else {
            (a.1.1, b.1.1)
        };
        pa.total_cmp(&pb)
    });
}

/// Where detection looked, as the error says it.
fn where_looked(frame: &Frame, roi: Roi) -> String {
    if roi == frame.whole() {
        format!("the whole {}×{} px frame", frame.width, frame.height)
    } else {
        format!("the region {}", roi.describe())
    }
}

/// The error when nothing is found.
fn not_found(frame: &Frame, roi: Roi, spec: MarkerSpec) -> TrackError {
    let what = match spec {
        MarkerSpec::Auto => "no coloured sticker, no bright or dark dot and no thin dark beam",
        MarkerSpec::Colour(_) => "no sticker of that colour",
        MarkerSpec::Bright => "no bright dot",
        MarkerSpec::Dark => "no dark dot",
        MarkerSpec::Tip => "no thin dark beam against a lighter background",
    };
    crate::setting::Refusal::new(
        format!(
            "no marker found in the first frame: looked at {} and found {what}",
            where_looked(frame, roi)
        ),
        format!(
            "give the region around the marker (px), or say what it is ({})",
            MarkerSpec::NAMES
        ),
        &[super::error::ASK_ROI, super::error::ASK_MARKER],
    )
    .into()
}
