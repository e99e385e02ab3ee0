//! In-place Cholesky factorisation and solves on row-major buffers, for the
//! exact beam's Newton matrix and mass matrix: small (tens of rows), refactored
//! every step, so they live in buffers the model owns and never allocate.

/// Factors the leading `n` × `n` block of the symmetric positive definite
/// `a` (row-major, `stride` per row) into L Lᵀ, L in the lower triangle.
/// False if a pivot is not positive (the matrix is not positive definite).
pub fn cholesky(a: &mut [f64], n: usize, stride: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * stride + j];
        for k in 0..j {
            d -= a[j * stride + k] * a[j * stride + k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[j * stride + j] = d;
        for i in j + 1..n {
            let mut s = a[i * stride + j];
            for k in 0..j {
                s -= a[i * stride + k] * a[j * stride + k];
            }
            a[i * stride + j] = s / d;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place for a factor from [`cholesky`].
pub fn solve(l: &[f64], n: usize, stride: usize, b: &mut [f64]) {
    let b = &mut b[..n];
    for i in 0..n {
        let row = &l[i * stride..i * stride + i + 1];
        let s: f64 = row[..i].iter().zip(&b[..i]).map(|(a, x)| a * x).sum();
        b[i] = (b[i] - s) / row[i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for (k, bk) in b.iter().enumerate().skip(i + 1) {
            s -= l[k * stride + i] * bk;
        }
        b[i] = s / l[i * stride + i];
    }
}

/// Factors the leading `n` × `n` block of `a` (row-major, `stride`) into
/// P A = L U with partial pivoting, in place; `pivot` gets the row order.
/// False if a pivot vanishes (the matrix is singular).
pub fn lu(a: &mut [f64], n: usize, stride: usize, pivot: &mut [usize]) -> bool {
    for (i, p) in pivot.iter_mut().enumerate().take(n) {
        *p = i;
    }
    for j in 0..n {
        let mut best = j;
        for i in j + 1..n {
            if a[i * stride + j].abs() > a[best * stride + j].abs() {
                best = i;
            }
        }
        let d = a[best * stride + j];
        if !(d != 0.0 && d.is_finite()) {
            return false;
        }
        if best != j {
            for c in 0..n {
                a.swap(j * stride + c, best * stride + c);
            }
            pivot.swap(j, best);
        }
        for i in j + 1..n {
            let f = a[i * stride + j] / d;
            a[i * stride + j] = f;
            for c in j + 1..n {
                a[i * stride + c] -= f * a[j * stride + c];
            }
        }
    }
    true
}

/// Solves A x = b for a factor from [`lu`]; `work` is scratch of length n.
pub fn lu_solve(
    lu: &[f64],
    n: usize,
    stride: usize,
    pivot: &[usize],
    b: &mut [f64],
    work: &mut [f64],
) {
    for i in 0..n {
        work[i] = b[pivot[i]];
    }
    for i in 0..n {
        let mut s = work[i];
        for k in 0..i {
            s -= lu[i * stride + k] * work[k];
        }
        work[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = work[i];
        for k in i + 1..n {
            s -= lu[i * stride + k] * work[k];
        }
        work[i] = s / lu[i * stride + i];
    }
    b[..n].copy_from_slice(&work[..n]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_solves_a_small_spd_system() {
        // A = [[4, 2, 0], [2, 5, 1], [0, 1, 3]], x = [1, −2, 3]
        let a0 = [4.0, 2.0, 0.0, 2.0, 5.0, 1.0, 0.0, 1.0, 3.0];
        let x = [1.0, -2.0, 3.0];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a0[i * 3 + j] * x[j]).sum())
            .collect();
        let mut a = a0;
        assert!(cholesky(&mut a, 3, 3));
        solve(&a, 3, 3, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
        let mut bad = [1.0, 2.0, 2.0, 1.0];
        assert!(!cholesky(&mut bad, 2, 2));
    }

    #[test]
    fn lu_solves_a_nonsymmetric_system_that_needs_pivoting() {
        // a zero first pivot: [[0, 2, 1], [1, 1, 0], [3, 0, 1]], x = [2, −1, 0.5]
        let a0 = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let x = [2.0, -1.0, 0.5];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a0[i * 3 + j] * x[j]).sum())
            .collect();
        let (mut a, mut piv, mut work) = (a0, [0; 3], [0.0; 3]);
        assert!(lu(&mut a, 3, 3, &mut piv));
        lu_solve(&a, 3, 3, &piv, &mut b, &mut work);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
        let mut singular = [1.0, 2.0, 2.0, 4.0];
        assert!(!lu(&mut singular, 2, 2, &mut [0; 2]));
    }
}
