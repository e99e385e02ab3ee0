//! Vertices for one frame: the beam swept along its centerline with its real
//! cross-section, the hub carriage and rail, and the floor grid.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// One vertex of the scene shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable, PartialEq)]
pub struct Vertex {
    /// World position (m).
    pub position: [f32; 3],
    /// Unit normal, or zero for an unlit line vertex.
    pub normal: [f32; 3],
    /// Linear RGB colour.
    pub color: [f32; 3],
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

/// Everything that changes per frame, as plain data.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameData {
    /// Beam centerline in world coordinates, root to tip.
    pub centerline: Vec<Vec3>,
    /// Cross-section.
    pub section: SectionShape,
    /// Beam colour (linear RGB).
    pub beam_color: [f32; 3],
    /// Top centre of the hub carriage, where the beam is clamped (m).
    pub hub: Vec3,
    /// Half extents of the hub block (m).
    pub hub_half: Vec3,
    /// Rail along X under the hub: (x_min, x_max), if drawn.
    pub rail_x: Option<(f32, f32)>,
    /// Half size of the floor grid (m) and its spacing (m).
    pub grid: (f32, f32),
    /// Height of the floor (m).
    pub floor_z: f32,
    /// Background colour (linear RGB).
    pub clear_color: [f32; 3],
}

/// Colours used by the scene (linear RGB).
pub mod palette {
    /// The beam: brushed steel blue.
    pub const BEAM: [f32; 3] = [0.30, 0.50, 0.85];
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
}

fn v(p: Vec3, n: Vec3, c: [f32; 3]) -> Vertex {
    Vertex {
        position: p.to_array(),
        normal: n.to_array(),
        color: c,
    }
}

/// Appends the swept beam to `tris` (triangle list). Rebuilt each frame.
pub fn push_beam(frame: &FrameData, tris: &mut Vec<Vertex>) {
    let pts = &frame.centerline;
    if pts.len() < 2 {
        return;
    }
    // frames by parallel transport from the root frame (X = thickness, Y = width)
    let mut normal = Vec3::X;
    let mut frames = Vec::with_capacity(pts.len());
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
        let binormal = t.cross(normal);
        frames.push((t, normal, binormal));
    }
    let c = frame.beam_color;
    match frame.section {
        SectionShape::Rectangle { half_x, half_y } => {
            // four flat faces
            let corners = [(1.0, -1.0), (1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0)];
            for f in 0..4 {
                let (a, b) = (corners[f], corners[(f + 1) % 4]);
                for i in 0..pts.len() - 1 {
                    let ring = |k: usize, cr: (f32, f32)| {
                        let (_, n, bn) = frames[k];
                        pts[k] + n * (cr.0 * half_x) + bn * (cr.1 * half_y)
                    };
                    let face_n = |k: usize| {
                        let (_, n, bn) = frames[k];
                        (n * (a.0 + b.0) + bn * (a.1 + b.1)).normalize()
                    };
                    let (p00, p01, p10, p11) =
                        (ring(i, a), ring(i, b), ring(i + 1, a), ring(i + 1, b));
                    let (n0, n1) = (face_n(i), face_n(i + 1));
                    tris.extend([
                        v(p00, n0, c),
                        v(p10, n1, c),
                        v(p11, n1, c),
                        v(p00, n0, c),
                        v(p11, n1, c),
                        v(p01, n0, c),
                    ]);
                }
            }
            let (t, n, bn) = frames[pts.len() - 1];
            let tip = pts[pts.len() - 1];
            let q: Vec<Vec3> = corners
                .iter()
                .map(|cr| tip + n * (cr.0 * half_x) + bn * (cr.1 * half_y))
                .collect();
            tris.extend([
                v(q[0], t, c),
                v(q[1], t, c),
                v(q[2], t, c),
                v(q[0], t, c),
                v(q[2], t, c),
                v(q[3], t, c),
            ]);
        }
        SectionShape::Circle { radius } => {
            const SEG: usize = 16;
            let dir = |k: usize, s: usize| {
                let ang = s as f32 / SEG as f32 * std::f32::consts::TAU;
                let (_, n, bn) = frames[k];
                n * ang.cos() + bn * ang.sin()
            };
            for i in 0..pts.len() - 1 {
                for s in 0..SEG {
                    let (d00, d01, d10, d11) =
                        (dir(i, s), dir(i, s + 1), dir(i + 1, s), dir(i + 1, s + 1));
                    let p = |k: usize, d: Vec3| pts[k] + d * radius;
                    tris.extend([
                        v(p(i, d00), d00, c),
                        v(p(i + 1, d10), d10, c),
                        v(p(i + 1, d11), d11, c),
                        v(p(i, d00), d00, c),
                        v(p(i + 1, d11), d11, c),
                        v(p(i, d01), d01, c),
                    ]);
                }
            }
            let k = pts.len() - 1;
            let (t, _, _) = frames[k];
            for s in 0..SEG {
                tris.extend([
                    v(pts[k], t, c),
                    v(pts[k] + dir(k, s) * radius, t, c),
                    v(pts[k] + dir(k, s + 1) * radius, t, c),
                ]);
            }
        }
    }
}

