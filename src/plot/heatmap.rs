//! Robustness maps as a PNG: one heatmap per shaper, side by side, the
//! residual (% of unshaped) coloured from 0 to a cap, the tolerance contour
//! drawn over it (marching squares, white), the design point marked, axes
//! with round ticks and units, and one colour bar for all.

use std::path::Path;

use image::{Rgb, RgbImage};

use super::text::{draw, width_px};
use super::ticks::round_ticks;
use crate::sim::robustness::{FREQ_ERROR, RobustnessMap};

/// The colours' top: residuals at or above it share the last colour (%).
pub const CAP_PCT: f64 = 25.0;
/// One heatmap's plot area (px).
const PLOT_W: u32 = 320;
const PLOT_H: u32 = 240;
/// Margins around a plot: left (y ticks and label), top (title), bottom (x).
const LEFT: u32 = 78;
const TOP: u32 = 34;
const BOTTOM: u32 = 56;
const GAP: u32 = 24;
/// The colour bar's width and its labels' room (px).
const BAR_W: u32 = 18;
const BAR_ROOM: u32 = 70;
const FONT: f64 = 14.0;
const INK: [u8; 3] = [30, 30, 35];

/// A key as an axis label with its unit, the scene schema's (a ratio's is
/// 1); `freq_error` is shown in %.
pub fn axis_label(key: &str) -> String {
    if key == FREQ_ERROR {
        return "frequency error (%)".into();
    }
    match crate::scene::schema::key(key) {
        Some(k) if k.unit.is_empty() => format!("{key} (1)"),
        Some(k) => format!("{key} ({})", k.unit),
        None => key.to_string(),
    }
}

/// An axis value as labelled: freq_error in %.
fn shown(key: &str, v: f64) -> f64 {
    if key == FREQ_ERROR { 100.0 * v } else { v }
}

/// A sequential colour map from dark blue (0) through teal and green to
/// yellow (1), for u in [0, 1].
pub fn colour(u: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [0.15, 0.10, 0.40],
        [0.15, 0.35, 0.60],
        [0.15, 0.60, 0.55],
        [0.50, 0.80, 0.30],
        [0.99, 0.90, 0.15],
    ];
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        1.0
    };
    let x = u * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let t = x - k as f64;
    let mut c = [0u8; 3];
    for i in 0..3 {
        c[i] = (255.0 * (STOPS[k][i] + t * (STOPS[k + 1][i] - STOPS[k][i]))).round() as u8;
    }
    c
}

fn line(img: &mut RgbImage, a: (f64, f64), b: (f64, f64), rgb: [u8; 3], width: f64) {
    let n = ((b.0 - a.0).hypot(b.1 - a.1) * 2.0).ceil().max(1.0) as usize;
    let r = (width / 2.0).ceil() as i64;
    for k in 0..=n {
        let t = k as f64 / n as f64;
        let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        for dy in -r..=r {
            for dx in -r..=r {
                let (px, py) = (x.round() as i64 + dx, y.round() as i64 + dy);
                if ((dx * dx + dy * dy) as f64).sqrt() <= width / 2.0
                    && px >= 0
                    && py >= 0
                    && (px as u32) < img.width()
                    && (py as u32) < img.height()
                {
                    img.put_pixel(px as u32, py as u32, Rgb(rgb));
                }
            }
        }
    }
}

/// The tolerance contour of one map as segments in grid coordinates (i, j):
/// marching squares on the cells, the crossing placed by linear interpolation.
pub fn contour_segments(z: &[Vec<f64>], level: f64) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = Vec::new();
    let ny = z.len();
    let nx = z.first().map_or(0, Vec::len);
    for j in 0..ny.saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            // corners counter-clockwise from (i, j)
            let c = [
                (i as f64, j as f64, z[j][i]),
                (i as f64 + 1.0, j as f64, z[j][i + 1]),
                (i as f64 + 1.0, j as f64 + 1.0, z[j + 1][i + 1]),
                (i as f64, j as f64 + 1.0, z[j + 1][i]),
            ];
            let mut hits = Vec::with_capacity(4);
            for e in 0..4 {
                let (p, q) = (c[e], c[(e + 1) % 4]);
                if (p.2 < level) != (q.2 < level) {
                    let t = (level - p.2) / (q.2 - p.2);
                    hits.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
                }
            }
            // two crossings: one segment; four (a saddle): two
            for pair in hits.chunks(2) {
                if let [a, b] = pair {
                    out.push((*a, *b));
                }
            }
        }
    }
    out
}

