//! No code. This package names, in its Cargo.toml, the features the
//! workspace's builds turn on in the numerical core's dependencies, so that
//! building one package alone (the Python wheel) resolves the core's tree as
//! the whole workspace's test build does and reuses the core it compiled.
//! Cargo.toml says why and how.
