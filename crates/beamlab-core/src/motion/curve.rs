//! Closed curves traced at a steady pace: the circle and the figure-eight.
//! The curve is a function of an angle θ, and θ(t) ramps its rate smoothly up
//! from rest, holds it, and ramps it down to rest, so the hub starts and ends
//! at rest. Position c(θ), velocity c′θ̇, acceleration c″θ̇² + c′θ̈: all exact.

use super::error::{MotionError, MotionField};
use super::trajectory::{Kinematics, Trajectory};
use std::f64::consts::PI;

/// θ(t): smoothstep ramp of the rate (3τ² − 2τ³) up over `ramp_s`, constant
/// rate `omega`, and the mirror image down.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AngleRamp {
    omega: f64,
    ramp_s: f64,
    total_s: f64,
    total_angle: f64,
}

impl AngleRamp {
    /// `laps` laps of 2π, `lap_s` per lap at full rate; the ramps last a quarter lap
    /// (or the whole motion when it is shorter).
    fn new(lap_s: f64, laps: f64) -> Self {
        let omega = 2.0 * PI / lap_s;
        let total_angle = 2.0 * PI * laps;
        let ramp_s = (0.25 * lap_s).min(laps * lap_s);
        // the two ramps together cover omega·ramp_s, like ramp_s at full rate
        let cruise = total_angle / omega - ramp_s;
        Self {
            omega,
            ramp_s,
            total_s: 2.0 * ramp_s + cruise,
            total_angle,
        }
    }

    fn up(&self, t: f64) -> (f64, f64, f64) {
        let tau = (t / self.ramp_s).clamp(0.0, 1.0);
        let w = self.omega;
        (
            w * self.ramp_s * (tau.powi(3) - 0.5 * tau.powi(4)),
            w * tau * tau * (3.0 - 2.0 * tau),
            w * 6.0 * tau * (1.0 - tau) / self.ramp_s,
        )
    }

    /// (θ, θ̇, θ̈) at `t` from the start.
    fn eval(&self, t: f64) -> (f64, f64, f64) {
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t >= self.total_s {
            return (self.total_angle, 0.0, 0.0);
        }
        if t < self.ramp_s {
            return self.up(t);
        }
        if t > self.total_s - self.ramp_s {
            let (th, w, a) = self.up(self.total_s - t);
            return (self.total_angle - th, w, -a);
        }
        (
            0.5 * self.omega * self.ramp_s + self.omega * (t - self.ramp_s),
            self.omega,
            0.0,
        )
    }
}

/// Which closed curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CurveShape {
    /// Radius (m); starts at center + (r, 0), counter-clockwise.
    Circle {
        /// m
        radius_m: f64,
    },
    /// x = w/2 sin θ, y = h/2 sin 2θ: a figure-eight of size w × h (m) through the center.
    Figure8 {
        /// [w, h] (m)
        size_m: [f64; 2],
    },
}

/// A closed curve traced `laps` times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Curve {
    center_m: [f64; 2],
    shape: CurveShape,
    start_s: f64,
    ramp: AngleRamp,
}

impl Curve {
    /// `lap_s` per lap at full pace, `laps` > 0, beginning at `start_s`.
    pub fn new(
        center_m: [f64; 2],
        shape: CurveShape,
        lap_s: f64,
        laps: f64,
        start_s: f64,
    ) -> Result<Self, MotionError> {
        match shape {
            CurveShape::Circle { radius_m } if !(radius_m.is_finite() && radius_m > 0.0) => {
                return Err(MotionError::new(
                    MotionField::Radius,
                    radius_m,
                    "a radius > 0 m",
                ));
            }
            CurveShape::Figure8 { size_m } if !size_m.iter().all(|s| s.is_finite() && *s > 0.0) => {
                return Err(MotionError::new(
                    MotionField::Size,
                    format!("{size_m:?}"),
                    "a size [w, h] with both > 0 m",
                ));
            }
            _ => {}
        }
        if !(lap_s.is_finite() && lap_s > 0.0) {
            return Err(MotionError::new(
                MotionField::Duration,
                lap_s,
                "a lap time > 0 s",
            ));
        }
        if !(laps.is_finite() && laps > 0.0 && laps <= 1000.0) {
            return Err(MotionError::new(
                MotionField::Laps,
                laps,
                "a number of laps in (0, 1000]",
            ));
        }
        Ok(Self {
            center_m,
            shape,
            start_s,
            ramp: AngleRamp::new(lap_s, laps),
        })
    }

    /// c(θ), c′(θ), c″(θ) relative to the center.
    fn geometry(&self, th: f64) -> ([f64; 2], [f64; 2], [f64; 2]) {
        match self.shape {
            CurveShape::Circle { radius_m: r } => {
                let (s, c) = th.sin_cos();
                ([r * c, r * s], [-r * s, r * c], [-r * c, -r * s])
            }
            CurveShape::Figure8 { size_m } => {
                let (a, b) = (0.5 * size_m[0], 0.5 * size_m[1]);
                let (s1, c1) = th.sin_cos();
                let (s2, c2) = (2.0 * th).sin_cos();
                (
                    [a * s1, b * s2],
                    [a * c1, 2.0 * b * c2],
                    [-a * s1, -4.0 * b * s2],
                )
            }
        }
    }
}

impl Trajectory for Curve {
    fn sample(&self, t_s: f64) -> Kinematics {
        let (th, w, al) = self.ramp.eval(t_s - self.start_s);
        let (c, d1, d2) = self.geometry(th);
        let mut k = Kinematics::default();
        for i in 0..2 {
            k.pos_m[i] = self.center_m[i] + c[i];
            k.vel_m_s[i] = d1[i] * w;
            k.acc_m_s2[i] = d2[i] * w * w + d1[i] * al;
        }
        k
    }
    fn end_time_s(&self) -> f64 {
        self.start_s + self.ramp.total_s
    }
    fn breakpoints_s(&self) -> Vec<f64> {
        let s = self.start_s;
        let r = &self.ramp;
        vec![s, s + r.ramp_s, s + r.total_s - r.ramp_s, s + r.total_s]
    }
}
