//! Clamped–free Euler–Bernoulli mode shapes in the numerically stable form.
//!
//! The textbook form φ = cosh βz − cos βz − σ(sinh βz − sin βz) loses about λ/2.3
//! digits to cancellation and is useless beyond mode 10. This module evaluates
//! the shapes and their first three derivatives in the form of docs/physics.md eq. (5),
//! where every growing exponential is written as a decaying one measured from the
//! far end. Shapes are normalised so that ∫₀ᴸ φ² dz = L (normalisation N1), which
//! makes modal coordinates metres and φ_r(L) = ±2.

/// The most modes beamlab supports per bending direction.
pub const MAX_MODES: usize = 30;

/// One clamped–free mode: its eigenvalue λ = βL and the constants of eq. (5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClampedFreeMode {
    /// Mode number, starting at 1.
    pub index: usize,
    /// Dimensionless eigenvalue λ_r = β_r L, root of 1 + cosh λ cos λ = 0.
    pub lambda: f64,
    /// σ_r = (cosh λ + cos λ)/(sinh λ + sin λ), computed from c_r without cancellation.
    pub sigma: f64,
    /// c_r of eq. (5): the coefficient of the far-end exponential.
    pub c: f64,
}

/// Values of φ and its first three derivatives with respect to z (not ξ).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ShapeValues {
    /// φ(z)
    pub phi: f64,
    /// dφ/dz
    pub d1: f64,
    /// d²φ/dz²
    pub d2: f64,
    /// d³φ/dz³
    pub d3: f64,
}

/// The r-th root of 1 + cosh λ cos λ = 0 (r ≥ 1).
///
/// Newton's method on g(λ) = cos λ + 1/cosh λ, which has the same roots but stays
/// bounded, started from the asymptote (2r − 1)π/2.
pub fn clamped_free_eigenvalue(r: usize) -> f64 {
    assert!(r >= 1, "mode numbers start at 1");
    let mut x = if r == 1 {
        1.875
    } else {
        (2.0 * r as f64 - 1.0) * std::f64::consts::FRAC_PI_2
    };
    for _ in 0..60 {
        let sech = 1.0 / x.cosh();
        let g = x.cos() + sech;
        let dg = -x.sin() - sech * x.tanh();
        let dx = g / dg;
        x -= dx;
        if dx.abs() < 1e-15 * x {
            break;
        }
    }
    x
}

impl ClampedFreeMode {
    /// Mode `r` (1-based) with its constants.
    pub fn new(r: usize) -> Self {
        let lambda = clamped_free_eigenvalue(r);
        let e = (-lambda).exp();
        let (s, co) = lambda.sin_cos();
        let c = (s - co - e) / (1.0 - e * e + 2.0 * e * s);
        let sigma = 1.0 - 2.0 * c * e;
        Self {
            index: r,
            lambda,
            sigma,
            c,
        }
    }

    /// The first `n` modes.
    pub fn first(n: usize) -> Vec<Self> {
        (1..=n).map(Self::new).collect()
    }

    /// β_r = λ_r / L in 1/m.
    pub fn beta(&self, length_m: f64) -> f64 {
        self.lambda / length_m
    }

    /// Γ_r = (1/L)∫φ_r dz = 2σ_r/λ_r (eq. 4), the participation factor.
    pub fn participation(&self) -> f64 {
        2.0 * self.sigma / self.lambda
    }

    /// φ_r(L) = 2(−1)^{r+1}.
    pub fn tip_value(&self) -> f64 {
        if self.index % 2 == 1 { 2.0 } else { -2.0 }
    }

    /// φ and its derivatives at z on a beam of length `length_m`, by eq. (5).
    pub fn eval(&self, z_m: f64, length_m: f64) -> ShapeValues {
        let l = self.lambda;
        let xi = z_m / length_m;
        let (s, c) = (l * xi).sin_cos();
        let near = 0.5 * (1.0 + self.sigma) * (-l * xi).exp();
        let far = self.c * (-l * (1.0 - xi)).exp();
        let sg = self.sigma;
        let k = l / length_m;
        ShapeValues {
            phi: -c + sg * s + near + far,
            d1: k * (s + sg * c - near + far),
            d2: k * k * (c - sg * s + near + far),
            d3: k * k * k * (-s - sg * c - near + far),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_eigenvalue() {
        assert!((clamped_free_eigenvalue(1) - 1.875_104_07).abs() < 1e-8);
        assert!((clamped_free_eigenvalue(30) - 92.676_983_28).abs() < 1e-7);
    }

    #[test]
    fn boundary_conditions_hold() {
        for m in ClampedFreeMode::first(30) {
            let root = m.eval(0.0, 1.0);
            let tip = m.eval(1.0, 1.0);
            let scale = m.lambda.powi(3);
            assert!(root.phi.abs() < 1e-12, "φ(0) mode {}", m.index);
            assert!(root.d1.abs() < 1e-12 * m.lambda);
            assert!(tip.d2.abs() < 1e-10 * scale / m.lambda);
            assert!(tip.d3.abs() < 1e-10 * scale);
        }
    }
}
