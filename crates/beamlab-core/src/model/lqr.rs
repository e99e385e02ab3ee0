//! Linear-quadratic regulation of a force-driven hub and its beam: the gain
//! K that minimises ∫ xᵀQx + R f² dt for ẋ = A x + B f, from the continuous
//! algebraic Riccati equation AᵀX + XA − XBR⁻¹BᵀX + Q = 0, f = −Kx with
//! K = R⁻¹BᵀX.
//!
//! The equation is solved by Newton–Kleinman iteration: from a stabilising
//! gain (the servo's PD, which holds any beam), each step solves the
//! Lyapunov equation (A − BK)ᵀX + X(A − BK) + Q + KᵀRK = 0 and takes
//! K = R⁻¹BᵀX; it converges quadratically, to a residual at rounding level.
//! The Lyapunov equations are solved in their Kronecker form (n² unknowns),
//! which is why the state is limited to `MAX_STATES`. An observer's gain is
//! the same equation's dual (`care` with several inputs); it has no
//! stabilising start at hand, so the matrix sign function gives one.

use nalgebra::{DMatrix, DVector};

use super::error::ModelError;

/// The largest state an LQR design takes: 12 beam modes and the hub, with
/// their rates (a Kronecker system of 676 unknowns).
pub const MAX_STATES: usize = 26;

/// Newton steps at most: from a poor start the first steps only halve the
/// error, then a handful finish it.
const STEPS: usize = 100;

/// A designed regulator.
#[derive(Debug, Clone)]
pub struct Lqr {
    /// K, the state-feedback gain (f = −Kᵀx).
    pub gain: DVector<f64>,
    /// X, the Riccati solution.
    pub riccati: DMatrix<f64>,
    /// Newton steps taken.
    pub iterations: usize,
}

/// X with aᵀX + Xa + q = 0 (a stable), through the Kronecker form
/// (I⊗aᵀ + aᵀ⊗I) vec X = −vec q; None when that system is singular.
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    // row (i + n j), column (k + n l): δ_jl a_ki + a_lj δ_ik
    let mut l = DMatrix::zeros(n * n, n * n);
    for j in 0..n {
        for i in 0..n {
            let row = i + n * j;
            for k in 0..n {
                l[(row, k + n * j)] += a[(k, i)];
            }
            for c in 0..n {
                l[(row, i + n * c)] += a[(c, j)];
            }
        }
    }
    let rhs = DVector::from_iterator(n * n, q.iter().map(|v| -v));
    let x = l.lu().solve(&rhs)?;
    let x = DMatrix::from_column_slice(n, n, x.as_slice());
    Some((&x + x.transpose()) * 0.5)
}

/// The Riccati equation's residual relative to the size of its terms:
/// ‖AᵀX + XA − XBR⁻¹BᵀX + Q‖ / (‖AᵀX‖ + ‖XA‖ + ‖XBR⁻¹BᵀX‖ + ‖Q‖).
pub fn riccati_residual(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    q: &DMatrix<f64>,
    r: f64,
    x: &DMatrix<f64>,
) -> f64 {
    let b = DMatrix::from_column_slice(b.len(), 1, b.as_slice());
    care_residual(a, &b, q, &DMatrix::from_element(1, 1, r), x)
}

/// [`riccati_residual`] for several inputs: B is n×m and R is m×m.
pub fn care_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let Some(rinv) = r.clone().try_inverse() else {
        return f64::INFINITY;
    };
    let atx = a.transpose() * x;
    let xa = x * a;
    let xb = x * b;
    let quad = &xb * rinv * xb.transpose();
    let res = &atx + &xa - &quad + q;
    res.norm() / (atx.norm() + xa.norm() + quad.norm() + q.norm())
}

/// The LQR gain for (A, B, Q, R), from the stabilising gain `start`.
pub fn design(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    q: &DMatrix<f64>,
    r: f64,
    start: &DVector<f64>,
) -> Result<Lqr, ModelError> {
    if !(r.is_finite() && r > 0.0) {
        return Err(ModelError::Numerical(
            "LQR design: the force weight must be > 0".into(),
        ));
    }
    let bm = DMatrix::from_column_slice(b.len(), 1, b.as_slice());
    let k0 = DMatrix::from_row_slice(1, start.len(), start.as_slice());
    let k0_stable = stabilising(a, &bm, &k0);
    if !k0_stable {
        return Err(ModelError::Numerical(
            "LQR design: the servo's PD gains do not hold the hub; give hub.servo gains that do"
                .into(),
        ));
    }
    let c = care(a, &bm, q, &DMatrix::from_element(1, 1, r), Some(&k0))?;
    Ok(Lqr {
        gain: c.gain.row(0).transpose(),
        riccati: c.riccati,
        iterations: c.iterations,
    })
}

/// A solution of the algebraic Riccati equation with several inputs.
#[derive(Debug, Clone)]
pub struct Care {
    /// K = R⁻¹BᵀX (m×n): the input u = −Kx.
    pub gain: DMatrix<f64>,
    /// X, the stabilising solution.
    pub riccati: DMatrix<f64>,
    /// Newton steps taken.
    pub iterations: usize,
}

/// A − BK has every eigenvalue in the left half plane.
fn stabilising(a: &DMatrix<f64>, b: &DMatrix<f64>, k: &DMatrix<f64>) -> bool {
    (a - b * k).complex_eigenvalues().iter().all(|l| l.re < 0.0)
}

