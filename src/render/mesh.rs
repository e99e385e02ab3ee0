//! Vertices for one frame, from plain data: each beam swept along its
//! centerline with its real cross-section (coloured solid, by strain or by
//! deflection), its hub carriage, the rails or XY gantry, the floor grid with
//! a scale, the command and shaped paths, the fading tip trail, the tip
//! marker, and the screen-space colour legend.

use bytemuck::{Pod, Zeroable};
use glam::{Vec2, Vec3};

use super::colormap::diverging;

/// One vertex of the scene shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable, PartialEq)]
pub struct Vertex {
    /// World position (m); for overlay vertices, normalised device coordinates.
    pub position: [f32; 3],
    /// Unit normal, or zero for an unlit vertex.
    pub normal: [f32; 3],
    /// Linear RGB colour and opacity.
    pub color: [f32; 4],
}

/// The beam's cross-section as drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SectionShape {
    /// A strip: `half_x` along the bending (thickness) axis, `half_y` across (width).
    Rectangle {
        /// m
        half_x: f32,
        /// m
        half_y: f32,
    },
    /// A round rod.
    Circle {
        /// m
        radius: f32,
    },
}

/// One beam in the picture (the main one, or a ghost of another run).
#[derive(Debug, Clone, PartialEq)]
pub struct BeamView {
    /// Centerline in world coordinates, root to tip.
    pub centerline: Vec<Vec3>,
    /// Top centre of its hub carriage, where it is clamped (m).
    pub hub: Vec3,
    /// Per-point values in [−1, 1] for the colour map; empty: `color` throughout.
    pub values: Vec<f32>,
    /// Solid colour (linear RGB).
    pub color: [f32; 3],
    /// Opacity: 1 for the main beam, less for a ghost.
    pub alpha: f32,
    /// Section and hub scale: 1 for the main beam; a ghost is drawn thinner
    /// ([`GHOST_GIRTH`]) so where it coincides with the main beam it lies
    /// inside it, never on the same surface (no z-fighting).
    pub girth: f32,
    /// Y offset of the lane this beam's hub rides in (its own rails or
    /// gantry), m: 0 for the scene's beam, the side-by-side shift for a ghost.
    pub lane_y: f32,
}

/// How much thinner a ghost beam and its hub are drawn than the main ones.
pub const GHOST_GIRTH: f32 = 0.8;

impl SectionShape {
    /// The section scaled by `f` across.
    pub fn scaled(self, f: f32) -> Self {
        match self {
            Self::Rectangle { half_x, half_y } => Self::Rectangle {
                half_x: half_x * f,
                half_y: half_y * f,
            },
            Self::Circle { radius } => Self::Circle { radius: radius * f },
        }
    }
}

/// What carries the hub.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rails {
    /// Nothing drawn.
    None,
    /// Two rails along X (the planar model), from `x0` to `x1`.
    Planar {
        /// m
        x0: f32,
        /// m
        x1: f32,
    },
    /// An XY gantry: rails along X at y0 and y1, and a bridge along Y that moves with the hub.
    Gantry {
        /// m
        x0: f32,
        /// m
        x1: f32,
        /// m
        y0: f32,
        /// m
        y1: f32,
    },
}

/// A polyline drawn on the floor (paths) or in space (the tip trail).
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    /// Points (m), in order.
    pub points: Vec<Vec3>,
    /// Colour (linear RGB).
    pub color: [f32; 3],
    /// Fade from the background (first point) to `color` (last point), as a trail.
    pub fade: bool,
}

/// The colour legend in the picture's corner.
#[derive(Debug, Clone, PartialEq)]
pub struct Legend {
    /// What the colours mean, with the unit, e.g. "deflection (mm)".
    pub title: String,
    /// Value at the top of the bar.
    pub max_label: String,
    /// Signed values: the bar runs from −max to max; otherwise from 0 to max.
    pub signed: bool,
}

