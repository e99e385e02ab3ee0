//! The geometrically exact beam as a run steps it: state, the implicit
//! midpoint step, and what it reports.
//!
//! The coordinates q are the Galerkin model's (bending along X and along Y
//! in the clamped–free modes) plus twist amplitudes; the chain (`chain`)
//! turns them into the beam's exact shape. The elastic energy ½qᵀKq is exact
//! in these coordinates (K is the Galerkin stiffness, and GJ on the twist),
//! so the nonlinearity is all in the kinetic energy and in the weight, which
//! the chain integrates link by link.
//!
//! The step is the implicit midpoint rule on (q, p), p = M(q)q̇, which is
//! symplectic: without damping and with the hub still, energy oscillates at
//! O(dt²) and does not drift. The midpoint velocity is found by Newton's
//! method with the matrix M + (dt/2)C + (dt²/4)K, M taken at the step's
//! start (factored once a step; each iteration is one O(S·N) sweep). The hub's
//! acceleration enters as a uniform field, gravity less the acceleration, in
//! the hub's frame. While the hub, the loads and the beam stay in the XZ
//! plane, only the X coordinates are stepped: the out-of-plane and twist
//! forces vanish there exactly, by symmetry.

use super::chain::{Chain, MassScratch, Sweep};
use super::dense;
use crate::model::error::ModelError;
use crate::model::galerkin::Galerkin;
use crate::model::linear_axis::LinearAxis;
use crate::model::params::{Gravity, ModelParams, STANDARD_GRAVITY};

/// Twist shapes carried by the exact beam: sin((2i − 1)πs/2L), i = 1..3.
pub const TWIST_MODES: usize = 3;
/// Links of the chain drawn on screen (the model's own field, finer).
pub const DRAWN_LINKS: usize = 64;
/// A joint turning more than this (rad) means the links no longer resolve
/// the curvature.
pub const MAX_JOINT_RAD: f64 = 0.5;
/// Newton iterations before a step is refused.
pub const MAX_ITERATIONS: usize = 40;
/// The iteration at which a slow step refreshes Newton's matrix.
pub const SLOW_ITERATIONS: usize = 8;
/// Newton's relative tolerance on the midpoint velocity.
pub const TOLERANCE: f64 = 1e-10;

/// Where [`ExactBeam::residual`] writes.
#[derive(Clone, Copy)]
enum Resid {
    Rhs,
    Base,
    Column(usize),
}

type V3 = [f64; 3];

/// A geometrically exact beam on a position-driven hub.
#[derive(Debug, Clone)]
pub struct ExactBeam {
    pub(super) chain: Chain,
    pub(super) drawn: Chain,
    pub(super) nq: usize,
    pub(super) length_m: f64,
    pub(super) dt_s: f64,
    /// K, row-major nq × nq.
    pub(super) stiffness: Vec<f64>,
    /// C, row-major nq × nq: the linear model's modal damping.
    pub(super) damping: Vec<f64>,
    pub(super) gravity_m_s2: V3,
    pub(super) q: Vec<f64>,
    pub(super) p: Vec<f64>,
    pub(super) v: Vec<f64>,
    pub(super) accel: Vec<f64>,
    pub(super) spatial: bool,
    pub(super) sweep: Sweep,
    pub(super) mass: MassScratch,
    /// The factor of the mass matrix at the current q.
    pub(super) mass_factor: Vec<f64>,
    /// Newton's matrix: Cholesky-factored from the mass matrix, or
    /// LU-factored by differences.
    pub(super) newton: Vec<f64>,
    pub(super) pivot: Vec<usize>,
    pub(super) vm: Vec<f64>,
    pub(super) force: Vec<f64>,
    r0: Vec<f64>,

    pub(super) q_mid: Vec<f64>,
    pub(super) rhs: Vec<f64>,
    /// First moment Σmp of the straight beam (kg·m), for the weight's zero.
    pub(super) straight_moment_kg_m: V3,
    /// Energy dissipated and work done by the hub (J).
    pub dissipated_j: f64,
    /// Work of the hub's acceleration and of the tip force on the beam (J).
    pub work_j: f64,
    /// Newton iterations of the last step.
    pub iterations: usize,
}

