//! Stability margins of a force-driven hub's loop, broken at the plant
//! input (the hub force): the loop gain L(s) = (g_y + s g_ẏ)ᵀ (s²M + sC + K)⁻¹ e₀
//! of the plant (M, C, K without feedback) under the controller's gains on
//! y = [h, q] and ẏ (`feedback::LoopMatrices`), swept over frequency.
//!
//! - Gain margins: at each phase crossover ω (L(jω) real and negative),
//!   scaling every gain of the controller by 1/|L(jω)| puts a closed-loop
//!   pole at jω. The nearest such factor above 1 (how much the gains may
//!   grow) and the nearest below 1 (how much they may shrink) bound the
//!   gains around the design, in dB; a loop that is unstable as designed has
//!   no such interval, whatever the crossovers say (see `closed_loop_poles`).
//! - Phase margin: at each gain crossover (|L| = 1), 180° − |∠L|; the smallest.
//!
//! A flexible beam has several crossovers; each is found by bisection
//! between the sweep's points.

use nalgebra::{Complex, DMatrix, DVector};

use super::error::ModelError;
use super::feedback::{LoopMatrices, loop_matrices};
use super::galerkin::Galerkin;
use super::params::{Drive, ModelParams};

/// Sweep points per decade.
const PER_DECADE: usize = 400;
/// The sweep's range (Hz).
const SWEEP_HZ: (f64, f64) = (0.01, 2000.0);

/// One direction's margins.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Margins {
    /// "x" or "y".
    pub axis: &'static str,
    /// How much every gain may grow before a pole reaches the imaginary axis
    /// (dB > 0), None when no phase crossover calls for it in the sweep.
    pub gain_up_db: Option<f64>,
    /// Where that pole would be (Hz).
    pub gain_up_at_hz: Option<f64>,
    /// How much every gain may shrink (dB < 0), None likewise.
    pub gain_down_db: Option<f64>,
    /// Where that pole would be (Hz).
    pub gain_down_at_hz: Option<f64>,
    /// The smallest phase margin (degrees), None without a gain crossover.
    pub phase_deg: Option<f64>,
    /// Where it is (Hz).
    pub phase_at_hz: Option<f64>,
}

/// The loop of one direction: the plant and the controller's gains (and
/// its own dynamics, if any).
pub struct Loop {
    plant: LoopMatrices,
    position_gain: DVector<f64>,
    rate_gain: DVector<f64>,
    dynamics: Option<super::controller::Dynamics>,
}

impl Loop {
    /// The loop of a direction with stiffness `k` and hub mass `hub_mass_kg`.
    pub fn of(
        g: &Galerkin,
        k: &DMatrix<f64>,
        params: &ModelParams,
        hub_mass_kg: f64,
    ) -> Result<Option<Self>, ModelError> {
        let Drive::Force { servo: Some(servo) } = params.hub.drive else {
            return Ok(None);
        };
        let plant = loop_matrices(g, k, &params.beam.damping, hub_mass_kg, None)?;
        let looped = loop_matrices(g, k, &params.beam.damping, hub_mass_kg, Some(servo))?;
        Ok(Some(Self::between(looped, plant)))
    }

    /// The loop of `looped` (a direction's loop) around `plant` (the same
    /// without feedback).
    pub fn between(looped: LoopMatrices, plant: LoopMatrices) -> Self {
        Self {
            plant,
            position_gain: looped.position_gain,
            rate_gain: looped.rate_gain,
            dynamics: looped.dynamics,
        }
    }

