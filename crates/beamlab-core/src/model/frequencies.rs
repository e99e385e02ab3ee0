//! Natural frequencies and damping ratios per bending direction, as `modes` reports them.
//!
//! For the position drive these are the clamped-hub modes of (M_qq, K + K_g);
//! for the force drive, the free-hub modes of the full (hub + beam) system
//! without servo, whose rigid-body mode at 0 Hz is reported apart. The damping
//! ratio of a free-hub mode is its Rayleigh quotient φᵀCφ/(2ω), exact when the
//! damping is classical and a close estimate otherwise (docs/physics.md §7.2).

use nalgebra::DMatrix;

use super::error::ModelError;
pub use super::feedback::free_hub_matrices;
use super::galerkin::Galerkin;
use super::modal::generalized_symmetric_eigen;
use super::params::{Damping, Drive, ModelParams};

/// One natural mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NaturalMode {
    /// Mode number from 1 (flexible modes only).
    pub mode: usize,
    /// Natural frequency in Hz.
    pub freq_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
}

/// Modes of one bending direction.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisModes {
    /// "x" or "y".
    pub axis: &'static str,
    /// Flexible modes, lowest first.
    pub modes: Vec<NaturalMode>,
    /// The rigid-body frequency of a free hub (Hz, ≈ 0), if the drive has one.
    pub rigid_body_hz: Option<f64>,
}

/// The natural modes of the model described by `params`, per direction.
pub fn natural_modes(params: &ModelParams) -> Result<Vec<AxisModes>, ModelError> {
    params.validate()?;
    natural_modes_on(params, &Galerkin::of(params))
}

/// As [`natural_modes`], on matrices already built for this beam (`g` must
/// [`Galerkin::fits`] `params`).
pub fn natural_modes_on(params: &ModelParams, g: &Galerkin) -> Result<Vec<AxisModes>, ModelError> {
    params.validate()?;
    debug_assert!(g.fits(params), "matrices of another beam");
    let b = &params.beam;
    let mut out = Vec::new();
    for (axis, ei, hub_mass) in params.directions() {
        let k = g.stiffness(ei);
        out.push(match params.hub.drive {
            Drive::Position => clamped_modes(axis, g, &k, &b.damping)?,
            Drive::Force { .. } => free_hub_modes(axis, g, &k, &b.damping, hub_mass)?,
        });
    }
    Ok(out)
}

fn to_hz(lambda: f64) -> f64 {
    lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
}

fn clamped_modes(
    axis: &'static str,
    g: &Galerkin,
    k: &DMatrix<f64>,
    damping: &Damping,
) -> Result<AxisModes, ModelError> {
    let (lam, _) = generalized_symmetric_eigen(k, &g.mass)?;
    let modes = lam
        .iter()
        .enumerate()
        .map(|(r, &l)| NaturalMode {
            mode: r + 1,
            freq_hz: to_hz(l),
            damping_ratio: damping.ratio_for(r, l.max(0.0).sqrt()),
        })
        .collect();
    Ok(AxisModes {
        axis,
        modes,
        rigid_body_hz: None,
    })
}

fn free_hub_modes(
    axis: &'static str,
    g: &Galerkin,
    k: &DMatrix<f64>,
    damping: &Damping,
    hub_mass_kg: f64,
) -> Result<AxisModes, ModelError> {
    let n = g.n();
    let (m_full, k_full) = free_hub_matrices(g, k, hub_mass_kg);
    let (lam, phi) = generalized_symmetric_eigen(&k_full, &m_full)?;
    // the flexible block's damping, defined on the clamped modes (§8.2)
    let c_qq = super::feedback::clamped_damping(g, k, damping)?;
    let mut modes = Vec::with_capacity(n);
    for r in 1..=n {
        let v = phi.column(r);
        let q = v.rows(1, n);
        let w = lam[r].max(0.0).sqrt();
        let zeta = if w > 0.0 {
            q.dot(&(&c_qq * q)) / (2.0 * w)
        } else {
            0.0
        };
        modes.push(NaturalMode {
            mode: r,
            freq_hz: to_hz(lam[r]),
            damping_ratio: zeta,
        });
    }
    Ok(AxisModes {
        axis,
        modes,
        rigid_body_hz: Some(lam[0].abs().sqrt() / (2.0 * std::f64::consts::PI)),
    })
}
