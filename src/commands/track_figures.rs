//! The figure of a track (`track --plot`, `identify VIDEO --plot`): the
//! first frame with each marker ringed and numbered (the tip's in amber,
//! the clamp's in blue) and the tip's whole path dotted over it, above the
//! tip's deflection (and the clamp's motion) over time. PNG or SVG by the
//! file's extension; the SVG carries the frame as an embedded PNG.

use std::path::Path;

use base64::Engine as _;
use beamlab::plot::{Figure, Panel, Series, text};
use beamlab::track::Track;
use image::RgbImage;

/// The frame's picture at most this wide and high (px).
const FRAME_BOX_PX: (f64, f64) = (960.0, 540.0);
/// The tip's colour (amber), the clamp's (blue), any other marker's (green).
const TIP_RGB: [u8; 3] = [255, 176, 0];
const HUB_RGB: [u8; 3] = [40, 110, 255];
const OTHER_RGB: [u8; 3] = [40, 200, 90];

/// A track's figure: the marked first frame over the track's curves.
pub(crate) struct TrackFigure {
    frame: RgbImage,
    curves: Vec<Figure>,
}

/// Sets the pixel at (x, y) if it is on the image.
fn put(img: &mut RgbImage, x: i64, y: i64, c: [u8; 3]) {
    if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
        img.put_pixel(x as u32, y as u32, image::Rgb(c));
    }
}

/// A ring of radius `r` and width 2 px around (x, y).
fn ring(img: &mut RgbImage, (x, y): (f64, f64), r: f64, c: [u8; 3]) {
    let steps = (std::f64::consts::TAU * r * 2.0).ceil() as usize;
    for k in 0..steps {
        let a = std::f64::consts::TAU * k as f64 / steps as f64;
        for dr in [0.0, 1.0] {
            put(
                img,
                (x + (r + dr) * a.cos()) as i64,
                (y + (r + dr) * a.sin()) as i64,
                c,
            );
        }
    }
}

/// The first frame scaled into [`FRAME_BOX_PX`], each marker ringed and
/// numbered, the tip's path dotted.
fn marked_frame(track: &Track) -> RgbImage {
    let f = &track.first_frame;
    let img = RgbImage::from_raw(f.width as u32, f.height as u32, f.to_rgb8()).unwrap_or_default();
    let k = (FRAME_BOX_PX.0 / f.width as f64).min(FRAME_BOX_PX.1 / f.height as f64);
    let (w, h) = (
        (f.width as f64 * k).round().max(1.0),
        (f.height as f64 * k).round().max(1.0),
    );
    let mut img = image::imageops::resize(
        &img,
        w as u32,
        h as u32,
        image::imageops::FilterType::Triangle,
    );
    let tip = &track.points[track.tip];
    for (x, y) in tip
        .x_px
        .iter()
        .zip(&tip.y_px)
        .filter(|(x, _)| x.is_finite())
    {
        put(&mut img, (x * k) as i64, (y * k) as i64, TIP_RGB);
    }
    for (i, p) in track.points.iter().enumerate() {
        let (x, y) = p.start_px();
        let (colour, role) = if i == track.tip {
            (TIP_RGB, " tip")
        } else if Some(i) == track.hub {
            (HUB_RGB, " clamp")
        } else {
            (OTHER_RGB, "")
        };
        let r = (p.model.radius_px * k + 6.0).max(8.0);
        ring(&mut img, (x * k, y * k), r, colour);
        let label = format!("{}{role}", i + 1);
        let lx = (x * k + r + 4.0).min(w - text::width_px(&label, 16.0) - 2.0);
        text::draw(&mut img, &label, lx, (y * k - 8.0).max(0.0), 16.0, colour);
    }
    img
}

