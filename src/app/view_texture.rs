//! The 3D view as an egui texture (egui's native-texture pattern): each
//! frame the `Renderer` draws the picture into a texture the size of the
//! central panel, registered once with egui-wgpu, and the central panel
//! shows it as an image (`ui::view3d`), under the overlay text and the
//! beams' labels. egui then draws the whole window in one pass, so a
//! screenshot or a GIF frame is that pass drawn again into another target.

use crate::render::{Camera, DrawData, FrameData, Gpu, Renderer};

/// What the 3D view is drawn in: plain 8-bit RGBA, which egui samples as
/// sRGB-encoded colour (the scene shader encodes it itself).
pub const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The picture's renderer, its draw data and the texture egui shows.
pub struct View3dTexture {
    renderer: Renderer,
    draw: DrawData,
    texture: wgpu::TextureView,
    size_px: (u32, u32),
    id: egui::TextureId,
}

impl View3dTexture {
    /// A renderer at `samples` per pixel and a first (1×1) texture,
    /// registered with `egui_renderer`: its id is the one the central panel
    /// shows from the first frame on.
    pub fn new(gpu: &Gpu, egui_renderer: &mut egui_wgpu::Renderer, samples: u32) -> Self {
        let texture = create_texture(&gpu.device, (1, 1));
        let id =
            egui_renderer.register_native_texture(&gpu.device, &texture, wgpu::FilterMode::Linear);
        Self {
            renderer: Renderer::with_samples(&gpu.device, VIEW_FORMAT, samples),
            draw: DrawData::default(),
            texture,
            size_px: (1, 1),
            id,
        }
    }

    /// The texture's id in egui.
    pub fn id(&self) -> egui::TextureId {
        self.id
    }

    /// Records the drawing of `frame` seen by `camera` into the texture, at
    /// `size_px` (the central panel's size in physical pixels): a new size
    /// makes a new texture under the same id.
    pub fn draw(
        &mut self,
        gpu: &Gpu,
        egui_renderer: &mut egui_wgpu::Renderer,
        enc: &mut wgpu::CommandEncoder,
        frame: &FrameData,
        camera: &Camera,
        size_px: (u32, u32),
    ) {
        let side = gpu.max_texture_side();
        let size_px = (size_px.0.clamp(1, side), size_px.1.clamp(1, side));
        if size_px != self.size_px {
            self.texture = create_texture(&gpu.device, size_px);
            self.size_px = size_px;
            egui_renderer.update_egui_texture_from_wgpu_texture(
                &gpu.device,
                &self.texture,
                wgpu::FilterMode::Linear,
                self.id,
            );
        }
        self.renderer
            .draw_data(&mut self.draw, frame, camera, size_px, None);
        self.renderer.upload(&gpu.device, &gpu.queue, &self.draw);
        self.renderer
            .render(enc, &self.texture, &self.draw, frame.clear_color);
    }
}

/// A colour texture the renderer draws into and egui samples.
fn create_texture(device: &wgpu::Device, (w, h): (u32, u32)) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("3D view"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: VIEW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
        .create_view(&Default::default())
}