/// Draws the maps to a PNG at `path`.
pub fn robustness_png(map: &RobustnessMap, tolerance_pct: f64, path: &Path) -> std::io::Result<()> {
    let n = map.maps.len().max(1) as u32;
    let cols = n.min(4);
    let rows = n.div_ceil(cols);
    let cell_w = LEFT + PLOT_W + GAP;
    let cell_h = TOP + PLOT_H + BOTTOM;
    let width = cols * cell_w + BAR_W + BAR_ROOM + GAP;
    let height = rows * cell_h + 64;
    let mut img = RgbImage::from_pixel(width, height, Rgb([255, 255, 255]));
    for (k, m) in map.maps.iter().enumerate() {
        let (col, row) = (k as u32 % cols, k as u32 / cols);
        let origin = (
            (col * cell_w + LEFT) as f64,
            (row * cell_h + TOP) as f64 + 30.0,
        );
        draw_map(&mut img, map, m, origin, tolerance_pct);
    }
    // the colour bar, on the right
    let bx = (cols * cell_w + GAP / 2) as f64;
    let (bt, bb) = ((TOP + 30) as f64, (TOP + 30 + PLOT_H) as f64);
    for yy in bt as u32..bb as u32 {
        let u = (bb - yy as f64) / (bb - bt);
        for xx in 0..BAR_W {
            img.put_pixel(bx as u32 + xx, yy, Rgb(colour(u)));
        }
    }
    for (v, _) in round_ticks(0.0, CAP_PCT, 5.0) {
        let y = bb - v / CAP_PCT * (bb - bt);
        let s = if v >= CAP_PCT {
            format!("≥{v:.0}")
        } else {
            format!("{v:.0}")
        };
        draw(
            &mut img,
            &s,
            bx + BAR_W as f64 + 5.0,
            y - FONT / 2.0,
            FONT,
            INK,
        );
    }
    draw(&mut img, "residual (%)", bx - 10.0, bt - 26.0, FONT, INK);
    let note = format!(
        "residual as % of the unshaped move's on the same true beam; white: {tolerance_pct} % contour; red ring: the design point ({})",
        map.method
    );
    draw(
        &mut img,
        &note,
        12.0,
        (height - 26) as f64,
        13.0,
        [90, 90, 95],
    );
    img.save(path).map_err(std::io::Error::other)
}

/// One shaper's heatmap with its contour, design point, frame, title, ticks
/// and labels, its plot area's top-left corner at `origin` (px).
fn draw_map(
    img: &mut RgbImage,
    map: &RobustnessMap,
    m: &crate::sim::robustness::ShaperMap,
    origin: (f64, f64),
    tolerance_pct: f64,
) {
    let (ox, oy) = origin;
    let (x0v, x1v) = (map.x[0], map.x[map.x.len() - 1]);
    let (y0v, y1v) = (map.y[0], map.y[map.y.len() - 1]);
    let (nx, ny) = (map.x.len(), map.y.len());
    // value → pixel inside the plot (y up)
    let px = |v: f64| ox + (v - x0v) / (x1v - x0v) * PLOT_W as f64;
    let py = |v: f64| oy + PLOT_H as f64 - (v - y0v) / (y1v - y0v) * PLOT_H as f64;
    draw_cells(img, &m.residual_pct, origin);
    // the tolerance contour
    let gx = |i: f64| ox + i / (nx - 1) as f64 * PLOT_W as f64;
    let gy = |j: f64| oy + PLOT_H as f64 - j / (ny - 1) as f64 * PLOT_H as f64;
    for (a, b) in contour_segments(&m.residual_pct, tolerance_pct) {
        line(
            img,
            (gx(a.0), gy(a.1)),
            (gx(b.0), gy(b.1)),
            [255, 255, 255],
            2.0,
        );
    }
    // the design point: a ring
    let (dx, dy) = (px(map.design[0]), py(map.design[1]));
    if (x0v..=x1v).contains(&map.design[0]) && (y0v..=y1v).contains(&map.design[1]) {
        for a in 0..48 {
            let t0 = a as f64 / 48.0 * std::f64::consts::TAU;
            let t1 = (a + 1) as f64 / 48.0 * std::f64::consts::TAU;
            let r = 7.0;
            line(
                img,
                (dx + r * t0.cos(), dy + r * t0.sin()),
                (dx + r * t1.cos(), dy + r * t1.sin()),
                [240, 60, 50],
                2.0,
            );
        }
    }
    draw_frame_and_axes(img, map, &m.shaper, origin);
}

