//! Hub trajectories with analytic position, velocity and acceleration.
//!
//! The model needs ḧ exactly (docs/physics.md §7.7), so every command is a closed-form
//! function of time: a `Trajectory` returns the full kinematics at any t. Moves
//! are built from a normalised 1D `profile` scaled to a displacement and a
//! duration, or from constant-jerk pieces planned under limits (`scalar`);
//! paths, curves and excitation signals each have a module; `spec` is the
//! plain-data description a scene holds and the planner that builds from it.
//! Shaped commands are sums of time-shifted copies.

pub mod curve;
mod error;
pub mod excitation;
pub mod path;
pub mod profile;
pub mod sampled;
pub mod scalar;
pub mod spec;
pub mod trajectory;

pub use curve::{Curve, CurveShape};
pub use error::{MotionError, MotionField, check_limit};
pub use excitation::{Excitation, Signal, Sweep};
pub use path::{Corner, Path};
pub use profile::Profile;
pub use sampled::Sampled;
pub use scalar::{Limits, SpeedProfile};
pub use spec::{MotionSpec, MoveProfile, plan_move};
pub use trajectory::{Hold, Kinematics, Move, PiecewiseJerk, Shaped, Trajectory};
