//! The beam's physics: mode shapes, Galerkin matrices, the planar and spatial
//! models and their exact modal integrator (docs/physics.md).
//!
//! Data flows one way: `params` (validated numbers) → `galerkin` (matrices built
//! on the clamped–free `modes` by `quadrature`) → `modal` (eigen-decomposition) →
//! `linear_axis` (exact propagation per direction, `propagator`) and `nonlinear`
//! (cubic coupling) → `beam_model` (what a run steps). No threads, no GPU.

pub mod axis_input;
pub mod beam_model;
pub mod block_propagator;
pub mod controller;
pub mod dense_core;
pub mod error;
pub mod exact;
pub mod feedback;
pub mod frequencies;
pub mod galerkin;
mod initial_tip;
pub mod io;
pub mod linear_axis;
pub mod lqr;
pub mod margins;
pub mod modal;
pub mod modes;
pub mod nonlinear;
pub mod param;
pub mod params;
pub mod physical;
pub mod propagator;
pub mod pull;
pub mod quadrature;
pub mod range;
pub mod readout;
pub mod simd;
pub mod step_rows;

pub use beam_model::{BeamModel, HubInput, Outputs};
pub use error::ModelError;
pub use initial_tip::InitialShape;
pub use param::Param;
pub use params::{
    BeamParams, BeamSensor, Damping, Drive, Gravity, HubParams, LqrWeights, ModelKind, ModelParams,
    Observer, Ppf, Servo, TipForce, TipImpulse,
};
pub use pull::TipPull;
