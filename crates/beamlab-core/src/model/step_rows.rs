//! What a dense core's step reads of its state, and the rows that read it:
//! the controller's share of the hub force, the hub, the tip, and the
//! beam's rates along the principal axes of its damping (so the power it
//! dissipates is a weighted sum of squares). `dense_core` reads them
//! through one `readout::Readout` after every step.

use nalgebra::{DMatrix, DVector};

/// What each step reads from the state: the rows of `DenseCore::step_rows`
/// and the entries of `DenseCore::now`.
pub mod step_row {
    /// The controller's state share of the hub force (N).
    pub const FORCE: usize = 0;
    /// The hub's position (m)...
    pub const HUB: usize = 1;
    /// ...and velocity (m/s).
    pub const HUB_RATE: usize = 2;
    /// The tip's deflection relative to the hub (m)...
    pub const TIP: usize = 3;
    /// ...and its absolute velocity ḣ + φ(L)ᵀq̇ (m/s).
    pub const TIP_RATE: usize = 4;
    /// From here on, the beam's rates in the principal axes of its damping,
    /// d = Uᵀq̇ with C_qq = U Λ Uᵀ, so the power it dissipates is Σ λᵢ dᵢ²
    /// (`DenseCore::damping_weights`).
    pub const DAMPING: usize = 5;
}

/// What the rows of what a step reads (`step_row`) are made of.
pub(super) struct StepRows<'a> {
    /// φ(L): the tip's deflection per Galerkin coordinate.
    pub(super) tip: &'a DVector<f64>,
    /// The controller's gains on [y, ẏ].
    pub(super) static_gain: &'a DVector<f64>,
    /// A controller's own states' gain k_ξ, and where they start in the
    /// balanced state.
    pub(super) own: Option<(usize, &'a DVector<f64>)>,
    /// U of C_qq = U Λ Uᵀ.
    pub(super) damping_axes: &'a DMatrix<f64>,
}

impl StepRows<'_> {
    /// The rows on the state whose y and ẏ rows are `physical`: the force's
    /// state share g_yᵀy + g_ẏᵀẏ + k_ξᵀξ, h, ḣ, φ(L)ᵀq, ḣ + φ(L)ᵀq̇ and Uᵀq̇.
    pub(super) fn on(&self, physical: &DMatrix<f64>) -> DMatrix<f64> {
        let n = self.tip.len();
        let nf = n + 1;
        let dim = physical.ncols();
        let mut rows = DMatrix::zeros(step_row::DAMPING + n, dim);
        let mut force = self.static_gain.transpose() * physical;
        if let Some((offset, gain)) = self.own {
            let mut r = force.columns_mut(offset, gain.len());
            r += gain.transpose();
        }
        rows.row_mut(step_row::FORCE).copy_from(&force);
        rows.row_mut(step_row::HUB).copy_from(&physical.row(0));
        rows.row_mut(step_row::HUB_RATE)
            .copy_from(&physical.row(nf));
        let q_rate = physical.rows(nf + 1, n);
        rows.row_mut(step_row::TIP)
            .copy_from(&(self.tip.transpose() * physical.rows(1, n)));
        rows.row_mut(step_row::TIP_RATE)
            .copy_from(&(physical.row(nf) + self.tip.transpose() * q_rate));
        rows.rows_mut(step_row::DAMPING, n)
            .copy_from(&(self.damping_axes.transpose() * q_rate));
        rows
    }
}
