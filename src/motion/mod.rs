//! Hub trajectories with analytic position, velocity and acceleration.
//!
//! The model needs ḧ exactly (physics.md §7.7), so every command is a closed-form
//! function of time: a `Trajectory` returns the full kinematics at any t. Moves
//! are built from a normalised 1D `profile` scaled to a displacement and a
//! duration; jerk-limited motion is a sum of constant-jerk segments, exact at
//! every breakpoint. Shaped commands are sums of time-shifted copies.

pub mod profile;
pub mod trajectory;

pub use profile::Profile;
pub use trajectory::{Hold, Kinematics, Move, PiecewiseJerk, Shaped, Trajectory};
