//! The 3D view as an egui widget: the central panel paints the app's paint
//! callback over its rectangle, which copies in the picture the app drew
//! into a texture of the panel's size (egui's custom-3D pattern,
//! `app::view_texture`), and the camera and the hub
//! jog are driven by egui's pointer input on it, so a kittest harness drives
//! them exactly as a window does. The picture's overlay text (the legend's
//! numbers, the grid's scale) is painted here with egui's font.
//!
//! - drag: orbit; right or middle drag: pan; scroll: zoom;
//! - Shift+drag: the hub jogs to the point of its plane under the pointer.

use std::any::Any;
use std::sync::Arc;

use crate::render::{Camera, OverlayText};

/// The 3D view's place on screen and what is drawn in it.
#[derive(Debug, Clone)]
pub struct View3d {
    /// The central panel's rectangle (points), as of the last egui pass:
    /// the app draws the picture there.
    pub rect: egui::Rect,
    /// The picture's overlay text, as of the last `Sandbox::frame`.
    pub texts: Vec<OverlayText>,
    /// The paint callback that puts the picture in the panel (the app's,
    /// `app::view_texture`; none without a GPU, as in the UI tests: the
    /// panel then shows the text alone).
    pub picture: Option<Arc<dyn Any + Send + Sync>>,
}

impl Default for View3d {
    fn default() -> Self {
        Self {
            rect: egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 800.0)),
            texts: Vec::new(),
            picture: None,
        }
    }
}

impl View3d {
    /// The view's size in physical pixels at `pixels_per_point` (the
    /// picture's texture), at least 1×1.
    pub fn size_px(&self, pixels_per_point: f32) -> (u32, u32) {
        let s = self.rect.size() * pixels_per_point;
        (s.x.round().max(1.0) as u32, s.y.round().max(1.0) as u32)
    }
}

/// What the pointer did to the hub this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JogInput {
    /// Nothing.
    None,
    /// Shift+drag: jog the hub to this point (m).
    To([f64; 2]),
    /// The drag ended: the hub is let go.
    Released,
}

/// The central panel: the picture, its overlay text and the camera's input.
pub fn view3d_ui(ui: &mut egui::Ui, view: &mut View3d, camera: &mut Camera) -> JogInput {
    let mut jog = JogInput::None;
    egui::CentralPanel::default()
        .frame(egui::Frame::NONE)
        .show(ui, |ui| {
            let (rect, resp) =
                ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
            view.rect = rect;
            let painter = ui.painter_at(rect);
            if let Some(callback) = &view.picture {
                painter.add(egui::PaintCallback {
                    rect,
                    callback: callback.clone(),
                });
            }
            for t in &view.texts {
                let size = t.size_px(rect.height());
                let font = egui::FontId::proportional(size);
                let [r, g, b] = t.srgb8();
                let galley =
                    painter.layout_no_wrap(t.text.clone(), font, egui::Color32::from_rgb(r, g, b));
                let (x, y) = t.top_left_px(rect.width(), rect.height(), galley.size().x, size);
                painter.galley(rect.min + egui::vec2(x, y), galley, egui::Color32::WHITE);
            }
            let (w, h) = (rect.width().max(1.0) as u32, rect.height().max(1.0) as u32);
            let shift = ui.input(|i| i.modifiers.shift);
            if resp.dragged_by(egui::PointerButton::Primary) {
                if shift {
                    if let Some(p) = resp.interact_pointer_pos() {
                        let local = p - rect.min;
                        if let Some(v) = camera.pick_plane_z(local.x, local.y, w, h, 0.0) {
                            jog = JogInput::To([f64::from(v.x), f64::from(v.y)]);
                        }
                    }
                } else {
                    let d = resp.drag_delta();
                    camera.orbit(d.x, d.y);
                }
            } else if resp.dragged_by(egui::PointerButton::Secondary)
                || resp.dragged_by(egui::PointerButton::Middle)
            {
                let d = resp.drag_delta();
                camera.pan(d.x, d.y);
            }
            if resp.drag_stopped() {
                jog = JogInput::Released;
            }
            if resp.hovered() {
                let scroll = ui.input(|i| i.smooth_scroll_delta.y);
                if scroll != 0.0 {
                    camera.zoom(scroll / 50.0);
                }
            }
        });
    jog
}
