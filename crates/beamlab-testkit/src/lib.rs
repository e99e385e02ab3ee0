//! The tests' own instruments, shared by the core's tests and the app's:
//! generators written from closed forms and nothing of beamlab's (a camera
//! filming a beam, a printer firmware's capture format), so that
//! what beamlab reads is checked against what it did not make. A crate of
//! its own so that it is compiled optimised in the tests' build
//! (`Cargo.toml`'s profile for it): a clip of a thousand supersampled
//! frames is most of a video test's time when built as the tests are.

pub mod camera;
pub mod noise;
pub mod rrf;
pub mod ruler;
