//! The path canvas: a top view of the hub's XY workspace.
//!
//! Two tools: *draw* (press and drag a free-hand stroke: the hub follows it
//! as `motion.kind = "drawn"`) and *waypoints* (click to add a corner, drag
//! one to move it, right-click one to delete it: `motion.kind = "path"`).
//! Waypoints snap to a grid when asked; a stroke never does (a snapped stroke
//! is a staircase): it is thinned, then smoothed so no point moves further
//! than the smoothing tolerance from where it was drawn, and the motion
//! times the result. Every change can be undone and redone
//! (Ctrl+Z, Ctrl+Shift+Z or Ctrl+Y). *Jog* drags the hub itself: the
//! position under the pointer is sent to the physics thread as a live
//! command. Over the grid the canvas draws what the app gives it: the planned
//! path, the shaped path and the hub's trace so far. The canvas only edits
//! its own state; the app turns a finished change into scene edits.

use super::action::Action;
use super::canvas_view::{View, draw_grid, legend};

/// What a press on the canvas does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tool {
    /// Free-hand strokes.
    #[default]
    Draw,
    /// Corners of a path.
    Waypoints,
    /// Drag the hub live.
    Jog,
}

/// Pointer distance that picks a waypoint (points).
const PICK_PX: f32 = 9.0;
/// Undo steps kept.
const UNDO_DEPTH: usize = 100;

/// The canvas state.
#[derive(Debug, Clone, PartialEq)]
pub struct Canvas {
    /// The canvas window is shown.
    pub open: bool,
    /// The active tool.
    pub tool: Tool,
    /// The path being edited (m, XY), as in the scene.
    pub points: Vec<[f64; 2]>,
    /// "drawn" or "path": how `points` is timed.
    pub kind: String,
    /// Snap new and moved waypoints to the grid (strokes are never snapped).
    pub snap: bool,
    /// How far a smoothed stroke may leave the drawn one (m).
    pub smoothing_m: f64,
    /// Grid spacing (m).
    pub grid_m: f64,
    /// Half the width of the view (m).
    pub half_extent_m: f64,
    /// View centre (m).
    pub center_m: [f64; 2],
    /// Earlier paths, for undo.
    pub undo: Vec<Vec<[f64; 2]>>,
    /// The pointer was over the canvas's window last frame: Ctrl+Z there
    /// steps its path back, elsewhere the scene.
    pub hovered: bool,
    /// Undone paths, for redo.
    pub redo: Vec<Vec<[f64; 2]>>,
    /// The jog target under the pointer while jogging (m), else `None`.
    pub jog_target: Option<[f64; 2]>,
    /// The command path the scene plans (m), from the app.
    pub planned: Vec<[f64; 2]>,
    /// The shaped command path (m), from the app.
    pub shaped: Vec<[f64; 2]>,
    /// Where the hub has been in this run (m), from the app.
    pub hub_trace: Vec<[f64; 2]>,
    /// Where the hub is now (m), from the app.
    pub hub_now: [f64; 2],
    /// Why the last change was refused, from the app.
    pub error: Option<String>,
    /// Where the drawing area was last drawn (screen points).
    pub area: Option<egui::Rect>,
    stroke: Vec<[f64; 2]>,
    dragging: Option<usize>,
}

impl Default for Canvas {
    fn default() -> Self {
        Self {
            open: false,
            tool: Tool::Draw,
            points: Vec::new(),
            kind: "drawn".into(),
            snap: true,
            smoothing_m: 0.0005,
            grid_m: 0.01,
            half_extent_m: 0.15,
            center_m: [0.05, 0.0],
            undo: Vec::new(),
            hovered: false,
            redo: Vec::new(),
            jog_target: None,
            planned: Vec::new(),
            shaped: Vec::new(),
            hub_trace: Vec::new(),
            hub_now: [0.0; 2],
            error: None,
            area: None,
            stroke: Vec::new(),
            dragging: None,
        }
    }
}

