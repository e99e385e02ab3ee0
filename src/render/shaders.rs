//! The WGSL sources the renderer compiles, built into the binary from
//! `shaders/` (a test validates each with naga).

/// The WGSL source of the scene shader.
pub const SCENE_WGSL: &str = include_str!("../../shaders/scene.wgsl");

/// The WGSL source of the picture copy (`blit`).
pub const BLIT_WGSL: &str = include_str!("../../shaders/blit.wgsl");
