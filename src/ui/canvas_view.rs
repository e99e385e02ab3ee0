//! The path canvas's view: the map between metres and screen points, and
//! what is drawn under and beside the paths (grid, scale, legend).

/// Maps between metres and screen points in the canvas rectangle (Y up).
#[derive(Debug, Clone, Copy)]
pub(super) struct View {
    pub(super) rect: egui::Rect,
    center: [f64; 2],
    scale: f64,
}

impl View {
    pub(super) fn new(rect: egui::Rect, center: [f64; 2], half_extent_m: f64) -> Self {
        let half_px = 0.5 * rect.width().min(rect.height()) as f64;
        Self {
            rect,
            center,
            scale: half_px / half_extent_m.max(1e-6),
        }
    }
    /// The screen point of a point in metres.
    pub(super) fn screen_from_world(self, p: [f64; 2]) -> egui::Pos2 {
        let c = self.rect.center();
        egui::pos2(
            c.x + ((p[0] - self.center[0]) * self.scale) as f32,
            c.y - ((p[1] - self.center[1]) * self.scale) as f32,
        )
    }
    /// The point in metres under a screen point.
    pub(super) fn world_from_screen(self, s: egui::Pos2) -> [f64; 2] {
        let c = self.rect.center();
        [
            self.center[0] + (s.x - c.x) as f64 / self.scale,
            self.center[1] - (s.y - c.y) as f64 / self.scale,
        ]
    }
}

/// The canvas's background: its grid of `grid_m` (coarser when zoomed out), the axes
/// brighter, and the grid's scale in words.
pub(super) fn draw_grid(painter: &egui::Painter, view: &View, grid_m: f64) {
    let rect = view.rect;
    painter.rect_filled(rect, 2.0, egui::Color32::from_gray(24));
    let g = grid_m.max(1e-4);
    let lo = view.world_from_screen(rect.left_bottom());
    let hi = view.world_from_screen(rect.right_top());
    // at most ~60 lines a direction: coarser grid lines when zoomed out
    let mut step = g;
    while (hi[0] - lo[0]) / step > 60.0 {
        step *= 5.0;
    }
    let color = egui::Color32::from_gray(45);
    let axis = egui::Color32::from_gray(90);
    let mut x = (lo[0] / step).floor() * step;
    while x <= hi[0] {
        let s = view.screen_from_world([x, 0.0]).x;
        let col = if x.abs() < step * 1e-3 { axis } else { color };
        painter.line_segment(
            [egui::pos2(s, rect.top()), egui::pos2(s, rect.bottom())],
            egui::Stroke::new(1.0, col),
        );
        x += step;
    }
    let mut y = (lo[1] / step).floor() * step;
    while y <= hi[1] {
        let s = view.screen_from_world([0.0, y]).y;
        let col = if y.abs() < step * 1e-3 { axis } else { color };
        painter.line_segment(
            [egui::pos2(rect.left(), s), egui::pos2(rect.right(), s)],
            egui::Stroke::new(1.0, col),
        );
        y += step;
    }
    painter.text(
        rect.right_top() + egui::vec2(-6.0, 6.0),
        egui::Align2::RIGHT_TOP,
        format!("grid {:.0} mm · X to the right, Y up", step * 1e3),
        egui::FontId::proportional(11.0),
        egui::Color32::from_gray(150),
    );
}

/// What the canvas's three curves are.
pub(super) fn legend(painter: &egui::Painter, rect: egui::Rect) {
    let items = [
        ("planned", egui::Color32::from_rgb(110, 150, 230)),
        ("shaped", egui::Color32::from_rgb(240, 160, 60)),
        ("hub", egui::Color32::from_rgb(90, 200, 120)),
    ];
    for (i, (name, col)) in items.iter().enumerate() {
        let p = rect.left_top() + egui::vec2(8.0, 8.0 + 14.0 * i as f32);
        painter.line_segment(
            [p + egui::vec2(0.0, 6.0), p + egui::vec2(14.0, 6.0)],
            egui::Stroke::new(2.0, *col),
        );
        painter.text(
            p + egui::vec2(18.0, 0.0),
            egui::Align2::LEFT_TOP,
            *name,
            egui::FontId::proportional(11.0),
            egui::Color32::from_gray(190),
        );
    }
}