/// Appends an axis-aligned box.
pub fn push_box(center: Vec3, half: Vec3, color: [f32; 3], tris: &mut Vec<Vertex>) {
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    for (i, &n) in axes.iter().enumerate() {
        for sign in [1.0f32, -1.0] {
            let nn = n * sign;
            let u = axes[(i + 1) % 3];
            let w = axes[(i + 2) % 3];
            let c0 = center + nn * half[i];
            let (hu, hw) = (u * half[(i + 1) % 3], w * half[(i + 2) % 3]);
            let q = [c0 - hu - hw, c0 + hu - hw, c0 + hu + hw, c0 - hu + hw];
            tris.extend([
                v(q[0], nn, color),
                v(q[1], nn, color),
                v(q[2], nn, color),
                v(q[0], nn, color),
                v(q[2], nn, color),
                v(q[3], nn, color),
            ]);
        }
    }
}

/// Appends the floor grid as lines (every `spacing`, a brighter line every 5).
pub fn push_grid(half: f32, spacing: f32, z: f32, lines: &mut Vec<Vertex>) {
    let n = (half / spacing).round() as i32;
    for i in -n..=n {
        let c = if i % 5 == 0 {
            palette::GRID_MAJOR
        } else {
            palette::GRID
        };
        let s = i as f32 * spacing;
        lines.extend([
            v(Vec3::new(s, -half, z), Vec3::ZERO, c),
            v(Vec3::new(s, half, z), Vec3::ZERO, c),
            v(Vec3::new(-half, s, z), Vec3::ZERO, c),
            v(Vec3::new(half, s, z), Vec3::ZERO, c),
        ]);
    }
}

/// Builds all triangles and lines of a frame into the two buffers (cleared first).
pub fn build_frame(frame: &FrameData, tris: &mut Vec<Vertex>, lines: &mut Vec<Vertex>) {
    tris.clear();
    lines.clear();
    push_beam(frame, tris);
    let hub_center = frame.hub - Vec3::Z * frame.hub_half.z;
    push_box(hub_center, frame.hub_half, palette::HUB, tris);
    if let Some((x0, x1)) = frame.rail_x {
        let rail_half = Vec3::new(
            0.5 * (x1 - x0),
            frame.hub_half.y * 0.25,
            frame.hub_half.z * 0.15,
        );
        for side in [-1.0f32, 1.0] {
            let c = Vec3::new(
                0.5 * (x0 + x1),
                frame.hub.y + side * frame.hub_half.y * 0.7,
                frame.hub.z - 2.0 * frame.hub_half.z - rail_half.z,
            );
            push_box(c, rail_half, palette::RAIL, tris);
        }
    }
    push_grid(frame.grid.0, frame.grid.1, frame.floor_z, lines);
}