impl ExactBeam {
    /// The exact beam of `params` with `links` links, on the Galerkin
    /// matrices `g` and the linear directions `axes` (their modal damping).
    pub fn new(
        params: &ModelParams,
        g: &Galerkin,
        axes: &[LinearAxis],
        links: usize,
        dt_s: f64,
    ) -> Result<Self, ModelError> {
        let b = &params.beam;
        let (l, n) = (b.length_m, g.n());
        let slope = |r: usize, s: f64| g.modes[r].eval(s, l).d1;
        let twist = |i: usize, s: f64| {
            let k = (2 * i + 1) as f64 * std::f64::consts::PI / (2.0 * l);
            (k * s).sin()
        };
        let build = |links| {
            Chain::new(
                l,
                links,
                n,
                TWIST_MODES,
                b.linear_density_kg_m,
                b.twist_inertia_kg_m,
                b.tip_mass_kg,
                slope,
                twist,
            )
        };
        let chain = build(links);
        let nq = chain.nq();
        let mut stiffness = vec![0.0; nq * nq];
        let mut damping = vec![0.0; nq * nq];
        for (dir, ei) in [(0, b.ei_x_n_m2), (1, b.ei_y_n_m2)] {
            let c =
                super::linear::modal_damping(g, &axes[dir.min(axes.len() - 1)], ei, &b.damping)?;
            for i in 0..n {
                for j in 0..n {
                    let (r, s) = (dir * n + i, dir * n + j);
                    stiffness[r * nq + s] = ei * g.stiffness_per_ei[(i, j)];
                    damping[r * nq + s] = c[i * n + j];
                }
            }
        }
        for i in 0..TWIST_MODES {
            // ∫χ′² = k²L/2, ∫χ² = L/2 on sin(ks)
            let k = (2 * i + 1) as f64 * std::f64::consts::PI / (2.0 * l);
            let r = 2 * n + i;
            let (kt, mt) = (
                b.torsion_gj_n_m2 * k * k * l / 2.0,
                b.twist_inertia_kg_m * l / 2.0,
            );
            stiffness[r * nq + r] = kt;
            let w = (kt / mt).sqrt();
            damping[r * nq + r] = 2.0 * b.damping.ratio_for(i, w) * w * mt;
        }
        let gz = match params.gravity {
            Gravity::Off => 0.0,
            // the clamp's frame has z along the beam: up when upright
            Gravity::Upright => -STANDARD_GRAVITY,
            Gravity::Hanging => STANDARD_GRAVITY,
        };
        let mut beam = Self {
            drawn: build(DRAWN_LINKS),
            chain,
            nq,
            length_m: l,
            dt_s,
            stiffness,
            damping,
            gravity_m_s2: [0.0, 0.0, gz],
            q: vec![0.0; nq],
            p: vec![0.0; nq],
            v: vec![0.0; nq],
            accel: vec![0.0; nq],
            spatial: false,
            sweep: Sweep::new(links, nq),
            mass: MassScratch::new(nq),
            mass_factor: vec![0.0; nq * nq],
            newton: vec![0.0; nq * nq],
            pivot: vec![0; nq],
            vm: vec![0.0; nq],
            force: vec![0.0; nq],
            r0: vec![0.0; nq],

            q_mid: vec![0.0; nq],
            rhs: vec![0.0; nq],
            straight_moment_kg_m: [0.0; 3],
            dissipated_j: 0.0,
            work_j: 0.0,
            iterations: 0,
        };
        beam.refresh_from_velocity()?;
        beam.straight_moment_kg_m = beam.sweep.first_moment_kg_m;
        Ok(beam)
    }

    /// Coordinates in all (X bending, Y bending, twist).
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Straight and at rest, the bookkeeping cleared.
    pub fn reset(&mut self) {
        self.q.fill(0.0);
        self.v.fill(0.0);
        self.accel.fill(0.0);
        self.spatial = false;
        self.dissipated_j = 0.0;
        self.work_j = 0.0;
        // a straight beam's mass matrix is positive definite
        let _ = self.refresh_from_velocity();
    }

    /// Sets one bending direction's coordinates and rates (0 = X, 1 = Y),
    /// or the twist's (2).
    pub fn set_coordinates(
        &mut self,
        group: usize,
        q: &[f64],
        q_dot: &[f64],
    ) -> Result<(), ModelError> {
        let n = self.chain.n_bend;
        let (start, len) = match group {
            0 => (0, n),
            1 => (n, n),
            _ => (2 * n, TWIST_MODES),
        };
        for i in 0..len {
            self.q[start + i] = q.get(i).copied().unwrap_or(0.0);
            self.v[start + i] = q_dot.get(i).copied().unwrap_or(0.0);
        }
        if group > 0 && (q.iter().chain(q_dot).any(|&x| x != 0.0)) {
            self.spatial = true;
        }
        self.accel.fill(0.0);
        self.refresh_from_velocity()
    }