/// Everything that changes per frame, as plain data.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameData {
    /// The beams; the first is the main one, the rest are ghosts.
    pub beams: Vec<BeamView>,
    /// Cross-section.
    pub section: SectionShape,
    /// Half extents of a hub block (m).
    pub hub_half: Vec3,
    /// Rails or gantry.
    pub rails: Rails,
    /// Half size of the floor grid (m) and its spacing (m); a half size of
    /// 0, no grid (and no scale written).
    pub grid: (f32, f32),
    /// Height of the floor (m).
    pub floor_z: f32,
    /// Background colour (linear RGB).
    pub clear_color: [f32; 3],
    /// Command, shaped path, trails.
    pub paths: Vec<Polyline>,
    /// A marker at the main beam's tip, in this colour.
    pub tip_marker: Option<[f32; 3]>,
    /// Colour legend, when the beam is coloured by a quantity.
    pub legend: Option<Legend>,
}

/// Colours used by the scene (linear RGB).
pub mod palette {
    /// The beam: brushed steel blue.
    pub const BEAM: [f32; 3] = [0.30, 0.50, 0.85];
    /// A ghost beam.
    pub const GHOST: [f32; 3] = [0.90, 0.55, 0.25];
    /// The hub block.
    pub const HUB: [f32; 3] = [0.85, 0.45, 0.12];
    /// Rails.
    pub const RAIL: [f32; 3] = [0.35, 0.35, 0.38];
    /// Grid lines.
    pub const GRID: [f32; 3] = [0.20, 0.22, 0.26];
    /// Major grid lines.
    pub const GRID_MAJOR: [f32; 3] = [0.32, 0.34, 0.40];
    /// Background.
    pub const BACKGROUND: [f32; 3] = [0.015, 0.018, 0.025];
    /// The unshaped command path.
    pub const COMMAND: [f32; 3] = [0.45, 0.45, 0.50];
    /// The shaped path.
    pub const SHAPED: [f32; 3] = [0.20, 0.85, 0.55];
    /// The tip trail and marker.
    pub const TIP: [f32; 3] = [1.00, 0.85, 0.20];
    /// Overlay text.
    pub const TEXT: [f32; 3] = [0.85, 0.87, 0.90];
}

/// The vertex lists of a frame, by pipeline.
#[derive(Debug, Default, Clone)]
pub struct FrameMesh {
    /// Opaque lit triangles (world).
    pub tris: Vec<Vertex>,
    /// Translucent triangles (world), drawn after the opaque ones.
    pub ghost_tris: Vec<Vertex>,
    /// Unlit lines (world).
    pub lines: Vec<Vertex>,
    /// Unlit triangles in normalised device coordinates (the legend's bar).
    pub overlay: Vec<Vertex>,
    /// Text over the picture, drawn by whoever shows it.
    pub texts: Vec<OverlayText>,
}

fn v(p: Vec3, n: Vec3, c: [f32; 3], a: f32) -> Vertex {
    Vertex {
        position: p.to_array(),
        normal: n.to_array(),
        color: [c[0], c[1], c[2], a],
    }
}

/// Parallel-transport frames (tangent, normal, binormal) along a centerline,
/// starting from the root frame (X = thickness, Y = width).
fn transport_frames(pts: &[Vec3], frames: &mut Vec<(Vec3, Vec3, Vec3)>) {
    frames.clear();
    let mut normal = Vec3::X;
    for i in 0..pts.len() {
        let t = if i == 0 {
            pts[1] - pts[0]
        } else if i == pts.len() - 1 {
            pts[i] - pts[i - 1]
        } else {
            pts[i + 1] - pts[i - 1]
        }
        .normalize_or(Vec3::Z);
        normal = (normal - t * normal.dot(t)).normalize_or(Vec3::X);
        frames.push((t, normal, t.cross(normal)));
    }
}

