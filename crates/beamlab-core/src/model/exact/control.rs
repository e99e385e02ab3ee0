//! A force-driven hub's controller on the exact beam: the servo and every
//! controller of docs/control.md, designed as for the linear model
//! (`feedback::direction_loop`) and run on the exact beam's state.
//!
//! The exact beam's bending coordinates are the Galerkin model's, so the
//! designed law f = g_r r + g_ṙ ṙ − g_yᵀy − g_ẏᵀẏ − k_ξᵀξ on y = [h, q]
//! applies to them as it stands; its sensors are the linear model's (the
//! tip's deflection as φ(L)ᵀq, the root's curvature as φ″(0)ᵀq — the
//! latter exact in this model, whose curvature field is linear in q). The
//! force is sampled at each step's start and held over it (every
//! `hub.control_rate` period when one is given), clamped to `hub.max_force`;
//! a controller's own states (PPF's filter, an observer) advance over the
//! step exactly for that held input, ξ₁ = e^{F dt}ξ₀ + Γ(G x₀ + h f) with
//! Γ = ∫₀^dt e^{Fs} ds, plus the measurement noise an observer's run adds.

use nalgebra::{DMatrix, DVector};
use rand::rngs::Xoshiro256PlusPlus as NoiseRng;
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;

use crate::model::controller::Dynamics;
use crate::model::dense_core::Sampling;
use crate::model::error::ModelError;
use crate::model::feedback::LoopMatrices;
use crate::model::galerkin::Galerkin;
use crate::model::params::{Drive, ModelParams};

/// One direction's controller.
#[derive(Debug, Clone)]
struct AxisLoop {
    position_gain: DVector<f64>,
    rate_gain: DVector<f64>,
    reference_gain: [f64; 2],
    own: Option<OwnStates>,
}

/// A controller's own states, stepped exactly over a held input.
#[derive(Debug, Clone)]
struct OwnStates {
    /// e^{F dt}.
    phi: DMatrix<f64>,
    /// Γ G and Γ h.
    gamma_g: DMatrix<f64>,
    gamma_h: DVector<f64>,
    /// Γ times the sensors' noise input, and each sensor's rms per step.
    gamma_noise: DMatrix<f64>,
    noise_rms: Vec<f64>,
    gain: DVector<f64>,
    starts_at_state: bool,
    seed: u64,
    rng: NoiseRng,
    xi: DVector<f64>,
    next: DVector<f64>,
    noise: DVector<f64>,
}

impl OwnStates {
    fn new(d: &Dynamics, dt_s: f64) -> Self {
        let (m, ns) = (d.len(), d.noise_input.ncols());
        // Γ = ∫₀^dt e^{Fs} ds from exp([[F dt, I dt], [0, 0]])
        let mut block = DMatrix::zeros(2 * m, 2 * m);
        block.view_mut((0, 0), (m, m)).copy_from(&(&d.f * dt_s));
        block
            .view_mut((0, m), (m, m))
            .copy_from(&(DMatrix::identity(m, m) * dt_s));
        let e = block.exp();
        let gamma = e.view((0, m), (m, m)).into_owned();
        Self {
            phi: e.view((0, 0), (m, m)).into_owned(),
            gamma_g: &gamma * &d.g,
            gamma_h: &gamma * &d.h,
            gamma_noise: &gamma * &d.noise_input,
            noise_rms: d.noise_density.iter().map(|x| x / dt_s.sqrt()).collect(),
            gain: d.gain.clone(),
            starts_at_state: d.starts_at_state,
            seed: d.seed,
            rng: NoiseRng::seed_from_u64(d.seed),
            xi: DVector::zeros(m),
            next: DVector::zeros(m),
            noise: DVector::zeros(ns),
        }
    }
}

/// The controllers of a force-driven exact beam, one per direction.
#[derive(Debug, Clone)]
pub struct ExactLoop {
    axes: Vec<AxisLoop>,
    /// The actuator's limit (N; infinite without one).
    max_force_n: f64,
    /// Steps between two updates of the force, and steps to the next.
    every: u32,
    countdown: u32,
    /// The force held (N), and whether it was clamped.
    held_n: [f64; 2],
    at_limit: bool,
    /// Steps in which the force was at its limit.
    pub saturated_steps: u64,
    /// The plant state x = [h, q, ḣ, q̇] of one direction, scratch.
    x: DVector<f64>,
}

impl ExactLoop {
    /// The controllers of a force-driven exact beam, designed as the linear
    /// model's (`feedback::direction_loop`, both directions), sampled as
    /// `sampling` says; None on a position drive.
    pub fn of(
        params: &ModelParams,
        g: &Galerkin,
        sampling: Sampling,
        dt_s: f64,
    ) -> Result<Option<Box<Self>>, ModelError> {
        if !matches!(params.hub.drive, Drive::Force { .. }) {
            return Ok(None);
        }
        let mut looped = Vec::with_capacity(2);
        for axis in ["x", "y"] {
            if let Some((l, _)) = crate::model::feedback::direction_loop(params, g, axis)? {
                looped.push(l);
            }
        }
        Ok(Some(Box::new(Self::new(
            &looped,
            sampling.max_force_n,
            sampling.every_steps,
            dt_s,
        ))))
    }