/// The residual (%) over the plot, each pixel bilinear between the grid's
/// values around it (`z[j][i]`: row j of y, column i of x).
fn draw_cells(img: &mut RgbImage, z: &[Vec<f64>], (ox, oy): (f64, f64)) {
    let (nx, ny) = (z[0].len(), z.len());
    for yy in 0..PLOT_H {
        for xx in 0..PLOT_W {
            let gi = xx as f64 / (PLOT_W - 1) as f64 * (nx - 1) as f64;
            let gj = (PLOT_H - 1 - yy) as f64 / (PLOT_H - 1) as f64 * (ny - 1) as f64;
            let (i, j) = ((gi as usize).min(nx - 2), (gj as usize).min(ny - 2));
            let (u, w) = (gi - i as f64, gj - j as f64);
            let v = (1.0 - u) * (1.0 - w) * z[j][i]
                + u * (1.0 - w) * z[j][i + 1]
                + (1.0 - u) * w * z[j + 1][i]
                + u * w * z[j + 1][i + 1];
            img.put_pixel(ox as u32 + xx, oy as u32 + yy, Rgb(colour(v / CAP_PCT)));
        }
    }
}

/// The plot's frame, the shaper's name over it, and both axes' ticks and
/// labels.
fn draw_frame_and_axes(
    img: &mut RgbImage,
    map: &RobustnessMap,
    shaper: &str,
    (ox, oy): (f64, f64),
) {
    let (x0v, x1v) = (map.x[0], map.x[map.x.len() - 1]);
    let (y0v, y1v) = (map.y[0], map.y[map.y.len() - 1]);
    let (l, t, r, b) = (ox, oy, ox + PLOT_W as f64, oy + PLOT_H as f64);
    for (p, q) in [
        ((l, t), (r, t)),
        ((r, t), (r, b)),
        ((r, b), (l, b)),
        ((l, b), (l, t)),
    ] {
        line(img, p, q, INK, 1.0);
    }
    let title = shaper.to_uppercase();
    draw(
        img,
        &title,
        l + (PLOT_W as f64 - width_px(&title, 18.0)) / 2.0,
        t - 48.0,
        18.0,
        INK,
    );
    let xs = (shown(&map.x_key, x0v), shown(&map.x_key, x1v));
    for (v, s) in round_ticks(xs.0, xs.1, 5.0) {
        let x = l + (v - xs.0) / (xs.1 - xs.0) * PLOT_W as f64;
        line(img, (x, b), (x, b + 5.0), INK, 1.0);
        draw(img, &s, x - width_px(&s, FONT) / 2.0, b + 7.0, FONT, INK);
    }
    let xl = axis_label(&map.x_key);
    draw(
        img,
        &xl,
        l + (PLOT_W as f64 - width_px(&xl, FONT)) / 2.0,
        b + 28.0,
        FONT,
        INK,
    );
    let ys = (shown(&map.y_key, y0v), shown(&map.y_key, y1v));
    for (v, s) in round_ticks(ys.0, ys.1, 4.0) {
        let y = b - (v - ys.0) / (ys.1 - ys.0) * PLOT_H as f64;
        line(img, (l - 5.0, y), (l, y), INK, 1.0);
        draw(
            img,
            &s,
            l - 8.0 - width_px(&s, FONT),
            y - FONT / 2.0,
            FONT,
            INK,
        );
    }
    // the y label above its axis (no rotated text here)
    let yl = axis_label(&map.y_key);
    draw(
        img,
        &yl,
        (l - LEFT as f64 + 4.0).max(2.0),
        t - 6.0 - FONT,
        FONT,
        INK,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_contour_of_a_cone_is_a_circle() {
        // z = distance from the centre of a 41×41 grid; the level-10 contour
        // is a circle of radius 10 (interpolated linearly: within 0.1)
        let z: Vec<Vec<f64>> = (0..41)
            .map(|j| {
                (0..41)
                    .map(|i| (i as f64 - 20.0).hypot(j as f64 - 20.0))
                    .collect()
            })
            .collect();
        let segs = contour_segments(&z, 10.0);
        assert!(segs.len() > 40, "{} segments", segs.len());
        for (a, b) in segs {
            for p in [a, b] {
                let r = (p.0 - 20.0).hypot(p.1 - 20.0);
                assert!((r - 10.0).abs() < 0.1, "a contour point at radius {r}");
            }
        }
        assert!(
            contour_segments(&z, 100.0).is_empty(),
            "nothing reaches 100"
        );
    }

    #[test]
    fn axes_are_labelled_with_units() {
        assert_eq!(axis_label("freq_error"), "frequency error (%)");
        assert_eq!(axis_label("beam.tip_mass"), "beam.tip_mass (kg)");
        assert_eq!(axis_label("beam.damping.ratio"), "beam.damping.ratio (1)");
        assert_eq!(axis_label("beam.length"), "beam.length (m)");
        let values: Vec<f64> = round_ticks(-20.0, 20.0, 5.0).iter().map(|t| t.0).collect();
        assert_eq!(values, vec![-20.0, -10.0, 0.0, 10.0, 20.0]);
        assert_eq!(super::super::tick_label(0.005, 0.005), "0.005");
    }
}
