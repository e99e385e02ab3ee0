//! The video panel: a clip's (or a folder of frames') first frame, on
//! which the user clicks the markers to track (or keeps those found),
//! drags the calibration length and types it in mm, sets the capture rate
//! where the clip does not say it, and starts tracking; a progress bar
//! while the app tracks; then the track's modes, and "Use f1, ζ1". The
//! panel edits `VideoPanel`; the app's video feature (`app::video_feature`)
//! opens the clip, tracks and identifies.

use super::action::{Action, VideoAction};
use super::ident_panel::{IdentOutcome, outcome_ui, use_ui};

/// The video panel's state: the clip opened, and what its track gave.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VideoPanel {
    /// The clip opened, with its first frame; the panel is shown while
    /// there is one.
    pub setup: Option<VideoSetup>,
    /// What its track's identification found.
    pub outcome: Option<IdentOutcome>,
    /// A poor identification's (f₁ Hz, ζ₁) waiting for the user's yes.
    pub confirm_use: Option<(f64, f64)>,
    /// What the last "Use f1, ζ1" set, said beside the button.
    pub applied: Option<String>,
}

/// The video section of the side panel, while a clip is open: its setup,
/// then what its track gave.
pub fn video_panel_ui(ui: &mut egui::Ui, state: &mut VideoPanel, out: &mut Vec<Action>) {
    let Some(v) = &mut state.setup else {
        return;
    };
    super::sections::section(ui, "Video (a clip tracked)", "video", true).show(ui, |ui| {
        video_ui(ui, v, out);
        if let Some(o) = &state.outcome {
            ui.separator();
            outcome_ui(ui, o);
            let used = &mut state.confirm_use;
            use_ui(ui, o, used, state.applied.as_deref(), out, |f, z| {
                Action::Video(VideoAction::Use(f, z))
            });
        }
    });
}

/// The first frame as a texture (no `Debug` of its own).
#[derive(Clone, PartialEq)]
pub struct FrameTexture(pub egui::TextureHandle);

impl std::fmt::Debug for FrameTexture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FrameTexture({:?})", self.0.id())
    }
}

/// A clip opened for tracking.
#[derive(Debug, Clone, PartialEq)]
pub struct VideoSetup {
    /// The clip or folder.
    pub path: std::path::PathBuf,
    /// Its first frame.
    pub texture: FrameTexture,
    /// The frame's size (px).
    pub size_px: (usize, usize),
    /// What the source is, in words ("H264 video, 1920×1080 px, 2400 frames").
    pub about: String,
    /// The markers found by themselves: position (px) and kind.
    pub found: Vec<((f64, f64), String)>,
    /// The points the user clicked (px): tracked instead of those found.
    pub picks: Vec<(f64, f64)>,
    /// Dragging on the frame draws the calibration length.
    pub calibrating: bool,
    /// The calibration length's ends (px).
    pub calibration: Option<((f64, f64), (f64, f64))>,
    /// Its length (mm).
    pub calibration_mm: f64,
    /// The calibration is the line between the markers found, at the
    /// scene's beam length, until the user draws a line or types a length.
    pub calibration_from_markers: bool,
    /// The first frame is shown large, in a window of its own.
    pub enlarged: bool,
    /// The capture rate (fps), as the clip says it or the user sets it.
    pub fps: f64,
    /// The rate the clip gives itself (the first frame's source's).
    pub clip_fps: f64,
    /// Where the rate comes from, or why it must be given.
    pub timing: String,
    /// The rate is not known: the user must set it.
    pub fps_needed: bool,
    /// Frames tracked so far, and of how many, while tracking.
    pub progress: Option<(usize, Option<usize>)>,
    /// Why tracking could not start or failed.
    pub error: Option<String>,
    /// Where the frame was drawn last (points), for tests to click in.
    pub image_rect: Option<egui::Rect>,
}

/// The preview's width in the side panel (points).
const PREVIEW_WIDTH_PT: f32 = 420.0;

