//! Turning a scene and beam states into the renderer's plain `FrameData`.
//!
//! This is the seam between physics and picture: it knows the scene's section,
//! its orientation and what the user asked to see (colouring, ghosts, paths,
//! the trail), and hands the renderer nothing but world-space points, values
//! in [−1, 1], sizes and colours.

use glam::Vec3;

use crate::model::modes::ClampedFreeMode;
use crate::model::{Gravity, ModelKind};
use crate::render::mesh::palette;
use crate::render::{
    BeamView, Camera, FrameData, GHOST_GIRTH, Legend, Polyline, Rails, SectionShape,
};
use crate::scene::Scene;
use crate::scene::resolve::Section;

/// Centerline samples of a static first-mode shape with the given tip deflection
/// along X (m), relative to the hub: 65 points root to tip.
pub fn static_mode_shape(length_m: f64, tip_deflection_m: f64, axis_sign: f64) -> Vec<[f64; 3]> {
    let m = ClampedFreeMode::new(1);
    (0..65)
        .map(|i| {
            let s = length_m * i as f64 / 64.0;
            [
                0.5 * tip_deflection_m * m.eval(s, length_m).phi,
                0.0,
                axis_sign * s,
            ]
        })
        .collect()
}

/// The renderer's section for a scene (drawn at least 1.5 mm thick so a thin strip stays visible).
pub fn section_shape(scene: &Scene) -> SectionShape {
    match scene.section {
        Section::Rectangle {
            width_m,
            thickness_m,
        } => SectionShape::Rectangle {
            half_x: (0.5 * thickness_m).max(0.00075) as f32,
            half_y: (0.5 * width_m) as f32,
        },
        Section::Circle { diameter_m } => SectionShape::Circle {
            radius: (0.5 * diameter_m).max(0.00075) as f32,
        },
    }
}

/// The camera preset a scene asks for.
pub fn scene_camera(scene: &Scene) -> Camera {
    let preset = scene.view.camera;
    Camera::preset(
        preset,
        scene.params.beam.length_m as f32,
        scene.params.gravity.axis_sign() as f32,
    )
}

/// What colours the beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColorBy {
    /// One colour.
    #[default]
    Solid,
    /// Bending strain at the outer fibre (signed in the planar model).
    Strain,
    /// Lateral deflection from the hub (signed in the planar model).
    Deflection,
}

impl ColorBy {
    /// Parses solid | strain | deflection.
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "solid" => Self::Solid,
            "strain" => Self::Strain,
            "deflection" => Self::Deflection,
            _ => return None,
        })
    }
}

/// One beam's state: its centerline relative to the hub (as
/// `BeamModel::centerline_into` writes it) and the hub position.
#[derive(Debug, Clone, Copy)]
pub struct BeamState<'a> {
    /// Root to tip, relative to the hub (m).
    pub centerline_rel: &'a [[f64; 3]],
    /// Hub position (m).
    pub hub_m: [f64; 2],
}

/// The extras of a picture beyond the main beam.
#[derive(Debug, Clone, Default)]
pub struct PictureExtras<'a> {
    /// Colouring of the beams.
    pub color_by: ColorBy,
    /// Full scale of the colouring (strain, or m); values beyond saturate.
    pub color_full_scale: f64,
    /// Ghost beams (other runs) and where their hubs are shifted to (m).
    pub ghosts: Vec<(BeamState<'a>, [f64; 2])>,
    /// Command path and shaped path of the hub (m), drawn on the floor.
    pub command_path_m: &'a [[f64; 2]],
    /// The shaped path.
    pub shaped_path_m: &'a [[f64; 2]],
    /// Recent tip positions (world m, oldest first), drawn as a fading trail.
    pub trail: &'a [Vec3],
    /// Mark the main beam's tip.
    pub tip_marker: bool,
    /// The deflection's scale in the picture; None: the scene's
    /// `view.exaggeration` (the sandbox passes its slider's).
    pub exaggeration: Option<f64>,
    /// Give no scale away (a sealed beam, whose length is the student's to
    /// find): no floor grid and no hub path on the floor (the standard
    /// move's length is known); the hub and rails already scale with the
    /// beam.
    pub no_scale: bool,
}

