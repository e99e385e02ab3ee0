//! Offscreen frames to PNG, through the same renderer the window uses.

use std::path::{Path, PathBuf};

use crate::render::offscreen::OFFSCREEN_FORMAT;
use crate::render::{Camera, FrameData, Gpu, GpuError, Offscreen, Renderer};

/// A headless drawing context: a device, a renderer and a target of one size.
#[derive(Debug)]
pub struct Headless {
    /// The device.
    pub gpu: Gpu,
    /// The renderer (sRGB offscreen format).
    pub renderer: Renderer,
    /// The target.
    pub target: Offscreen,
}

impl Headless {
    /// Opens a device and a `width`×`height` target.
    pub fn new(width: u32, height: u32) -> Result<Self, GpuError> {
        let gpu = Gpu::headless()?;
        let renderer = Renderer::new(&gpu.device, OFFSCREEN_FORMAT);
        let target = Offscreen::new(&gpu.device, width, height);
        Ok(Self {
            gpu,
            renderer,
            target,
        })
    }

    /// Renders one frame and reads it back.
    pub fn render(
        &mut self,
        frame: &FrameData,
        camera: &Camera,
    ) -> Result<image::RgbaImage, GpuError> {
        let size = self.target.size;
        self.renderer
            .prepare(&self.gpu.device, &self.gpu.queue, frame, camera, size);
        let mut enc = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("headless frame"),
            });
        self.renderer
            .render(&mut enc, &self.target.view, frame.clear_color);
        self.target.copy_to_buffer(&mut enc);
        self.gpu.queue.submit([enc.finish()]);
        self.target.read(&self.gpu)
    }
}

/// Writes an image as PNG at `dir/name`, creating `dir`.
pub fn save_png(img: &image::RgbaImage, dir: &Path, name: &str) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join(name);
    img.save(&path).map_err(std::io::Error::other)?;
    Ok(path)
}
