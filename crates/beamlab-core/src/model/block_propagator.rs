//! The exact propagator of a dense linear system in its real modal basis:
//! e^{A dt} split into independent 2×2 blocks, one per complex pole pair
//! (or pair of real poles), so a step costs 4 multiplies per state instead
//! of a full matrix–vector product.
//!
//! The closed loop of a force-driven hub with an observer has 28 states at
//! n = 6; its dense step is a 28 × 28 product. In the basis V of its
//! eigenvectors (real and imaginary parts of each complex one) the same
//! transition is block diagonal: W = V⁻¹ e^{A dt} V. The blocks are taken
//! from the exact dense transition, so they carry its accuracy; the basis is
//! only accepted when it is well conditioned and W is block diagonal to
//! rounding (`try_new` returns None otherwise: a defective loop, such as a
//! free hub's double pole at zero, keeps the dense step).

use nalgebra::{Complex, DMatrix, DVector};

use super::propagator::DensePropagator;
use super::simd;

/// The largest condition number ‖V‖‖V⁻¹‖ (Frobenius) accepted for the modal
/// basis: the states read back through V lose about this factor times the
/// machine epsilon (2e-16 · 1e6 = 2e-10 relative).
const MAX_BASIS_CONDITION: f64 = 1e6;

/// The largest part of W = V⁻¹ e^{A dt} V off its 2×2 blocks, relative to W
/// (Frobenius), that may be dropped.
const MAX_OFF_BLOCK: f64 = 1e-11;

/// e^{A dt} as 2×2 blocks on w, with z = V w. Block k acts on
/// (w[k], w[half + k]); the blocks' entries are stored row by row
/// (`simd::coef`), so one step is a few vector operations.
#[derive(Debug, Clone)]
pub struct BlockPropagator {
    /// Half the length of w: the number of blocks.
    half: usize,
    /// The blocks' entries and input gains, `simd::coef::ROWS` rows of `half`.
    coef: Vec<f64>,
    /// V: the original state is z = V w.
    pub to_state: DMatrix<f64>,
    /// V⁻¹: w = V⁻¹ z.
    pub from_state: DMatrix<f64>,
}

impl BlockPropagator {
    /// The block form of `prop` (the exact transition of ż = A z + b u over
    /// one step), or None when A's eigenvector basis is defective or ill
    /// conditioned, or the transition is not block diagonal in it.
    pub fn try_new(a: &DMatrix<f64>, prop: &DensePropagator) -> Option<Self> {
        let dim = a.nrows();
        if dim == 0 || !dim.is_multiple_of(2) {
            return None;
        }
        let pairs = dim / 2;
        let v = real_eigenbasis(a)?;
        let v_inv = v.clone().try_inverse()?;
        if v.norm() * v_inv.norm() > MAX_BASIS_CONDITION {
            return None;
        }
        let w = &v_inv * &prop.phi * &v;
        // the part off the blocks, summed directly (a difference of two
        // norms would lose it to rounding)
        let mut off_sq = 0.0;
        for (j, col) in w.column_iter().enumerate() {
            for (i, x) in col.iter().enumerate() {
                if i % pairs != j % pairs {
                    off_sq += x * x;
                }
            }
        }
        // (a NaN fails the test too)
        let block_diagonal = off_sq.sqrt() <= MAX_OFF_BLOCK * w.norm();
        if !block_diagonal {
            return None;
        }
        let (g0, g1) = (&v_inv * &prop.g0, &v_inv * &prop.g1);
        let half = pairs;
        let mut coef = vec![0.0; simd::coef::ROWS * half];
        for k in 0..half {
            let (i, j) = (k, half + k);
            for (row, value) in [
                (simd::coef::A, w[(i, i)]),
                (simd::coef::B, w[(i, j)]),
                (simd::coef::C, w[(j, i)]),
                (simd::coef::D, w[(j, j)]),
                (simd::coef::LEVEL, g0[i]),
                (simd::coef::LEVEL_SECOND, g0[j]),
                (simd::coef::SLOPE, g1[i]),
                (simd::coef::SLOPE_SECOND, g1[j]),
            ] {
                coef[row * half + k] = value;
            }
        }
        Some(Self {
            half,
            coef,
            to_state: v,
            from_state: v_inv,
        })
    }

    /// The length of w.
    pub fn state_len(&self) -> usize {
        2 * self.half
    }

    /// w ← W w + G₀ u₀ + G₁ (u₁ − u₀), writing into `out` (no allocation).
    pub fn step_into(&self, w: &[f64], u0: f64, u1: f64, out: &mut [f64]) {
        let h = self.half;
        let (wf, ws) = w.split_at(h);
        let (of, os) = out.split_at_mut(h);
        simd::block_step(&self.coef, wf, ws, (u0, u1 - u0), of, os);
    }
}

