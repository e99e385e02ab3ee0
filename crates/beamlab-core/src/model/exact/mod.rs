//! The geometrically exact beam (`model.kind = "exact"`): a Galerkin
//! expansion of the rotation field, carried by a chain of rigid links
//! (docs/exact.md). Bending both ways with EI_x ≠ EI_y, twist with GJ, no
//! stretching, any deflection the links resolve, stepped by an implicit,
//! symplectic midpoint rule.
//!
//! `chain` is the geometry (one sweep gives the momentum, the kinetic
//! energy's gradient and the loads), `planar` its fast path in the XZ
//! plane, `mass` its mass matrix, `joints` the map between coordinates and joint angles, `vec3`
//! the sweeps' small vector algebra; `beam` is the state and the step,
//! `newton` its implicit solve, `hub` a force-driven hub's coordinates, `control`
//! its controller;
//! `linear` its damping, the linear model's; `explicit` the references it
//! is checked against (its small-amplitude frequencies, an RK4
//! integration); `dense` the small in-place factorisations; `host` its
//! place in `BeamModel`.

pub mod beam;
pub mod chain;
pub mod control;
pub mod dense;

pub use beam::ExactBeam;
pub mod explicit;
pub mod host;
pub mod hub;
pub mod joints;
pub mod linear;
pub mod mass;
pub mod newton;
pub mod planar;
pub mod vec3;