/// The stabilising solution of AᵀX + XA − XBR⁻¹BᵀX + Q = 0 by Newton–
/// Kleinman from the stabilising gain `start`, or, without one, from the
/// matrix sign function's solution (which needs no start and is then
/// polished to rounding by the Newton steps).
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    start: Option<&DMatrix<f64>>,
) -> Result<Care, ModelError> {
    let n = a.nrows();
    let fail = |why: &str| ModelError::Numerical(format!("Riccati equation: {why}"));
    if n > MAX_STATES {
        return Err(fail(&format!(
            "{n} states; at most {MAX_STATES} (12 beam modes): lower beam.modes"
        )));
    }
    let rinv = r
        .clone()
        .cholesky()
        .ok_or_else(|| fail("the input weight R must be positive definite"))?
        .inverse();
    let mut k = match start {
        Some(k) => k.clone(),
        None => {
            let x = sign_function_solution(a, b, q, &rinv)
                .ok_or_else(|| fail("the Hamiltonian has eigenvalues on the imaginary axis (a mode no input reaches, or no weight sees)"))?;
            &rinv * b.transpose() * x
        }
    };
    if !stabilising(a, b, &k) {
        return Err(fail("no stabilising start"));
    }
    for it in 1..=STEPS {
        let closed = a - b * &k;
        let weight = q + k.transpose() * r * &k;
        let x = lyapunov(&closed, &weight).ok_or_else(|| fail("a Lyapunov system is singular"))?;
        let next = &rinv * b.transpose() * &x;
        let step = (&next - &k).norm();
        k = next;
        // quadratic convergence ends in rounding: stop when a step no longer
        // moves the gain, or the equation holds to rounding
        if step <= 1e-12 * k.norm() || care_residual(a, b, q, r, &x) < 1e-13 {
            return Ok(Care {
                gain: k,
                riccati: x,
                iterations: it,
            });
        }
    }
    Err(fail(&format!(
        "Newton's iteration did not converge in {STEPS} steps: the weights may be too far apart (try a larger hub.controller.r_force)"
    )))
}

/// X from the sign of the Hamiltonian H = [[A, −BR⁻¹Bᵀ], [−Q, −Aᵀ]]: its
/// stable subspace is spanned by [I; X], on which sign(H) = −I, so
/// [W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁] (solved in least squares). The sign
/// comes from Newton's iteration Z ← (Z/c + cZ⁻¹)/2 with determinant scaling
/// c = |det Z|^(1/2n), which converges in a few tens of steps.
fn sign_function_solution(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    rinv: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let mut z = DMatrix::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n))
        .copy_from(&(-(b * rinv * b.transpose())));
    z.view_mut((n, 0), (n, n)).copy_from(&(-q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    for _ in 0..STEPS {
        let lu = z.clone().lu();
        // log |det Z| from the LU factor's diagonal: det itself overflows
        let log_det: f64 = lu.u().diagonal().iter().map(|d| d.abs().ln()).sum();
        let inv = lu.try_inverse()?;
        let c = (log_det / (2 * n) as f64).exp();
        if !c.is_finite() || c == 0.0 {
            return None;
        }
        let next = (&z / c + inv * c) * 0.5;
        let change = (&next - &z).norm();
        z = next;
        if change <= 1e-12 * z.norm() {
            break;
        }
    }
    let w = |r: usize, c: usize| z.view((r * n, c * n), (n, n)).into_owned();
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w(0, 1));
    lhs.view_mut((n, 0), (n, n)).copy_from(&(w(1, 1) + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(w(0, 0) + &eye)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w(1, 0)));
    let x = lhs.svd(true, true).solve(&rhs, 1e-14).ok()?;
    let x = (&x + x.transpose()) * 0.5;
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_double_integrator_has_the_textbook_gain() {
        // ẍ = f, Q = diag(q, 0), R = r: K = [√(q/r), √(2√(q/r))]
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DVector::from_column_slice(&[0.0, 1.0]);
        let (q, r) = (4.0, 0.25);
        let qm = DMatrix::from_row_slice(2, 2, &[q, 0.0, 0.0, 0.0]);
        let lqr = design(&a, &b, &qm, r, &DVector::from_column_slice(&[1.0, 1.0])).unwrap();
        let k1 = (q / r).sqrt();
        let k2 = (2.0 * k1).sqrt();
        assert!((lqr.gain[0] - k1).abs() < 1e-12 && (lqr.gain[1] - k2).abs() < 1e-12);
        assert!(riccati_residual(&a, &b, &qm, r, &lqr.riccati) < 1e-14);
    }

    #[test]
    fn the_sign_function_finds_the_double_integrators_solution_unaided() {
        // the same plant with no start: X = [[√(q r)·k2, √(q r)], [√(q r), r k2]]
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_column_slice(2, 1, &[0.0, 1.0]);
        let (q, r) = (4.0, 0.25);
        let qm = DMatrix::from_row_slice(2, 2, &[q, 0.0, 0.0, 0.0]);
        let rm = DMatrix::from_element(1, 1, r);
        let x0 = sign_function_solution(&a, &b, &qm, &rm.clone().try_inverse().unwrap()).unwrap();
        let c = care(&a, &b, &qm, &rm, None).unwrap();
        let k1 = (q / r).sqrt();
        let k2 = (2.0 * k1).sqrt();
        assert!((c.gain[(0, 0)] - k1).abs() < 1e-12 && (c.gain[(0, 1)] - k2).abs() < 1e-12);
        // the sign function alone is already close; Newton polishes it
        assert!((&x0 - &c.riccati).norm() < 1e-8 * c.riccati.norm());
        assert!(c.iterations <= 3, "{} Newton steps", c.iterations);
    }
}