    /// L(jω) at `f_hz`.
    pub fn gain_at(&self, f_hz: f64) -> Complex<f64> {
        let s = Complex::new(0.0, std::f64::consts::TAU * f_hz);
        let p = &self.plant;
        let n = p.mass.nrows();
        let dynamic = DMatrix::from_fn(n, n, |i, j| {
            s * s * p.mass[(i, j)] + s * p.damping[(i, j)] + Complex::new(p.stiffness[(i, j)], 0.0)
        });
        let mut e0 = DVector::from_element(n, Complex::new(0.0, 0.0));
        e0[0] = Complex::new(1.0, 0.0);
        let Some(y) = dynamic.lu().solve(&e0) else {
            return Complex::new(f64::INFINITY, 0.0);
        };
        if let Some(d) = &self.dynamics {
            let x = DVector::from_fn(2 * n, |i, _| if i < n { y[i] } else { s * y[i - n] });
            let mut k = DVector::zeros(2 * n);
            k.rows_mut(0, n).copy_from(&self.position_gain);
            k.rows_mut(n, n).copy_from(&self.rate_gain);
            return d
                .force_per_state(s, &x, &k)
                .unwrap_or(Complex::new(f64::INFINITY, 0.0));
        }
        (0..n)
            .map(|i| (Complex::new(self.position_gain[i], 0.0) + s * self.rate_gain[i]) * y[i])
            .sum()
    }

    /// The margins over the sweep.
    pub fn margins(&self, axis: &'static str) -> Margins {
        let decades = (SWEEP_HZ.1 / SWEEP_HZ.0).log10();
        let count = (decades * PER_DECADE as f64) as usize;
        let freqs: Vec<f64> = (0..=count)
            .map(|k| SWEEP_HZ.0 * 10f64.powf(decades * k as f64 / count as f64))
            .collect();
        let values: Vec<Complex<f64>> = freqs.iter().map(|&f| self.gain_at(f)).collect();
        let mut up: Option<(f64, f64)> = None;
        let mut down: Option<(f64, f64)> = None;
        let mut phase: Option<(f64, f64)> = None;
        for k in 0..count {
            let (a, b) = (values[k], values[k + 1]);
            // phase crossover: Im L changes sign where Re L < 0
            if a.im.signum() != b.im.signum() && (a.re < 0.0 || b.re < 0.0) {
                let f = self.bisect(freqs[k], freqs[k + 1], |l| l.im);
                let l = self.gain_at(f);
                if l.re < 0.0 {
                    let db = -20.0 * l.norm().log10();
                    if db > 0.0 && up.is_none_or(|(g, _)| db < g) {
                        up = Some((db, f));
                    }
                    if db < 0.0 && down.is_none_or(|(g, _)| db > g) {
                        down = Some((db, f));
                    }
                }
            }
            // gain crossover: |L| − 1 changes sign
            if (a.norm() - 1.0).signum() != (b.norm() - 1.0).signum() {
                let f = self.bisect(freqs[k], freqs[k + 1], |l| l.norm() - 1.0);
                let l = self.gain_at(f);
                // the phase of −1 is ±180°: the margin is how far L is from it
                let pm = 180.0 - l.arg().to_degrees().abs();
                if phase.is_none_or(|(p, _)| pm < p) {
                    phase = Some((pm, f));
                }
            }
        }
        Margins {
            axis,
            gain_up_db: up.map(|g| g.0),
            gain_up_at_hz: up.map(|g| g.1),
            gain_down_db: down.map(|g| g.0),
            gain_down_at_hz: down.map(|g| g.1),
            phase_deg: phase.map(|p| p.0),
            phase_at_hz: phase.map(|p| p.1),
        }
    }

    /// The frequency in [lo, hi] where `of(L)` changes sign, by bisection.
    fn bisect(&self, lo: f64, hi: f64, of: impl Fn(Complex<f64>) -> f64) -> f64 {
        let (mut lo, mut hi) = (lo, hi);
        let s_lo = of(self.gain_at(lo)).signum();
        for _ in 0..60 {
            let mid = (lo * hi).sqrt();
            if of(self.gain_at(mid)).signum() == s_lo {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (lo * hi).sqrt()
    }
}

/// The margins of every direction of a scene with a closed loop (None for a
/// position drive or a hub with no servo).
pub fn loop_margins(params: &ModelParams) -> Result<Option<Vec<Margins>>, ModelError> {
    params.validate()?;
    if !matches!(params.hub.drive, Drive::Force { servo: Some(_) }) {
        return Ok(None);
    }
    let g = Galerkin::of(params);
    let mut out = Vec::new();
    for (axis, _, _) in params.directions() {
        let Some((looped, plant)) = super::feedback::direction_loop(params, &g, axis)? else {
            return Ok(None);
        };
        out.push(Loop::between(looped, plant).margins(axis));
    }
    Ok(Some(out))
}
