//! The core's tests in one binary: each module was a test file of its own,
//! and each of those compiled the generic linear algebra again. `cargo test
//! -p beamlab-core --test core sim_thread::` runs one module. The
//! allocation test stays a binary of its own (`no_alloc.rs`): it counts
//! every allocation in its process.

mod fit;

mod controllers;
mod exact;
mod exports;
mod feedback;
mod firmware_tune;
mod ident;
mod ident_files;
mod ident_world;
mod input_kind;
mod instruments;
mod lessons;
mod live_klipper;
mod live_phyphox;
mod live_plucks;
mod live_serial;
mod live_streamed;
mod motion;
mod physics_linear;
mod physics_nonlinear;
mod pluck;
mod range_shapers;
mod rrf_files;
mod scene_keys;
mod shaping;
mod sim_thread;
mod tip_force;
mod video;
mod workflow;