impl Canvas {
    /// What the app is asked to apply: the path as it now is.
    fn committed(&self) -> Action {
        Action::CommitPath {
            kind: self.kind.clone(),
            points_m: self.points.clone(),
        }
    }

    /// Replaces the path with `points` of `kind`, keeping the old one for undo;
    /// the action that applies it.
    pub fn set_path(&mut self, kind: &str, points: Vec<[f64; 2]>) -> Action {
        self.undo.push(std::mem::take(&mut self.points));
        if self.undo.len() > UNDO_DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
        self.points = points;
        self.kind = kind.to_string();
        self.committed()
    }

    /// Steps back to the path before the last change; the action that
    /// applies it, if there was one.
    pub fn undo(&mut self) -> Option<Action> {
        let prev = self.undo.pop()?;
        self.redo.push(std::mem::replace(&mut self.points, prev));
        Some(self.committed())
    }

    /// Steps forward again after an undo; the action that applies it, if
    /// there was one.
    pub fn redo(&mut self) -> Option<Action> {
        let next = self.redo.pop()?;
        self.undo.push(std::mem::replace(&mut self.points, next));
        Some(self.committed())
    }

    /// Shows a scene's path without making an undo step.
    pub fn show_scene_path(&mut self, kind: &str, points: Vec<[f64; 2]>) {
        self.points = points;
        self.kind = kind.to_string();
    }

