//! The window's backdrop: the panels' flat colour is the egui pass's clear,
//! and the panels themselves fill nothing. A software rasterizer pays for
//! every pixel egui fills (its shader samples the font atlas and blends,
//! even for a flat rectangle), and the side and plot panels' fills were
//! over half of the pixels egui drew at 1280×800; a clear costs next to
//! nothing. The picture is the same: each theme's panel colour, taken from
//! egui's own style before the panels are told to leave it out.

/// Each theme's panel colour, and how the target stores colour.
#[derive(Debug, Clone, Copy)]
pub struct Backdrop {
    /// The dark and the light theme's panel fill.
    fills: [egui::Color32; 2],
    /// The target encodes sRGB on store (the clear is then given linear).
    srgb_target: bool,
}

impl Backdrop {
    /// Takes each theme's panel fill from `ctx`'s styles and leaves the
    /// panels' own fill out (transparent: the tessellator draws nothing
    /// for it), for a target of `format`.
    pub fn take_panel_fill(ctx: &egui::Context, format: wgpu::TextureFormat) -> Self {
        let fills =
            [egui::Theme::Dark, egui::Theme::Light].map(|t| ctx.style_of(t).visuals.panel_fill);
        ctx.all_styles_mut(|s| s.visuals.panel_fill = egui::Color32::TRANSPARENT);
        Self {
            fills,
            srgb_target: format.is_srgb(),
        }
    }

    /// The clear colour for `theme`.
    pub fn clear(&self, theme: egui::Theme) -> wgpu::Color {
        let c = self.fills[usize::from(theme == egui::Theme::Light)];
        clear_color(c, self.srgb_target)
    }
}

/// `c` as a clear value: its sRGB bytes as they are on a plain 8-bit
/// target, decoded to linear on one that encodes on store.
fn clear_color(c: egui::Color32, srgb_target: bool) -> wgpu::Color {
    let [r, g, b, a] = if srgb_target {
        egui::Rgba::from(c).to_array()
    } else {
        c.to_array().map(|x| f32::from(x) / 255.0)
    };
    wgpu::Color {
        r: f64::from(r),
        g: f64::from(g),
        b: f64::from(b),
        a: f64::from(a),
    }
}

/// egui's pass over a target the picture is already drawn into, cleared
/// to `clear` (the panels' colour) first.
pub fn egui_pass<'a>(
    enc: &'a mut wgpu::CommandEncoder,
    target: &'a wgpu::TextureView,
    clear: wgpu::Color,
) -> wgpu::RenderPass<'a> {
    enc.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("egui pass"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clear_is_each_themes_panel_colour_and_the_panels_fill_nothing() {
        let ctx = egui::Context::default();
        let dark = ctx.style_of(egui::Theme::Dark).visuals.panel_fill;
        let light = ctx.style_of(egui::Theme::Light).visuals.panel_fill;
        assert_ne!(dark, light);
        let b = Backdrop::take_panel_fill(&ctx, wgpu::TextureFormat::Bgra8Unorm);
        for t in [egui::Theme::Dark, egui::Theme::Light] {
            assert_eq!(
                ctx.style_of(t).visuals.panel_fill,
                egui::Color32::TRANSPARENT
            );
        }
        let c = b.clear(egui::Theme::Dark);
        assert!(
            (c.r * 255.0 - f64::from(dark.r())).abs() < 1e-4 && c.a == 1.0,
            "{c:?} for {dark:?}"
        );
        let c = b.clear(egui::Theme::Light);
        assert!((c.g * 255.0 - f64::from(light.g())).abs() < 1e-4);
        // on an sRGB target the same colour, decoded: mid grey 128 is 0.216
        let grey = clear_color(egui::Color32::from_gray(128), true);
        assert!((grey.r - 0.2158605).abs() < 1e-4, "{}", grey.r);
    }
}
