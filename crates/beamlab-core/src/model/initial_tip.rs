//! A beam bent at rest into its first mode's shape with its tip at a
//! given deflection (a scene's `beam.initial`), on every model: the linear
//! and cubic models' first Galerkin coordinate, the exact beam's slope
//! amplitude found so that its tip, not its linearised tip, stands there.

use super::beam_model::BeamModel;

/// The shape of a beam bent at rest before its release (a scene's
/// `beam.initial.shape`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum InitialShape {
    /// The first mode's: a release that rings in mode 1 alone.
    #[default]
    FirstMode,
    /// The static shape under a dead tip load (`model::pull`): a pluck,
    /// which rings mostly in mode 1 with a little of the higher modes.
    TipLoad,
}

/// The secant's most steps, and its tolerance (of the tip's asked
/// deflection), placing the exact beam's initial tip.
const INITIAL_TIP_ITERATIONS: usize = 40;
const INITIAL_TIP_TOLERANCE: f64 = 1e-10;

impl BeamModel {
    /// Bends one direction (0 = X, 1 = Y) at rest into the first mode's
    /// shape with its tip `tip_m` from the hub's axis (a scene's
    /// `beam.initial`). The linear and cubic models take the first
    /// Galerkin coordinate tip / φ₁(L); the exact beam's coordinates are
    /// its slope's, and a large bend's tip falls short of the linear one,
    /// so its amplitude is the one whose tip stands at `tip_m`, found by
    /// the secant method from the linear guess.
    pub fn set_initial_tip(&mut self, axis: usize, tip_m: f64) {
        // first-mode shape: φ₁(L) = 2
        let linear = tip_m / 2.0;
        self.set_galerkin_state(axis, &[linear], &[]);
        if let Some(e) = &mut self.exact {
            let mut tip_at = |a: f64| match e.set_coordinates(axis, &[a], &[]) {
                Ok(()) => e.tip_deflection_m()[axis],
                Err(_) => f64::NAN,
            };
            // the straight beam's tip is at 0: the secant's first point
            let (mut a0, mut t0) = (0.0, 0.0);
            let (mut a1, mut t1) = (linear, tip_at(linear));
            for _ in 0..INITIAL_TIP_ITERATIONS {
                let slope = (t1 - t0) / (a1 - a0);
                if (t1 - tip_m).abs() <= INITIAL_TIP_TOLERANCE * tip_m.abs() || !slope.is_normal() {
                    break;
                }
                let next = a1 - (t1 - tip_m) / slope;
                (a0, t0) = (a1, t1);
                (a1, t1) = (next, tip_at(next));
            }
            if !t1.is_finite() {
                // out of the chain's reach: the linear guess stands
                tip_at(linear);
            }
        }
        self.refresh_nonlinear_forces();
    }
}
