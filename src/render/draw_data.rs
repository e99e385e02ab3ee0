//! One frame's draw data, prepared on the CPU apart from the pipelines (as
//! in rerun's re_renderer): the frame's vertex lists, the camera's
//! uniforms and the target's size. Building it needs no
//! GPU; `Renderer::upload` sends it, `Renderer::render` draws it. A caller
//! keeps one and refills it each frame, so its lists are not reallocated.

use bytemuck::{Pod, Zeroable};

use super::camera::Camera;
use super::mesh::{FrameData, FrameMesh, build_frame};

/// The scene shader's uniforms.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(super) struct Globals {
    /// clip_from_world, column-major.
    pub(super) clip_from_world: [[f32; 4]; 4],
    /// Direction towards the key light; w = 1 when the target is not sRGB
    /// (the shader then encodes to sRGB itself).
    pub(super) light_dir: [f32; 4],
    /// Camera position (w = 1).
    pub(super) eye: [f32; 4],
}

/// What one frame draws.
#[derive(Debug, Clone, Default)]
pub struct DrawData {
    /// The vertex lists and the overlay's texts.
    pub mesh: FrameMesh,
    pub(super) globals: Globals,
    /// The target's size (px).
    pub size: (u32, u32),
}

impl Default for Globals {
    fn default() -> Self {
        Self::zeroed()
    }
}

impl DrawData {
    /// Refills the draw data with `frame` seen by `camera`, for a target of
    /// `size` px whose format is sRGB or not.
    pub fn fill(
        &mut self,
        frame: &FrameData,
        camera: &Camera,
        size: (u32, u32),
        srgb_target: bool,
    ) {
        self.size = size;
        let aspect = size.0 as f32 / size.1.max(1) as f32;
        build_frame(frame, aspect, &mut self.mesh);
        let eye = camera.eye();
        self.globals = Globals {
            clip_from_world: camera.clip_from_world(aspect).to_cols_array_2d(),
            light_dir: [0.35, -0.55, 0.75, f32::from(!srgb_target)],
            eye: [eye.x, eye.y, eye.z, 1.0],
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::camera::CameraPreset;

    /// Filled without a GPU: the projection takes the target's aspect, and
    /// the light's w says whether the shader encodes sRGB itself.
    #[test]
    fn draw_data_is_made_on_the_cpu_for_the_target() {
        let scene = crate::scene::load(std::path::Path::new("scenes/seed-1d-beam.toml"), &[])
            .expect("the seed scene");
        let line = crate::frame::static_mode_shape(scene.params.beam.length_m, 0.01, 1.0);
        let frame = crate::frame::frame_data(&scene, &line, [0.0; 2]);
        let camera = Camera::preset(CameraPreset::Iso, 0.5, 1.0);
        let mut d = DrawData::default();
        d.fill(&frame, &camera, (100, 300), false);
        assert_eq!(d.size, (100, 300));
        let want = camera.clip_from_world(100.0 / 300.0).to_cols_array_2d();
        assert_eq!(d.globals.clip_from_world, want);
        assert_eq!(d.globals.light_dir[3], 1.0);
        assert!(!d.mesh.tris.is_empty(), "the beam and the hub are drawn");
        d.fill(&frame, &camera, (800, 600), true);
        assert_eq!(d.globals.light_dir[3], 0.0);
    }
}