/// Appends one beam to `tris` (triangle list).
pub fn push_beam(beam: &BeamView, section: SectionShape, tris: &mut Vec<Vertex>) {
    let pts = &beam.centerline;
    if pts.len() < 2 {
        return;
    }
    let mut frames = Vec::with_capacity(pts.len());
    transport_frames(pts, &mut frames);
    let a = beam.alpha;
    let color = |k: usize| match beam.values.get(k) {
        Some(&x) => diverging(x),
        None => beam.color,
    };
    match section {
        SectionShape::Rectangle { half_x, half_y } => {
            let corners = [(1.0, -1.0), (1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0)];
            let ring = |k: usize, cr: (f32, f32)| {
                let (_, n, bn) = frames[k];
                pts[k] + n * (cr.0 * half_x) + bn * (cr.1 * half_y)
            };
            for f in 0..4 {
                let (ca, cb) = (corners[f], corners[(f + 1) % 4]);
                let face_n = |k: usize| {
                    let (_, n, bn) = frames[k];
                    (n * (ca.0 + cb.0) + bn * (ca.1 + cb.1)).normalize()
                };
                for i in 0..pts.len() - 1 {
                    let (p00, p01, p10, p11) =
                        (ring(i, ca), ring(i, cb), ring(i + 1, ca), ring(i + 1, cb));
                    let (n0, n1) = (face_n(i), face_n(i + 1));
                    let (c0, c1) = (color(i), color(i + 1));
                    tris.extend([
                        v(p00, n0, c0, a),
                        v(p10, n1, c1, a),
                        v(p11, n1, c1, a),
                        v(p00, n0, c0, a),
                        v(p11, n1, c1, a),
                        v(p01, n0, c0, a),
                    ]);
                }
            }
            let k = pts.len() - 1;
            let (t, _, _) = frames[k];
            push_flat_quad(corners.map(|cr| ring(k, cr)), t, color(k), a, tris);
        }
        SectionShape::Circle { radius } => {
            const SEG: usize = 16;
            let dir = |k: usize, s: usize| {
                let ang = s as f32 / SEG as f32 * std::f32::consts::TAU;
                let (_, n, bn) = frames[k];
                n * ang.cos() + bn * ang.sin()
            };
            for i in 0..pts.len() - 1 {
                let (c0, c1) = (color(i), color(i + 1));
                for s in 0..SEG {
                    let (d00, d01, d10, d11) =
                        (dir(i, s), dir(i, s + 1), dir(i + 1, s), dir(i + 1, s + 1));
                    let p = |k: usize, d: Vec3| pts[k] + d * radius;
                    tris.extend([
                        v(p(i, d00), d00, c0, a),
                        v(p(i + 1, d10), d10, c1, a),
                        v(p(i + 1, d11), d11, c1, a),
                        v(p(i, d00), d00, c0, a),
                        v(p(i + 1, d11), d11, c1, a),
                        v(p(i, d01), d01, c0, a),
                    ]);
                }
            }
            let k = pts.len() - 1;
            let (t, _, _) = frames[k];
            let c = color(k);
            for s in 0..SEG {
                tris.extend([
                    v(pts[k], t, c, a),
                    v(pts[k] + dir(k, s) * radius, t, c, a),
                    v(pts[k] + dir(k, s + 1) * radius, t, c, a),
                ]);
            }
        }
    }
}

/// Appends a flat quad (corners in order) as two triangles with one normal.
fn push_flat_quad(q: [Vec3; 4], n: Vec3, c: [f32; 3], a: f32, tris: &mut Vec<Vertex>) {
    tris.extend([0, 1, 2, 0, 2, 3].map(|i| v(q[i], n, c, a)));
}