    /// Frames the scene's path and planned command: the view centred on
    /// them, its half width a round number (m) with a margin around them,
    /// never under 20 mm. For a newly opened scene (not after each edit, so
    /// the view holds still while the user draws).
    pub fn fit_view(&mut self) {
        let pts = self.points.iter().chain(&self.planned);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in pts {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if !(lo[0].is_finite() && lo[1].is_finite()) {
            return;
        }
        let half = 0.5 * (hi[0] - lo[0]).max(hi[1] - lo[1]);
        // 1, 2 or 5 × 10^k at or above 1.3 × the half extent
        let want = (1.3 * half).max(0.02);
        let decade = 10f64.powf(want.log10().floor());
        let nice = [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * decade)
            .find(|v| *v >= want - 1e-12)
            .unwrap_or(10.0 * decade);
        self.half_extent_m = nice;
        self.center_m = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    }

    /// `p` on the grid when snapping.
    pub fn snapped(&self, p: [f64; 2]) -> [f64; 2] {
        if self.snap && self.grid_m > 0.0 {
            let g = self.grid_m;
            [(p[0] / g).round() * g, (p[1] / g).round() * g]
        } else {
            p
        }
    }

    /// A stroke smoothed within `smoothing_m` (see `stroke::smooth`).
    /// Never snapped: snapping is for waypoints.
    pub fn smooth_stroke(&self, stroke: &[[f64; 2]]) -> Vec<[f64; 2]> {
        super::stroke::smooth(stroke, self.smoothing_m)
    }
}

/// The canvas window (shown while `canvas.open`).
pub fn canvas_ui(ctx: &egui::Context, c: &mut Canvas, out: &mut Vec<Action>) {
    let mut open = c.open;
    // beside the side panel, over the 3D view's right half
    let right = ctx.content_rect().right();
    egui::Window::new("Path canvas")
        .open(&mut open)
        .default_pos([(right - 460.0).max(300.0), 30.0])
        .default_size([440.0, 520.0])
        .resizable(true)
        .show(ctx, |ui| canvas_contents_ui(ui, c, out));
    c.open = open;
}

/// The canvas's tools and drawing area, in any `Ui`.
pub fn canvas_contents_ui(ui: &mut egui::Ui, c: &mut Canvas, out: &mut Vec<Action>) {
    c.hovered = ui.rect_contains_pointer(ui.max_rect());
    tools_ui(ui, c, out);
    undo_keys(ui, c, out);
    let size = ui.available_size().max(egui::vec2(200.0, 200.0));
    let (resp, painter) = ui.allocate_painter(size, egui::Sense::click_and_drag());
    let view = View::new(resp.rect, c.center_m, c.half_extent_m);
    c.area = Some(resp.rect);
    draw_grid(&painter, &view, c.grid_m);
    let line = |pts: &[[f64; 2]], color: egui::Color32, width: f32| {
        if pts.len() >= 2 {
            painter.add(egui::Shape::line(
                pts.iter().map(|p| view.screen_from_world(*p)).collect(),
                egui::Stroke::new(width, color),
            ));
        }
    };
    line(&c.planned, egui::Color32::from_rgb(110, 150, 230), 2.0);
    line(&c.shaped, egui::Color32::from_rgb(240, 160, 60), 1.5);
    line(&c.hub_trace, egui::Color32::from_rgb(90, 200, 120), 1.0);
    if c.kind == "path" || c.tool == Tool::Waypoints {
        line(&c.points, egui::Color32::from_gray(160), 1.0);
        for (i, p) in c.points.iter().enumerate() {
            let r = if Some(i) == c.dragging { 6.0 } else { 4.5 };
            painter.circle_filled(
                view.screen_from_world(*p),
                r,
                egui::Color32::from_rgb(230, 230, 90),
            );
        }
    } else {
        line(&c.points, egui::Color32::from_gray(170), 1.0);
    }
    line(&c.stroke, egui::Color32::WHITE, 2.0);
    painter.circle_stroke(
        view.screen_from_world(c.hub_now),
        6.0,
        egui::Stroke::new(2.0, egui::Color32::from_rgb(90, 200, 120)),
    );
    legend(&painter, resp.rect);
    if let Some(e) = &c.error {
        painter.text(
            resp.rect.left_bottom() + egui::vec2(6.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
            e,
            egui::FontId::proportional(12.0),
            egui::Color32::from_rgb(230, 80, 70),
        );
    }
    out.extend(handle_pointer(c, &resp, &view));
}

/// The tools, undo and redo, clearing, the grid and the view's extent,
/// and the stroke smoothing.
fn tools_ui(ui: &mut egui::Ui, c: &mut Canvas, out: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        ui.selectable_value(&mut c.tool, Tool::Draw, "draw");
        ui.selectable_value(&mut c.tool, Tool::Waypoints, "waypoints");
        ui.selectable_value(&mut c.tool, Tool::Jog, "jog");
        ui.separator();
        if ui
            .add_enabled(!c.undo.is_empty(), egui::Button::new("Undo"))
            .clicked()
        {
            out.extend(c.undo());
        }
        if ui
            .add_enabled(!c.redo.is_empty(), egui::Button::new("Redo"))
            .clicked()
        {
            out.extend(c.redo());
        }
        if ui
            .add_enabled(!c.points.is_empty(), egui::Button::new("Clear"))
            .clicked()
        {
            let kind = c.kind.clone();
            out.push(c.set_path(&kind, Vec::new()));
        }
    });
    ui.horizontal(|ui| {
        let l = ui.checkbox(&mut c.snap, "snap waypoints to grid");
        ui.add(
            egui::DragValue::new(&mut c.grid_m)
                .range(0.001..=0.1)
                .speed(0.001)
                .suffix(" m"),
        )
        .labelled_by(l.id);
        let l = ui.label("view ±");
        ui.add(
            egui::DragValue::new(&mut c.half_extent_m)
                .range(0.02..=2.0)
                .speed(0.005)
                .suffix(" m"),
        )
        .labelled_by(l.id);
    });
    ui.horizontal(|ui| {
        let l = ui.label("stroke smoothing");
        ui.add(
            egui::DragValue::new(&mut c.smoothing_m)
                .range(0.0..=0.01)
                .speed(0.0001)
                .custom_formatter(|v, _| format!("{:.1} mm", v * 1e3))
                .custom_parser(|t| {
                    t.trim()
                        .trim_end_matches("mm")
                        .trim()
                        .parse::<f64>()
                        .ok()
                        .map(|mm| mm * 1e-3)
                }),
        )
        .labelled_by(l.id);
        ui.weak("(strokes are never snapped)");
    });
}

