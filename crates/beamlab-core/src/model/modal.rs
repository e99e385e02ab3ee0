//! Modal decomposition: the generalized symmetric eigenproblem K Φ = M Φ Ω².
//!
//! The exact integrator works mode by mode, so every model diagonalises its
//! mass and stiffness once here. Φ is mass-normalised (Φᵀ M Φ = I); eigenvalues
//! come out sorted, lowest first. The buckling helpers solve the same kind of
//! problem with the geometric stiffness on the right-hand side.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::error::ModelError;
use super::galerkin::Galerkin;
use super::params::{Gravity, ModelParams, STANDARD_GRAVITY};

/// Solves K x = λ M x for symmetric K and SPD M; returns (λ ascending, Φ with ΦᵀMΦ = I).
pub fn generalized_symmetric_eigen(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Result<(DVector<f64>, DMatrix<f64>), ModelError> {
    let chol = m
        .clone()
        .cholesky()
        .ok_or_else(|| ModelError::Numerical("mass matrix is not positive definite".into()))?;
    let l = chol.l();
    // A = L⁻¹ K L⁻ᵀ
    let linv_k = l
        .solve_lower_triangular(k)
        .ok_or_else(|| ModelError::Numerical("singular Cholesky factor".into()))?;
    let a = l
        .solve_lower_triangular(&linv_k.transpose())
        .ok_or_else(|| ModelError::Numerical("singular Cholesky factor".into()))?;
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let n = k.nrows();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lt = l.transpose();
    let mut values = DVector::zeros(n);
    let mut vectors = DMatrix::zeros(n, n);
    for (col, &i) in order.iter().enumerate() {
        values[col] = eig.eigenvalues[i];
        let v = eig.eigenvectors.column(i).into_owned();
        let phi = lt
            .solve_upper_triangular(&v)
            .ok_or_else(|| ModelError::Numerical("singular Cholesky factor".into()))?;
        // Fix the sign so that each mode's tip-most large entry is positive: makes
        // output deterministic across LAPACK-free eigen solvers.
        let pivot = phi
            .iter()
            .fold(0.0f64, |acc, &x| if x.abs() > acc.abs() { x } else { acc });
        let phi = if pivot < 0.0 { -phi } else { phi };
        vectors.set_column(col, &phi);
    }
    Ok((values, vectors))
}

/// The critical gravity multiplier of an upright beam: the smallest μ > 0 with
/// det(EI·K₁ + μ K_g) = 0, where K_g is the upright geometric stiffness at 1 g.
/// Returns ∞ when gravity cannot buckle the beam.
pub fn critical_gravity_factor(g: &Galerkin, ei_n_m2: f64) -> Result<f64, ModelError> {
    // upright K_g at 1 g is −g(∫ρ(L−z)φ'φ' + M_t G), negative definite
    let minus_kg = (&g.self_weight_per_g + &g.slope * g.tip_mass_kg) * STANDARD_GRAVITY;
    let k = &g.stiffness_per_ei * ei_n_m2;
    let (mu, _) = generalized_symmetric_eigen(&k, &minus_kg)?;
    Ok(mu[0])
}

/// The critical tip mass (kg) of an upright beam including its self-weight; 0 if
/// the bare beam already buckles.
pub fn critical_tip_mass_kg(g: &Galerkin, ei_n_m2: f64) -> Result<f64, ModelError> {
    let k = &g.stiffness_per_ei * ei_n_m2 - &g.self_weight_per_g * STANDARD_GRAVITY;
    let rhs = &g.slope * STANDARD_GRAVITY;
    let (m, _) = generalized_symmetric_eigen(&k, &rhs)?;
    Ok(m[0].max(0.0))
}
/// Refuses an upright beam that its own weight (and tip mass) would buckle:
/// the critical gravity factor of each direction's stiffness must exceed 1.
pub(crate) fn check_buckling(
    params: &ModelParams,
    n_axes: usize,
    eis: &[f64; 2],
) -> Result<(), ModelError> {
    let b = &params.beam;
    // use a converged basis for the check itself
    let g = Galerkin::new(
        b.length_m,
        b.linear_density_kg_m,
        b.tip_mass_kg,
        Gravity::Upright,
        b.modes.max(10),
    );
    for &ei in eis.iter().take(n_axes) {
        let mu = critical_gravity_factor(&g, ei)?;
        if mu <= 1.0 {
            let load = b.linear_density_kg_m * STANDARD_GRAVITY * b.length_m.powi(3) / ei;
            let _ = critical_tip_mass_kg(&g, ei);
            return Err(ModelError::Buckled {
                load,
                critical: load * mu,
                tip_mass_kg: b.tip_mass_kg,
            });
        }
    }
    Ok(())
}
