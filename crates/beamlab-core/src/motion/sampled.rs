//! A measured hub signal as a trajectory: a natural cubic spline through
//! uniformly spaced samples, so position, velocity and acceleration are
//! continuous and analytic between samples (the model needs all three).
//! Before the first sample and after the last the hub rests there.

use super::error::{MotionError, MotionField};
use super::trajectory::{Kinematics, Trajectory};

/// A sampled signal along one axis, splined.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampled {
    t0_s: f64,
    dt_s: f64,
    axis: usize,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl Sampled {
    /// Splines `values` (m) sampled every `dt_s` from `t0_s` along X (`axis` 0) or Y (1).
    pub fn new(t0_s: f64, dt_s: f64, values: &[f64], axis: usize) -> Result<Self, MotionError> {
        if values.len() < 4 || !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(MotionError::new(
                MotionField::Samples,
                format!("{} samples every {dt_s} s", values.len()),
                "at least 4 samples at a positive step",
            ));
        }
        let n = values.len();
        // natural spline: tridiagonal system for the second derivatives (Thomas algorithm)
        let mut m = vec![0.0; n];
        let mut c = vec![0.0; n];
        let mut d = vec![0.0; n];
        let h2 = dt_s * dt_s;
        for i in 1..n - 1 {
            let rhs = 6.0 * (values[i + 1] - 2.0 * values[i] + values[i - 1]) / h2;
            let denom = 4.0 - c[i - 1];
            c[i] = 1.0 / denom;
            d[i] = (rhs - d[i - 1]) / denom;
        }
        for i in (1..n - 1).rev() {
            m[i] = d[i] - c[i] * m[i + 1];
        }
        Ok(Self {
            t0_s,
            dt_s,
            axis,
            y: values.to_vec(),
            m,
        })
    }
}

impl Trajectory for Sampled {
    fn sample(&self, t_s: f64) -> Kinematics {
        let n = self.y.len();
        let mut k = Kinematics::default();
        let u = (t_s - self.t0_s) / self.dt_s;
        let (p, v, a) = if u <= 0.0 {
            (self.y[0], 0.0, 0.0)
        } else if u >= (n - 1) as f64 {
            (self.y[n - 1], 0.0, 0.0)
        } else {
            let i = (u.floor() as usize).min(n - 2);
            let h = self.dt_s;
            let s = (u - i as f64) * h;
            let (y0, y1, m0, m1) = (self.y[i], self.y[i + 1], self.m[i], self.m[i + 1]);
            let b = (y1 - y0) / h - h * (2.0 * m0 + m1) / 6.0;
            (
                y0 + b * s + 0.5 * m0 * s * s + (m1 - m0) * s * s * s / (6.0 * h),
                b + m0 * s + 0.5 * (m1 - m0) * s * s / h,
                m0 + (m1 - m0) * s / h,
            )
        };
        k.pos_m[self.axis] = p;
        k.vel_m_s[self.axis] = v;
        k.acc_m_s2[self.axis] = a;
        k
    }
    fn end_time_s(&self) -> f64 {
        self.t0_s + (self.y.len() - 1) as f64 * self.dt_s
    }
}