/// The factor a beam's deflection is drawn at: `asked` (the sandbox's
/// slider) or the scene's `view.exaggeration`, and 1 on the exact beam,
/// whose deflection scaled would stretch it.
pub fn drawn_exaggeration(scene: &Scene, asked: Option<f64>) -> f32 {
    match scene.params.kind {
        ModelKind::Exact => 1.0,
        _ => asked.unwrap_or(scene.view.exaggeration) as f32,
    }
}

/// World points of a centerline with exaggeration `ex`: the hub frame's
/// points (deflections scaled, heights not) moved to the hub.
fn world_centerline(ex: f32, b: &BeamState, shift_m: [f64; 2]) -> (Vec<Vec3>, Vec3) {
    let hub = Vec3::new(
        (b.hub_m[0] + shift_m[0]) as f32,
        (b.hub_m[1] + shift_m[1]) as f32,
        0.0,
    );
    let world_from_hub =
        glam::Affine3A::from_translation(hub) * glam::Affine3A::from_scale(Vec3::new(ex, ex, 1.0));
    let pts = b
        .centerline_rel
        .iter()
        .map(|p| world_from_hub.transform_point3(Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)))
        .collect();
    (pts, hub)
}

/// Half-distances to the outer fibre for bending along X and along Y (m).
fn fibre_m(scene: &Scene) -> [f64; 2] {
    match scene.section {
        Section::Rectangle {
            width_m,
            thickness_m,
        } => [0.5 * thickness_m, 0.5 * width_m],
        Section::Circle { diameter_m } => [0.5 * diameter_m, 0.5 * diameter_m],
    }
}

/// Bending strain along a centerline sampled at equal arc length: the outer
/// fibre's c·w″, by central second differences (one-sided, second order, at
/// the ends).
pub fn bending_strain(scene: &Scene, centerline_rel: &[[f64; 3]]) -> Vec<f64> {
    let n = centerline_rel.len();
    if n < 4 {
        return vec![0.0; n];
    }
    let ds = scene.params.beam.length_m / (n - 1) as f64;
    let c = fibre_m(scene);
    let planar = scene.params.kind == ModelKind::Planar;
    (0..n)
        .map(|i| {
            let mut k = [0.0; 2];
            for (axis, kk) in k.iter_mut().enumerate() {
                let w = |j: usize| centerline_rel[j][axis];
                *kk = if i == 0 {
                    2.0 * w(0) - 5.0 * w(1) + 4.0 * w(2) - w(3)
                } else if i == n - 1 {
                    2.0 * w(n - 1) - 5.0 * w(n - 2) + 4.0 * w(n - 3) - w(n - 4)
                } else {
                    w(i + 1) - 2.0 * w(i) + w(i - 1)
                } / (ds * ds);
            }
            if planar {
                -c[0] * k[0]
            } else {
                (c[0] * k[0]).hypot(c[1] * k[1])
            }
        })
        .collect()
}

/// The quantity `color_by` maps, per centerline point (strain, or m).
pub fn color_values(scene: &Scene, color_by: ColorBy, centerline_rel: &[[f64; 3]]) -> Vec<f64> {
    match color_by {
        ColorBy::Solid => Vec::new(),
        ColorBy::Strain => bending_strain(scene, centerline_rel),
        ColorBy::Deflection => {
            let planar = scene.params.kind == ModelKind::Planar;
            centerline_rel
                .iter()
                .map(|p| if planar { p[0] } else { p[0].hypot(p[1]) })
                .collect()
        }
    }
}

