//! Small line figures for reports (`identify --plot`): a decay with its fitted
//! envelope, a frequency response with its modal fit, a measured against a
//! simulated deflection. Written as SVG (text) or PNG (rasterised here, the
//! labels in the picture's bitmap font), chosen by the file's extension.

use std::path::Path;

use crate::render::font;

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// sRGB colour.
    pub color: [u8; 3],
    /// Dots instead of a line.
    pub dots: bool,
}

/// A figure: axes, labels and curves.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title (top left).
    pub title: String,
    /// X axis label.
    pub x_label: String,
    /// Y axis label.
    pub y_label: String,
    /// Logarithmic Y axis.
    pub log_y: bool,
    /// Curves.
    pub series: Vec<Series>,
}

/// Axis ticks: (value in axis units, label).
type Ticks = Vec<(f64, String)>;

const W: f64 = 800.0;
const H: f64 = 480.0;
const MARGIN: (f64, f64, f64, f64) = (96.0, 24.0, 40.0, 50.0); // left, right, top, bottom

/// Round ticks within [lo, hi] (see `Figure::tick_labels`).
fn linear_ticks(lo: f64, hi: f64) -> Ticks {
    let raw = (hi - lo) / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let digits = (-step.log10().floor()).max(0.0) as usize;
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            let label = format!("{v:.digits$}");
            let label = if label
                .trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                "0".to_string()
            } else {
                label
            };
            (v, label)
        })
        .collect()
}

/// Decade ticks within [lo, hi] in log10 units, labelled 1e-3 and so on.
fn log_ticks(lo: f64, hi: f64) -> Ticks {
    let (first, last) = (lo.floor() as i32, hi.ceil() as i32);
    let mantissas: &[f64] = if hi - lo < 2.0 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    (first..=last)
        .flat_map(|k| mantissas.iter().map(move |m| (*m, k)))
        .map(|(m, k)| ((m * 10f64.powi(k)).log10(), format!("{m}e{k}")))
        .filter(|(v, _)| *v >= lo && *v <= hi)
        .collect()
}

