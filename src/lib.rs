//! beamlab: a flexible cantilever on a moving hub, its Galerkin models, input
//! shaping, and a GPU-rendered sandbox to see and teach it.
//!
//! Layers, top to bottom (arrows only point down, shared/spec/architecture.md):
//! `app` (window) → `ui` (egui panels) → `render` (wgpu) → `sim` (runs) →
//! `scene`, `motion`, `model` (pure numerics).

// Index loops mirror the tensor notation of physics.md (Σ_ijkl); iterator chains would hide it.
#![allow(clippy::needless_range_loop)]

pub use beamlab_core::{ident, model, motion, scene, shaping, sim};

pub mod app;
pub mod frame;
pub mod gif;
pub mod headless;
pub mod plot;
pub mod render;
pub mod ui;
