//! Runs of a scene: building the model and the (shaped) command, stepping at the
//! scene's fixed dt, and the samples and metrics a run produces. The physics
//! thread of the sandbox builds on the same `run` functions.

pub mod run;

pub use run::{RunResult, Sample, run_scene, scene_trajectory, shaper_impulses};
