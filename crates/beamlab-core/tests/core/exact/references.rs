//! References the exact beam is checked against, written here from the
//! equations, sharing no code with beamlab's model: the elastica of a tip
//! load and of a heavy upright column (shooting, RK4 on a fine grid), a
//! planar chain of rigid links with rotational springs (its own Lagrange
//! equations in the links' angles, RK4), and the clamped–free mode shape.

/// RK4 on s ∈ [0, 1] for y′ = f(s, y) from `y0`, `n` steps; the end state.
fn rk4<const N: usize>(y0: [f64; N], n: usize, f: impl Fn(f64, &[f64; N]) -> [f64; N]) -> [f64; N] {
    let h = 1.0 / n as f64;
    let mut y = y0;
    let add = |a: &[f64; N], b: &[f64; N], c: f64| {
        let mut r = *a;
        for i in 0..N {
            r[i] += c * b[i];
        }
        r
    };
    for i in 0..n {
        let s = i as f64 * h;
        let k1 = f(s, &y);
        let k2 = f(s + 0.5 * h, &add(&y, &k1, 0.5 * h));
        let k3 = f(s + 0.5 * h, &add(&y, &k2, 0.5 * h));
        let k4 = f(s + h, &add(&y, &k3, h));
        for j in 0..N {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    y
}

/// The root of `g` on [lo, hi] (a sign change there) by bisection.
fn bisect(mut lo: f64, mut hi: f64, g: impl Fn(f64) -> f64) -> f64 {
    let g_lo = g(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (g(mid) > 0.0) == (g_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The cantilever under a dead tip load across its axis, α = PL²/EI:
/// θ″ = −α cos θ, θ(0) = 0, θ′(1) = 0. Returns (deflection across, the
/// tip's position along the clamp's axis), both over L.
pub fn tip_load_elastica(alpha: f64) -> (f64, f64) {
    let shoot = |k0: f64| {
        rk4([0.0, k0, 0.0, 0.0], 8000, |_, y| {
            [y[1], -alpha * y[0].cos(), y[0].sin(), y[0].cos()]
        })
    };
    // θ′(1) falls as θ′(0) grows; the root lies below α (the linear one)
    let k0 = bisect(0.0, alpha * 1.0001, |k| shoot(k)[1]);
    let y = shoot(k0);
    (y[2], y[3])
}

/// The heavy upright column's buckled shape: θ″ = −λ(1 − s) sin θ with
/// λ = ρgL³/EI (θ from the vertical), θ(0) = 0, θ′(1) = 0, on the branch
/// with θ′(0) > 0. Returns (tip across, tip along the vertical), over L.
pub fn heavy_column(lambda: f64) -> (f64, f64) {
    let shoot = |k0: f64| {
        rk4([0.0, k0, 0.0, 0.0], 8000, |s, y| {
            [
                y[1],
                -lambda * (1.0 - s) * y[0].sin(),
                y[0].sin(),
                y[0].cos(),
            ]
        })
    };
    // a small θ′(0) ends with θ′(1) of one sign past the critical λ, a large
    // one (the column bent far over) with the other
    let k0 = bisect(1e-6, 6.0, |k| shoot(k)[1]);
    let y = shoot(k0);
    (y[2], y[3])
}

/// The first clamped–free mode's slope φ′(s) on a beam of length `l`, up to
/// scale: φ = cosh βs − cos βs − σ(sinh βs − sin βs).
pub fn mode1_slope(s: f64, l: f64) -> f64 {
    let lam: f64 = 1.875_104_068_711_961;
    let sigma = (lam.cosh() + lam.cos()) / (lam.sinh() + lam.sin());
    let b = lam / l;
    let x = b * s;
    b * (x.sinh() + x.sin() - sigma * (x.cosh() - x.cos()))
}

/// The beam a chain is made of.
#[derive(Clone, Copy)]
pub struct Strip {
    /// L (m).
    pub length_m: f64,
    /// ρ (kg/m).
    pub rho_kg_m: f64,
    /// EI (N·m²).
    pub ei_n_m2: f64,
    /// The tip mass (kg).
    pub tip_mass_kg: f64,
}

/// A planar chain of `n` rigid links (length h = L/n, mass ρh at each
/// node between links, half that and `tip_mass` at the tip) with rotational springs from the
/// bending energy's differences: EI/h between neighbouring links, EI/(h/2)
/// between the clamp and the first. Released from rest with the links'
/// angles θ(s) given at their centres; RK4 at `dt`. Returns the mean period
/// (s) of the tip's motion across the axis over `cycles` cycles.
pub fn chain_period(
    n: usize,
    strip: Strip,
    theta0: impl Fn(f64) -> f64,
    dt: f64,
    cycles: usize,
) -> f64 {
    let Strip {
        length_m,
        rho_kg_m,
        ei_n_m2,
        tip_mass_kg,
    } = strip;
    let h = length_m / n as f64;
    // μ_mn = Σ_j m_j a_jm a_jn, a_jm the lever of link m at node j (the
    // end of link j): h for the links before it; node masses ρh, the tip's
    // ρh/2 plus the tip mass
    let masses: Vec<(f64, Vec<f64>)> = (0..n)
        .map(|j| {
            let a = (0..n).map(|m| if m <= j { h } else { 0.0 }).collect();
            let mass = if j + 1 < n {
                rho_kg_m * h
            } else {
                0.5 * rho_kg_m * h + tip_mass_kg
            };
            (mass, a)
        })
        .collect();
    let mut mu = vec![vec![0.0; n]; n];
    for (mj, a) in &masses {
        for m in 0..n {
            for k in 0..n {
                mu[m][k] += mj * a[m] * a[k];
            }
        }
    }
    let k_spring = |i: usize| {
        if i == 0 {
            ei_n_m2 / (0.5 * h)
        } else {
            ei_n_m2 / h
        }
    };
    let accel = |th: &[f64], om: &[f64]| -> Vec<f64> {
        // Σ μ cos(θm−θn) θ̈n = −∂V/∂θm − Σ μ sin(θm−θn) θ̇n²
        let mut a = vec![vec![0.0; n + 1]; n];
        for m in 0..n {
            let mut rhs = 0.0;
            // V = ½ Σ k_i (θ_i − θ_{i−1})², θ_{−1} = 0
            let rel = |i: usize| th[i] - if i == 0 { 0.0 } else { th[i - 1] };
            rhs -= k_spring(m) * rel(m);
            if m + 1 < n {
                rhs += k_spring(m + 1) * rel(m + 1);
            }
            for k in 0..n {
                let d = th[m] - th[k];
                a[m][k] = mu[m][k] * d.cos();
                rhs -= mu[m][k] * d.sin() * om[k] * om[k];
            }
            a[m][n] = rhs;
        }
        // Gaussian elimination with partial pivoting
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
                .unwrap();
            a.swap(c, p);
            let pivot = a[c].clone();
            for row in a.iter_mut().skip(c + 1) {
                let f = row[c] / pivot[c];
                for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                    *x -= f * p;
                }
            }
        }
        let mut x = vec![0.0; n];
        for r in (0..n).rev() {
            let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
            x[r] = (a[r][n] - s) / a[r][r];
        }
        x
    };
    let mut th: Vec<f64> = (0..n).map(|j| theta0((j as f64 + 0.5) * h)).collect();
    let mut om = vec![0.0; n];
    let tip_x = |th: &[f64]| th.iter().map(|t| h * t.sin()).sum::<f64>();
    let mut crossings = Vec::new();
    let mut prev = tip_x(&th);
    let mut t = 0.0;
    while crossings.len() < cycles + 1 {
        let f = |th: &[f64], om: &[f64]| (om.to_vec(), accel(th, om));
        let shift = |x: &[f64], d: &[f64], c: f64| -> Vec<f64> {
            x.iter().zip(d).map(|(a, b)| a + c * b).collect()
        };
        let (k1t, k1o) = f(&th, &om);
        let (k2t, k2o) = f(&shift(&th, &k1t, 0.5 * dt), &shift(&om, &k1o, 0.5 * dt));
        let (k3t, k3o) = f(&shift(&th, &k2t, 0.5 * dt), &shift(&om, &k2o, 0.5 * dt));
        let (k4t, k4o) = f(&shift(&th, &k3t, dt), &shift(&om, &k3o, dt));
        for i in 0..n {
            th[i] += dt / 6.0 * (k1t[i] + 2.0 * k2t[i] + 2.0 * k3t[i] + k4t[i]);
            om[i] += dt / 6.0 * (k1o[i] + 2.0 * k2o[i] + 2.0 * k3o[i] + k4o[i]);
        }
        t += dt;
        let x = tip_x(&th);
        // downward crossings of zero: once a cycle
        if prev > 0.0 && x <= 0.0 {
            crossings.push(t - dt + dt * prev / (prev - x));
        }
        prev = x;
        assert!(t < 100.0, "the chain never crossed zero");
    }
    (crossings[cycles] - crossings[0]) / cycles as f64
}
