//! The texture the 3D view is drawn into, shown by egui in the central panel
//! (the window and `render --ui` alike). It is plain 8-bit RGBA: the scene
//! shader encodes to sRGB itself there, so egui samples the bytes it expects
//! and no sRGB re-view of the texture is needed (which the GL backend lacks).

use crate::render::{Camera, FrameData, Gpu, Offscreen, Renderer};

/// The 3D view's colour format.
pub const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The 3D view's texture and its egui id.
pub struct ViewTarget {
    target: Offscreen,
    id: egui::TextureId,
}

impl ViewTarget {
    /// The target, made or remade at `size` (px) when it is not that size;
    /// the egui id stays the same across resizes. The size is held within
    /// `screen` (px), the window or picture it is shown in: egui's first
    /// pass after a change of scale can report a view of any size.
    pub fn ensure(
        slot: &mut Option<Self>,
        gpu: &Gpu,
        egui_renderer: &mut egui_wgpu::Renderer,
        size: (u32, u32),
        screen: (u32, u32),
    ) -> egui::TextureId {
        let max = gpu.max_texture_side();
        let size = (
            size.0.clamp(1, screen.0.clamp(1, max)),
            size.1.clamp(1, screen.1.clamp(1, max)),
        );
        match slot {
            Some(v) if v.target.size == size => v.id,
            Some(v) => {
                v.target = Offscreen::with_format(&gpu.device, size.0, size.1, VIEW_FORMAT);
                egui_renderer.update_egui_texture_from_wgpu_texture(
                    &gpu.device,
                    &v.target.view,
                    wgpu::FilterMode::Nearest,
                    v.id,
                );
                v.id
            }
            None => {
                let target = Offscreen::with_format(&gpu.device, size.0, size.1, VIEW_FORMAT);
                // nearest: the texture is the view's size, one texel a pixel
                let id = egui_renderer.register_native_texture(
                    &gpu.device,
                    &target.view,
                    wgpu::FilterMode::Nearest,
                );
                slot.insert(Self { target, id }).id
            }
        }
    }

    /// Draws `frame` through `camera` into the texture.
    pub fn draw(
        &self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        enc: &mut wgpu::CommandEncoder,
        frame: &FrameData,
        camera: &Camera,
    ) {
        renderer.prepare(&gpu.device, &gpu.queue, frame, camera, self.target.size);
        renderer.render(enc, &self.target.view, frame.clear_color);
    }
}
