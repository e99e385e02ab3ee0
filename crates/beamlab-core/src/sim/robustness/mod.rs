//! Robustness maps: what each shaper, designed for the scene's nominal
//! beam, leaves of the vibration when the true beam is another one (a
//! heavier payload, a longer beam, the wrong damping, every frequency off by
//! a fraction), over a grid of two parameters.
//!
//! The residual at a grid point is the docs/shaping.md §5 residual (max |tip
//! deflection| over the window after the shaped command ends, both
//! directions of a spatial beam together) of the true beam under the
//! nominal shaper, as % of the unshaped move's residual on the same true
//! beam.
//!
//! Linear position-driven models are computed per mode, with no time
//! simulation: after the command ends at T_e each mode rings freely, and its
//! ringing follows from the Laplace transform of the hub acceleration at the
//! mode's pole s = −ζω + iω_d: η(t) = −(ψ/ω_d)·Im(e^{st}·A(s)), where the
//! shaped command's A(s) is the profile's times the shaper's Σ A_i e^{−s t_i}
//! (computed as products of decaying exponentials only, so a well damped
//! high mode cannot overflow).
//! The window is sampled at the scene's output step, as the simulation is.
//! Nonlinear and force-driven models are simulated, grid points in parallel.

mod grid;
mod map;
mod modal;
mod recommend;

pub use grid::{
    FREQ_ERROR, MapAxis, RobustnessMap, ShaperMap, is_modal, nominal_value,
    simulated_residuals_pct, true_scene,
};
pub use map::{Progress, robustness_map, robustness_map_with};
pub use modal::modal_residuals_pct;
pub use recommend::{Candidate, Recommendation, candidate_kinds, choice_of_kind, recommend};