    /// A knock: the tip's momentum jumps by `impulse_n_s` (X, Y).
    pub fn apply_tip_impulse(&mut self, impulse_n_s: [f64; 2]) -> Result<(), ModelError> {
        if impulse_n_s[1] != 0.0 && !self.spatial {
            self.spatial = true;
            self.refresh_from_velocity()?;
        }
        // Jᵀ·impulse: the sweep's load of a tip "force" on a beam at rest
        self.rhs.fill(0.0);
        let kick = [impulse_n_s[0], impulse_n_s[1], 0.0];
        self.chain.sweep(
            &self.q,
            &self.rhs,
            [0.0; 3],
            kick,
            self.spatial,
            &mut self.sweep,
        );
        let nk = self.chain.active(self.spatial);
        for k in 0..nk {
            self.p[k] += self.sweep.load[k];
        }
        self.refresh_from_momentum()
    }

    /// Builds and factors the mass matrix at the current q, sets p = M q̇,
    /// and sweeps there.
    pub(super) fn refresh_from_velocity(&mut self) -> Result<(), ModelError> {
        self.factor_mass()?;
        let g = self.gravity_m_s2;
        self.chain
            .sweep(&self.q, &self.v, g, [0.0; 3], self.spatial, &mut self.sweep);
        let nk = self.chain.active(self.spatial);
        self.p[..nk].copy_from_slice(&self.sweep.momentum[..nk]);
        Ok(())
    }

    /// Builds and factors the mass matrix at the current q and sets
    /// q̇ = M⁻¹p; the kinetic energy and the tip follow without a sweep.
    pub(super) fn refresh_from_momentum(&mut self) -> Result<(), ModelError> {
        self.factor_mass()?;
        let nk = self.chain.active(self.spatial);
        self.v[..nk].copy_from_slice(&self.p[..nk]);
        dense::solve(&self.mass_factor, nk, self.nq, &mut self.v[..nk]);
        self.sweep.kinetic_j = 0.5 * (0..nk).map(|k| self.v[k] * self.p[k]).sum::<f64>();
        self.sweep.tip_m = self.mass.tip_m;
        self.sweep.first_moment_kg_m = self.mass.first_moment_kg_m;
        self.sweep.max_joint_rad = self.mass.max_joint_rad;
        Ok(())
    }

    fn factor_mass(&mut self) -> Result<(), ModelError> {
        self.chain.mass_into(&self.q, self.spatial, &mut self.mass);
        let nk = self.chain.active(self.spatial);
        self.mass_factor.copy_from_slice(&self.mass.mass);
        if !dense::cholesky(&mut self.mass_factor, nk, self.nq) {
            return Err(ModelError::Numerical(
                "the exact beam's mass matrix is not positive definite".into(),
            ));
        }
        Ok(())
    }

    /// The step's residual at the midpoint velocity `self.vm`:
    /// M(q_m)v_m − p₀ − (dt/2)F(q_m, v_m) into `out`, the force F into
    /// `self.force`; q_m = q₀ + (dt/2)v_m.
    fn residual(&mut self, field: [f64; 3], push: [f64; 3], out: Resid) {
        let (dt, nq, nk) = (self.dt_s, self.nq, self.chain.active(self.spatial));
        for k in 0..nk {
            self.q_mid[k] = self.q[k] + 0.5 * dt * self.vm[k];
        }
        self.chain.sweep(
            &self.q_mid,
            &self.vm,
            field,
            push,
            self.spatial,
            &mut self.sweep,
        );
        for k in 0..nk {
            let mut f = self.sweep.dt_dq[k] + self.sweep.load[k];
            let row = &self.stiffness[k * nq..k * nq + nk];
            let crow = &self.damping[k * nq..k * nq + nk];
            for j in 0..nk {
                f -= row[j] * self.q_mid[j] + crow[j] * self.vm[j];
            }
            self.force[k] = f;
            let r = self.sweep.momentum[k] - self.p[k] - 0.5 * dt * f;
            match out {
                Resid::Rhs => self.rhs[k] = r,
                Resid::Base => self.r0[k] = r,
                Resid::Column(c) => self.newton[k * nq + c] = r,
            }
        }
    }

