//! A marker's model and its measurement in one frame, to a fraction of a
//! pixel.
//!
//! Every kind of marker (a coloured sticker, a bright or a dark dot, the
//! tip of a dark beam) is one colour `m` against a local background `b`.
//! A pixel `p` that mixes the two (the marker's edge, motion blur) lies on
//! the line from `b` to `m`, at the fraction α = (p − b)·(m − b)/|m − b|²
//! of the way: the share of the pixel the marker covers. The marker's
//! position is the α-weighted centroid, which is unbiased for any shape
//! and any sub-pixel offset because α is linear in coverage. A pixel far
//! off that line (another colour) is not the marker's. The background is
//! the median of the search window's border, measured each frame, and the
//! marker's colour is scaled with it: a flickering light changes both.
//!
//! The free end of a thin dark beam is the weighted centroid of its last
//! two widths: a piece of the beam that moves with the tip, so its
//! position across the beam (the deflection) is exact to a fraction of a
//! pixel, and along it to about one.

use super::frame::{Frame, Roi, luma};

/// What a marker is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MarkerKind {
    /// A coloured sticker.
    Colour,
    /// A dot brighter than its background.
    Bright,
    /// A dot darker than its background.
    Dark,
    /// The free end of a thin dark beam against a light background.
    Tip,
}

impl MarkerKind {
    /// The kind in words.
    pub fn name(self) -> &'static str {
        match self {
            Self::Colour => "coloured sticker",
            Self::Bright => "bright dot",
            Self::Dark => "dark dot",
            Self::Tip => "beam tip",
        }
    }
}

/// A marker as detection found it in the first frame.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerModel {
    /// What it is.
    pub kind: MarkerKind,
    /// Its colour (RGB 0–255).
    pub colour: [f32; 3],
    /// The background's colour where it was found (RGB 0–255).
    pub background: [f32; 3],
    /// Its radius (px), or a beam's half-width.
    pub radius_px: f64,
    /// Its weight Σα in the first frame (px²): a lost marker weighs much
    /// less.
    pub mass_px2: f64,
    /// For a beam tip, the unit vector from the clamp to the tip (image
    /// axes).
    pub along: Option<[f64; 2]>,
}

/// One measurement of a marker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Position (px, image axes).
    pub x_px: f64,
    /// Position (px, image axes).
    pub y_px: f64,
    /// 0–1: the weight found against the first frame's (1 is as seen then).
    pub confidence: f64,
    /// The weight Σα found (px²).
    pub mass_px2: f64,
}

/// A pixel this far off the background–marker line (in units of
/// |m − b|) is another colour.
const OFF_LINE: f32 = 0.45;
/// A pixel covered this much is the marker's core (its connected part).
const CORE_ALPHA: f32 = 0.5;
/// Below this share of the first frame's weight, the marker is lost.
const LOST_MASS: f64 = 0.3;

/// The median of each channel along the border of `win`.
pub fn border_median(frame: &Frame, win: Roi) -> [f32; 3] {
    border_median_in(frame, win, &mut Default::default())
}

/// [`border_median`] in the buffers `ch`.
fn border_median_in(frame: &Frame, win: Roi, ch: &mut [Vec<f32>; 3]) -> [f32; 3] {
    ch.iter_mut().for_each(Vec::clear);
    let mut push = |x: usize, y: usize| {
        let c = frame.rgb_at(x, y);
        for k in 0..3 {
            ch[k].push(c[k]);
        }
    };
    for x in win.x..win.x + win.w {
        push(x, win.y);
        push(x, win.y + win.h - 1);
    }
    for y in win.y + 1..win.y + win.h - 1 {
        push(win.x, y);
        push(win.x + win.w - 1, y);
    }
    let mut out = [0.0; 3];
    for k in 0..3 {
        let v = &mut ch[k];
        let mid = v.len() / 2;
        out[k] = *v.select_nth_unstable_by(mid, f32::total_cmp).1;
    }
    out
}

/// The coverage α of each pixel of `win` by a marker of colour `m` on the
/// background `b`, with `NaN` for a pixel of another colour.
fn coverage(frame: &Frame, win: Roi, m: [f32; 3], b: [f32; 3], out: &mut Vec<f32>) {
    let e = [m[0] - b[0], m[1] - b[1], m[2] - b[2]];
    let e2 = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).max(1.0);
    out.clear();
    for y in win.y..win.y + win.h {
        for x in win.x..win.x + win.w {
            let p = frame.rgb_at(x, y);
            let d = [p[0] - b[0], p[1] - b[1], p[2] - b[2]];
            let a = (d[0] * e[0] + d[1] * e[1] + d[2] * e[2]) / e2;
            let off = [d[0] - a * e[0], d[1] - a * e[1], d[2] - a * e[2]];
            let off2 = (off[0] * off[0] + off[1] * off[1] + off[2] * off[2]) / e2;
            out.push(if off2 > OFF_LINE * OFF_LINE {
                f32::NAN
            } else {
                a
            });
        }
    }
}

/// The buffers a measurement works in, kept from frame to frame (a
/// window's coverage, its regions' labels, the flood fill's stack), so
/// tracking allocates nothing per frame once they have grown.
#[derive(Debug, Default)]
pub struct Scratch {
    alpha: Vec<f32>,
    label: Vec<u32>,
    stack: Vec<usize>,
    border: [Vec<f32>; 3],
}

