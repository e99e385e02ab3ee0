//! beamlab: a flexible cantilever on a moving hub, its Galerkin models, input
//! shaping, and a GPU-rendered sandbox to see and teach it. This crate is
//! the app: the picture, the panels, the window and the command line's
//! work; the numerics are the `beamlab-core` crate, re-exported here under
//! their own names (`beamlab::model`, `beamlab::sim`, ...).
//!
//! Layers, top to bottom (arrows only point down; ARCHITECTURE.md):
//! `app` (the window and the sandbox) → `ui` (egui panels) → `headless`
//! (offscreen sequences, PNG and GIF) → `frame` (run states to world
//! points), `render` (wgpu) and `plot` (report figures) → the core: `sim`
//! (runs) → `scene` (scene files) → `ident`, `shaping`, `motion`, `model`.

pub use beamlab_core::{
    challenge, ident, live, model, motion, scene, setting, shaping, sim, track, workflow,
};

pub mod app;
pub mod frame;
pub mod gif;
pub mod headless;
pub mod plot;
pub mod render;
pub mod ui;
