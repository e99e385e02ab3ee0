//! The exact beam's implicit midpoint step solved: Newton's method on the
//! midpoint velocity (docs/exact.md §2), its residual, its first guess and,
//! for a slow step, the full Jacobian by differences. On a free hub the
//! hub's midpoint velocity is solved with the beam's, its row of the
//! residual its momentum balance, through the Schur complement (`hub`).

use super::beam::{ExactBeam, MAX_ITERATIONS, Resid, SLOW_ITERATIONS, TOLERANCE};
use super::chain::Loads;
use super::dense;
use super::hub::FreeHub;
use crate::model::error::ModelError;

impl ExactBeam {
    /// The sweep's loads at the midpoint: on a free hub the clamp moves at
    /// the hub's midpoint velocity.
    fn midpoint_loads(&self, field: [f64; 3], push: [f64; 3]) -> Loads {
        let clamp = self
            .hub
            .as_ref()
            .map_or([0.0; 3], |h| FreeHub::clamp(h.mid_vel));
        Loads {
            field_m_s2: field,
            tip_force_n: push,
            clamp_vel_m_s: clamp,
        }
    }

    /// The step's residual at the midpoint velocity `self.vm`:
    /// M(q_m)v_m − p₀ − (dt/2)F(q_m, v_m) into `out`, the force F into
    /// `self.force`; q_m = q₀ + (dt/2)v_m. On a free hub, also its
    /// momentum's residual, returned (zero without one).
    pub(super) fn residual(&mut self, field: [f64; 3], push: [f64; 3], out: Resid) -> [f64; 2] {
        let (dt, nq, nk) = (self.dt_s, self.nq, self.chain.active(self.spatial));
        for k in 0..nk {
            self.q_mid[k] = self.q[k] + 0.5 * dt * self.vm[k];
        }
        let loads = self.midpoint_loads(field, push);
        self.chain
            .sweep(&self.q_mid, &self.vm, loads, self.spatial, &mut self.sweep);
        for k in 0..nk {
            let row = &self.stiffness[k * nq..k * nq + nk];
            let crow = &self.damping[k * nq..k * nq + nk];
            let f = self.sweep.force[k]
                - dense::dot(row, &self.q_mid[..nk])
                - dense::dot(crow, &self.vm[..nk]);
            self.force[k] = f;
            let r = self.sweep.momentum[k] - self.p[k] - 0.5 * dt * f;
            match out {
                Resid::Rhs => self.rhs[k] = r,
                Resid::Base => self.r0[k] = r,
                Resid::Column(c) => self.newton[k * nq + c] = r,
            }
        }
        let pm = self.sweep.linear_momentum_kg_m_s;
        self.hub.as_ref().map_or([0.0; 2], |h| {
            std::array::from_fn(|a| {
                h.mass_kg[a] * h.mid_vel[a] + pm[a] - h.momentum[a] - 0.5 * dt * h.force_n[a]
            })
        })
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

    /// Newton's matrix from the step's start, M(q₀) + (dt/2)C + (dt²/4)K,
    /// factored; on a free hub, with its Schur complement.
    fn factor_newton(&mut self, time_s: f64) -> Result<(), ModelError> {
        let (dt, nq, nk) = (self.dt_s, self.nq, self.chain.active(self.spatial));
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
        if let Some(h) = self.hub.as_mut() {
            h.prepare(&self.newton, nk, nq, &self.mass.hub_coupling[..nk]);
        }
        Ok(())
    }

    /// Newton's method on the midpoint velocity `vm` (and a free hub's):
    /// from the predictor, with M(q₀) + (dt/2)C + (dt²/4)K (the full
    /// Jacobian by differences if it is slow, on a clamped hub), until the
    /// estimated error is below the tolerance. Leaves the midpoint's force
    /// in `force` and its sweep.
    pub(super) fn solve_midpoint(
        &mut self,
        time_s: f64,
        field: [f64; 3],
        push: [f64; 3],
    ) -> Result<(), ModelError> {
        let (dt, nq, nk) = (self.dt_s, self.nq, self.chain.active(self.spatial));
        self.predict(nk);
        self.factor_newton(time_s)?;
        let mut lu = false;
        let scale_v = self.length_m / dt;
        let mut converged = false;
        let mut last_update = f64::INFINITY;
        self.iterations = 0;
        while self.iterations < MAX_ITERATIONS {
            self.iterations += 1;
            // a slow step (a bent beam's twist swings its whole shape, whose
            // inertia the start's mass matrix misses) takes the full Jacobian
            if self.iterations == SLOW_ITERATIONS && self.hub.is_none() {
                if !self.refresh_jacobian(field, push) {
                    break;
                }
                lu = true;
            }
            let r_hub = self.residual(field, push, Resid::Rhs);
            let mut vmax = self.vm[..nk].iter().fold(0.0f64, |a, v| a.max(v.abs()));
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
            if let Some(h) = self.hub.as_mut() {
                let dh = h.solve(
                    &mut self.rhs[..nk],
                    nq,
                    &self.mass.hub_coupling[..nk],
                    r_hub,
                );
                for a in 0..2 {
                    h.mid_vel[a] -= dh[a];
                    dmax = dmax.max(dh[a].abs());
                    vmax = vmax.max(h.mid_vel[a].abs());
                }
            }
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

    /// The first guess at the midpoint velocity: extrapolated from the last
    /// three steps' (its error O(dt³), a tenth of the one below at the first
    /// mode's rate, which saves Newton an iteration), from two, or after a
    /// jump in the state, v₀ + (dt/2)a from the last step's end; a free
    /// hub's from its last step's change.
    fn predict(&mut self, nk: usize) {
        let (nq, dt) = (self.nq, self.dt_s);
        let (p1, rest) = self.past_vm.split_at(nq);
        let (p2, p3) = rest.split_at(nq);
        for k in 0..nk {
            self.vm[k] = match self.past_steps {
                3.. => 3.0 * (p1[k] - p2[k]) + p3[k],
                2 => 2.0 * p1[k] - p2[k],
                _ => self.v[k] + 0.5 * dt * self.accel[k],
            };
        }
        if let Some(h) = self.hub.as_mut() {
            h.mid_vel = std::array::from_fn(|a| h.vel_m_s[a] + 0.5 * dt * h.accel[a]);
        }
    }
}
