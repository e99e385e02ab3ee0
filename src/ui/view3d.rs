//! The 3D view as an egui widget: the central panel paints the app's paint
//! callback over its rectangle, which copies in the picture the app drew
//! into a texture of the panel's size (egui's custom-3D pattern,
//! `app::view_texture`), and the camera and the hub
//! jog are driven by egui's pointer input on it, so a kittest harness drives
//! them exactly as a window does. The picture's overlay text (the legend's
//! numbers, the grid's scale) is painted here with egui's font.
//!
//! - drag: orbit; right or middle drag: pan; scroll: zoom;
//! - Shift+drag: the hub jogs to the point of its plane under the pointer;
//! - Ctrl+drag (⌘ on a Mac) from a beam's tip: the tip is pulled aside,
//!   and let go it rings (the sandbox maps the pointer to the pull).
//!
//! What a drag does is decided by the modifier held when it starts, so a
//! key pressed or let go halfway does not turn an orbit into a pull.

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
    /// What the primary drag under way does, chosen at its start.
    drag: Option<Drag>,
}

/// What a primary-button drag in the view does.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Drag {
    Orbit,
    Jog,
    /// A pull, from where the press was (points).
    Pull(egui::Pos2),
}

impl Default for View3d {
    fn default() -> Self {
        Self {
            rect: egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 800.0)),
            texts: Vec::new(),
            picture: None,
            drag: None,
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

/// What the pointer asked of the scene this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointerInput {
    /// Nothing.
    None,
    /// Shift+drag: jog the hub to this point (m).
    JogTo([f64; 2]),
    /// The jog's drag ended: the hub is let go.
    JogReleased,
    /// Ctrl+drag: the tip pulled toward the pointer `at`, in a drag that
    /// started at `from` (screen points).
    Pull {
        /// Where the drag started.
        from: egui::Pos2,
        /// Where the pointer is.
        at: egui::Pos2,
    },
    /// The pull's drag ended: the tip is let go.
    PullReleased,
}

/// The central panel: the picture, its overlay text and the camera's input.
pub fn view3d_ui(ui: &mut egui::Ui, view: &mut View3d, camera: &mut Camera) -> PointerInput {
    let mut input = PointerInput::None;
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
            // decided once a drag, at its first frame (or the first one
            // this view saw of it)
            let primary = resp.dragged_by(egui::PointerButton::Primary);
            if resp.drag_started_by(egui::PointerButton::Primary)
                || (primary && view.drag.is_none())
            {
                let m = ui.input(|i| i.modifiers);
                log::debug!("3D view drag with {m:?}");
                let from = ui
                    .input(|i| i.pointer.press_origin())
                    .or_else(|| resp.interact_pointer_pos())
                    .unwrap_or(rect.center());
                view.drag = Some(if m.command {
                    Drag::Pull(from)
                } else if m.shift {
                    Drag::Jog
                } else {
                    Drag::Orbit
                });
            }
            if resp.dragged_by(egui::PointerButton::Primary) {
                let at = resp.interact_pointer_pos();
                match (view.drag, at) {
                    (Some(Drag::Jog), Some(p)) => {
                        let local = p - rect.min;
                        if let Some(v) = camera.pick_plane_z(local.x, local.y, w, h, 0.0) {
                            input = PointerInput::JogTo([f64::from(v.x), f64::from(v.y)]);
                        }
                    }
                    (Some(Drag::Pull(from)), Some(at)) => input = PointerInput::Pull { from, at },
                    _ => {
                        let d = resp.drag_delta();
                        camera.orbit(d.x, d.y);
                    }
                }
            } else if resp.dragged_by(egui::PointerButton::Secondary)
                || resp.dragged_by(egui::PointerButton::Middle)
            {
                let d = resp.drag_delta();
                camera.pan(d.x, d.y);
            }
            if resp.drag_stopped() {
                input = match view.drag.take() {
                    Some(Drag::Pull(_)) => PointerInput::PullReleased,
                    Some(Drag::Jog) => PointerInput::JogReleased,
                    _ => PointerInput::None,
                };
            }
            if resp.hovered() {
                let scroll = ui.input(|i| i.smooth_scroll_delta.y);
                if scroll != 0.0 {
                    camera.zoom(scroll / 50.0);
                }
            }
        });
    input
}
