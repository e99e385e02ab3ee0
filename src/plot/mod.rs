//! Line figures for reports (`identify --plot`): a decay with its fit, peaks
//! and envelope over its spectrum; a frequency response (magnitude, phase,
//! coherence) with its modal fit; a measured against a simulated deflection.
//! A figure is a title over panels stacked top to bottom; each panel has its
//! axes (linear or logarithmic), curves, a legend kept clear of the data by
//! headroom, and markers (a vertical line with a label, as for a fitted
//! mode's f and ζ) whose labels are stacked so they never overlap.
//!
//! The layout is worked out once (`figure`) and drawn as SVG text
//! (`svg.rs`) or as a PNG (`raster.rs`, text from egui's own font), chosen
//! by the file's extension.

mod figure;
pub mod heatmap;
mod raster;
mod svg;
pub mod text;
mod ticks;

pub use figure::{Figure, MAIN_PANEL_PX, Marker, Panel, SIDE_PANEL_PX, Series};
pub use ticks::{round_step, round_ticks, significant, tick_label};

use std::path::Path;

impl Figure {
    /// The figure as SVG text.
    pub fn to_svg(&self) -> String {
        svg::render(self)
    }

    /// The figure as a PNG image.
    pub fn to_image(&self) -> image::RgbImage {
        raster::render(self)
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