/// Appends an axis-aligned box.
pub fn push_box(center: Vec3, half: Vec3, color: [f32; 3], alpha: f32, tris: &mut Vec<Vertex>) {
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    for (i, &n) in axes.iter().enumerate() {
        for sign in [1.0f32, -1.0] {
            let nn = n * sign;
            let u = axes[(i + 1) % 3];
            let w = axes[(i + 2) % 3];
            let c0 = center + nn * half[i];
            let (hu, hw) = (u * half[(i + 1) % 3], w * half[(i + 2) % 3]);
            let q = [c0 - hu - hw, c0 + hu - hw, c0 + hu + hw, c0 - hu + hw];
            push_flat_quad(q, nn, color, alpha, tris);
        }
    }
}

/// Appends the floor grid as lines (every `spacing`, a brighter line every 5)
/// and a scale bar of one spacing with its length written beside it.
pub fn push_grid(half: f32, spacing: f32, z: f32, lines: &mut Vec<Vertex>) {
    if half <= 0.0 {
        return;
    }
    let n = (half / spacing).round() as i32;
    for i in -n..=n {
        let c = if i % 5 == 0 {
            palette::GRID_MAJOR
        } else {
            palette::GRID
        };
        let s = i as f32 * spacing;
        lines.extend([
            v(Vec3::new(s, -half, z), Vec3::ZERO, c, 1.0),
            v(Vec3::new(s, half, z), Vec3::ZERO, c, 1.0),
            v(Vec3::new(-half, s, z), Vec3::ZERO, c, 1.0),
            v(Vec3::new(half, s, z), Vec3::ZERO, c, 1.0),
        ]);
    }
}

/// Appends a polyline as line segments (optionally fading in along its length).
pub fn push_polyline(p: &Polyline, background: [f32; 3], lines: &mut Vec<Vertex>) {
    let n = p.points.len();
    if n < 2 {
        return;
    }
    let col = |i: usize| {
        if !p.fade {
            return p.color;
        }
        let t = i as f32 / (n - 1) as f32;
        let mut c = [0.0; 3];
        for k in 0..3 {
            c[k] = background[k] + (p.color[k] - background[k]) * t;
        }
        c
    };
    for i in 0..n - 1 {
        lines.push(v(p.points[i], Vec3::ZERO, col(i), 1.0));
        lines.push(v(p.points[i + 1], Vec3::ZERO, col(i + 1), 1.0));
    }
}

/// Appends an axis-aligned rectangle in device coordinates, (x0, y0)–(x1, y1),
/// with colours at its bottom and top edges.
fn push_quad(lo: Vec2, hi: Vec2, bottom: [f32; 3], top: [f32; 3], out: &mut Vec<Vertex>) {
    let p = |x: f32, y: f32| Vec3::new(x, y, 0.0);
    out.extend([
        v(p(lo.x, lo.y), Vec3::ZERO, bottom, 1.0),
        v(p(hi.x, lo.y), Vec3::ZERO, bottom, 1.0),
        v(p(hi.x, hi.y), Vec3::ZERO, top, 1.0),
        v(p(lo.x, lo.y), Vec3::ZERO, bottom, 1.0),
        v(p(hi.x, hi.y), Vec3::ZERO, top, 1.0),
        v(p(lo.x, hi.y), Vec3::ZERO, top, 1.0),
    ]);
}

/// Where a line of overlay text sits against its anchor point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextAnchor {
    /// The anchor is the text's bottom-left corner.
    BottomLeft,
    /// The anchor is the text's bottom-right corner.
    BottomRight,
}

/// A line of text over the 3D view (the colour legend's numbers and title,
/// the grid's scale), as data: drawn with egui's font by whoever shows the
/// picture (egui's painter in the sandbox, `plot::text` in headless frames),
/// so it is as crisp as the panels' text.
#[derive(Debug, Clone, PartialEq)]
pub struct OverlayText {
    /// The text.
    pub text: String,
    /// Anchor point in normalised device coordinates (x right, y up, −1..1).
    pub at_ndc: Vec2,
    /// How the text sits against `at_ndc`.
    pub anchor: TextAnchor,
    /// The text's bottom is raised this many line heights above the anchor
    /// (−0.5 centres it on the anchor): spacing in lines stays right when
    /// the font's size is held at its minimum in a small picture.
    pub lines_up: f32,
    /// Font size as a fraction of the view's height.
    pub size_of_height: f32,
    /// Colour (linear RGB).
    pub color: [f32; 3],
}

