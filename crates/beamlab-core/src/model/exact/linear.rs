//! The exact beam's stiffness and damping: the Galerkin stiffness (exact in
//! its coordinates) and GJ on the twist; the linear model's modal damping,
//! so that its small-amplitude decay is the linear model's (docs/exact.md
//! §1).

use crate::model::error::ModelError;
use crate::model::galerkin::Galerkin;
use crate::model::linear_axis::{Core, LinearAxis};
use crate::model::params::ModelParams;

/// K and C (row-major, nq × nq) of the exact beam of `params` on the
/// Galerkin matrices `g`, with `n_twist` twist shapes sin((2i − 1)πs/2L):
/// each bending direction's Galerkin stiffness and its linear direction's
/// (`axes`) clamped modal damping, and the twist's GJ and modal damping.
pub(super) fn matrices(
    params: &ModelParams,
    g: &Galerkin,
    axes: &[LinearAxis],
    n_twist: usize,
    dt_s: f64,
) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
    let b = &params.beam;
    let (l, n) = (b.length_m, g.n());
    let nq = 2 * n + n_twist;
    let mut stiffness = vec![0.0; nq * nq];
    let mut damping = vec![0.0; nq * nq];
    for (dir, ei) in [(0, b.ei_x_n_m2), (1, b.ei_y_n_m2)] {
        // the clamped modes' damping, as the linear model's beam has on
        // either drive (a force-driven direction's axis holds the loop)
        let clamped;
        let axis = match &axes[dir.min(axes.len() - 1)] {
            a @ LinearAxis {
                core: Core::Modal(_),
                ..
            } => a,
            _ => {
                clamped = LinearAxis::position(g, &g.stiffness(ei), &b.damping, dt_s)?;
                &clamped
            }
        };
        let c = modal_damping(g, axis, ei, &b.damping)?;
        for i in 0..n {
            for j in 0..n {
                let (r, s) = (dir * n + i, dir * n + j);
                stiffness[r * nq + s] = ei * g.stiffness_per_ei[(i, j)];
                damping[r * nq + s] = c[i * n + j];
            }
        }
    }
    for i in 0..n_twist {
        // ∫χ′² = k²L/2, ∫χ² = L/2 on sin(ks)
        let k = (2 * i + 1) as f64 * std::f64::consts::PI / (2.0 * l);
        let r = 2 * n + i;
        let (kt, mt) = (
            b.torsion_gj_n_m2 * k * k * l / 2.0,
            b.twist_inertia_kg_m * l / 2.0,
        );
        stiffness[r * nq + r] = kt;
        let w = (kt / mt).sqrt();
        damping[r * nq + r] = 2.0 * b.damping.ratio_for(i, w) * w * mt;
    }
    Ok((stiffness, damping))
}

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
