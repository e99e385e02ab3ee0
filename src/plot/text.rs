//! Text for the figures: the sans-serif face egui ships (Ubuntu Light, with
//! Greek and superscripts, so ζ and s² print as such), measured and
//! rasterised with anti-aliasing by ab_glyph. One face for the PNG's pixels
//! and for the widths every layout decision uses, so what is measured is
//! what is drawn.

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};

/// The face, parsed once.
fn face() -> &'static FontRef<'static> {
    static FACE: OnceLock<FontRef<'static>> = OnceLock::new();
    FACE.get_or_init(|| {
        FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT)
            .expect("egui's bundled font parses")
    })
}

/// The name of the face, for SVG's font-family.
pub const FAMILY: &str = "Ubuntu, 'DejaVu Sans', sans-serif";

/// Width (px) of `s` at `size_px`.
pub fn width_px(s: &str, size_px: f64) -> f64 {
    let f = face().as_scaled(PxScale::from(size_px as f32));
    let mut w = 0.0f32;
    let mut prev = None;
    for c in s.chars() {
        let id = f.glyph_id(c);
        if let Some(p) = prev {
            w += f.kern(p, id);
        }
        w += f.h_advance(id);
        prev = Some(id);
    }
    f64::from(w)
}

/// Whether the face has a glyph for every character of `s`.
pub fn covers(s: &str) -> bool {
    s.chars()
        .all(|c| c.is_whitespace() || face().glyph_id(c).0 != 0)
}

/// Calls `put(x, y, coverage)` for every pixel `s` covers, its top-left
/// corner at (`x`, `top`) px.
fn rasterize(s: &str, x: f64, top: f64, size_px: f64, mut put: impl FnMut(i64, i64, f32)) {
    let f = face().as_scaled(PxScale::from(size_px as f32));
    let baseline = top as f32 + f.ascent();
    let mut pen = x as f32;
    let mut prev = None;
    for c in s.chars() {
        let id = f.glyph_id(c);
        if let Some(p) = prev {
            pen += f.kern(p, id);
        }
        let glyph = id.with_scale_and_position(f.scale(), point(pen, baseline));
        pen += f.h_advance(id);
        prev = Some(id);
        let Some(outline) = f.outline_glyph(glyph) else {
            continue;
        };
        let b = outline.px_bounds();
        outline.draw(|gx, gy, cover| {
            put(
                b.min.x as i64 + i64::from(gx),
                b.min.y as i64 + i64::from(gy),
                cover.clamp(0.0, 1.0),
            )
        });
    }
}

/// Draws `s` with its top-left corner at (`x`, `top`) px on an RGB or RGBA
/// image: its coverage blended over the colour channels (alpha kept).
pub fn draw<P>(
    img: &mut image::ImageBuffer<P, Vec<u8>>,
    s: &str,
    x: f64,
    top: f64,
    size_px: f64,
    rgb: [u8; 3],
) where
    P: image::Pixel<Subpixel = u8>,
{
    let (w, h) = (i64::from(img.width()), i64::from(img.height()));
    rasterize(s, x, top, size_px, |px, py, a| {
        if px < 0 || py < 0 || px >= w || py >= h {
            return;
        }
        let dst = img.get_pixel_mut(px as u32, py as u32).channels_mut();
        for (d, c) in dst.iter_mut().zip(rgb) {
            *d = (f32::from(*d) * (1.0 - a) + f32::from(c) * a).round() as u8;
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_face_has_what_the_figures_print() {
        assert!(covers("f1 2.630 Hz, ζ 0.0080 |H| (s²) −180° γ²"));
        // wider text measures wider, and width scales with the size
        let (a, b) = (width_px("10", 13.0), width_px("1000", 13.0));
        assert!(b > 1.8 * a, "{a} {b}");
        assert!((width_px("1000", 26.0) / b - 2.0).abs() < 0.05);
    }

    #[test]
    fn drawn_text_lands_where_it_was_measured() {
        let mut img = image::RgbImage::from_pixel(200, 40, image::Rgb([255, 255, 255]));
        draw(&mut img, "Hz 50", 10.0, 5.0, 16.0, [0, 0, 0]);
        let inked: Vec<u32> = img
            .enumerate_pixels()
            .filter(|(_, _, p)| p.0[0] < 128)
            .map(|(x, _, _)| x)
            .collect();
        let (lo, hi) = (*inked.iter().min().unwrap(), *inked.iter().max().unwrap());
        let w = width_px("Hz 50", 16.0);
        assert!((10..=13).contains(&lo), "{lo}");
        assert!(
            (f64::from(hi) - (10.0 + w)).abs() < 3.0,
            "{hi} vs {}",
            10.0 + w
        );
    }
}
