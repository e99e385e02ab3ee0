//! Empty: a build script only so that the `[build-dependencies]` in
//! Cargo.toml, syn with the features the workspace's derive macros turn on,
//! are part of the build's resolution of the host's crates.

fn main() {}