/// Text height of the overlay, as a fraction of the view's height (18 px at 720).
const OVERLAY_TEXT_SIZE: f32 = 0.025;

impl OverlayText {
    /// Top-left corner (px) of the text in a `width`×`height` view, given its
    /// width `text_w_px` and font size `size_px` (the text's line height).
    pub fn top_left_px(&self, width: f32, height: f32, text_w_px: f32, size_px: f32) -> (f32, f32) {
        let x = (self.at_ndc.x + 1.0) * 0.5 * width;
        let y = (1.0 - self.at_ndc.y) * 0.5 * height - self.lines_up * size_px;
        match self.anchor {
            TextAnchor::BottomLeft => (x, y - size_px),
            TextAnchor::BottomRight => (x - text_w_px, y - size_px),
        }
    }

    /// The colour as 8-bit sRGB (what a PNG or egui's `Color32` holds).
    pub fn srgb8(&self) -> [u8; 3] {
        self.color
            .map(|c| (super::colormap::srgb_from_linear(c) * 255.0).round() as u8)
    }

    /// Font size (px) in a view `height` px high.
    pub fn size_px(&self, height: f32) -> f32 {
        (self.size_of_height * height).max(11.0)
    }
}

/// The legend's colour bar, on the right edge (its numbers and title are
/// `overlay_texts`). `aspect` = width/height.
fn legend_bar(aspect: f32) -> (f32, f32, f32, f32) {
    let (x1, x0) = (0.96, 0.96 - 0.03 / aspect);
    (x0, x1, -0.55, 0.55)
}

/// Appends the legend's colour bar (quads in device coordinates).
fn push_legend(legend: &Legend, aspect: f32, out: &mut Vec<Vertex>) {
    let (x0, x1, y0, y1) = legend_bar(aspect);
    const STEPS: usize = 32;
    for i in 0..STEPS {
        let (a, b) = (i as f32 / STEPS as f32, (i + 1) as f32 / STEPS as f32);
        let ya = y0 + (y1 - y0) * a;
        let yb = y0 + (y1 - y0) * b;
        push_quad(
            Vec2::new(x0, ya),
            Vec2::new(x1, yb),
            diverging(if legend.signed { 2.0 * a - 1.0 } else { a }),
            diverging(if legend.signed { 2.0 * b - 1.0 } else { b }),
            out,
        );
    }
}

/// The text over the picture: the legend's values (right-aligned against its
/// bar, each centred on its value) and title (above the bar), and the grid's
/// scale (bottom left). `aspect` = width/height.
pub fn overlay_texts(frame: &FrameData, aspect: f32) -> Vec<OverlayText> {
    let aspect = aspect.max(1e-3);
    let line = |text: String, at_ndc: Vec2, lines_up: f32, anchor: TextAnchor, color| OverlayText {
        text,
        at_ndc,
        anchor,
        lines_up,
        size_of_height: OVERLAY_TEXT_SIZE,
        color,
    };
    let mut texts = Vec::new();
    if let Some(legend) = &frame.legend {
        let (x0, x1, y0, y1) = legend_bar(aspect);
        let gap = 0.012 / aspect;
        let values: Vec<(String, f32)> = if legend.signed {
            vec![
                (legend.max_label.clone(), y1),
                ("0".into(), 0.0),
                (format!("\u{2212}{}", legend.max_label), y0),
            ]
        } else {
            vec![(legend.max_label.clone(), y1), ("0".into(), y0)]
        };
        for (text, y) in values {
            texts.push(line(
                text,
                Vec2::new(x0 - gap, y),
                -0.5,
                TextAnchor::BottomRight,
                palette::TEXT,
            ));
        }
        texts.push(line(
            legend.title.clone(),
            Vec2::new(x1, y1),
            0.6,
            TextAnchor::BottomRight,
            palette::TEXT,
        ));
    }
    if frame.grid.0 > 0.0 {
        texts.push(line(
            format!("grid {:.0} mm", frame.grid.1 * 1000.0),
            Vec2::new(-0.96, -0.94),
            0.0,
            TextAnchor::BottomLeft,
            palette::GRID_MAJOR,
        ));
    }
    texts
}

