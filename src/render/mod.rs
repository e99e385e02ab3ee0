//! wgpu rendering of the beam scene from plain data (no egui, no winit).
//!
//! `gpu` picks the adapter and opens the device; `camera` turns an orbit camera
//! into matrices; `mesh` builds vertices from a centerline, a section, the hub and
//! the grid, paths and the legend's colour bar (`colormap` helps), and lists
//! the text over the picture as `OverlayText` for egui's font to draw;
//! `renderer` owns the long-lived pipelines and draws a `FrameData` into any
//! `wgpu::TextureView`; `offscreen` is a texture target with readback.

pub mod blit;
pub mod camera;
pub mod colormap;
pub mod draw_data;
pub mod gpu;
pub mod mesh;
pub mod offscreen;
pub mod renderer;
mod shaders;

pub use blit::Blit;
pub use camera::{Camera, CameraPreset};
pub use draw_data::DrawData;
pub use gpu::{Gpu, GpuError};
pub use mesh::{
    BeamView, FrameData, GHOST_GIRTH, Legend, OverlayText, Polyline, Rails, SectionShape,
    TextAnchor,
};
pub use offscreen::Offscreen;
pub use renderer::Renderer;
pub use shaders::{BLIT_WGSL, SCENE_WGSL};
