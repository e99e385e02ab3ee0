//! A figure as a PNG image, from the layout in `figure`: one-pixel lines,
//! curves clipped to their panel, anti-aliased text from egui's font.

use super::figure::{
    Figure, LABEL_SIZE, PanelLayout, TITLE_LINE_PX, TITLE_SIZE, layout, title_lines,
};
use super::text;

type Img = image::RgbImage;

fn put(img: &mut Img, x: f64, y: f64, c: [u8; 3]) {
    // to the nearest pixel: a step of a line lands a hair under an integer
    // as often as on it, and truncation would skip pixels
    let (x, y) = (x.round(), y.round());
    if x >= 0.0 && y >= 0.0 && (x as u32) < img.width() && (y as u32) < img.height() {
        img.put_pixel(x as u32, y as u32, image::Rgb(c));
    }
}

/// A line from `a` to `b`, drawn only inside `clip` (left, top, right, bottom)
/// and only where `on(step)` says (dashes).
fn line(
    img: &mut Img,
    a: (f64, f64),
    b: (f64, f64),
    c: [u8; 3],
    clip: (f64, f64, f64, f64),
    on: impl Fn(usize) -> bool,
) {
    let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
    for i in 0..=n {
        let t = i as f64 / n as f64;
        let (x, y) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        if on(i) && x >= clip.0 && x <= clip.2 && y >= clip.1 && y <= clip.3 {
            put(img, x, y, c);
        }
    }
}

const INK: [u8; 3] = [40, 40, 40];

fn panel(img: &mut Img, p: &super::figure::Panel, l: &PanelLayout) {
    let all = (0.0, 0.0, f64::MAX, f64::MAX);
    let (x0, y0, x1, y1) = l.rect;
    let frame = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
    for i in 0..4 {
        line(img, frame[i], frame[(i + 1) % 4], [68, 68, 68], all, |_| {
            true
        });
    }
    for (v, label) in &l.x_ticks {
        let (px, _) = l.axis_to_px(*v, l.y_range.0);
        line(img, (px, y1), (px, y1 + 5.0), INK, all, |_| true);
        let w = text::width_px(label, LABEL_SIZE);
        text::draw(img, label, px - 0.5 * w, y1 + 7.0, LABEL_SIZE, INK);
    }
    for (v, label) in &l.y_ticks {
        let (_, py) = l.axis_to_px(l.x_range.0, *v);
        line(img, (x0 - 5.0, py), (x0, py), INK, all, |_| true);
        let w = text::width_px(label, LABEL_SIZE);
        text::draw(img, label, x0 - 8.0 - w, py - 9.0, LABEL_SIZE, INK);
    }
    text::draw(img, &p.y_label, x0, y0 - 21.0, LABEL_SIZE, INK);
    let w = text::width_px(&p.x_label, LABEL_SIZE);
    text::draw(
        img,
        &p.x_label,
        0.5 * (x0 + x1 - w),
        y1 + 27.0,
        LABEL_SIZE,
        INK,
    );
    for m in &l.markers {
        line(
            img,
            (m.x_px, y0),
            (m.x_px, y1),
            [140, 140, 140],
            l.rect,
            |i| i % 7 < 4,
        );
    }
    for ser in &p.series {
        let mapped: Vec<Option<(f64, f64)>> =
            ser.points.iter().map(|&(x, y)| l.to_px(x, y)).collect();
        let pts: Vec<(f64, f64)> = mapped.iter().flatten().copied().collect();
        if ser.dots {
            // dense dots (a phase over every bin) small, a few peaks large
            let r: i32 = if pts.len() > 200 { 1 } else { 2 };
            for p in &pts {
                for dx in -r..=r {
                    for dy in -r..=r {
                        let q = (p.0 + dx as f64, p.1 + dy as f64);
                        line(img, q, q, ser.color, l.rect, |_| true);
                    }
                }
            }
        } else {
            // a point the axis cannot show (NaN, ≤ 0 on a log axis) breaks the line
            for w in mapped.windows(2) {
                if let [Some(a), Some(b)] = w {
                    line(img, *a, *b, ser.color, l.rect, |_| true);
                }
            }
        }
    }
    for m in l.markers.iter().filter(|m| !m.label.is_empty()) {
        text::draw(
            img,
            &m.label,
            m.label_x_px,
            l.marker_row_top(m.row) + 1.0,
            LABEL_SIZE,
            [50, 50, 50],
        );
    }
    let legend_w = p
        .series
        .iter()
        .map(|s| text::width_px(&s.name, LABEL_SIZE))
        .fold(0.0, f64::max);
    // unnamed curves (a panel's only one) take no legend row
    for (i, ser) in p.series.iter().filter(|s| !s.name.is_empty()).enumerate() {
        let y = l.legend_row_top(i);
        let x = x1 - 12.0 - legend_w - 28.0;
        if ser.dots {
            for dx in -2..=2 {
                for dy in -2..=2 {
                    put(img, x + 10.0 + dx as f64, y + 9.0 + dy as f64, ser.color);
                }
            }
        } else {
            for dy in 0..2 {
                let yy = y + 9.0 + dy as f64;
                line(img, (x, yy), (x + 20.0, yy), ser.color, all, |_| true);
            }
        }
        text::draw(img, &ser.name, x + 28.0, y, LABEL_SIZE, ser.color);
    }
}

/// The figure as pixels.
pub(super) fn render(f: &Figure) -> Img {
    let ((w, h), panels) = layout(f);
    let mut img = Img::from_pixel(w as u32, h.ceil() as u32, image::Rgb([255, 255, 255]));
    for (i, line) in title_lines(&f.title).iter().enumerate() {
        let top = 8.0 + TITLE_LINE_PX * i as f64;
        text::draw(&mut img, line, 12.0, top, TITLE_SIZE, [20, 20, 20]);
    }
    for (p, l) in f.panels.iter().zip(&panels) {
        panel(&mut img, p, l);
    }
    img
}