/// The first frame as large as the window holds, in a window of its own,
/// while `enlarged`: the same picks and calibration as the preview.
fn enlarged_ui(ctx: &egui::Context, v: &mut VideoSetup) {
    if !v.enlarged {
        return;
    }
    // as large as the window holds: 90 % of its width, 80 % of its height
    let screen = ctx.content_rect();
    let aspect = v.size_px.0 as f32 / v.size_px.1.max(1) as f32;
    let width = (0.9 * screen.width()).min(0.8 * screen.height() * aspect);
    let mut open = true;
    egui::Window::new(format!("first frame, {}×{} px", v.size_px.0, v.size_px.1))
        .id(egui::Id::unique("video first frame"))
        .open(&mut open)
        .collapsible(false)
        .resizable(false)
        .default_pos(screen.min + egui::vec2(40.0, 40.0))
        .show(ctx, |ui| {
            ui.weak("click a marker to pick it · with \"Draw the calibration length\" on, drag along a known length");
            ui.set_min_width(width);
            frame_ui(ui, v, width);
        });
    v.enlarged = open;
}

/// The picks' ring colour (amber) and the markers found's (green).
const PICK_COLOR: egui::Color32 = egui::Color32::from_rgb(255, 176, 0);
const FOUND_COLOR: egui::Color32 = egui::Color32::from_rgb(60, 210, 110);
const CALIBRATION_COLOR: egui::Color32 = egui::Color32::from_rgb(60, 140, 255);

impl VideoSetup {
    /// A frame position (px) where the frame is drawn in `rect`.
    pub fn to_screen(&self, rect: egui::Rect, (x, y): (f64, f64)) -> egui::Pos2 {
        let k = rect.width() as f64 / self.size_px.0 as f64;
        rect.min + egui::vec2((x * k) as f32, (y * k) as f32)
    }

    /// The frame position (px) of a point of the screen in `rect`.
    fn to_frame(&self, rect: egui::Rect, p: egui::Pos2) -> (f64, f64) {
        let k = self.size_px.0 as f64 / rect.width() as f64;
        let d = p - rect.min;
        (
            (d.x as f64 * k).clamp(0.0, self.size_px.0 as f64),
            (d.y as f64 * k).clamp(0.0, self.size_px.1 as f64),
        )
    }

    /// The calibration's scale (mm per px), if a length is drawn.
    pub fn mm_per_px(&self) -> Option<f64> {
        let ((x1, y1), (x2, y2)) = self.calibration?;
        let px = (x1 - x2).hypot(y1 - y2);
        (px >= 1.0 && self.calibration_mm > 0.0).then(|| self.calibration_mm / px)
    }
}

/// The first frame, `width_pt` wide at most, with its rings and the
/// calibration line; clicks add picks, drags draw the calibration.
fn frame_ui(ui: &mut egui::Ui, v: &mut VideoSetup, width_pt: f32) {
    let w = ui.available_width().min(width_pt);
    let h = w * v.size_px.1 as f32 / v.size_px.0.max(1) as f32;
    let (rect, response) = ui.allocate_exact_size(egui::vec2(w, h), egui::Sense::click_and_drag());
    v.image_rect = Some(rect);
    let painter = ui.painter_at(rect);
    painter.image(
        v.texture.0.id(),
        rect,
        egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
        egui::Color32::WHITE,
    );
    let rings: Vec<((f64, f64), egui::Color32, String)> = if v.picks.is_empty() {
        v.found
            .iter()
            .enumerate()
            .map(|(i, (p, _))| (*p, FOUND_COLOR, format!("{}", i + 1)))
            .collect()
    } else {
        v.picks
            .iter()
            .enumerate()
            .map(|(i, p)| (*p, PICK_COLOR, format!("{}", i + 1)))
            .collect()
    };
    for (p, colour, label) in rings {
        let c = v.to_screen(rect, p);
        painter.circle_stroke(c, 9.0, egui::Stroke::new(2.0, colour));
        painter.text(
            c + egui::vec2(12.0, -8.0),
            egui::Align2::LEFT_TOP,
            label,
            egui::FontId::proportional(13.0),
            colour,
        );
    }
    if let Some((a, b)) = v.calibration {
        let (a, b) = (v.to_screen(rect, a), v.to_screen(rect, b));
        painter.line_segment([a, b], egui::Stroke::new(2.0, CALIBRATION_COLOR));
        for e in [a, b] {
            painter.circle_filled(e, 3.0, CALIBRATION_COLOR);
        }
    }
    if v.calibrating {
        // from where the button went down, not where the drag was noticed
        if response.drag_started()
            && let Some(p) = ui.input(|i| i.pointer.press_origin())
        {
            let at = v.to_frame(rect, p);
            v.calibration = Some((at, at));
            v.calibration_from_markers = false;
        } else if response.dragged()
            && let (Some(p), Some((a, _))) = (response.interact_pointer_pos(), v.calibration)
        {
            v.calibration = Some((a, v.to_frame(rect, p)));
        }
        if response.drag_stopped() {
            v.calibrating = false;
        }
    } else if response.clicked()
        && let Some(p) = response.interact_pointer_pos()
    {
        v.picks.push(v.to_frame(rect, p));
    }
}

