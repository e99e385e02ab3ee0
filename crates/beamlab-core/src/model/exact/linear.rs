//! The exact beam's damping: the linear model's modal damping, so that its
//! small-amplitude decay is the linear model's (docs/exact.md §1).

use crate::model::error::ModelError;
use crate::model::galerkin::Galerkin;
use crate::model::linear_axis::{Core, LinearAxis};

/// The damping matrix C = M₀Φ diag(2ζω) ΦᵀM₀ of a linear direction: its
/// modes' (so that the small-amplitude limit is the linear model's), or,
/// where gravity buckles the straight upright beam and a mode has no
/// frequency about it, the modes of the beam's bending stiffness alone.
pub(super) fn modal_damping(
    g: &Galerkin,
    axis: &LinearAxis,
    ei_n_m2: f64,
    damping: &crate::model::params::Damping,
) -> Result<Vec<f64>, ModelError> {
    let n = g.n();
    let mut c = vec![0.0; n * n];
    let Core::Modal(core) = &axis.core else {
        return Ok(c);
    };
    let buckled = core.omega_rad_s.iter().any(|&w| w <= 0.0 || w.is_nan());
    let (omega, zeta, shapes) = if buckled {
        let (lam, shapes) = crate::model::modal::generalized_symmetric_eigen(
            &g.stiffness_per_ei.scale(ei_n_m2),
            &g.mass,
        )?;
        let omega: Vec<f64> = lam.iter().map(|l| l.max(0.0).sqrt()).collect();
        let zeta = omega
            .iter()
            .enumerate()
            .map(|(r, &w)| damping.ratio_for(r, w))
            .collect();
        (omega, zeta, shapes)
    } else {
        (
            core.omega_rad_s.clone(),
            core.zeta.clone(),
            core.shapes.clone(),
        )
    };
    let mphi = &g.mass * &shapes;
    for r in 0..n {
        let d = 2.0 * zeta[r] * omega[r];
        for i in 0..n {
            for j in 0..n {
                c[i * n + j] += d * mphi[(i, r)] * mphi[(j, r)];
            }
        }
    }
    Ok(c)
}