/// The points a camera frames to show every beam of `frame` whole
/// wherever its hub goes: the ends of each beam's rails (or gantry), on
/// the floor and a beam's length (`length_m` along the hanging axis's
/// `axis_sign`) above them; with no rails, each root and tip (world m).
/// They do not move with the run, so a camera framed on them stays put.
pub fn framing_points(frame: &FrameData, length_m: f32, axis_sign: f32) -> Vec<Vec3> {
    let up = Vec3::new(0.0, 0.0, length_m * axis_sign);
    let mut out = Vec::new();
    for b in &frame.beams {
        let z = frame.floor_z;
        let ends = match frame.rails {
            crate::render::mesh::Rails::None => match b.centerline.first() {
                Some(root) => vec![*root],
                None => continue,
            },
            crate::render::mesh::Rails::Planar { x0, x1 } => {
                vec![Vec3::new(x0, b.lane_y, z), Vec3::new(x1, b.lane_y, z)]
            }
            crate::render::mesh::Rails::Gantry { x0, x1, y0, y1 } => vec![
                Vec3::new(x0, y0 + b.lane_y, z),
                Vec3::new(x1, y1 + b.lane_y, z),
            ],
        };
        for e in ends {
            out.push(e);
            out.push(Vec3::new(e.x, e.y, 0.0) + up);
        }
    }
    out
}

/// The spacing of beams drawn side by side (m), along Y, for a ghost run and
/// the compare view's variants alike (an overlaid ghost would hide the
/// difference it is there to show): 0.4 L for the
/// planar model (its beams bend along X only); 1.5 L for the spatial one,
/// whose gantry spans 1.2 L in Y and whose beams also swing in Y.
pub fn side_by_side_step(scene: &Scene) -> [f64; 2] {
    let per_length = match scene.params.kind {
        ModelKind::Planar => 0.4,
        ModelKind::Spatial | ModelKind::Exact => 1.5,
    };
    [0.0, per_length * scene.params.beam.length_m]
}

/// A frame of the scene with one beam, solid colour, no extras.
pub fn frame_data(scene: &Scene, centerline_rel: &[[f64; 3]], hub_m: [f64; 2]) -> FrameData {
    picture(
        scene,
        BeamState {
            centerline_rel,
            hub_m,
        },
        &PictureExtras::default(),
    )
}

/// A frame of the scene: the main beam and the extras.
pub fn picture(scene: &Scene, main: BeamState, extras: &PictureExtras) -> FrameData {
    let l = scene.params.beam.length_m as f32;
    let hub_half = Vec3::new(0.06 * l, 0.06 * l, 0.04 * l);
    let hanging = scene.params.gravity == Gravity::Hanging;
    let floor_z = if hanging {
        -1.1 * l
    } else {
        -2.0 * hub_half.z - 0.02 * l
    };
    let scale = extras.color_full_scale.max(1e-300);
    let values = |b: &BeamState| -> Vec<f32> {
        color_values(scene, extras.color_by, b.centerline_rel)
            .iter()
            .map(|v| (v / scale) as f32)
            .collect()
    };
    let ex = drawn_exaggeration(scene, extras.exaggeration);
    let (pts, hub) = world_centerline(ex, &main, [0.0; 2]);
    let mut beams = vec![BeamView {
        centerline: pts,
        hub,
        values: values(&main),
        color: palette::BEAM,
        alpha: 1.0,
        girth: 1.0,
        lane_y: 0.0,
    }];
    for (g, shift) in &extras.ghosts {
        let (pts, hub) = world_centerline(ex, g, *shift);
        beams.push(BeamView {
            centerline: pts,
            hub,
            values: values(g),
            color: palette::GHOST,
            alpha: 0.45,
            girth: GHOST_GIRTH,
            lane_y: shift[1] as f32,
        });
    }
    let paths = if extras.no_scale {
        Vec::new()
    } else {
        paths(extras, floor_z + 0.002 * l)
    };
    let signed = scene.params.kind == ModelKind::Planar;
    let rails = match scene.params.kind {
        ModelKind::Planar => Rails::Planar {
            x0: -0.6 * l,
            x1: 0.6 * l,
        },
        ModelKind::Spatial | ModelKind::Exact => Rails::Gantry {
            x0: -0.6 * l,
            x1: 0.6 * l,
            y0: -0.6 * l,
            y1: 0.6 * l,
        },
    };
    FrameData {
        beams,
        section: section_shape(scene),
        hub_half,
        rails,
        // no grid at all where it would measure the beam
        grid: (if extras.no_scale { 0.0 } else { l }, 0.05),
        floor_z,
        clear_color: palette::BACKGROUND,
        paths,
        tip_marker: extras.tip_marker.then_some(palette::TIP),
        legend: legend(extras, signed),
    }
}

