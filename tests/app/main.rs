//! The app's tests in one binary: each module was a test file of its own, and
//! each of those linked wgpu, egui and winit again (one link of the GPU
//! stack costs tens of seconds on two cores). `cargo test --test app
//! ui_sandbox::` runs one module. The core's tests are in
//! crates/beamlab-core/tests/ and need no GPU crate.

mod common;

mod cli;
mod cli_challenge;
mod cli_exam;
mod cli_ident;
mod cli_live;
mod cli_shaping;
mod cli_track;
mod cli_tune;
mod cli_tune_live;
mod docs;
mod house;
mod house_build;
mod house_docs;
mod ident_sim;
mod lessons;
mod render_offscreen;
mod render_sequence;
mod robustness;
mod session;
mod ui_capture;
mod ui_challenge;
mod ui_control;
mod ui_exact;
mod ui_explore;
mod ui_first_hour;
mod ui_live;
mod ui_panels;
mod ui_pluck;
mod ui_records;
mod ui_sandbox;
mod ui_snapshots;
mod ui_undo;
mod ui_video;
mod ui_views;
