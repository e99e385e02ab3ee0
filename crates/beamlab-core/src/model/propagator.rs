//! Exact exponential propagators with first-order-hold inputs (docs/physics.md §4).
//!
//! Over one step the input is taken as a straight line between its end values;
//! the matrix exponential of an augmented matrix then gives the state transition
//! Φ and the input gains G₀ (level) and G₁ (slope) exactly, for any damping,
//! overdamped modes included. States are scaled by the mode's frequency before
//! the exponential so that its entries are balanced even for the 9 kHz mode 30.

use nalgebra::{DMatrix, DVector, Matrix4};

/// Transition of one damped mode η̈ + 2ζωη̇ + ω²η = p over a step dt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModePropagator {
    /// State transition on [η, η̇].
    pub phi: [[f64; 2]; 2],
    /// Gain of the input level p_k.
    pub g0: [f64; 2],
    /// Gain of the input increment p_{k+1} − p_k.
    pub g1: [f64; 2],
}

impl ModePropagator {
    /// Builds the propagator for circular frequency `omega_rad_s`, damping ratio
    /// `zeta` and step `dt_s`.
    pub fn new(omega_rad_s: f64, zeta: f64, dt_s: f64) -> Self {
        let dt = dt_s;
        if omega_rad_s * dt < 1e-9 {
            // rigid-body (or nearly so): exact polynomial integration
            return Self {
                phi: [[1.0, dt], [0.0, 1.0]],
                g0: [0.5 * dt * dt, dt],
                g1: [dt * dt / 6.0, 0.5 * dt],
            };
        }
        let w = omega_rad_s;
        let h = w * dt;
        // scaled state [η, η̇/ω], scaled input p/ω²
        let m = Matrix4::new(
            0.0,
            h,
            0.0,
            0.0,
            -h,
            -2.0 * zeta * h,
            h,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
        );
        let e = m.exp();
        let w2 = w * w;
        Self {
            phi: [[e[(0, 0)], e[(0, 1)] / w], [e[(1, 0)] * w, e[(1, 1)]]],
            g0: [e[(0, 2)] / w2, e[(1, 2)] / w],
            g1: [e[(0, 3)] / w2, e[(1, 3)] / w],
        }
    }

    /// Advances [η, η̇] by one step with inputs p_k and p_{k+1}.
    #[inline]
    pub fn step(&self, eta: f64, eta_dot: f64, p0: f64, p1: f64) -> (f64, f64) {
        let dp = p1 - p0;
        (
            self.phi[0][0] * eta + self.phi[0][1] * eta_dot + self.g0[0] * p0 + self.g1[0] * dp,
            self.phi[1][0] * eta + self.phi[1][1] * eta_dot + self.g0[1] * p0 + self.g1[1] * dp,
        )
    }
}

/// Transition of a dense linear system ż = A z + b u with scalar FOH input u.
#[derive(Debug, Clone)]
pub struct DensePropagator {
    /// State transition e^{A dt}.
    pub phi: DMatrix<f64>,
    /// Gain of the input level.
    pub g0: DVector<f64>,
    /// Gain of the input increment.
    pub g1: DVector<f64>,
}

impl DensePropagator {
    /// Builds the propagator; `a` and `b` should already be balanced by the caller.
    pub fn new(a: &DMatrix<f64>, b: &DVector<f64>, dt_s: f64) -> Self {
        let n = a.nrows();
        let mut m = DMatrix::zeros(n + 2, n + 2);
        m.view_mut((0, 0), (n, n)).copy_from(&(a * dt_s));
        m.view_mut((0, n), (n, 1)).copy_from(&(b * dt_s));
        m[(n, n + 1)] = 1.0;
        let e = m.exp();
        Self {
            phi: e.view((0, 0), (n, n)).into_owned(),
            g0: e.view((0, n), (n, 1)).column(0).into_owned(),
            g1: e.view((0, n + 1), (n, 1)).column(0).into_owned(),
        }
    }

    /// z ← Φ z + G₀ u₀ + G₁ (u₁ − u₀), writing into `out` (no allocation).
    pub fn step_into(&self, z: &DVector<f64>, u0: f64, u1: f64, out: &mut DVector<f64>) {
        out.gemv(1.0, &self.phi, z, 0.0);
        out.axpy(u0, &self.g0, 1.0);
        out.axpy(u1 - u0, &self.g1, 1.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_decay_matches_closed_form() {
        let (w, z, dt) = (22.4, 0.02, 0.001);
        let p = ModePropagator::new(w, z, dt);
        let (mut x, mut v) = (1.0, 0.0);
        for _ in 0..1000 {
            (x, v) = p.step(x, v, 0.0, 0.0);
        }
        let t = 1.0;
        let wd = w * (1.0f64 - z * z).sqrt();
        let exact =
            (-z * w * t).exp() * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin());
        assert!((x - exact).abs() < 1e-12, "{x} vs {exact}");
    }

    #[test]
    fn overdamped_stiff_mode_is_stable() {
        let p = ModePropagator::new(54_707.0, 2.5, 0.001);
        let (mut x, mut v) = (1.0, 0.0);
        for _ in 0..100 {
            (x, v) = p.step(x, v, 1.0, 1.0);
        }
        let static_x = 1.0 / (54_707.0f64 * 54_707.0);
        assert!(x.is_finite() && v.is_finite());
        assert!((x - static_x).abs() < 1e-6 * static_x);
    }
}