impl Figure {
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let ty = |y: f64| {
            if self.log_y {
                y.abs().max(1e-300).log10()
            } else {
                y
            }
        };
        let mut x = (f64::INFINITY, f64::NEG_INFINITY);
        let mut y = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for &(a, b) in &s.points {
                if a.is_finite() && b.is_finite() {
                    x = (x.0.min(a), x.1.max(a));
                    y = (y.0.min(ty(b)), y.1.max(ty(b)));
                }
            }
        }
        if x.0.partial_cmp(&x.1) != Some(std::cmp::Ordering::Less) {
            x = (x.0.min(0.0), x.0.max(0.0) + 1.0);
        }
        if y.0.partial_cmp(&y.1) != Some(std::cmp::Ordering::Less) {
            y = (y.0 - 1.0, y.0 + 1.0);
        }
        // headroom above the data for the legend, so it never covers a curve
        let plot_px = H - MARGIN.2 - MARGIN.3;
        let legend_px = 18.0 * self.series.len() as f64 + 12.0;
        let pad = 0.05 * (y.1 - y.0);
        let span = (y.1 - y.0 + 2.0 * pad) / (1.0 - (legend_px / plot_px).min(0.5));
        (x, (y.0 - pad, y.0 - pad + span))
    }

    /// Maps data to pixel coordinates.
    fn mapper(&self) -> impl Fn(f64, f64) -> (f64, f64) + '_ {
        let (xr, yr) = self.ranges();
        let log_y = self.log_y;
        move |x, y| {
            let yy = if log_y {
                y.abs().max(1e-300).log10()
            } else {
                y
            };
            (
                MARGIN.0 + (x - xr.0) / (xr.1 - xr.0) * (W - MARGIN.0 - MARGIN.1),
                H - MARGIN.3 - (yy - yr.0) / (yr.1 - yr.0) * (H - MARGIN.2 - MARGIN.3),
            )
        }
    }

    /// Ticks at round numbers: steps of 1, 2 or 5 × 10^k on a linear axis
    /// (about five), decades on a logarithmic one (with 2 and 5 between
    /// them when the axis spans less than two decades), each printed with
    /// the digits its step needs.
    fn tick_labels(&self) -> (Ticks, Ticks) {
        let (xr, yr) = self.ranges();
        (
            linear_ticks(xr.0, xr.1),
            if self.log_y {
                log_ticks(yr.0, yr.1)
            } else {
                linear_ticks(yr.0, yr.1)
            },
        )
    }

    /// The figure as SVG text.
    pub fn to_svg(&self) -> String {
        let map = self.mapper();
        let (xt, yt) = self.tick_labels();
        let (xr, yr) = self.ranges();
        let mut s = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{W}\" height=\"{H}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        );
        s += &format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n",
            MARGIN.0,
            MARGIN.2,
            W - MARGIN.0 - MARGIN.1,
            H - MARGIN.2 - MARGIN.3
        );
        for (v, l) in &xt {
            let (px, _) = map(*v, if self.log_y { 10f64.powf(yr.0) } else { yr.0 });
            s += &format!(
                "<text x=\"{px:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{l}</text>\n",
                H - MARGIN.3 + 16.0
            );
        }
        for (v, l) in &yt {
            let y = if self.log_y { 10f64.powf(*v) } else { *v };
            let (_, py) = map(xr.0, y);
            s += &format!(
                "<text x=\"{:.1}\" y=\"{py:.1}\" text-anchor=\"end\">{l}</text>\n",
                MARGIN.0 - 4.0
            );
        }
        s += &format!(
            "<text x=\"{}\" y=\"24\" font-size=\"14\">{}</text>\n",
            MARGIN.0, self.title
        );
        s += &format!(
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
            W / 2.0,
            H - 10.0,
            self.x_label
        );
        s += &format!(
            "<text x=\"14\" y=\"{}\" transform=\"rotate(-90 14 {})\" text-anchor=\"middle\">{}</text>\n",
            H / 2.0,
            H / 2.0,
            self.y_label
        );
        for (i, ser) in self.series.iter().enumerate() {
            let col = format!("rgb({},{},{})", ser.color[0], ser.color[1], ser.color[2]);
            if ser.dots {
                for &(x, y) in &ser.points {
                    let (px, py) = map(x, y);
                    s += &format!(
                        "<circle cx=\"{px:.1}\" cy=\"{py:.1}\" r=\"2\" fill=\"{col}\"/>\n"
                    );
                }
            } else {
                let pts: Vec<String> = ser
                    .points
                    .iter()
                    .map(|&(x, y)| {
                        let (px, py) = map(x, y);
                        format!("{px:.1},{py:.1}")
                    })
                    .collect();
                s += &format!(
                    "<polyline fill=\"none\" stroke=\"{col}\" stroke-width=\"1.2\" points=\"{}\"/>\n",
                    pts.join(" ")
                );
            }
            s += &format!(
                "<text x=\"{}\" y=\"{}\" fill=\"{col}\">{}</text>\n",
                W - MARGIN.1 - 220.0,
                MARGIN.2 + 16.0 * (i as f64 + 1.0),
                ser.name
            );
        }
        s + "</svg>\n"
    }

    /// The figure as a PNG image.
    pub fn to_image(&self) -> image::RgbImage {
        let mut img = image::RgbImage::from_pixel(W as u32, H as u32, image::Rgb([255, 255, 255]));
        let map = self.mapper();
        fn put(img: &mut image::RgbImage, x: f64, y: f64, c: [u8; 3]) {
            if x >= 0.0 && y >= 0.0 && (x as u32) < img.width() && (y as u32) < img.height() {
                img.put_pixel(x as u32, y as u32, image::Rgb(c));
            }
        }
        fn line(img: &mut image::RgbImage, a: (f64, f64), b: (f64, f64), c: [u8; 3]) {
            let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
            for i in 0..=n {
                let t = i as f64 / n as f64;
                put(img, a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t, c);
            }
        }
        let frame = [
            (MARGIN.0, MARGIN.2),
            (W - MARGIN.1, MARGIN.2),
            (W - MARGIN.1, H - MARGIN.3),
            (MARGIN.0, H - MARGIN.3),
        ];
        for i in 0..4 {
            line(&mut img, frame[i], frame[(i + 1) % 4], [68, 68, 68]);
        }
        let text = |img: &mut image::RgbImage, s: &str, x: f64, y: f64, c: [u8; 3]| {
            for (cx, cy) in font::cells(&s.to_lowercase()) {
                for dx in 0..2 {
                    for dy in 0..2 {
                        put(img, x + (2 * cx + dx) as f64, y + (2 * cy + dy) as f64, c);
                    }
                }
            }
        };
        let (xt, yt) = self.tick_labels();
        let (xr, yr) = self.ranges();
        for (v, l) in &xt {
            let (px, _) = map(*v, if self.log_y { 10f64.powf(yr.0) } else { yr.0 });
            text(
                &mut img,
                l,
                px - 6.0 * l.len() as f64,
                H - MARGIN.3 + 6.0,
                [40, 40, 40],
            );
        }
        for (v, l) in &yt {
            let y = if self.log_y { 10f64.powf(*v) } else { *v };
            let (_, py) = map(xr.0, y);
            text(
                &mut img,
                l,
                MARGIN.0 - 4.0 - 12.0 * l.len() as f64,
                py - 7.0,
                [40, 40, 40],
            );
        }
        // title on top, the y axis's title under it, the x axis's below the ticks
        let fit = |s: &str, room: f64| -> String {
            let chars = (room / 12.0) as usize;
            if s.chars().count() > chars {
                s.chars().take(chars.saturating_sub(3)).collect::<String>() + "..."
            } else {
                s.to_string()
            }
        };
        text(
            &mut img,
            &fit(&self.title, W - 16.0),
            8.0,
            4.0,
            [20, 20, 20],
        );
        text(
            &mut img,
            &fit(&self.y_label, W - MARGIN.0),
            8.0,
            22.0,
            [40, 40, 40],
        );
        let xl = fit(&self.x_label, W);
        text(
            &mut img,
            &xl,
            0.5 * (W - 12.0 * xl.chars().count() as f64),
            H - 18.0,
            [40, 40, 40],
        );
        for (i, ser) in self.series.iter().enumerate() {
            let pts: Vec<(f64, f64)> = ser.points.iter().map(|&(x, y)| map(x, y)).collect();
            if ser.dots {
                for p in &pts {
                    for dx in -1..=1 {
                        for dy in -1..=1 {
                            put(&mut img, p.0 + dx as f64, p.1 + dy as f64, ser.color);
                        }
                    }
                }
            } else {
                for w in pts.windows(2) {
                    line(&mut img, w[0], w[1], ser.color);
                }
            }
            let y = MARGIN.2 + 6.0 + 18.0 * i as f64;
            line(
                &mut img,
                (W - 250.0, y + 7.0),
                (W - 230.0, y + 7.0),
                ser.color,
            );
            text(&mut img, &ser.name, W - 224.0, y, ser.color);
        }
        img
    }

    /// Writes the figure as SVG or PNG by the extension of `path`.
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
        {
            Some(e) if e == "svg" => std::fs::write(path, self.to_svg()),
            Some(e) if e == "png" => self.to_image().save(path).map_err(std::io::Error::other),
            _ => Err(std::io::Error::other(format!(
                "{}: expected a .svg or .png file",
                path.display()
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{linear_ticks, log_ticks};

    #[test]
    fn ticks_fall_at_round_numbers() {
        let labels = |t: super::Ticks| t.into_iter().map(|(_, l)| l).collect::<Vec<_>>();
        assert_eq!(labels(linear_ticks(0.269, 47.26)), ["10", "20", "30", "40"]);
        assert_eq!(
            labels(linear_ticks(-0.041, 0.043)),
            ["-0.04", "-0.02", "0", "0.02", "0.04"]
        );
        assert_eq!(
            labels(log_ticks(-6.4, 2.3)),
            [
                "1e-6", "1e-5", "1e-4", "1e-3", "1e-2", "1e-1", "1e0", "1e1", "1e2"
            ]
        );
        // under two decades, 2 and 5 between them
        assert_eq!(
            labels(log_ticks(-3.1, -1.9)),
            ["1e-3", "2e-3", "5e-3", "1e-2"]
        );
    }
}