/// Ctrl+Z undoes, Ctrl+Shift+Z or Ctrl+Y redoes, unless a text field has
/// the keyboard.
fn undo_keys(ui: &egui::Ui, c: &mut Canvas, out: &mut Vec<Action>) {
    if c.hovered && !ui.ctx().egui_wants_keyboard_input() {
        let (undo, redo) = ui.input(|i| {
            let cmd = i.modifiers.command;
            let z = i.key_pressed(egui::Key::Z);
            (
                cmd && z && !i.modifiers.shift,
                cmd && ((z && i.modifiers.shift) || i.key_pressed(egui::Key::Y)),
            )
        });
        if undo {
            out.extend(c.undo());
        }
        if redo {
            out.extend(c.redo());
        }
    }
}

/// The pointer on the drawing area: a stroke, waypoints placed, moved or
/// removed, or the jog target; the action that applies a changed path.
fn handle_pointer(c: &mut Canvas, resp: &egui::Response, view: &View) -> Option<Action> {
    let pos = resp.interact_pointer_pos();
    let world = pos.map(|p| view.world_from_screen(p));
    match c.tool {
        Tool::Draw => {
            if resp.drag_started()
                && let Some(w) = world
            {
                c.stroke = vec![w];
            } else if resp.dragged()
                && let Some(w) = world
            {
                c.stroke.push(w);
            }
            if resp.drag_stopped() {
                let stroke = std::mem::take(&mut c.stroke);
                let pts = c.smooth_stroke(&stroke);
                if pts.len() >= 2 {
                    return Some(c.set_path("drawn", pts));
                }
            }
        }
        Tool::Waypoints => {
            let near = |c: &Canvas, s: egui::Pos2| {
                c.points
                    .iter()
                    .position(|p| view.screen_from_world(*p).distance(s) <= PICK_PX)
            };
            if resp.drag_started()
                && let Some(s) = pos
            {
                c.dragging = near(c, s);
                if c.dragging.is_some() {
                    c.undo.push(c.points.clone());
                    c.redo.clear();
                }
            }
            if let (Some(i), Some(w)) = (c.dragging, world)
                && resp.dragged()
            {
                c.points[i] = c.snapped(w);
            }
            if resp.drag_stopped() && c.dragging.take().is_some() {
                c.kind = "path".into();
                return Some(c.committed());
            }
            if resp.clicked()
                && let (Some(s), Some(w)) = (pos, world)
                && near(c, s).is_none()
            {
                let mut pts = if c.kind == "path" {
                    c.points.clone()
                } else {
                    Vec::new()
                };
                pts.push(c.snapped(w));
                return Some(c.set_path("path", pts));
            }
            if resp.secondary_clicked()
                && let Some(s) = pos
                && let Some(i) = near(c, s)
            {
                let mut pts = c.points.clone();
                pts.remove(i);
                return Some(c.set_path("path", pts));
            }
        }
        Tool::Jog => {
            c.jog_target = if resp.dragged() || resp.drag_started() {
                world.map(|w| c.snapped(w))
            } else {
                None
            };
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undo_and_redo_walk_the_history() {
        let mut c = Canvas::default();
        c.set_path("path", vec![[0.0, 0.0], [0.1, 0.0]]);
        c.set_path("path", vec![[0.0, 0.0], [0.1, 0.0], [0.1, 0.1]]);
        assert_eq!(c.points.len(), 3);
        c.undo();
        assert_eq!(c.points.len(), 2);
        c.undo();
        assert!(c.points.is_empty());
        c.undo(); // nothing more: no change
        assert!(c.points.is_empty());
        c.redo();
        c.redo();
        assert_eq!(c.points.len(), 3);
        // a new change after an undo drops the redo steps
        c.undo();
        let asked = c.set_path("path", vec![[0.2, 0.2], [0.3, 0.3]]);
        assert!(c.redo.is_empty());
        assert_eq!(
            asked,
            Action::CommitPath {
                kind: "path".into(),
                points_m: vec![[0.2, 0.2], [0.3, 0.3]]
            }
        );
    }

    #[test]
    fn a_new_scene_s_path_is_framed_at_a_round_width() {
        // an 80 mm S curve from the origin: half extent 40 mm, ×1.3 = 52 mm → 100 mm
        let mut c = Canvas {
            points: vec![[0.0, 0.0], [0.04, 0.04], [0.08, 0.08]],
            ..Default::default()
        };
        c.fit_view();
        assert_eq!(c.half_extent_m, 0.1);
        assert_eq!(c.center_m, [0.04, 0.04]);
        // a 50 mm move along X (no waypoints, the planned command): 25 mm → 50 mm
        let mut c = Canvas {
            planned: vec![[0.0, 0.0], [0.05, 0.0]],
            ..Default::default()
        };
        c.fit_view();
        assert_eq!(c.half_extent_m, 0.05);
        assert_eq!(c.center_m, [0.025, 0.0]);
        // nothing to frame: the view stays
        let mut c = Canvas::default();
        let before = (c.half_extent_m, c.center_m);
        c.fit_view();
        assert_eq!((c.half_extent_m, c.center_m), before);
    }

    #[test]
    fn strokes_are_smoothed_within_the_tolerance_and_never_snapped() {
        let c = Canvas::default(); // 10 mm grid, snapping on, 0.5 mm smoothing
        // a quarter circle of 80 mm drawn with ±0.3 mm of hand jitter
        // white: a 64-bit LCG's top bits, uniform in ±0.3 mm
        let jitter = |i: usize| {
            let x = (i as u64 + 1)
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            6e-4 * ((x >> 11) as f64 / (1u64 << 53) as f64) - 3e-4
        };
        let circle = |a: f64, r: f64| [r * a.cos(), r * a.sin()];
        let stroke: Vec<[f64; 2]> = (0..=400)
            .map(|i| {
                circle(
                    std::f64::consts::FRAC_PI_2 * i as f64 / 400.0,
                    0.08 + jitter(i),
                )
            })
            .collect();
        let pts = c.smooth_stroke(&stroke);
        let radius_error = |p: &[f64; 2]| (p[0].hypot(p[1]) - 0.08).abs();
        // within the tolerance of the drawing, and closer to the true circle
        // than the hand was (the jitter is smoothed out)
        let rms = |v: &[[f64; 2]]| {
            (v.iter().map(|p| radius_error(p).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
        };
        let thinned: Vec<[f64; 2]> = stroke.iter().step_by(10).copied().collect();
        let (smoothed, drawn) = (rms(&pts[1..pts.len() - 1]), rms(&thinned));
        assert!(smoothed < 0.5 * drawn, "rms {smoothed} vs drawn {drawn}");
        for p in &pts {
            let d = stroke
                .iter()
                .map(|q| (p[0] - q[0]).hypot(p[1] - q[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= c.smoothing_m + 1e-12, "{p:?} is {d} m off the drawing");
        }
        // not a staircase: no interior point on the 10 mm grid
        let on_grid = |v: f64| ((v / c.grid_m).round() * c.grid_m - v).abs() < 1e-6;
        assert!(
            pts[1..pts.len() - 1]
                .iter()
                .all(|p| !(on_grid(p[0]) && on_grid(p[1])))
        );
        // thinned to about 2 mm, the ends kept as drawn
        assert!((55..=70).contains(&pts.len()), "{}", pts.len());
        assert_eq!(pts.first(), stroke.first());
        assert_eq!(pts.last(), stroke.last());
    }
}
