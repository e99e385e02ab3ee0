//! beamlab-core: the numerical heart of beamlab, with no GPU, window or
//! widget crate in its dependency tree.
//!
//! Layers, top to bottom (arrows only point down, ARCHITECTURE.md):
//! `workflow` (the use cases the command line, the sandbox and Python share) →
//! `sim` (runs: the stepper, the physics thread, metrics, robustness maps) →
//! `scene` (scene files, their schema and resolution) → `ident`
//! (identification from records), `shaping` (input shapers), `motion`
//! (hub trajectories), `model` (the beam's Galerkin models). The app crate
//! (`beamlab`) adds the picture, the panels and the window on top.
//! The equations and reference numbers are in docs/physics.md,
//! docs/shaping.md and docs/control.md.

// Index loops mirror the tensor notation of docs/physics.md (Σ_ijkl); iterator chains would hide it.
#![allow(clippy::needless_range_loop)]

pub mod challenge;
pub mod ident;
pub mod live;
pub mod model;
pub mod motion;
pub mod scene;
pub mod setting;
pub mod shaping;
pub mod sim;
pub mod track;
pub mod workflow;

/// The repository's root folder at build time: where `scenes/` and the
/// other shipped files live. Tests and examples find their files here.
pub const REPO_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
