//! In-place Cholesky factorisation and solves on row-major buffers, for the
//! exact beam's Newton matrix and mass matrix: small (tens of rows), refactored
//! every step, so they live in buffers the model owns and never allocate.

/// Σ aᵢbᵢ over the shorter of the two, in four running sums: a single sum
/// waits on each addition in turn, four let the additions overlap (the
/// beam's rows are a few tens long, so this is most of the factor's time).
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    if n < 8 {
        // too short for the four sums to pay for their set-up
        return a.iter().zip(b).map(|(x, y)| x * y).sum();
    }
    let mut s = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for i in 0..4 {
            s[i] += x[i] * y[i];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// Factors the leading `n` × `n` block of the symmetric positive definite
/// `a` (row-major, `stride` per row) into L Lᵀ, L in the lower triangle with
/// the reciprocals of its diagonal on the diagonal (the solves multiply by
/// them: a division takes several times a multiplication's time, and the
/// solves run in every Newton iteration). False if a pivot is not positive
/// (the matrix is not positive definite).
pub fn cholesky(a: &mut [f64], n: usize, stride: usize) -> bool {
    for j in 0..n {
        // rows up to j above the split, the rows below it read row j
        let (upper, lower) = a.split_at_mut((j + 1) * stride);
        let row_j = &mut upper[j * stride..j * stride + j + 1];
        let d = row_j[j] - dot(&row_j[..j], &row_j[..j]);
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let inv = 1.0 / d.sqrt();
        row_j[j] = inv;
        let row_j = &row_j[..j];
        for i in j + 1..n {
            let r = (i - j - 1) * stride;
            let s = lower[r + j] - dot(&lower[r..r + j], row_j);
            lower[r + j] = s * inv;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place for a factor from [`cholesky`]: forward by
/// rows of L, back by the same rows (each x found is taken out of the
/// entries above it), so both passes read L along its rows.
pub fn solve(l: &[f64], n: usize, stride: usize, b: &mut [f64]) {
    let b = &mut b[..n];
    for i in 0..n {
        let row = &l[i * stride..i * stride + i + 1];
        b[i] = (b[i] - dot(&row[..i], &b[..i])) * row[i];
    }
    for i in (0..n).rev() {
        let row = &l[i * stride..i * stride + i + 1];
        let x = b[i] * row[i];
        b[i] = x;
        for (bk, lk) in b[..i].iter_mut().zip(&row[..i]) {
            *bk -= lk * x;
        }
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
    fn it_solves_a_larger_spd_system_in_a_wider_buffer() {
        // A = BᵀB + I for a fixed B (9 × 9 inside rows of 11), x known:
        // rows long enough for the four running sums and their remainder
        let (n, stride) = (9, 11);
        let b: Vec<f64> = (0..n * n)
            .map(|i| ((i * 37 % 23) as f64 - 11.0) / 7.0)
            .collect();
        let mut a = vec![f64::NAN; n * stride];
        for i in 0..n {
            for j in 0..n {
                let g: f64 = (0..n).map(|k| b[k * n + i] * b[k * n + j]).sum();
                a[i * stride + j] = g + if i == j { 1.0 } else { 0.0 };
            }
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64 - 4.0) * 0.75).collect();
        let mut rhs: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i * stride + j] * x[j]).sum())
            .collect();
        assert!(cholesky(&mut a, n, stride));
        solve(&a, n, stride, &mut rhs);
        for i in 0..n {
            assert!(
                (rhs[i] - x[i]).abs() < 1e-11,
                "{i}: {} against {}",
                rhs[i],
                x[i]
            );
        }
        // and the four running sums add up as one does
        let (u, v): (Vec<f64>, Vec<f64>) =
            (0..11).map(|i| (i as f64, 1.0 / (1.0 + i as f64))).unzip();
        let plain: f64 = u.iter().zip(&v).map(|(x, y)| x * y).sum();
        assert!((dot(&u, &v) - plain).abs() < 1e-13);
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