    /// The loops `looped` (one per direction, X first) at the step `dt_s`,
    /// with the actuator's limit and the control period in steps.
    pub fn new(
        looped: &[LoopMatrices],
        max_force_n: Option<f64>,
        every_steps: Option<u32>,
        dt_s: f64,
    ) -> Self {
        let axes: Vec<AxisLoop> = looped
            .iter()
            .map(|l| AxisLoop {
                position_gain: l.position_gain.clone(),
                rate_gain: l.rate_gain.clone(),
                reference_gain: l.reference_gain,
                own: l.dynamics.as_ref().map(|d| OwnStates::new(d, dt_s)),
            })
            .collect();
        let nf = axes.first().map_or(1, |a| a.position_gain.len());
        Self {
            axes,
            max_force_n: max_force_n.unwrap_or(f64::INFINITY),
            every: every_steps.unwrap_or(1).max(1),
            countdown: 0,
            held_n: [0.0; 2],
            at_limit: false,
            saturated_steps: 0,
            x: DVector::zeros(2 * nf),
        }
    }

    /// Back to the start, each direction's plant state given by `state(a, x)`
    /// (an observer starts there, a filter at zero).
    pub fn reset(&mut self, mut state: impl FnMut(usize, &mut DVector<f64>)) {
        self.countdown = 0;
        self.held_n = [0.0; 2];
        self.at_limit = false;
        self.saturated_steps = 0;
        for (a, ax) in self.axes.iter_mut().enumerate() {
            if let Some(o) = ax.own.as_mut() {
                o.rng = NoiseRng::seed_from_u64(o.seed);
                if o.starts_at_state {
                    state(a, &mut self.x);
                    o.xi.copy_from(&self.x);
                } else {
                    o.xi.fill(0.0);
                }
            }
        }
    }

    /// The controller's force for this step (N, X and Y) at the command
    /// `command` (position, velocity per direction) and the plant state
    /// `state(a, x)` fills; advances the controller's own states over the
    /// step.
    pub fn force_n(
        &mut self,
        command: [(f64, f64); 2],
        mut state: impl FnMut(usize, &mut DVector<f64>),
    ) -> [f64; 2] {
        let update = self.countdown == 0;
        self.countdown = if update {
            self.every - 1
        } else {
            self.countdown - 1
        };
        if update {
            self.at_limit = false;
        }
        for (a, ax) in self.axes.iter_mut().enumerate() {
            state(a, &mut self.x);
            let nf = ax.position_gain.len();
            if update {
                let (r, r_dot) = command[a];
                let mut f = ax.reference_gain[0] * r + ax.reference_gain[1] * r_dot
                    - ax.position_gain.dot(&self.x.rows(0, nf))
                    - ax.rate_gain.dot(&self.x.rows(nf, nf));
                if let Some(o) = &ax.own {
                    f -= o.gain.dot(&o.xi);
                }
                if f.abs() > self.max_force_n {
                    f = self.max_force_n.copysign(f);
                    self.at_limit = true;
                }
                self.held_n[a] = f;
            }
            if let Some(o) = ax.own.as_mut() {
                o.next.gemv(1.0, &o.phi, &o.xi, 0.0);
                o.next.gemv(1.0, &o.gamma_g, &self.x, 1.0);
                o.next.axpy(self.held_n[a], &o.gamma_h, 1.0);
                if !o.noise_rms.is_empty() {
                    for (n, rms) in o.noise.iter_mut().zip(&o.noise_rms) {
                        let z: f64 = o.rng.sample(StandardNormal);
                        *n = rms * z;
                    }
                    o.next.gemv(1.0, &o.gamma_noise, &o.noise, 1.0);
                }
                std::mem::swap(&mut o.xi, &mut o.next);
            }
        }
        self.saturated_steps += u64::from(self.at_limit);
        self.held_n
    }

    /// The force held now (N).
    pub fn held_n(&self) -> [f64; 2] {
        self.held_n
    }
}

impl crate::model::exact::beam::ExactBeam {
    /// Direction `axis`'s plant state as the controller reads it,
    /// x = [h, q, ḣ, q̇] (the hub at zero on a position drive).
    pub fn plant_state(&self, axis: usize, x: &mut DVector<f64>) {
        let n = self.chain.n_bend;
        let (pos, vel) = self
            .hub
            .as_ref()
            .map_or((0.0, 0.0), |h| (h.pos_m[axis], h.vel_m_s[axis]));
        x[0] = pos;
        x[n + 1] = vel;
        for i in 0..n {
            x[1 + i] = self.q[axis * n + i];
            x[n + 2 + i] = self.v[axis * n + i];
        }
    }
}
