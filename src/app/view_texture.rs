//! The 3D view in egui's central panel, as egui's custom-3D pattern draws
//! it: each frame the `Renderer` draws the picture into a texture the size
//! of the central panel, and the panel paints an egui paint callback over
//! its rectangle whose `paint` copies that texture, texel for texel, inside
//! egui's own render pass (`render::Blit`). egui then draws the whole
//! window, panels and picture, in one pass, so a screenshot or a GIF frame
//! is that pass drawn again into another target.

use std::any::Any;
use std::sync::Arc;

use crate::render::{Blit, Camera, DrawData, FrameData, Gpu, Renderer};

/// What the 3D view is drawn in: plain 8-bit RGBA, holding sRGB-encoded
/// colour (the scene shader encodes it itself).
pub const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// egui-wgpu's options for the sandbox's window: no dithering. The panels
/// are flat colours and the picture is copied as whole 8-bit values, so
/// dithering would change nothing on screen but cost a noise computation
/// per pixel.
pub fn egui_options() -> egui_wgpu::RendererOptions {
    egui_wgpu::RendererOptions {
        dithering: false,
        ..Default::default()
    }
}

/// The picture's renderer, its draw data and the texture it draws into.
pub struct View3dTexture {
    renderer: Renderer,
    draw: DrawData,
    texture: wgpu::TextureView,
    size_px: (u32, u32),
}

/// The paint callback's work inside egui's pass: the copy of the picture
/// (kept in egui-wgpu's callback resources, where `paint` finds it).
struct PictureCopy;

impl egui_wgpu::CallbackTrait for PictureCopy {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(blit) = resources.get::<Blit>() {
            blit.draw(pass);
        }
    }
}

impl View3dTexture {
    /// A renderer at `samples` per pixel, a first (1×1) texture, and the
    /// copy onto egui's targets of `target_format`, handed to `egui_renderer`.
    pub fn new(
        gpu: &Gpu,
        egui_renderer: &mut egui_wgpu::Renderer,
        samples: u32,
        target_format: wgpu::TextureFormat,
    ) -> Self {
        let texture = create_texture(&gpu.device, (1, 1));
        let mut blit = Blit::new(&gpu.device, target_format);
        blit.set_source(&gpu.device, &texture);
        egui_renderer.callback_resources.insert(blit);
        Self {
            renderer: Renderer::with_samples(&gpu.device, VIEW_FORMAT, samples),
            draw: DrawData::default(),
            texture,
            size_px: (1, 1),
        }
    }

    /// The paint callback the central panel paints over its rectangle
    /// (`ui::view3d::View3d::picture`).
    pub fn callback() -> Arc<dyn Any + Send + Sync> {
        egui_wgpu::Callback::new_paint_callback(egui::Rect::NOTHING, PictureCopy).callback
    }

    /// Records the drawing of `frame` seen by `camera` into the texture, at
    /// `size_px` (the central panel's size in physical pixels): a new size
    /// makes a new texture, which the copy then reads.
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
            if let Some(blit) = egui_renderer.callback_resources.get_mut::<Blit>() {
                blit.set_source(&gpu.device, &self.texture);
            }
        }
        self.renderer
            .draw_data(&mut self.draw, frame, camera, size_px);
        self.renderer.upload(&gpu.device, &gpu.queue, &self.draw);
        self.renderer
            .render(enc, &self.texture, &self.draw, frame.clear_color);
    }
}

/// A colour texture the renderer draws into and the copy reads.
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