/// The command's and the shaped command's paths at height `path_z` (just
/// above the floor, so the grid does not hide them), and the tip's trail.
fn paths(extras: &PictureExtras, path_z: f32) -> Vec<Polyline> {
    let on_floor = |p: &[[f64; 2]]| -> Vec<Vec3> {
        p.iter()
            .map(|q| Vec3::new(q[0] as f32, q[1] as f32, path_z))
            .collect()
    };
    let mut paths = Vec::new();
    if extras.command_path_m.len() > 1 {
        paths.push(Polyline {
            points: on_floor(extras.command_path_m),
            color: palette::COMMAND,
            fade: false,
        });
    }
    if extras.shaped_path_m.len() > 1 {
        paths.push(Polyline {
            points: on_floor(extras.shaped_path_m),
            color: palette::SHAPED,
            fade: false,
        });
    }
    if extras.trail.len() > 1 {
        paths.push(Polyline {
            points: extras.trail.to_vec(),
            color: palette::TIP,
            fade: true,
        });
    }
    paths
}

/// The colour legend for the colouring in use (`signed`: values of both
/// signs, as a planar beam's).
fn legend(extras: &PictureExtras, signed: bool) -> Option<Legend> {
    match extras.color_by {
        ColorBy::Solid => None,
        ColorBy::Strain => Some(Legend {
            title: "bending strain (m/m)".into(),
            max_label: format!("{:.1e}", extras.color_full_scale),
            signed,
        }),
        ColorBy::Deflection => Some(Legend {
            title: "deflection (mm)".into(),
            max_label: format!("{:.1}", extras.color_full_scale * 1e3),
            signed,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(name: &str) -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(name);
        crate::scene::load(&path, &[]).unwrap()
    }

    /// A ghost never shares the main beam's surfaces: in both models it is
    /// drawn in a lane of its own, thinner, and its hub rides its own rails.
    #[test]
    fn ghosts_get_a_lane_of_their_own_in_both_models() {
        for (name, lanes_l) in [
            ("seed-zv-shaped.toml", 0.4),
            ("3d-circle-per-axis.toml", 1.5),
        ] {
            let s = scene(name);
            let l = s.params.beam.length_m;
            let line = static_mode_shape(l, 0.01, 1.0);
            let state = BeamState {
                centerline_rel: &line,
                hub_m: [0.0, 0.0],
            };
            let extras = PictureExtras {
                ghosts: vec![(state, side_by_side_step(&s))],
                ..Default::default()
            };
            let f = picture(&s, state, &extras);
            let (main, ghost) = (&f.beams[0], &f.beams[1]);
            assert!(
                (f64::from(ghost.hub.y - main.hub.y) - lanes_l * l).abs() < 1e-6,
                "{name}"
            );
            assert!((f64::from(ghost.lane_y) - lanes_l * l).abs() < 1e-6);
            assert!(ghost.girth < 1.0 && main.girth == 1.0);
            // each hub has its rails: the ghost as many rail vertices as the main
            let mut mesh = crate::render::mesh::FrameMesh::default();
            crate::render::mesh::build_frame(&f, 1.5, &mut mesh);
            let rails = |v: &[crate::render::mesh::Vertex]| {
                v.iter().filter(|v| v.color[..3] == palette::RAIL).count()
            };
            assert!(rails(&mesh.tris) > 0, "{name}");
            assert_eq!(rails(&mesh.ghost_tris), rails(&mesh.tris), "{name}");
        }
    }
}
