//! Resampling an unevenly timed record onto a uniform grid by a natural
//! cubic spline through the samples (their own times, not the nominal ones):
//! a camera or a logger whose timestamps jitter still sampled the signal at
//! those timestamps, so the spline puts each value back where it was taken.
//! The error is of order (h ω)⁴ of the signal, far below sensor noise at
//! the rates a beam is recorded at.

/// Values of the natural cubic spline through (`t`, `y`) at the sorted
/// times `grid` (inside [t₀, t_last]). `t` increases strictly.
pub fn resample_uniform(t: &[f64], y: &[f64], grid: &[f64]) -> Vec<f64> {
    let n = t.len();
    if n < 3 {
        return grid
            .iter()
            .map(|_| y.first().copied().unwrap_or(0.0))
            .collect();
    }
    // second derivatives m at the knots: tridiagonal, natural ends (Thomas algorithm)
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    for i in 1..n - 1 {
        let a = h[i - 1];
        let b = 2.0 * (h[i - 1] + h[i]);
        let cc = h[i];
        let rhs = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
        let denom = b - a * c[i - 1];
        c[i] = cc / denom;
        d[i] = (rhs - a * d[i - 1]) / denom;
    }
    let mut m = vec![0.0; n];
    for i in (1..n - 1).rev() {
        m[i] = d[i] - c[i] * m[i + 1];
    }
    let mut out = Vec::with_capacity(grid.len());
    let mut i = 0;
    for &g in grid {
        while i + 2 < n && t[i + 1] < g {
            i += 1;
        }
        let hi = h[i];
        let a = (t[i + 1] - g) / hi;
        let b = (g - t[i]) / hi;
        out.push(
            a * y[i]
                + b * y[i + 1]
                + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * hi * hi / 6.0,
        );
    }
    out
}
