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
//! which is why the state is limited to `MAX_STATES`.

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
    let atx = a.transpose() * x;
    let xa = x * a;
    let xb = x * b;
    let quad = &xb * xb.transpose() / r;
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
    let n = a.nrows();
    let fail = |why: &str| ModelError::Numerical(format!("LQR design: {why}"));
    if n > MAX_STATES {
        return Err(fail(&format!(
            "{n} states; at most {MAX_STATES} (12 beam modes): lower beam.modes"
        )));
    }
    if !(r.is_finite() && r > 0.0) {
        return Err(fail("the force weight must be > 0"));
    }
    let stable = |k: &DVector<f64>| {
        let closed = a - b * k.transpose();
        closed.complex_eigenvalues().iter().all(|l| l.re < 0.0)
    };
    if !stable(start) {
        return Err(fail(
            "the servo's PD gains do not hold the hub; give hub.servo gains that do",
        ));
    }
    let mut k = start.clone();
    for it in 1..=STEPS {
        let closed = a - b * k.transpose();
        let weight = q + &k * k.transpose() * r;
        let x = lyapunov(&closed, &weight).ok_or_else(|| fail("a Lyapunov system is singular"))?;
        let next = x.transpose() * b / r;
        let step = (&next - &k).norm();
        k = next;
        // quadratic convergence ends in rounding: stop when a step no longer
        // moves the gain, or the equation holds to rounding
        if step <= 1e-12 * k.norm() || riccati_residual(a, b, q, r, &x) < 1e-13 {
            return Ok(Lqr {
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
}