/// The calibration's length and scale, or that there is none.
fn calibration_ui(ui: &mut egui::Ui, v: &mut VideoSetup) {
    if v.calibration.is_some() {
        ui.horizontal(|ui| {
            ui.label("calibration length");
            let typed = ui.add(
                egui::DragValue::new(&mut v.calibration_mm)
                    .range(0.1..=10_000.0)
                    .speed(1.0)
                    .suffix(" mm"),
            );
            if typed.changed() {
                v.calibration_from_markers = false;
            }
            match v.mm_per_px() {
                Some(s) => ui.label(format!("= {s:.4} mm/px")),
                None => ui.colored_label(super::style::WARN_COLOR, "too short: drag a longer line"),
            };
        });
        if v.calibration_from_markers {
            ui.colored_label(
                super::style::WARN_COLOR,
                "assumed: the markers found (blue line), the scene's beam length apart; \
                 type the length you measure between them, or draw another",
            );
        }
    } else {
        ui.weak("no calibration: the track is in pixels (f and ζ hold all the same)");
    }
}

/// The clip's setup: its frame, calibration, rate and tracking.
fn video_ui(ui: &mut egui::Ui, v: &mut VideoSetup, out: &mut Vec<Action>) {
    ui.strong(format!(
        "video: {}",
        v.path.file_name().map_or_else(
            || v.path.display().to_string(),
            |n| n.to_string_lossy().into_owned()
        )
    ));
    ui.horizontal(|ui| {
        ui.weak(&v.about);
        let label = if v.enlarged { "frame enlarged" } else { "enlarge the frame" };
        if ui
            .selectable_label(v.enlarged, label)
            .on_hover_text("the first frame in a window of its own, as large as the window holds, to pick and calibrate on")
            .clicked()
        {
            v.enlarged = !v.enlarged;
        }
    });
    frame_ui(ui, v, PREVIEW_WIDTH_PT);
    enlarged_ui(ui.ctx(), v);
    let what = if !v.picks.is_empty() {
        format!(
            "{} marker(s) picked: tracked from these points (click to add more)",
            v.picks.len()
        )
    } else if v.found.is_empty() {
        "no marker found by itself: click each marker on the frame".into()
    } else {
        format!(
            "{} marker(s) found (green); click a marker to pick your own instead",
            v.found.len()
        )
    };
    ui.label(what);
    ui.horizontal(|ui| {
        if ui
            .add_enabled(!v.picks.is_empty(), egui::Button::new("Clear the picks"))
            .clicked()
        {
            v.picks.clear();
        }
        let label = if v.calibrating {
            "drag along a known length…"
        } else {
            "Draw the calibration length"
        };
        if ui.selectable_label(v.calibrating, label).clicked() {
            v.calibrating = !v.calibrating;
        }
    });
    calibration_ui(ui, v);
    ui.horizontal(|ui| {
        ui.label("capture rate");
        ui.add(
            egui::DragValue::new(&mut v.fps)
                .range(1.0..=100_000.0)
                .speed(1.0)
                .suffix(" fps"),
        );
    });
    if v.fps_needed {
        ui.colored_label(super::style::WARN_COLOR, &v.timing);
    } else {
        ui.weak(format!("timed at {}", v.timing));
    }
    match v.progress {
        Some((done, total)) => {
            let frac = total.map_or(0.0, |n| done as f32 / n.max(1) as f32);
            let text = match total {
                Some(n) => format!("tracking: {done} / {n} frames"),
                None => format!("tracking: {done} frames"),
            };
            ui.add(egui::ProgressBar::new(frac).text(text));
        }
        None => {
            if ui.button("Track and identify").clicked() {
                v.error = None;
                out.push(Action::Video(VideoAction::Track));
            }
        }
    }
    if let Some(e) = &v.error {
        ui.colored_label(super::style::ERROR_COLOR, e);
    }
}