/// The connected core (α > [`CORE_ALPHA`]) of `alpha` (a `w`-wide window)
/// nearest (`px`, `py`) (window coordinates) among the heavy ones: its
/// label in `label`, or `None` if there is none.
fn nearest_core(
    alpha: &[f32],
    (label, stack): (&mut Vec<u32>, &mut Vec<usize>),
    w: usize,
    (px, py): (f64, f64),
    radius: f64,
) -> Option<u32> {
    let h = alpha.len() / w;
    label.clear();
    label.resize(alpha.len(), 0);
    stack.clear();
    let mut best: Option<(f64, u32)> = None;
    let mut next = 0u32;
    for start in 0..alpha.len() {
        if label[start] != 0 || alpha[start].is_nan() || alpha[start] <= CORE_ALPHA {
            continue;
        }
        next += 1;
        label[start] = next;
        stack.push(start);
        let (mut mass, mut sx, mut sy) = (0.0f64, 0.0f64, 0.0f64);
        while let Some(i) = stack.pop() {
            let (x, y) = (i % w, i / w);
            let a = alpha[i] as f64;
            mass += a;
            sx += a * (x as f64 + 0.5);
            sy += a * (y as f64 + 0.5);
            let mut visit = |j: usize| {
                if label[j] == 0 && alpha[j] > CORE_ALPHA {
                    label[j] = next;
                    stack.push(j);
                }
            };
            if x > 0 {
                visit(i - 1);
            }
            if x + 1 < w {
                visit(i + 1);
            }
            if y > 0 {
                visit(i - w);
            }
            if y + 1 < h {
                visit(i + w);
            }
        }
        let d2 = ((sx / mass - px).powi(2) + (sy / mass - py).powi(2)) / (radius * radius);
        let score = mass / (1.0 + d2);
        if best.is_none_or(|(s, _)| score > s) {
            best = Some((score, next));
        }
    }
    best.map(|(_, l)| l)
}

/// Measures `marker` in `frame` near (`x`, `y`) within a square of
/// half-width `half` (px) inside `roi`; `None` where it is lost.
pub fn measure(
    frame: &Frame,
    roi: Roi,
    marker: &MarkerModel,
    (x, y): (f64, f64),
    half: f64,
    scratch: &mut Scratch,
) -> Option<Sample> {
    let win = roi.around(x, y, half)?;
    let b = border_median_in(frame, win, &mut scratch.border);
    // the marker's colour follows the lighting, as the background does
    let k = (luma(b) / luma(marker.background).max(1.0)).clamp(0.5, 2.0);
    let m = marker.colour.map(|c| (c * k).min(255.0));
    let Scratch {
        alpha,
        label,
        stack,
        ..
    } = scratch;
    coverage(frame, win, m, b, alpha);
    let (lx, ly) = (x - win.x as f64, y - win.y as f64);
    let id = nearest_core(
        alpha,
        (label, stack),
        win.w,
        (lx, ly),
        marker.radius_px.max(1.0),
    )?;
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for (i, _) in label.iter().enumerate().filter(|(_, l)| **l == id) {
        let (cx, cy) = (i % win.w, i / win.w);
        (x0, y0, x1, y1) = (x0.min(cx), y0.min(cy), x1.max(cx), y1.max(cy));
    }
    if let Some(along) = marker.along {
        return measure_tip(alpha, win, (label, id), along, marker);
    }
    // the core's box and a two-pixel rim: its partly covered edge
    let (x0, y0) = (x0.saturating_sub(2), y0.saturating_sub(2));
    let (x1, y1) = ((x1 + 2).min(win.w - 1), (y1 + 2).min(win.h - 1));
    let (mut mass, mut sx, mut sy) = (0.0f64, 0.0f64, 0.0f64);
    for wy in y0..=y1 {
        for wx in x0..=x1 {
            let a = alpha[wy * win.w + wx];
            if a > 0.0 {
                let a = a.min(1.0) as f64;
                mass += a;
                sx += a * (wx as f64 + 0.5);
                sy += a * (wy as f64 + 0.5);
            }
        }
    }
    let ratio = mass / marker.mass_px2;
    (ratio > LOST_MASS).then(|| Sample {
        x_px: win.x as f64 + sx / mass,
        y_px: win.y as f64 + sy / mass,
        confidence: ratio.min(1.0 / ratio).clamp(0.0, 1.0),
        mass_px2: mass,
    })
}

/// The beam's end in a window: `alpha` the coverage of each pixel, the
/// pixels labelled `id` the beam's connected part, `along` the unit vector
/// from clamp to tip.
fn measure_tip(
    alpha: &[f32],
    win: Roi,
    (label, id): (&[u32], u32),
    along: [f64; 2],
    marker: &MarkerModel,
) -> Option<Sample> {
    let s_of = |i: usize| {
        let (x, y) = ((i % win.w) as f64 + 0.5, (i / win.w) as f64 + 0.5);
        x * along[0] + y * along[1]
    };
    let s_max = label
        .iter()
        .enumerate()
        .filter(|(_, l)| **l == id)
        .map(|(i, _)| s_of(i))
        .fold(f64::NEG_INFINITY, f64::max);
    if !s_max.is_finite() {
        return None;
    }
    let depth = 4.0 * marker.radius_px.max(1.0);
    let (mut mass, mut sx, mut sy) = (0.0f64, 0.0f64, 0.0f64);
    for (i, &a) in alpha.iter().enumerate() {
        let s = s_of(i);
        if a > 0.0 && s >= s_max - depth && s <= s_max + 1.5 {
            let a = a.min(1.0) as f64;
            mass += a;
            sx += a * ((i % win.w) as f64 + 0.5);
            sy += a * ((i / win.w) as f64 + 0.5);
        }
    }
    let ratio = mass / marker.mass_px2;
    (ratio > LOST_MASS).then(|| Sample {
        x_px: win.x as f64 + sx / mass,
        y_px: win.y as f64 + sy / mass,
        confidence: ratio.min(1.0 / ratio).clamp(0.0, 1.0),
        mass_px2: mass,
    })
}
