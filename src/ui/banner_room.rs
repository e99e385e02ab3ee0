//! The room the banner over the 3D view leaves the windows: its rectangle,
//! kept in egui's memory as it was last drawn, and the screen below it, to
//! which a window is held so that the banner (drawn over everything) never
//! hides a window's title and close button. Apart from `banner` so that a
//! window's module reads it without the banner's own imports.

/// Where the banner's rectangle is kept.
fn shown_id() -> egui::Id {
    egui::Id::unique("beamlab banner shown")
}

/// The banner was drawn at `rect` this frame (None: no banner).
pub(super) fn shown(ctx: &egui::Context, rect: Option<egui::Rect>) {
    ctx.data_mut(|d| match rect {
        Some(r) => {
            d.insert_temp(shown_id(), r);
        }
        None => d.remove::<egui::Rect>(shown_id()),
    });
}

/// The screen below the banner, while one is shown (the whole screen
/// otherwise): the area a window is held to (`Window::constrain_to`).
pub fn below_banner(ctx: &egui::Context) -> egui::Rect {
    let mut screen = ctx.content_rect();
    if let Some(b) = ctx.data(|d| d.get_temp::<egui::Rect>(shown_id())) {
        screen.min.y = screen.min.y.max(b.max.y + 4.0).min(screen.max.y - 40.0);
    }
    screen
}