/// The rails or gantry that carry one beam's hub, in its own lane (a ghost's
/// translucent like the ghost), so no hub floats.
fn push_rails(rails: Rails, beam: &BeamView, hh: Vec3, out: &mut Vec<Vertex>) {
    let rail_z = -2.0 * hh.z;
    let a = beam.alpha;
    match rails {
        Rails::None => {}
        Rails::Planar { x0, x1 } => {
            let y = beam.hub.y;
            let half = Vec3::new(0.5 * (x1 - x0), hh.y * 0.25, hh.z * 0.15);
            for side in [-1.0f32, 1.0] {
                let c = Vec3::new(0.5 * (x0 + x1), y + side * hh.y * 0.7, rail_z - half.z);
                push_box(c, half, palette::RAIL, a, out);
            }
        }
        Rails::Gantry { x0, x1, y0, y1 } => {
            let (y0, y1) = (y0 + beam.lane_y, y1 + beam.lane_y);
            let half = Vec3::new(0.5 * (x1 - x0), hh.y * 0.2, hh.z * 0.3);
            for y in [y0, y1] {
                let c = Vec3::new(0.5 * (x0 + x1), y, rail_z - 1.5 * half.z);
                push_box(c, half, palette::RAIL, a, out);
            }
            // the bridge rides the X rails at the hub's x and carries the hub along Y
            let bridge = Vec3::new(hh.x * 0.6, 0.5 * (y1 - y0), hh.z * 0.3);
            let c = Vec3::new(beam.hub.x, 0.5 * (y0 + y1), rail_z - 0.5 * bridge.z);
            push_box(c, bridge, palette::RAIL, a, out);
        }
    }
}

/// Builds all vertex lists of a frame (cleared first). `aspect` = width/height
/// places the screen-space overlay.
pub fn build_frame(frame: &FrameData, aspect: f32, mesh: &mut FrameMesh) {
    mesh.tris.clear();
    mesh.ghost_tris.clear();
    mesh.lines.clear();
    mesh.overlay.clear();
    let hh = frame.hub_half;
    for (i, beam) in frame.beams.iter().enumerate() {
        let out = if beam.alpha < 1.0 {
            &mut mesh.ghost_tris
        } else {
            &mut mesh.tris
        };
        push_beam(beam, frame.section.scaled(beam.girth), out);
        let hub_color = if i == 0 { palette::HUB } else { palette::GHOST };
        let half = hh * beam.girth;
        push_box(
            beam.hub - Vec3::Z * half.z,
            half,
            hub_color,
            beam.alpha,
            out,
        );
        push_rails(frame.rails, beam, hh, out);
    }
    if let (Some(c), Some(beam)) = (frame.tip_marker, frame.beams.first())
        && let Some(&tip) = beam.centerline.last()
    {
        let s = 0.6 * hh.x.min(hh.y) * 0.25;
        push_box(tip, Vec3::splat(s), c, 1.0, &mut mesh.tris);
    }
    push_grid(frame.grid.0, frame.grid.1, frame.floor_z, &mut mesh.lines);
    for p in &frame.paths {
        push_polyline(p, frame.clear_color, &mut mesh.lines);
    }
    if let Some(l) = &frame.legend {
        push_legend(l, aspect, &mut mesh.overlay);
    }
    mesh.texts = overlay_texts(frame, aspect);
}