/// The track's curves: the tip's deflection, and the clamp's motion.
fn curves(track: &Track) -> Figure {
    let unit = track.scale.unit();
    let series = |v: &[f64], name: &str, color: [u8; 3]| Series {
        name: name.into(),
        points: track
            .t_s
            .iter()
            .zip(v)
            .filter(|(_, y)| y.is_finite())
            .map(|(t, y)| (*t, *y))
            .collect(),
        color,
        dots: false,
    };
    let mut lines = vec![series(
        &track.deflection,
        &format!("marker {} (tip), relative to the clamp", track.tip + 1),
        [200, 120, 0],
    )];
    if let (Some(h), Some(m)) = (track.hub, &track.hub_motion) {
        lines.push(series(
            m,
            &format!("marker {} (clamp)", h + 1),
            [40, 90, 220],
        ));
    }
    Figure {
        title: format!(
            "Track of {}: {} frames at {} fps",
            track.source_name,
            track.t_s.len(),
            beamlab::ident::format_rate(track.info.fps)
        ),
        panels: vec![Panel::new(
            "time (s)",
            &format!("deflection along the tip's path ({unit})"),
            lines,
        )],
    }
}

/// The figure of `track`, with `more` (the identification's fit) below:
/// its lengths in pixels where the track has no scale (the record's
/// numbers are pixels then, though the fit's figure says metres).
pub(crate) fn track_figure(track: &Track, mut more: Option<Figure>) -> TrackFigure {
    if track.scale.mm_per_px().is_none() {
        for p in more.iter_mut().flat_map(|f| f.panels.iter_mut()) {
            p.y_label = p.y_label.replace("(m)", "(px)");
        }
    }
    TrackFigure {
        frame: marked_frame(track),
        curves: std::iter::once(curves(track)).chain(more).collect(),
    }
}

impl TrackFigure {
    /// The figure as one PNG image: the frame centred over the curves.
    fn to_image(&self) -> RgbImage {
        let plots: Vec<RgbImage> = self.curves.iter().map(Figure::to_image).collect();
        let w = plots
            .iter()
            .map(|p| p.width())
            .fold(self.frame.width(), u32::max);
        let h = self.frame.height() + plots.iter().map(|p| p.height()).sum::<u32>();
        let mut out = RgbImage::from_pixel(w, h, image::Rgb([255; 3]));
        let x0 = (w - self.frame.width()) / 2;
        image::imageops::replace(&mut out, &self.frame, i64::from(x0), 0);
        let mut top = self.frame.height();
        for p in &plots {
            image::imageops::replace(&mut out, p, 0, i64::from(top));
            top += p.height();
        }
        out
    }

    /// The figure as SVG: the frame as an embedded PNG over the curves'
    /// own SVG.
    fn to_svg(&self) -> Result<String, std::io::Error> {
        let mut png = Vec::new();
        self.frame
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .map_err(std::io::Error::other)?;
        let size = |inner: &str, key: &str| -> f64 {
            inner
                .split_once(&format!("{key}=\""))
                .and_then(|(_, rest)| rest.split('"').next())
                .and_then(|v| v.parse().ok())
                .unwrap_or(0.0)
        };
        let (fw, fh) = (self.frame.width() as f64, self.frame.height() as f64);
        let (mut w, mut top, mut nested) = (fw, fh, String::new());
        for c in &self.curves {
            let inner = c.to_svg();
            nested.push_str(&inner.replacen("<svg ", &format!("<svg y=\"{top}\" "), 1));
            w = w.max(size(&inner, "width"));
            top += size(&inner, "height");
        }
        Ok(format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{top}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<image x=\"{:.0}\" y=\"0\" width=\"{fw}\" height=\"{fh}\" href=\"data:image/png;base64,{}\"/>\n{nested}</svg>\n",
            (w - fw) / 2.0,
            base64::engine::general_purpose::STANDARD.encode(&png),
        ))
    }

    /// Writes the figure as PNG or SVG by the extension of `path`.
    pub(crate) fn save(&self, path: &Path) -> std::io::Result<()> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
        {
            Some(e) if e == "svg" => std::fs::write(path, self.to_svg()?),
            Some(e) if e == "png" => self.to_image().save(path).map_err(std::io::Error::other),
            _ => Err(std::io::Error::other(format!(
                "{}: expected a .svg or .png file",
                path.display()
            ))),
        }
    }
}