/// The real basis of A's eigenvectors: for each complex pair its
/// eigenvector's real part in column k and imaginary part in column
/// half + k; real eigenvalues two by two in the same way. None when the
/// eigenvalues do not pair up (an odd count of real ones) or an
/// eigenvector cannot be found.
fn real_eigenbasis(a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let dim = a.nrows();
    let half = dim / 2;
    let scale = a.norm().max(f64::MIN_POSITIVE);
    let lambdas = a.clone().complex_eigenvalues();
    if lambdas
        .iter()
        .any(|l| !l.re.is_finite() || !l.im.is_finite())
    {
        return None;
    }
    let is_real = |l: &Complex<f64>| l.im.abs() <= 1e-12 * scale;
    let upper: Vec<Complex<f64>> = lambdas
        .iter()
        .filter(|l| l.im > 1e-12 * scale)
        .copied()
        .collect();
    let reals: Vec<f64> = lambdas
        .iter()
        .filter(|l| is_real(l))
        .map(|l| l.re)
        .collect();
    if 2 * upper.len() + reals.len() != dim || !reals.len().is_multiple_of(2) {
        return None;
    }
    let mut v = DMatrix::zeros(dim, dim);
    let mut k = 0;
    for l in &upper {
        let e = eigenvector(a, *l, scale)?;
        v.set_column(k, &e.map(|x| x.re));
        v.set_column(half + k, &e.map(|x| x.im));
        k += 1;
    }
    for pair in reals.chunks(2) {
        let e0 = eigenvector(a, Complex::new(pair[0], 0.0), scale)?;
        let e1 = eigenvector(a, Complex::new(pair[1], 0.0), scale)?;
        v.set_column(k, &real_part(&e0));
        v.set_column(half + k, &real_part(&e1));
        k += 1;
    }
    // unit columns, so w is on the scale of z
    for j in 0..dim {
        let n = v.column(j).norm();
        if n == 0.0 || !n.is_finite() {
            return None;
        }
        v.column_mut(j).unscale_mut(n);
    }
    Some(v)
}

/// A real eigenvector from a complex one found for a real eigenvalue: its
/// phase turned so its largest entry is real.
fn real_part(e: &DVector<Complex<f64>>) -> DVector<f64> {
    let big = e.iter().fold(Complex::new(0.0, 0.0), |m, x| {
        if x.norm() > m.norm() { *x } else { m }
    });
    let turn = big.conj() / big.norm();
    e.map(|x| (x * turn).re)
}

/// The eigenvector of A for the eigenvalue λ by inverse iteration with a
/// shift a hair off λ (so the factorisation is not exactly singular).
fn eigenvector(
    a: &DMatrix<f64>,
    lambda: Complex<f64>,
    scale: f64,
) -> Option<DVector<Complex<f64>>> {
    let dim = a.nrows();
    let shift = lambda + Complex::new(1e-13 * scale, 1e-13 * scale);
    let mut m: DMatrix<Complex<f64>> = a.map(|x| Complex::new(x, 0.0));
    for i in 0..dim {
        m[(i, i)] -= shift;
    }
    let lu = m.lu();
    // a start with a part along every eigenvector
    let mut x = DVector::from_fn(dim, |i, _| {
        Complex::new(1.0 + 0.37 * i as f64, 0.21 * (i % 5) as f64)
    });
    for _ in 0..3 {
        x = lu.solve(&x)?;
        let n = x.norm();
        if n == 0.0 || !n.is_finite() {
            return None;
        }
        x.unscale_mut(n);
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two damped oscillators coupled both ways, with a real pole pair
    /// beside them: the block step equals the dense step.
    #[test]
    fn block_steps_equal_the_dense_steps() {
        let a = DMatrix::from_row_slice(
            6,
            6,
            &[
                0.0, 1.0, 0.0, 0.0, 0.0, 0.0, //
                -40.0, -0.3, 5.0, 0.2, 0.0, 0.0, //
                0.0, 0.0, 0.0, 1.0, 0.0, 0.0, //
                3.0, 0.1, -900.0, -1.1, 0.5, 0.0, //
                0.0, 0.0, 0.0, 0.0, -2.0, 0.3, //
                0.0, 0.0, 0.0, 0.0, 0.1, -7.0,
            ],
        );
        let b = DVector::from_column_slice(&[0.0, 1.0, 0.0, 0.5, 1.0, -1.0]);
        let dt = 1e-3;
        let dense = DensePropagator::new(&a, &b, dt);
        let blocks = BlockPropagator::try_new(&a, &dense).expect("diagonalisable");
        let mut z = DVector::from_column_slice(&[0.01, -0.2, 0.003, 0.1, 0.0, 0.05]);
        let mut w = (&blocks.from_state * &z).as_slice().to_vec();
        assert_eq!(w.len(), blocks.state_len());
        let (mut z_next, mut w_next) = (z.clone(), w.clone());
        for k in 0..2000 {
            let (u0, u1) = ((k as f64 * dt).sin(), ((k + 1) as f64 * dt).sin());
            dense.step_into(&z, u0, u1, &mut z_next);
            blocks.step_into(&w, u0, u1, &mut w_next);
            std::mem::swap(&mut z, &mut z_next);
            std::mem::swap(&mut w, &mut w_next);
        }
        let back = &blocks.to_state * DVector::from_column_slice(&w);
        assert!((&back - &z).norm() < 1e-12 * z.norm(), "{back} vs {z}");
    }

    /// A free mass (a double pole at zero) has no eigenvector basis: the
    /// dense step stays.
    #[test]
    fn a_defective_system_keeps_the_dense_step() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DVector::from_column_slice(&[0.0, 1.0]);
        let dense = DensePropagator::new(&a, &b, 1e-3);
        assert!(BlockPropagator::try_new(&a, &dense).is_none());
    }
}
