//! Turning a scene and a beam shape into the renderer's plain `FrameData`.
//!
//! This is the seam between physics and picture: it knows the scene's section
//! and orientation and the model's centerline, and hands the renderer nothing
//! but world-space points, sizes and colours.

use glam::Vec3;

use crate::model::modes::ClampedFreeMode;
use crate::model::{Gravity, ModelKind};
use crate::render::mesh::palette;
use crate::render::{Camera, CameraPreset, FrameData, SectionShape};
use crate::scene::Scene;
use crate::scene::resolve::Section;

/// Centerline samples of a static first-mode shape with the given tip deflection
/// along X (m), relative to the hub: 65 points root to tip.
pub fn static_mode_shape(length_m: f64, tip_m: f64, axis_sign: f64) -> Vec<[f64; 3]> {
    let m = ClampedFreeMode::new(1);
    (0..65)
        .map(|i| {
            let s = length_m * i as f64 / 64.0;
            [0.5 * tip_m * m.eval(s, length_m).phi, 0.0, axis_sign * s]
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
    let preset = CameraPreset::parse(&scene.view.camera).unwrap_or(CameraPreset::Iso);
    Camera::preset(
        preset,
        scene.params.beam.length_m as f32,
        scene.params.gravity.axis_sign() as f32,
    )
}

/// A frame of the scene with the beam's centerline `centerline_rel` (relative
/// to the hub, as `BeamModel::centerline_into` writes it) and the hub at `hub_m`.
pub fn frame_data(scene: &Scene, centerline_rel: &[[f64; 3]], hub_m: [f64; 2]) -> FrameData {
    let ex = scene.view.exaggeration;
    let hub = Vec3::new(hub_m[0] as f32, hub_m[1] as f32, 0.0);
    let centerline = centerline_rel
        .iter()
        .map(|p| hub + Vec3::new((ex * p[0]) as f32, (ex * p[1]) as f32, p[2] as f32))
        .collect();
    let l = scene.params.beam.length_m as f32;
    let hub_half = Vec3::new(0.06 * l, 0.06 * l, 0.04 * l);
    let hanging = scene.params.gravity == Gravity::Hanging;
    FrameData {
        centerline,
        section: section_shape(scene),
        beam_color: palette::BEAM,
        hub,
        hub_half,
        rail_x: (scene.params.kind == ModelKind::Planar).then_some((-0.6 * l, 0.6 * l)),
        grid: (l, 0.05),
        floor_z: if hanging {
            -1.1 * l
        } else {
            -2.0 * hub_half.z - 0.02 * l
        },
        clear_color: palette::BACKGROUND,
    }
}