    /// Newton's matrix ∂R/∂v_m by differences at the current `vm` (N + 1
    /// sweeps), LU-factored: for a step the start's matrix is slow on.
    fn refresh_jacobian(&mut self, field: [f64; 3], push: [f64; 3]) -> bool {
        let (nq, nk) = (self.nq, self.chain.active(self.spatial));
        self.residual(field, push, Resid::Base);
        let vmax = self.vm[..nk].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let eps = 1e-7 * (vmax + self.length_m);
        for c in 0..nk {
            let keep = self.vm[c];
            self.vm[c] = keep + eps;
            self.residual(field, push, Resid::Column(c));
            self.vm[c] = keep;
            for k in 0..nk {
                self.newton[k * nq + c] = (self.newton[k * nq + c] - self.r0[k]) / eps;
            }
        }
        dense::lu(&mut self.newton, nk, nq, &mut self.pivot)
    }

    /// Newton's method on the midpoint velocity `vm`: from the predictor
    /// v₀ + (dt/2)a, with M(q₀) + (dt/2)C + (dt²/4)K (the full Jacobian by
    /// differences if it is slow), until the estimated error is below the
    /// tolerance. Leaves the midpoint's force in `force` and its sweep.
    fn solve_midpoint(
        &mut self,
        time_s: f64,
        field: [f64; 3],
        push: [f64; 3],
    ) -> Result<(), ModelError> {
        let (dt, nq, nk) = (self.dt_s, self.nq, self.chain.active(self.spatial));
        for k in 0..nk {
            self.vm[k] = self.v[k] + 0.5 * dt * self.accel[k];
        }
        // Newton's matrix from the step's start: M(q₀) + (dt/2)C + (dt²/4)K
        for i in 0..nk {
            for j in 0..nk {
                let r = i * nq + j;
                self.newton[r] = self.mass.mass[r]
                    + 0.5 * dt * self.damping[r]
                    + 0.25 * dt * dt * self.stiffness[r];
            }
        }
        if !dense::cholesky(&mut self.newton, nk, nq) {
            return Err(self.failed(time_s, "its Newton matrix lost positive definiteness"));
        }
        let mut lu = false;
        let scale_v = self.length_m / dt;
        let mut converged = false;
        let mut last_update = f64::INFINITY;
        self.iterations = 0;
        while self.iterations < MAX_ITERATIONS {
            self.iterations += 1;
            // a slow step (a bent beam's twist swings its whole shape, whose
            // inertia the start's mass matrix misses) takes the full Jacobian
            if self.iterations == SLOW_ITERATIONS {
                if !self.refresh_jacobian(field, push) {
                    break;
                }
                lu = true;
            }
            self.residual(field, push, Resid::Rhs);
            let vmax = self.vm[..nk].iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if lu {
                dense::lu_solve(
                    &self.newton,
                    nk,
                    nq,
                    &self.pivot,
                    &mut self.rhs,
                    &mut self.r0,
                );
            } else {
                dense::solve(&self.newton, nk, nq, &mut self.rhs[..nk]);
            }
            let mut dmax = 0.0f64;
            for k in 0..nk {
                self.vm[k] -= self.rhs[k];
                dmax = dmax.max(self.rhs[k].abs());
            }
            if !dmax.is_finite() {
                break;
            }
            // the error left is about θ/(1 − θ) times the last update, θ the
            // contraction from the last two: stop on that estimate, not an
            // iteration later (the first update alone says nothing of θ)
            let theta = (dmax / last_update).min(0.99);
            last_update = dmax;
            let left = if self.iterations > 1 {
                theta / (1.0 - theta) * dmax
            } else {
                dmax
            };
            if left <= TOLERANCE * vmax + 1e-14 * scale_v {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(self.failed(
                time_s,
                &format!("Newton's method did not settle in {MAX_ITERATIONS} iterations"),
            ));
        }
        Ok(())
    }

    /// One step of dt under the hub accelerations `acc_start`/`acc_end`
    /// (m/s², X and Y, at the step's ends) and a tip force held over it.
    pub fn step(
        &mut self,
        time_s: f64,
        acc_start: [f64; 2],
        acc_end: [f64; 2],
        tip_force_n: [f64; 2],
    ) -> Result<(), ModelError> {
        let dt = self.dt_s;
        let a = [
            0.5 * (acc_start[0] + acc_end[0]),
            0.5 * (acc_start[1] + acc_end[1]),
        ];
        if !self.spatial && (a[1] != 0.0 || tip_force_n[1] != 0.0) {
            self.spatial = true;
            self.refresh_from_velocity()?;
        }
        let g = self.gravity_m_s2;
        let field = [g[0] - a[0], g[1] - a[1], g[2]];
        let push = [tip_force_n[0], tip_force_n[1], 0.0];
        let (nq, nk) = (self.nq, self.chain.active(self.spatial));
        self.solve_midpoint(time_s, field, push)?;
        // the work of the hub's acceleration and the tip force, the loss to damping
        let pm = self.sweep.linear_momentum_kg_m_s;
        let tv = self.sweep.tip_vel_m_s;
        self.work_j +=
            dt * (-(a[0] * pm[0] + a[1] * pm[1]) + tip_force_n[0] * tv[0] + tip_force_n[1] * tv[1]);
        let mut loss = 0.0;
        for i in 0..nk {
            for j in 0..nk {
                loss += self.vm[i] * self.damping[i * nq + j] * self.vm[j];
            }
        }
        self.dissipated_j += dt * loss;
        for k in 0..nk {
            self.q[k] += dt * self.vm[k];
            self.p[k] += dt * self.force[k];
            self.r0[k] = self.v[k];
        }
        self.refresh_from_momentum()
            .map_err(|_| self.failed(time_s, "its mass matrix lost positive definiteness"))?;
        for k in 0..nk {
            self.accel[k] = (self.v[k] - self.r0[k]) / dt;
        }
        self.check(time_s + dt)
    }

    fn failed(&self, time_s: f64, what: &str) -> ModelError {
        ModelError::Diverged {
            time_s,
            cause: format!(
                "the exact beam's step failed ({what}): the load or the motion is beyond what {} links \
                 and dt = {} s resolve; reduce sim.dt, raise model.segments, or soften the motion",
                self.chain.links, self.dt_s
            ),
        }
    }

    /// Refuses a state that is not finite or that turns a joint too far.
    fn check(&self, time_s: f64) -> Result<(), ModelError> {
        if !self.q.iter().chain(&self.v).all(|x| x.is_finite()) {
            return Err(ModelError::Diverged {
                time_s,
                cause: "the exact beam's state became non-finite; reduce sim.dt".into(),
            });
        }
        let (turn, link) = self.sweep.max_joint_rad;
        if turn > MAX_JOINT_RAD {
            return Err(ModelError::Diverged {
                time_s,
                cause: format!(
                    "the beam turns {:.0}° within one of its {} links (near s = {:.3} m): it bends more \
                     sharply than they resolve; raise model.segments (now {}), add modes (beam.modes), \
                     or soften the motion",
                    turn.to_degrees(),
                    self.chain.links,
                    (link as f64 + 0.5) * self.chain.link_m,
                    self.chain.links
                ),
            });
        }
        Ok(())
    }

    /// The tip's position relative to the clamp (m): X, Y, and along the
    /// beam less L (its shortening, negative).
    pub fn tip_deflection_m(&self) -> [f64; 3] {
        let t = self.sweep.tip_m;
        [t[0], t[1], t[2] - self.length_m]
    }

    /// Kinetic energy relative to the hub (J).
    pub fn kinetic_j(&self) -> f64 {
        self.sweep.kinetic_j
    }

    /// Elastic energy and the weight's potential from the straight beam (J).
    pub fn potential_j(&self) -> f64 {
        let nq = self.nq;
        let mut e = 0.0;
        for i in 0..nq {
            for j in 0..nq {
                e += 0.5 * self.q[i] * self.stiffness[i * nq + j] * self.q[j];
            }
        }
        let (g, m, m0) = (
            self.gravity_m_s2,
            self.sweep.first_moment_kg_m,
            self.straight_moment_kg_m,
        );
        e - (g[0] * (m[0] - m0[0]) + g[1] * (m[1] - m0[1]) + g[2] * (m[2] - m0[2]))
    }

    /// The centerline for drawing: `points` positions from the clamp to the
    /// tip along the model's own field on a finer chain, and each drawn link's
    /// frame (columns: the section's axes and the tangent).
    pub fn centerline_into(&self, out: &mut Vec<V3>, frames: Option<&mut Vec<[V3; 3]>>) {
        self.drawn.nodes_into(&self.q, self.spatial, out, frames);
    }
}
