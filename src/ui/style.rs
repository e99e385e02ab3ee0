//! The sandbox's look, in one place: the colours of a warning, an error
//! and a success, the side panel's width and the smallest text it draws.

/// The colour of a warning (an amber that reads on the dark and the light theme).
pub const WARN_COLOR: egui::Color32 = egui::Color32::from_rgb(226, 150, 30);
/// The colour of an error.
pub const ERROR_COLOR: egui::Color32 = egui::Color32::from_rgb(230, 80, 70);
/// The colour of a success.
pub const OK_COLOR: egui::Color32 = egui::Color32::from_rgb(80, 180, 100);

/// The side panel's width (points): fixed, so that opening a section
/// never shifts the 3D view and the plots (a long section scrolls), and
/// wide enough for a sensitivity curve of 300 px.
pub const SIDE_PANEL_WIDTH: f32 = 392.0;

/// The smallest text the sandbox draws (points at scale 1): egui's "small"
/// style is 9, too small to read on a projector.
pub const SMALLEST_TEXT: f32 = 11.0;

/// The sandbox's text sizes on `ctx`: nothing under `SMALLEST_TEXT` (the
/// sandbox applies them to the context that draws it).
pub fn apply_style(ctx: &egui::Context) {
    ctx.all_styles_mut(|s| {
        for font in s.text_styles.values_mut() {
            font.size = font.size.max(SMALLEST_TEXT);
        }
    });
}
